//! `dualspin report --pdf`: the report's page printed by headless Chromium (its print-to-PDF,
//! with the page's `@media print` rules: no figure or table cut by a page break), written
//! atomically as `DIR/report.pdf`.
//!
//! The browser is `$CHROMIUM` or the first of `chromium`, `chromium-browser`, `google-chrome`
//! on `PATH`; it runs with a fresh temporary profile, no network services, no sandbox (it
//! prints a local file) and no header or footer.

use anyhow::{Context, Result, bail};
use std::path::{Path, PathBuf};
use std::process::Command;

/// The flags of every Chromium run (no network, no profile state, no GPU).
const FLAGS: [&str; 9] = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-pdf-header-footer",
];

/// The browser to print with (module docs); an error naming what to install when none is found.
pub fn chromium() -> Result<PathBuf> {
    let env = std::env::var_os("CHROMIUM").filter(|v| !v.is_empty());
    let names: Vec<PathBuf> = env
        .into_iter()
        .map(PathBuf::from)
        .chain(["chromium", "chromium-browser", "google-chrome"].map(PathBuf::from))
        .collect();
    for name in &names {
        if name.components().count() > 1 {
            if name.is_file() {
                return Ok(name.clone());
            }
            continue;
        }
        let path = std::env::var_os("PATH").unwrap_or_default();
        for dir in std::env::split_paths(&path) {
            let candidate = dir.join(name);
            if candidate.is_file() {
                return Ok(candidate);
            }
        }
    }
    bail!(
        "no Chromium found to print the PDF (looked for $CHROMIUM, chromium, chromium-browser, google-chrome on PATH): install Debian's chromium package, or leave out --pdf"
    )
}

/// Prints `dir/index.html` to `dir/report.pdf` atomically; returns the PDF's path.
pub fn print(browser: &Path, dir: &Path) -> Result<PathBuf> {
    let dir = std::fs::canonicalize(dir).with_context(|| format!("--pdf: {}", dir.display()))?;
    let profile = tempdir(&dir)?;
    let tmp_pdf = dir.join(format!(".report.pdf.tmp-{}", std::process::id()));
    // Both removed by an interrupt too (`sim::output::temporaries`).
    sim::output::temporaries::register(&profile);
    sim::output::temporaries::register(&tmp_pdf);
    let status = Command::new(browser)
        .args(FLAGS)
        .arg(format!("--user-data-dir={}", profile.display()))
        .arg(format!("--print-to-pdf={}", tmp_pdf.display()))
        .arg(format!("file://{}", dir.join("index.html").display()))
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .status();
    // Best effort: the profile is ours and temporary.
    let _ = std::fs::remove_dir_all(&profile);
    sim::output::temporaries::release(&profile);
    let ok = matches!(&status, Ok(s) if s.success())
        && std::fs::read(&tmp_pdf).is_ok_and(|b| b.starts_with(b"%PDF"));
    if !ok {
        let _ = std::fs::remove_file(&tmp_pdf);
        sim::output::temporaries::release(&tmp_pdf);
        match status {
            Err(e) => bail!("--pdf: running {}: {e}", browser.display()),
            Ok(s) => bail!(
                "--pdf: {} did not print the page ({s}); the HTML report is written",
                browser.display()
            ),
        }
    }
    let target = dir.join("report.pdf");
    let renamed = std::fs::rename(&tmp_pdf, &target);
    if renamed.is_err() {
        let _ = std::fs::remove_file(&tmp_pdf);
    }
    sim::output::temporaries::release(&tmp_pdf);
    renamed.with_context(|| format!("--pdf: renaming into {}", target.display()))?;
    Ok(target)
}

/// A fresh, empty directory for the browser's profile, beside the system's temporary files.
fn tempdir(near: &Path) -> Result<PathBuf> {
    let base = std::env::temp_dir();
    for k in 0..100u32 {
        let p = base.join(format!("dualspin-chromium-{}-{k}", std::process::id()));
        if std::fs::create_dir(&p).is_ok() {
            return Ok(p);
        }
    }
    bail!(
        "--pdf: cannot create a temporary browser profile in {} (for {})",
        base.display(),
        near.display()
    )
}
