//! Nothing lost: output directories dualspin did not write are refused, symbolic links are
//! followed (the link stays), a closed standard output ends quietly, a full one exits 2.

use std::io::Read;
use std::path::PathBuf;
use std::process::{Command, Output, Stdio};

fn dualspin(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_dualspin"))
        .args(args)
        .output()
        .expect("the binary runs")
}

fn temp_dir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("dualspin-noloss-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Runs dualspin with `args`, reads the first 10 bytes of its standard output and closes the
/// pipe: the rest of the output meets a broken pipe.
fn read_ten_bytes_then_close(args: &[&str]) -> Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_dualspin"))
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut first = [0u8; 10];
    child.stdout.take().unwrap().read_exact(&mut first).unwrap();
    child.wait_with_output().unwrap()
}

#[test]
fn a_directory_dualspin_did_not_write_is_never_replaced() {
    let root = temp_dir("dir");
    let thesis = root.join("thesis");
    std::fs::create_dir_all(&thesis).unwrap();
    std::fs::write(thesis.join("chapter1.tex"), "my work").unwrap();
    let o = dualspin(&["rlocus", "--all", "--out", thesis.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("was not written by dualspin"), "{err}");
    assert_eq!(
        std::fs::read_to_string(thesis.join("chapter1.tex")).unwrap(),
        "my work"
    );
    // A fresh directory is written, marked, and may be replaced by the next run.
    let figs = root.join("figs");
    for _ in 0..2 {
        let o = dualspin(&["rlocus", "--all", "--out", figs.to_str().unwrap()]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        assert!(figs.join(".dualspin-output").is_file());
    }
    std::fs::remove_dir_all(&root).unwrap();
}

#[cfg(unix)]
#[test]
fn an_svg_onto_a_symlink_replaces_the_target_and_keeps_the_link() {
    let root = temp_dir("link");
    let target = root.join("real.svg");
    std::fs::write(&target, "old").unwrap();
    let link = root.join("link.svg");
    std::os::unix::fs::symlink("real.svg", &link).unwrap();
    let o = dualspin(&[
        "rlocus",
        "--loop",
        "lateral",
        "--svg",
        link.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(
        std::fs::symlink_metadata(&link)
            .unwrap()
            .file_type()
            .is_symlink()
    );
    assert!(
        std::fs::read_to_string(&target)
            .unwrap()
            .starts_with("<svg")
    );
    std::fs::remove_dir_all(&root).unwrap();
}

#[test]
fn a_closed_stdout_ends_quietly_and_a_full_one_exits_2() {
    let out = read_ten_bytes_then_close(&["rlocus", "--loop", "lateral", "--json"]);
    assert_eq!(out.status.code(), Some(0));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!err.contains("panicked"), "{err}");
    if std::path::Path::new("/dev/full").exists() {
        let full = std::fs::OpenOptions::new()
            .write(true)
            .open("/dev/full")
            .unwrap();
        let o = Command::new(env!("CARGO_BIN_EXE_dualspin"))
            .arg("analyze")
            .stdout(full)
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(2));
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(
            err.contains("standard output") && !err.contains("panicked"),
            "{err}"
        );
    }
}

#[test]
fn an_output_that_is_an_input_of_the_run_is_refused() {
    let root = temp_dir("same");
    let toml = root.join("my.toml");
    let shown = dualspin(&["scenario", "show"]);
    std::fs::write(&toml, &shown.stdout).unwrap();
    for args in [
        vec!["simulate", "--loop", "lateral", "--duration", "1", "--csv"],
        vec!["sweep", "--loop", "lateral", "--duration", "1", "--out"],
    ] {
        let mut a = args.clone();
        a.push(toml.to_str().unwrap());
        a.extend(["--scenario", toml.to_str().unwrap()]);
        let o = dualspin(&a);
        assert_eq!(o.status.code(), Some(2), "{a:?}");
        assert!(String::from_utf8_lossy(&o.stderr).contains("is an input of this run"));
        assert_eq!(
            std::fs::read(&toml).unwrap(),
            shown.stdout,
            "the scenario is intact"
        );
    }
    std::fs::remove_dir_all(&root).unwrap();
}

#[test]
fn an_interrupted_run_keeps_the_old_file_and_leaves_no_temporary() {
    let dir = temp_dir("sigint");
    let csv = dir.join("run.csv");
    std::fs::write(&csv, "precious\n").unwrap();
    // A nonlinear run of 100 orbits takes well over a minute: it is interrupted while writing.
    let mut child = Command::new(env!("CARGO_BIN_EXE_dualspin"))
        .args([
            "simulate",
            "--loop",
            "lateral",
            "--model",
            "nonlinear",
            "--orbits",
            "100",
            "--csv",
        ])
        .arg(&csv)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let temporaries = || {
        std::fs::read_dir(&dir)
            .unwrap()
            .filter_map(Result::ok)
            .filter(|e| e.file_name().to_string_lossy().contains(".tmp-"))
            .count()
    };
    let start = std::time::Instant::now();
    while temporaries() == 0 {
        assert!(
            child.try_wait().unwrap().is_none(),
            "the run ended before it was interrupted"
        );
        assert!(
            start.elapsed().as_secs() < 60,
            "the run never started writing"
        );
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    {
        let signal = "-INT";
        let sent = Command::new("kill")
            .args([signal, &child.id().to_string()])
            .status()
            .unwrap();
        assert!(sent.success());
    }
    let status = child.wait().unwrap();
    assert_eq!(status.code(), Some(130), "exit code after SIGINT");
    assert_eq!(std::fs::read_to_string(&csv).unwrap(), "precious\n");
    assert_eq!(temporaries(), 0, "the temporary was removed");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `/dev/stdout` onto a pipe names a FIFO through /proc's magic link (`pipe:[…]`, no path to
/// rename onto): it is written through, as `-` is.
#[cfg(target_os = "linux")]
#[test]
fn a_csv_onto_dev_stdout_through_a_pipe_is_written_through() {
    let o = dualspin(&["simulate", "--orbits", "0.001", "--csv", "/dev/stdout"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(out.starts_with('#'), "{}", &out[..out.len().min(200)]);
    // Header lines, the column names, then rows: 0.001 orbit at the default step.
    assert!(out.lines().filter(|l| !l.starts_with('#')).count() > 2);
    // Its reader going away ends the run quietly, through `/dev/stdout` as through `-`.
    for csv in ["/dev/stdout", "-"] {
        let out = read_ten_bytes_then_close(&["simulate", "--orbits", "1", "--csv", csv]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(0), "{csv}: {err}");
        assert!(err.is_empty(), "{csv}: {err}");
    }
}
