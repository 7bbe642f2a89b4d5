//! The temporary files and directories dualspin is writing right now, so that a signal handler
//! can remove them.
//!
//! Every temporary an [`OutputFile`](super::OutputFile) (or the report writer) creates is
//! registered here until it is renamed onto its target or removed. A process killed by SIGINT or
//! SIGTERM does not run destructors, so the binary installs a handler that calls
//! [`remove_all`] and exits: an interrupted run leaves neither a truncated output nor a stray
//! `.name.tmp-PID` beside it. (SIGKILL cannot be caught; the old file is still intact then,
//! since the target is only ever replaced by a rename.)

use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// A list of temporaries (one per process, [`PENDING`]; the tests make their own, so that
/// they do not remove each other's files when they run in parallel).
struct Registry(Mutex<Vec<PathBuf>>);

impl Registry {
    const fn new() -> Self {
        Self(Mutex::new(Vec::new()))
    }

    fn list(&self) -> std::sync::MutexGuard<'_, Vec<PathBuf>> {
        // A panic while the lock was held leaves a list that is still valid: keep using it.
        self.0
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner)
    }

    fn register(&self, path: &Path) {
        self.list().push(path.to_path_buf());
    }

    fn release(&self, path: &Path) {
        let mut p = self.list();
        if let Some(i) = p.iter().rposition(|q| q == path) {
            p.swap_remove(i);
        }
    }

    fn remove_all(&self) -> usize {
        let mut p = self.list();
        let mut removed = 0;
        for path in p.drain(..) {
            let gone = match std::fs::symlink_metadata(&path) {
                Ok(m) if m.is_dir() => std::fs::remove_dir_all(&path).is_ok(),
                Ok(_) => std::fs::remove_file(&path).is_ok(),
                Err(_) => false,
            };
            removed += usize::from(gone);
        }
        removed
    }
}

static PENDING: Registry = Registry::new();

/// Registers `path`, a file or directory this process created and will rename or remove.
pub fn register(path: &Path) {
    PENDING.register(path);
}

/// Forgets `path` (renamed onto its target, or removed).
pub fn release(path: &Path) {
    PENDING.release(path);
}

/// Removes every registered temporary (files, and directories with their contents); returns how
/// many were removed. Only paths this process registered are touched.
pub fn remove_all() -> usize {
    PENDING.remove_all()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn removes_registered_files_and_directories_only() {
        let dir = std::env::temp_dir().join(format!("sim-temporaries-{}", std::process::id()));
        std::fs::create_dir_all(dir.join("sub")).unwrap();
        let file = dir.join(".a.tmp");
        let kept = dir.join("kept");
        let released = dir.join("released");
        for f in [&file, &kept, &released] {
            std::fs::write(f, "x").unwrap();
        }
        std::fs::write(dir.join("sub/inner"), "x").unwrap();
        let r = Registry::new();
        r.register(&file);
        r.register(&dir.join("sub"));
        r.register(&released);
        r.release(&released);
        assert_eq!(r.remove_all(), 2);
        assert!(!file.exists() && !dir.join("sub").exists());
        assert!(kept.exists() && released.exists());
        assert_eq!(r.remove_all(), 0, "the list is empty after a removal");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
