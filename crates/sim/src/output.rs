//! Streaming CSV output of a time series.
//!
//! [`CsvWriter`] writes `#`-prefixed header lines (model, loop, orbit, integrator, tolerances),
//! one line of column names, then one row per sample, through a 1 MiB buffer into a temporary
//! file next to the target (`<name>.tmp-<pid>`); [`CsvWriter::finish`] flushes it and renames it
//! onto the target, so a failed or interrupted run never leaves a truncated file under the
//! requested name. Numbers are written in the shortest form that reads back to the same f64
//! (`zmij`), so the file is exact. Memory stays bounded whatever the run length.

use crate::SimError;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

/// Buffer size: large enough that writes are few, small against the 100 MB budget.
const BUFFER_BYTES: usize = 1 << 20;

/// A CSV file being written (module docs).
pub struct CsvWriter {
    target: PathBuf,
    temp: PathBuf,
    out: Option<BufWriter<File>>,
    columns: usize,
    rows: u64,
    fmt: zmij::Buffer,
    line: String,
}

fn io_err(path: &Path, e: &std::io::Error) -> SimError {
    SimError::Io {
        path: path.display().to_string(),
        reason: e.to_string(),
    }
}

impl std::fmt::Debug for CsvWriter {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("CsvWriter")
            .field("target", &self.target)
            .field("rows", &self.rows)
            .finish()
    }
}

impl CsvWriter {
    /// Creates the temporary file and writes `header_lines` (each prefixed with `# `) and the
    /// column names.
    pub fn create(
        path: &Path,
        header_lines: &[String],
        columns: &[String],
    ) -> Result<Self, SimError> {
        let name = path
            .file_name()
            .map_or_else(|| "output.csv".into(), |n| n.to_string_lossy().into_owned());
        let temp = path.with_file_name(format!(".{name}.tmp-{}", std::process::id()));
        let file = File::create(&temp).map_err(|e| io_err(&temp, &e))?;
        let mut out = BufWriter::with_capacity(BUFFER_BYTES, file);
        let mut head = String::new();
        for h in header_lines {
            head.push_str("# ");
            head.push_str(h);
            head.push('\n');
        }
        head.push_str(&columns.join(","));
        head.push('\n');
        out.write_all(head.as_bytes())
            .map_err(|e| io_err(&temp, &e))?;
        Ok(Self {
            target: path.to_path_buf(),
            temp,
            out: Some(out),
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
        let out = self.out.as_mut().ok_or_else(|| SimError::Io {
            path: self.temp.display().to_string(),
            reason: "writer already finished".into(),
        })?;
        out.write_all(self.line.as_bytes())
            .map_err(|e| io_err(&self.temp, &e))?;
        self.rows += 1;
        Ok(())
    }

    /// Flushes and renames the file onto its target.
    pub fn finish(mut self) -> Result<PathBuf, SimError> {
        if let Some(out) = self.out.take() {
            let file = out
                .into_inner()
                .map_err(|e| io_err(&self.temp, e.error()))?;
            file.sync_all().map_err(|e| io_err(&self.temp, &e))?;
        }
        std::fs::rename(&self.temp, &self.target).map_err(|e| io_err(&self.target, &e))?;
        Ok(self.target.clone())
    }
}

impl Drop for CsvWriter {
    fn drop(&mut self) {
        // Not finished (an error or a panic upstream): remove the partial temporary file.
        if self.out.take().is_some() {
            let _ = std::fs::remove_file(&self.temp);
        }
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
