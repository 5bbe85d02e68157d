//! SIGINT, SIGTERM and SIGHUP (Ctrl-C, and what Slurm and Kubernetes send): a clean
//! stop, leaving nothing behind, with exit status 128 + the signal (130, 143, 129) and
//! one line on stderr.
//!
//! A signal sets the interrupt flag, which a run polls after every chunk (chunks are
//! sized by work, a fraction of a second each), and unwinds as an error: staged files
//! are removed as the run's values drop, and `main` then [`terminate`]s. Should the run
//! not have stopped [`GRACE`] after the signal (one slow design, an adapter that takes
//! long to start), or on a second signal, the handler thread terminates on its own.
//!
//! Whatever a run creates on disk and must not outlive it (staging folders, lock files,
//! parents it created) is in the [`Cleanup`] registry, under one mutex: creating and
//! committing happen while holding it, and [`terminate`] takes it for good, removes what
//! is registered and exits, so that no file is created after the last cleanup.

use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM};
use std::collections::BTreeMap;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicI32, Ordering};
use std::sync::{Arc, Mutex, MutexGuard};
use std::time::Duration;

/// How long after a signal a run has to stop on its own before it is terminated.
pub const GRACE: Duration = Duration::from_millis(750);

/// The first signal received (0: none).
static SIGNAL: AtomicI32 = AtomicI32::new(0);

/// Whether an output folder was committed (moved into place, complete).
static COMMITTED: AtomicBool = AtomicBool::new(false);

/// Records that an output folder is in place, complete (called under the registry, by
/// the commit): a signal after it no longer means "no output written".
pub fn set_committed() {
    COMMITTED.store(true, Ordering::SeqCst);
}

/// What a registry entry is, and so how it is removed.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Entry {
    /// A folder and everything in it (a staging folder, an old output moved aside).
    Tree(PathBuf),
    /// A file (a lock file).
    File(PathBuf),
    /// A folder the run created, removed only when empty.
    EmptyDir(PathBuf),
}

impl Entry {
    /// Removes it (errors ignored: what cannot be removed is left).
    fn remove(&self) {
        match self {
            Entry::Tree(p) => remove_tree(p),
            Entry::File(p) => {
                let _ = std::fs::remove_file(p);
            }
            Entry::EmptyDir(p) => {
                let _ = std::fs::remove_dir(p);
            }
        }
    }

    /// Order of removal: trees, then files, then the folders holding them.
    fn rank(&self) -> u8 {
        match self {
            Entry::Tree(_) => 0,
            Entry::File(_) => 1,
            Entry::EmptyDir(_) => 2,
        }
    }
}

/// Removes folder (or file) `p` and everything in it; retried a few times, since a run
/// still writing may add a file while it goes.
pub fn remove_tree(p: &Path) {
    for _ in 0..8 {
        let gone = match std::fs::symlink_metadata(p) {
            Err(_) => return,
            Ok(m) if m.is_dir() => std::fs::remove_dir_all(p).is_ok(),
            Ok(_) => std::fs::remove_file(p).is_ok(),
        };
        if gone {
            return;
        }
    }
}

/// What must not outlive the process, by registration number.
#[derive(Debug, Default)]
pub struct Cleanup {
    next: u64,
    entries: BTreeMap<u64, Entry>,
}

impl Cleanup {
    /// Registers `entry`; returns its number.
    pub fn add(&mut self, entry: Entry) -> u64 {
        self.next += 1;
        self.entries.insert(self.next, entry);
        self.next
    }

    /// Forgets entry `id` (it was committed, or removed by its owner).
    pub fn forget(&mut self, id: u64) {
        self.entries.remove(&id);
    }

    /// Removes entry `id` from disk and forgets it.
    pub fn remove(&mut self, id: u64) {
        if let Some(e) = self.entries.remove(&id) {
            e.remove();
        }
    }

