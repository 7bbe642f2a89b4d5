//! Output files that never lose a user's file, and streaming CSV output of a time series.
//!
//! [`OutputFile`] is the one way dualspin writes a file (type docs: temporary file and rename,
//! symbolic links followed, `-` for standard output, FIFOs and devices written through).
//! [`CsvWriter`] writes `#`-prefixed header lines (model, loop, orbit, integrator, tolerances),
//! one line of column names, then one row per sample, through a 1 MiB buffer into an
//! [`OutputFile`]; [`CsvWriter::finish`] flushes it and renames it onto the target, so a failed
//! or interrupted run never leaves a truncated file under the requested name. Numbers are written in the shortest form that reads back to the same f64
//! (`zmij`), so the file is exact. Memory stays bounded whatever the run length.

use crate::SimError;

pub mod temporaries;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

/// Buffer size: large enough that writes are few, small against the 100 MB budget.
const BUFFER_BYTES: usize = 1 << 20;

fn io_err(path: &Path, e: &std::io::Error) -> SimError {
    if e.kind() == std::io::ErrorKind::BrokenPipe {
        return SimError::OutputClosed {
            path: path.display().to_string(),
        };
    }
    SimError::Io {
        path: path.display().to_string(),
        reason: e.to_string(),
    }
}

/// Where an [`OutputFile`] writes.
enum Sink {
    /// A temporary file beside the target, renamed onto it by [`OutputFile::finish`].
    Temp { temp: PathBuf, out: BufWriter<File> },
    /// Straight through: standard output (`-`) or an existing non-regular file (a FIFO, a
    /// device), which a rename would replace.
    Through(BufWriter<Box<dyn Write + Send>>),
}

/// An output file that never loses what was at its path:
/// * a regular file (or a new path) is written to `.<name>.tmp-<pid>` in the same directory and
///   renamed onto the target only when [`OutputFile::finish`] succeeds; a failed or interrupted
///   run leaves the old file untouched and its temporary removed (on drop);
/// * a symbolic link is followed: its target is the file replaced, the link stays;
/// * `-` is standard output, and an existing FIFO or device node is written through (a rename
///   would replace the node itself with a regular file).
pub struct OutputFile {
    target: PathBuf,
    sink: Option<Sink>,
}

impl std::fmt::Debug for OutputFile {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("OutputFile")
            .field("target", &self.target)
            .finish()
    }
}

impl OutputFile {
    /// Opens `path` for writing (type docs).
    pub fn create(path: &Path) -> Result<Self, SimError> {
        if path.as_os_str() == "-" {
            return Ok(Self {
                target: path.to_path_buf(),
                sink: Some(Sink::Through(BufWriter::with_capacity(
                    BUFFER_BYTES,
                    Box::new(std::io::stdout()),
                ))),
            });
        }
        // What the path finally names, every link followed by the kernel (including the
        // magic links of /proc: `/dev/stdout` onto a pipe is a FIFO, not a path to rename onto).
        if let Ok(m) = std::fs::metadata(path)
            && !m.is_file()
        {
            if m.is_dir() {
                return Err(SimError::Io {
                    path: path.display().to_string(),
                    reason: "is a directory; give a file name".into(),
                });
            }
            let file = std::fs::OpenOptions::new()
                .write(true)
                .open(path)
                .map_err(|e| io_err(path, &e))?;
            return Ok(Self {
                target: path.to_path_buf(),
                sink: Some(Sink::Through(BufWriter::with_capacity(
                    BUFFER_BYTES,
                    Box::new(file),
                ))),
            });
        }
        // Follow a symbolic link to the file it names (relative links from the link's directory).
        let mut target = path.to_path_buf();
        for _ in 0..40 {
            match std::fs::symlink_metadata(&target) {
                Ok(m) if m.file_type().is_symlink() => {
                    let link = std::fs::read_link(&target).map_err(|e| io_err(&target, &e))?;
                    target = match target.parent() {
                        Some(dir) if link.is_relative() => dir.join(link),
                        _ => link,
                    };
                }
                _ => break,
            }
        }
        let name = target
            .file_name()
            .map_or_else(|| "output".into(), |n| n.to_string_lossy().into_owned());
        let temp = target.with_file_name(format!(".{name}.tmp-{}", std::process::id()));
        let file = File::create(&temp).map_err(|e| io_err(&temp, &e))?;
        temporaries::register(&temp);
        Ok(Self {
            target,
            sink: Some(Sink::Temp {
                temp,
                out: BufWriter::with_capacity(BUFFER_BYTES, file),
            }),
        })
    }

    /// The file that receives the output (a symbolic link resolved).
    pub fn target(&self) -> &Path {
        &self.target
    }

