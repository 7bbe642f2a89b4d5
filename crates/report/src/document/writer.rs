//! Writing a document atomically: everything goes into a fresh temporary directory next to
//! the target, which replaces the target only once every file is written. A failed run removes
//! its temporary directory and leaves the target as it was (absent, or the previous report).
//!
//! Only a directory dualspin wrote is ever replaced: every output directory holds the marker
//! file [`MARKER`], and an existing target without it (a thesis folder, the current directory)
//! is refused unless it is empty, so no run can delete a user's files.
//!
//! Layout of the output directory:
//! ```text
//! DIR/index.html        the self-contained page
//! DIR/report.md         the Markdown version
//! DIR/figures/ID.svg    every figure (the Markdown links to these)
//! DIR/data/NAME         the data behind every figure (CSV/JSON) and every table (ID.csv)
//! ```

use super::{Document, html, markdown};
use crate::ReportError;
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

/// The marker file in every directory dualspin writes (module docs).
pub const MARKER: &str = ".dualspin-output";

/// Whether `dir` may be replaced: it holds [`MARKER`], or it is empty.
fn replaceable(dir: &Path) -> bool {
    dir.join(MARKER).is_file()
        || std::fs::read_dir(dir).is_ok_and(|mut entries| entries.next().is_none())
}

/// What was written.
#[derive(Debug, Clone, PartialEq)]
pub struct Written {
    /// The output directory.
    pub dir: PathBuf,
    /// Every file, relative to `dir`, sorted.
    pub files: Vec<PathBuf>,
}

/// Writes `doc` to `dir` atomically (module docs).
pub fn write(doc: &Document, dir: &Path) -> Result<Written, ReportError> {
    write_with(dir, |root| fill(doc, root))
}

/// Writes every figure of `doc` alone to `dir` atomically, with the same marker rule as
/// [`write()`]: `DIR/ID.svg`, each a standalone SVG with its label and caption in `<title>` and
/// its note in `<desc>` ([`super::Figure::standalone_svg`]).
pub fn write_figures(doc: &Document, dir: &Path) -> Result<Written, ReportError> {
    write_with(dir, |root| {
        std::fs::create_dir_all(root).map_err(io("create", root))?;
        write_marker(root)?;
        let mut names = BTreeSet::new();
        let mut files = Vec::new();
        for f in doc.figures() {
            check_name(&f.id, &mut names)?;
            let rel = PathBuf::from(format!("{}.svg", f.id));
            let path = root.join(&rel);
            std::fs::write(&path, f.standalone_svg()).map_err(io("write", &path))?;
            files.push(rel);
        }
        files.sort();
        Ok(files)
    })
}

/// The atomic replacement of `dir` by a fresh directory `fill` writes (module docs).
fn write_with(
    dir: &Path,
    fill: impl FnOnce(&Path) -> Result<Vec<PathBuf>, ReportError>,
) -> Result<Written, ReportError> {
    let name = dir.file_name().ok_or_else(|| ReportError::BadOutputDir {
        path: dir.to_path_buf(),
        problem: "has no final component",
    })?;
    let parent = match dir.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    if dir.exists() && !dir.is_dir() {
        return Err(ReportError::BadOutputDir {
            path: dir.to_path_buf(),
            problem: "exists and is not a directory",
        });
    }
    if dir.is_dir() && !replaceable(dir) {
        return Err(ReportError::BadOutputDir {
            path: dir.to_path_buf(),
            problem: "exists, is not empty and was not written by dualspin (it has no .dualspin-output marker), so it is left alone: give a new directory name",
        });
    }
    std::fs::create_dir_all(&parent).map_err(io("create", &parent))?;
    let unique = format!(
        "{}-{}",
        std::process::id(),
        std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(0, |d| d.as_nanos())
    );
    let tmp = parent.join(format!(".{}.tmp-{unique}", name.to_string_lossy()));
    // Registered so that an interrupt (SIGINT/SIGTERM) removes it (`sim::output::temporaries`).
    sim::output::temporaries::register(&tmp);
    let placed = fill_and_place(dir, &parent, &tmp, &unique, fill);
    sim::output::temporaries::release(&tmp);
    Ok(Written {
        dir: dir.to_path_buf(),
        files: placed?,
    })
}

/// Fills the temporary directory `tmp` and renames it onto `dir` (an old `dir` is moved aside
/// first and removed only once the new one is in place).
fn fill_and_place(
    dir: &Path,
    parent: &Path,
    tmp: &Path,
    unique: &str,
    fill: impl FnOnce(&Path) -> Result<Vec<PathBuf>, ReportError>,
) -> Result<Vec<PathBuf>, ReportError> {
    let name = dir.file_name().unwrap_or_default();
    let files = match fill(tmp) {
        Ok(files) => files,
        Err(e) => {
            // Best effort: the error that matters is the one that stopped the run.
            let _ = std::fs::remove_dir_all(tmp);
            return Err(e);
        }
    };
    if dir.exists() {
        let old = parent.join(format!(".{}.old-{unique}", name.to_string_lossy()));
        if let Err(e) = std::fs::rename(dir, &old) {
            let _ = std::fs::remove_dir_all(tmp);
            return Err(io("rename", dir)(e));
        }
        if let Err(e) = std::fs::rename(tmp, dir) {
            let _ = std::fs::rename(&old, dir);
            let _ = std::fs::remove_dir_all(tmp);
            return Err(io("rename", tmp)(e));
        }
        std::fs::remove_dir_all(&old).map_err(io("remove", &old))?;
    } else if let Err(e) = std::fs::rename(tmp, dir) {
        let _ = std::fs::remove_dir_all(tmp);
        return Err(io("rename", tmp)(e));
    }
    Ok(files)
}

