//! One run at a time per output folder: the lock file `.<name>.rotorsweep-lock` beside
//! it, held (`File::try_lock`, released by the kernel when the process ends, however it
//! ends) from before the first check of the folder until the run's end.
//!
//! The lock file is removed by its holder while it still holds it; a process that locked
//! a file already removed (it opened it just before) sees that the path no longer names
//! the file it holds, and tries again. A file of that name that is not a rotorsweep lock
//! (its text does not start with [`MAGIC`]) is never written, locked or removed.

use anyhow::bail;
use std::fs::{File, OpenOptions, TryLockError};
use std::io::{Read, Seek, Write};
use std::os::unix::fs::MetadataExt;
use std::path::{Path, PathBuf};

/// How every lock file's text starts.
pub const MAGIC: &str = "rotorsweep output lock";

/// A held lock on one output folder.
#[derive(Debug)]
pub struct OutputLock {
    file: File,
    /// The lock file.
    pub path: PathBuf,
}

/// The lock file of output folder `name` in `parent`.
pub fn lock_path(parent: &Path, name: &str) -> PathBuf {
    parent.join(format!(".{name}.rotorsweep-lock"))
}

/// Whether `file` (open) is still what `path` names.
fn same_file(file: &File, path: &Path) -> bool {
    match (file.metadata(), std::fs::symlink_metadata(path)) {
        (Ok(a), Ok(b)) => a.dev() == b.dev() && a.ino() == b.ino(),
        _ => false,
    }
}

impl OutputLock {
    /// Takes the lock of output folder `target` (lock file `path`), or says who holds it.
    pub fn acquire(target: &Path, path: &Path) -> anyhow::Result<OutputLock> {
        for _ in 0..16 {
            if let Ok(m) = std::fs::symlink_metadata(path) {
                if !m.is_file() {
                    bail!(
                        "{}: in the way of the lock of {} and not a rotorsweep lock file: move it away",
                        path.display(),
                        target.display()
                    );
                }
            }
            let mut file = OpenOptions::new()
                .read(true)
                .write(true)
                .create(true)
                .truncate(false)
                .open(path)
                .map_err(|e| {
                    anyhow::anyhow!("{}: cannot create the lock of {}: {e}", path.display(), target.display())
                })?;
            let mut text = String::new();
            let _ = file.read_to_string(&mut text);
            if !text.is_empty() && !text.starts_with(MAGIC) {
                bail!(
                    "{}: in the way of the lock of {} and not a rotorsweep lock file: move it away",
                    path.display(),
                    target.display()
                );
            }
            match file.try_lock() {
                Ok(()) => {}
                Err(TryLockError::WouldBlock) => {
                    let pid =
                        text.lines().find_map(|l| l.strip_prefix("pid ")).unwrap_or("?").trim().to_string();
                    bail!(
                        "{}: in use by another rotorsweep run (pid {pid}, lock {}): wait for it, or give another --out",
                        target.display(),
                        path.display()
                    );
                }
                Err(TryLockError::Error(e)) => {
                    bail!("{}: cannot lock {}: {e}", target.display(), path.display())
                }
            }
            if !same_file(&file, path) {
                // Its holder removed it between our open and our lock: take the new one.
                continue;
            }
            let stamp = format!("{MAGIC}\npid {}\n", std::process::id());
            file.set_len(0)?;
            file.rewind()?;
            file.write_all(stamp.as_bytes())?;
            return Ok(OutputLock { file, path: path.to_path_buf() });
        }
        bail!(
            "{}: the lock of {} keeps changing: another run is starting there",
            path.display(),
            target.display()
        )
    }

    /// Removes the lock file (still held) and releases the lock.
    pub fn release(self) {
        if same_file(&self.file, &self.path) {
            let _ = std::fs::remove_file(&self.path);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_second_lock_is_refused_and_a_foreign_file_is_left_alone() {
        let dir = std::env::temp_dir().join(format!("rotorsweep-lock-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = lock_path(&dir, "out");
        let first = OutputLock::acquire(&dir.join("out"), &path).unwrap();
        let e = OutputLock::acquire(&dir.join("out"), &path).unwrap_err().to_string();
        assert!(
            e.contains("in use by another rotorsweep run")
                && e.contains(&format!("pid {}", std::process::id())),
            "{e}"
        );
        first.release();
        assert!(!path.exists());
        OutputLock::acquire(&dir.join("out"), &path).unwrap().release();
        std::fs::write(&path, "my notes").unwrap();
        let e = OutputLock::acquire(&dir.join("out"), &path).unwrap_err().to_string();
        assert!(e.contains("not a rotorsweep lock file"), "{e}");
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "my notes");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