    /// Removes every entry from disk: trees, then files, then folders, the latest first.
    fn remove_all(&mut self) {
        let mut all: Vec<(u64, Entry)> = std::mem::take(&mut self.entries).into_iter().collect();
        all.sort_by_key(|(id, e)| (e.rank(), std::cmp::Reverse(*id)));
        for (_, e) in all {
            e.remove();
        }
    }
}

static CLEANUP: Mutex<Cleanup> = Mutex::new(Cleanup { next: 0, entries: BTreeMap::new() });

/// The registry, locked: create or commit what is registered while holding it.
pub fn cleanup() -> MutexGuard<'static, Cleanup> {
    CLEANUP.lock().unwrap_or_else(|e| e.into_inner())
}

/// The signal received, if any.
pub fn received() -> Option<i32> {
    match SIGNAL.load(Ordering::SeqCst) {
        0 => None,
        s => Some(s),
    }
}

/// The signal's name.
pub fn name(signal: i32) -> &'static str {
    match signal {
        SIGINT => "SIGINT",
        SIGTERM => "SIGTERM",
        SIGHUP => "SIGHUP",
        _ => "a signal",
    }
}

/// Removes everything registered, writes the one line and exits with 128 + `signal`,
/// without running destructors or exit handlers (other threads may be mid-work, a GPU
/// driver among them). Never returns; a second caller blocks on the registry until the
/// process is gone.
pub fn terminate(signal: i32) -> ! {
    let mut registry = cleanup();
    registry.remove_all();
    // Clear the progress bar's line first, when there is one.
    let clear = if std::io::stderr().is_terminal() { "\r\x1b[2K" } else { "" };
    if COMMITTED.load(Ordering::SeqCst) {
        eprintln!("{clear}Error: interrupted ({}) after the output was complete and in place", name(signal));
    } else {
        eprintln!("{clear}Error: interrupted: no output written ({})", name(signal));
    }
    signal_hook::low_level::exit(128 + signal)
}

/// Installs the handlers of SIGINT, SIGTERM and SIGHUP; returns the interrupt flag the
/// run polls.
pub fn install() -> anyhow::Result<Arc<AtomicBool>> {
    let flag = Arc::new(AtomicBool::new(false));
    let mut signals = signal_hook::iterator::Signals::new([SIGINT, SIGTERM, SIGHUP])?;
    let set = flag.clone();
    std::thread::Builder::new().name("signals".into()).spawn(move || {
        for signal in signals.forever() {
            if SIGNAL.compare_exchange(0, signal, Ordering::SeqCst, Ordering::SeqCst).is_err() {
                // A second signal: stop now.
                terminate(received().unwrap_or(signal));
            }
            set.store(true, Ordering::SeqCst);
            std::thread::spawn(move || {
                std::thread::sleep(GRACE);
                terminate(signal)
            });
        }
    })?;
    Ok(flag)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn trees_go_before_files_and_the_folders_holding_them() {
        let dir = std::env::temp_dir().join(format!("rotorsweep-cleanup-{}", std::process::id()));
        let inner = dir.join("a");
        std::fs::create_dir_all(inner.join("staging")).unwrap();
        std::fs::write(inner.join("staging/points.csv"), "x").unwrap();
        std::fs::write(inner.join("lock"), "").unwrap();
        let mut c = Cleanup::default();
        c.add(Entry::EmptyDir(dir.clone()));
        c.add(Entry::EmptyDir(inner.clone()));
        c.add(Entry::File(inner.join("lock")));
        c.add(Entry::Tree(inner.join("staging")));
        c.remove_all();
        assert!(!dir.exists());
        assert!(c.entries.is_empty());
    }

    #[test]
    fn a_folder_that_is_not_empty_is_kept() {
        let dir = std::env::temp_dir().join(format!("rotorsweep-cleanup-keep-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join("user.txt"), "mine").unwrap();
        let mut c = Cleanup::default();
        let id = c.add(Entry::EmptyDir(dir.clone()));
        c.remove(id);
        assert!(dir.join("user.txt").exists());
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