fn io(action: &'static str, path: &Path) -> impl FnOnce(std::io::Error) -> ReportError {
    let path = path.to_path_buf();
    move |source| ReportError::Io {
        action,
        path,
        source,
    }
}

/// The marker file of a directory dualspin wrote (module docs).
fn write_marker(root: &Path) -> Result<(), ReportError> {
    let marker = root.join(MARKER);
    std::fs::write(
        &marker,
        format!(
            "written by dualspin {}; the next run with this output directory replaces it\n",
            env!("CARGO_PKG_VERSION")
        ),
    )
    .map_err(io("write", &marker))
}

/// Writes every file into the fresh directory `root`: the files and their names are formed in
/// order (the first bad name is the error), then written in parallel (rayon; the first failed
/// write in that order is the error).
fn fill(doc: &Document, root: &Path) -> Result<Vec<PathBuf>, ReportError> {
    use rayon::prelude::*;
    use std::borrow::Cow;
    for d in [root.to_path_buf(), root.join("figures"), root.join("data")] {
        std::fs::create_dir_all(&d).map_err(io("create", &d))?;
    }
    write_marker(root)?;
    let mut names = BTreeSet::new();
    let mut files: Vec<(PathBuf, Cow<'_, str>)> = Vec::new();
    for f in doc.figures() {
        check_name(&f.id, &mut names)?;
        files.push((
            Path::new("figures").join(format!("{}.svg", f.id)),
            Cow::Owned(f.standalone_svg()),
        ));
        for d in &f.data {
            check_name(&d.name, &mut names)?;
            files.push((Path::new("data").join(&d.name), Cow::Borrowed(&d.contents)));
        }
    }
    for t in doc.tables() {
        check_name(&t.id, &mut names)?;
        files.push((
            Path::new("data").join(format!("{}.csv", t.id)),
            Cow::Owned(t.to_csv()),
        ));
    }
    files.push((
        PathBuf::from("report.md"),
        Cow::Owned(markdown::render(doc)),
    ));
    files.push((PathBuf::from("index.html"), Cow::Owned(html::render(doc))));
    files
        .par_iter()
        .map(|(rel, contents)| {
            let path = root.join(rel);
            std::fs::write(&path, contents.as_bytes()).map_err(io("write", &path))
        })
        .collect::<Vec<_>>()
        .into_iter()
        .collect::<Result<(), _>>()?;
    let mut files: Vec<PathBuf> = files.into_iter().map(|(rel, _)| rel).collect();
    files.sort();
    Ok(files)
}

/// A plain file name (ASCII letters, digits, `.`, `_`, `-`, not starting with `.`) not used
/// before.
fn check_name(name: &str, seen: &mut BTreeSet<String>) -> Result<(), ReportError> {
    let plain = !name.is_empty()
        && !name.starts_with('.')
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || matches!(c, '.' | '_' | '-'));
    if !plain {
        return Err(ReportError::BadName {
            name: name.to_string(),
            problem: "must be letters, digits, '.', '_' or '-' and not start with '.'",
        });
    }
    if !seen.insert(name.to_string()) {
        return Err(ReportError::BadName {
            name: name.to_string(),
            problem: "is used twice",
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::document::{DataFile, Figure, Section, Table};

    fn doc(second_figure_id: &str) -> Document {
        let mut s = Section::new(2, "part-1", "Part 1");
        s.paragraph("text & <markup>");
        for id in ["fig01", second_figure_id] {
            s.figure(Figure {
                id: id.to_string(),
                label: "Fig. 1".into(),
                caption: "a caption".into(),
                note: "a note".into(),
                svg: "<svg viewBox=\"0 0 10 10\"></svg>".into(),
                data: vec![DataFile {
                    name: format!("{id}.csv"),
                    contents: "x,y\n".into(),
                }],
            });
        }
        s.table(Table {
            id: "claims".into(),
            caption: "Claims".into(),
            header: vec!["claim".into(), "verdict".into()],
            rows: vec![
                vec!["a, b".into(), "reproduced".into()],
                vec!["c".into(), "differs: by 3 %".into()],
            ],
        });
        Document {
            title: "T".into(),
            header: vec![("version".into(), "0".into())],
            sections: vec![s],
        }
    }

    fn tmp_root(tag: &str) -> PathBuf {
        let p = std::env::temp_dir().join(format!("report-writer-{tag}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&p);
        std::fs::create_dir_all(&p).unwrap();
        p
    }

    fn leftovers(root: &Path) -> Vec<String> {
        std::fs::read_dir(root)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .filter(|n| n.starts_with('.'))
            .collect()
    }

    #[test]
    fn a_directory_without_the_marker_is_refused_and_kept() {
        let root = tmp_root("user");
        let out = root.join("thesis");
        std::fs::create_dir_all(&out).unwrap();
        std::fs::write(out.join("chapter.tex"), "mine").unwrap();
        let err = write(&doc("fig02"), &out).unwrap_err();
        assert!(matches!(err, ReportError::BadOutputDir { .. }), "{err}");
        assert_eq!(
            std::fs::read_to_string(out.join("chapter.tex")).unwrap(),
            "mine"
        );
        assert!(leftovers(&root).is_empty(), "no temporary left behind");
        std::fs::remove_dir_all(&root).unwrap();
    }

    #[test]
    fn writes_every_file_and_replaces_an_old_report() {
        let root = tmp_root("ok");
        let out = root.join("report");
        std::fs::create_dir_all(&out).unwrap();
        std::fs::write(out.join("stale.txt"), "old").unwrap();
        // An old report: dualspin's marker is in it (a directory without it is refused, below).
        std::fs::write(out.join(MARKER), "").unwrap();
        let w = write(&doc("fig02"), &out).unwrap();
        let names: Vec<String> = w.files.iter().map(|p| p.display().to_string()).collect();
        assert_eq!(
            names,
            [
                "data/claims.csv",
                "data/fig01.csv",
                "data/fig02.csv",
                "figures/fig01.svg",
                "figures/fig02.svg",
                "index.html",
                "report.md"
            ]
        );
        assert!(
            !out.join("stale.txt").exists(),
            "the old report is replaced"
        );
        let html = std::fs::read_to_string(out.join("index.html")).unwrap();
        assert!(html.contains("text &amp; &lt;markup&gt;"));
        assert!(html.contains("<figure id=\"fig02\"><svg"));
        assert!(html.contains("class=\"verdict-reproduced\""));
        assert!(html.contains("class=\"verdict-differs\""));
        let csv = std::fs::read_to_string(out.join("data/claims.csv")).unwrap();
        assert_eq!(
            csv,
            "claim,verdict\n\"a, b\",reproduced\nc,differs: by 3 %\n"
        );
        assert!(leftovers(&root).is_empty());
        std::fs::remove_dir_all(&root).unwrap();
    }

    #[test]
    fn a_failure_midway_leaves_nothing_half_written() {
        let root = tmp_root("fail");
        let out = root.join("report");
        // The second figure's id is refused after the first figure's files are written.
        let err = write(&doc("bad/id"), &out).unwrap_err();
        assert!(matches!(err, ReportError::BadName { .. }), "{err}");
        assert!(!out.exists());
        assert!(leftovers(&root).is_empty(), "{:?}", leftovers(&root));
        // An existing report survives a failed run untouched.
        write(&doc("fig02"), &out).unwrap();
        assert!(write(&doc("fig01"), &out).is_err(), "duplicate id");
        assert!(out.join("figures/fig02.svg").exists());
        assert!(leftovers(&root).is_empty());
        std::fs::remove_dir_all(&root).unwrap();
    }

    #[test]
    fn figures_alone_carry_their_caption_and_respect_the_marker() {
        let root = tmp_root("figs");
        let out = root.join("figs");
        let w = write_figures(&doc("fig02"), &out).unwrap();
        let names: Vec<String> = w.files.iter().map(|p| p.display().to_string()).collect();
        assert_eq!(names, ["fig01.svg", "fig02.svg"]);
        let svg = std::fs::read_to_string(out.join("fig02.svg")).unwrap();
        assert!(
            svg.starts_with(
                "<svg viewBox=\"0 0 10 10\"><title>Fig. 1: a caption</title><desc>a note</desc>"
            ),
            "{svg}"
        );
        assert!(out.join(MARKER).is_file());
        // Written again over its own output; refused over a user's directory.
        write_figures(&doc("fig02"), &out).unwrap();
        let mine = root.join("mine");
        std::fs::create_dir_all(&mine).unwrap();
        std::fs::write(mine.join("paper.tex"), "x").unwrap();
        assert!(matches!(
            write_figures(&doc("fig02"), &mine),
            Err(ReportError::BadOutputDir { .. })
        ));
        assert!(leftovers(&root).is_empty());
        std::fs::remove_dir_all(&root).unwrap();
    }

    #[test]
    fn a_file_in_the_way_is_refused() {
        let root = tmp_root("file");
        let out = root.join("report");
        std::fs::write(&out, "x").unwrap();
        assert!(matches!(
            write(&doc("fig02"), &out),
            Err(ReportError::BadOutputDir { .. })
        ));
        std::fs::remove_dir_all(&root).unwrap();
    }
}