    /// Writes `bytes`.
    pub fn write_all(&mut self, bytes: &[u8]) -> Result<(), SimError> {
        let r = match self.sink.as_mut() {
            Some(Sink::Temp { out, .. }) => out.write_all(bytes),
            Some(Sink::Through(out)) => out.write_all(bytes),
            None => Err(std::io::Error::other("already finished")),
        };
        r.map_err(|e| io_err(&self.target, &e))
    }

    /// Flushes and, for a temporary file, renames it onto the target.
    pub fn finish(mut self) -> Result<PathBuf, SimError> {
        match self.sink.take() {
            Some(Sink::Temp { temp, out }) => {
                let done = out
                    .into_inner()
                    .map_err(|e| io_err(&temp, e.error()))
                    .and_then(|f| f.sync_all().map_err(|e| io_err(&temp, &e)))
                    .and_then(|()| {
                        std::fs::rename(&temp, &self.target).map_err(|e| io_err(&self.target, &e))
                    });
                if done.is_err() {
                    let _ = std::fs::remove_file(&temp);
                }
                temporaries::release(&temp);
                done?;
            }
            Some(Sink::Through(mut out)) => out.flush().map_err(|e| io_err(&self.target, &e))?,
            None => {}
        }
        Ok(self.target.clone())
    }
}

impl Drop for OutputFile {
    fn drop(&mut self) {
        // Not finished (an error or a panic upstream): remove the partial temporary file.
        if let Some(Sink::Temp { temp, .. }) = self.sink.take() {
            let _ = std::fs::remove_file(&temp);
            temporaries::release(&temp);
        }
    }
}

/// Writes `text` to `path` through an [`OutputFile`].
pub fn write_file(path: &Path, text: &str) -> Result<PathBuf, SimError> {
    let mut f = OutputFile::create(path)?;
    f.write_all(text.as_bytes())?;
    f.finish()
}

/// A CSV file being written (module docs).
pub struct CsvWriter {
    out: OutputFile,
    columns: usize,
    rows: u64,
    fmt: zmij::Buffer,
    line: String,
}

impl std::fmt::Debug for CsvWriter {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("CsvWriter")
            .field("target", &self.out.target)
            .field("rows", &self.rows)
            .finish()
    }
}

impl CsvWriter {
    /// Creates the output ([`OutputFile::create`]) and writes `header_lines` (each prefixed
    /// with `# `) and the column names.
    pub fn create(
        path: &Path,
        header_lines: &[String],
        columns: &[String],
    ) -> Result<Self, SimError> {
        let mut out = OutputFile::create(path)?;
        let mut head = String::new();
        for h in header_lines {
            head.push_str("# ");
            head.push_str(h);
            head.push('\n');
        }
        head.push_str(&columns.join(","));
        head.push('\n');
        out.write_all(head.as_bytes())?;
        Ok(Self {
            out,
            columns: columns.len(),
            rows: 0,
            fmt: zmij::Buffer::new(),
            line: String::with_capacity(512),
        })
    }

    /// Number of columns.
    pub fn columns(&self) -> usize {
        self.columns
    }

    /// Rows written.
    pub fn rows(&self) -> u64 {
        self.rows
    }

    /// Writes one row (`values.len()` must equal the number of columns).
    pub fn row(&mut self, values: &[f64]) -> Result<(), SimError> {
        if values.len() != self.columns {
            return Err(SimError::Dimension {
                what: "CSV row",
                expected: self.columns,
                found: values.len(),
            });
        }
        self.line.clear();
        for (i, v) in values.iter().enumerate() {
            if i > 0 {
                self.line.push(',');
            }
            self.line.push_str(self.fmt.format(*v));
        }
        self.line.push('\n');
        self.out.write_all(self.line.as_bytes())?;
        self.rows += 1;
        Ok(())
    }

    /// Flushes and renames the file onto its target.
    pub fn finish(self) -> Result<PathBuf, SimError> {
        self.out.finish()
    }
}
#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn writes_exact_numbers_and_renames_at_the_end() {
        let dir = std::env::temp_dir().join(format!("sim-output-test-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("run.csv");
        let mut w =
            CsvWriter::create(&path, &["model paper".into()], &["t".into(), "y".into()]).unwrap();
        w.row(&[0.1, 1.0 / 3.0]).unwrap();
        assert!(w.row(&[1.0]).is_err());
        assert!(!path.exists(), "the target appears only at the end");
        w.finish().unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        let last = text.lines().last().unwrap();
        let v: Vec<f64> = last.split(',').map(|s| s.parse().unwrap()).collect();
        assert_eq!(v, vec![0.1, 1.0 / 3.0]);
        assert!(text.starts_with("# model paper\nt,y\n"));
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
