//! The output folder, written beside its final place and renamed into it only when the
//! run completed: a failed or interrupted run leaves nothing behind, and an existing
//! folder is never mixed with new files.
//!
//! Before any work, [`StagedFolder::create`]:
//! - refuses an `--out` that is not a name (`.`, `..`, `/`), one that holds a file the
//!   run reads (the sweep file, a table, a shard folder), an existing file, and an
//!   existing folder that is neither empty nor a rotorsweep output folder (it has no
//!   `summary.json` and no `shard.json`), unless `--force`;
//! - takes the folder's lock (`output::lock`): a second run into the same `--out` is
//!   refused while the first one runs;
//! - removes what killed runs into the same place left (`.<name>.partial-<pid>-<hex>` and
//!   `.<name>.old-<pid>-<hex>` whose process is gone);
//! - creates the missing parents (removed again, when empty, should the run fail) and the
//!   staging folder `.<name>.partial-<pid>-<hex>` (a fresh random suffix each time).
//!
//! [`StagedFolder::commit`] moves an existing folder aside (`.<name>.old-<pid>-<hex>`),
//! renames the staging folder into place and removes the old one. Everything it creates
//! is in the `signals` cleanup registry until it is committed or removed.

use crate::output::lock::{lock_path, OutputLock};
use crate::signals::{self, Cleanup, Entry};
use anyhow::{bail, Context};
use std::hash::{BuildHasher, Hasher};
use std::path::{Component, Path, PathBuf};

/// The files that mark a folder as rotorsweep's (a run's or a shard's).
pub const MARKERS: [&str; 2] = ["summary.json", "shard.json"];

/// A folder being written; removed on drop unless committed.
#[derive(Debug)]
pub struct StagedFolder {
    staging: PathBuf,
    target: PathBuf,
    parent: PathBuf,
    name: String,
    force: bool,
    lock: Option<OutputLock>,
    /// Registry numbers: the staging folder, the lock file, the parents created.
    staging_id: u64,
    lock_id: u64,
    parent_ids: Vec<u64>,
    committed: bool,
}

/// A fresh random suffix `<pid>-<16 hex digits>`.
fn unique_suffix() -> String {
    let mut h = std::collections::hash_map::RandomState::new().build_hasher();
    h.write_u128(
        std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map_or(0, |d| d.as_nanos()),
    );
    format!("{}-{:016x}", std::process::id(), h.finish())
}

/// The process id of a name `.<name>.<kind>-<pid>-<16 hex>` of ours, if it is one.
fn staged_pid(file: &str, name: &str) -> Option<u32> {
    let rest = ["partial", "old"].iter().find_map(|k| file.strip_prefix(&format!(".{name}.{k}-")))?;
    let (pid, hex) = rest.split_once('-')?;
    let hex_ok = hex.len() == 16 && hex.bytes().all(|b| b.is_ascii_hexdigit() && !b.is_ascii_uppercase());
    (hex_ok && !pid.is_empty() && pid.bytes().all(|b| b.is_ascii_digit())).then(|| pid.parse().ok()).flatten()
}

/// Whether process `pid` is alive (on this machine).
fn alive(pid: u32) -> bool {
    let Ok(pid) = libc::pid_t::try_from(pid) else { return false };
    // SAFETY: kill with signal 0 sends nothing; it only checks that the process exists.
    let r = unsafe { libc::kill(pid, 0) };
    r == 0 || std::io::Error::last_os_error().raw_os_error() == Some(libc::EPERM)
}

/// Why `target` may not be replaced (without `--force`), if it may not.
fn refusal(target: &Path) -> Option<String> {
    let meta = std::fs::symlink_metadata(target).ok()?;
    if meta.file_type().is_symlink() || !meta.is_dir() {
        let what = if meta.file_type().is_symlink() { "a symbolic link" } else { "not a folder" };
        return Some(format!(
            "{} exists and is {what}: --out names the output folder, which replaces it whole",
            target.display()
        ));
    }
    let mut entries = std::fs::read_dir(target).ok()?;
    let empty = entries.next().is_none();
    let ours = MARKERS.iter().any(|m| target.join(m).is_file());
    (!empty && !ours).then(|| {
        format!(
            "{} exists and is not a rotorsweep output folder (no summary.json or shard.json): it would be replaced whole",
            target.display()
        )
    })
}

/// Whether `inner` is `outer` or lies inside it (both made absolute where they exist).
fn inside(inner: &Path, outer: &Path) -> bool {
    let canon = |p: &Path| std::fs::canonicalize(p).unwrap_or_else(|_| p.to_path_buf());
    canon(inner).starts_with(canon(outer))
}

impl StagedFolder {
    /// Prepares `target` (see the module docs): `force` replaces whatever is there,
    /// `protect` lists files and folders the run reads, which `target` must not hold.
    pub fn create(target: &Path, force: bool, protect: &[&Path]) -> anyhow::Result<StagedFolder> {
        let name = match target.components().next_back() {
            Some(Component::Normal(n)) => n.to_string_lossy().into_owned(),
            _ => bail!("--out {}: name the output folder (not `.`, `..` or `/`)", target.display()),
        };
        if let Some(p) = protect.iter().find(|p| p.exists() && inside(p, target)) {
            bail!(
                "{}: the output folder would replace {}, which this run reads: give another --out",
                target.display(),
                p.display()
            );
        }
        if let (false, Some(why)) = (force, refusal(target)) {
            bail!("{why}: give another --out, or --force to replace it");
        }
        let parent =
            target.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new(".")).to_path_buf();
        let mut folder = StagedFolder {
            staging: PathBuf::new(),
            target: target.to_path_buf(),
            parent,
            name,
            force,
            lock: None,
            staging_id: 0,
            lock_id: 0,
            parent_ids: Vec::new(),
            committed: false,
        };
        // Under the registry (released before `folder` drops, which takes it again).
        let prepared = folder.prepare(&mut signals::cleanup());
        prepared.map(|()| folder)
    }

    /// Creates the parents, takes the lock, removes stale folders and creates the
    /// staging folder, registering each in `registry`.
    fn prepare(&mut self, registry: &mut Cleanup) -> anyhow::Result<()> {
        // Missing parents, outermost first; each registered as it is created.
        let missing: Vec<PathBuf> = self
            .parent
            .ancestors()
            .take_while(|p| !p.as_os_str().is_empty() && !p.exists())
            .map(Path::to_path_buf)
            .collect();
        for dir in missing.into_iter().rev() {
            match std::fs::create_dir(&dir) {
                Ok(()) => self.parent_ids.push(registry.add(Entry::EmptyDir(dir))),
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {}
                Err(e) => bail!("cannot create the output's parent folder {}: {e}", dir.display()),
            }
        }
        if !self.parent.is_dir() {
            bail!("{}: the output's parent {} is not a folder", self.target.display(), self.parent.display());
        }
        let lock_file = lock_path(&self.parent, &self.name);
        let lock = OutputLock::acquire(&self.target, &lock_file)?;
        self.lock_id = registry.add(Entry::File(lock_file));
        self.lock = Some(lock);
        self.remove_stale();
        // Checked again under the lock: another run may have finished there meanwhile.
        if let (false, Some(why)) = (self.force, refusal(&self.target)) {
            bail!("{why}: give another --out, or --force to replace it");
        }
        let staging = self.parent.join(format!(".{}.partial-{}", self.name, unique_suffix()));
        std::fs::create_dir(&staging)
            .with_context(|| format!("cannot create the staging folder {}", staging.display()))?;
        self.staging_id = registry.add(Entry::Tree(staging.clone()));
        self.staging = staging;
        Ok(())
    }

    /// Removes staging and aside folders of runs into this place whose process is gone;
    /// an aside folder with no output in place (a run killed between its two renames)
    /// is the earlier output: it is put back instead.
    fn remove_stale(&self) {
        let Ok(entries) = std::fs::read_dir(&self.parent) else { return };
        for e in entries.flatten() {
            let file = e.file_name().to_string_lossy().into_owned();
            let Some(pid) = staged_pid(&file, &self.name) else { continue };
            if pid == std::process::id() || alive(pid) {
                continue;
            }
            let aside = file.starts_with(&format!(".{}.old-", self.name));
            if aside
                && std::fs::symlink_metadata(&self.target).is_err()
                && std::fs::rename(e.path(), &self.target).is_ok()
            {
                continue;
            }
            signals::remove_tree(&e.path());
        }
    }

    /// Path of a file inside the staging folder.
    pub fn file(&self, name: &str) -> PathBuf {
        self.staging.join(name)
    }

    /// Moves the finished folder into place, replacing an existing one.
    pub fn commit(mut self) -> anyhow::Result<()> {
        let mut registry = signals::cleanup();
        if let Some(s) = signals::received() {
            bail!("interrupted ({}): no output written", signals::name(s));
        }
        if let (false, Some(why)) = (self.force, refusal(&self.target)) {
            bail!("{why}: it appeared during the run; nothing was replaced (--force replaces it)");
        }
        let aside = self.parent.join(format!(".{}.old-{}", self.name, unique_suffix()));
        let moved = std::fs::symlink_metadata(&self.target).is_ok();
        let aside_id = if moved {
            std::fs::rename(&self.target, &aside)
                .with_context(|| format!("cannot move the old {} aside", self.target.display()))?;
            Some(registry.add(Entry::Tree(aside.clone())))
        } else {
            None
        };
        if let Err(e) = std::fs::rename(&self.staging, &self.target) {
            if let Some(id) = aside_id {
                if std::fs::rename(&aside, &self.target).is_ok() {
                    registry.forget(id);
                }
            }
            return Err(e).with_context(|| format!("cannot move the output into {}", self.target.display()));
        }
        registry.forget(self.staging_id);
        for id in self.parent_ids.drain(..) {
            registry.forget(id);
        }
        self.committed = true;
        signals::set_committed();
        if let Some(id) = aside_id {
            registry.remove(id);
        }
        Ok(())
    }
}

impl Drop for StagedFolder {
    fn drop(&mut self) {
        let mut registry = signals::cleanup();
        if !self.committed {
            registry.remove(self.staging_id);
        }
        registry.forget(self.lock_id);
        if let Some(lock) = self.lock.take() {
            lock.release();
        }
        for id in self.parent_ids.drain(..).rev() {
            registry.remove(id);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_our_own_names_are_stale_candidates() {
        assert_eq!(staged_pid(".out.partial-123-0123456789abcdef", "out"), Some(123));
        assert_eq!(staged_pid(".out.old-7-fedcba9876543210", "out"), Some(7));
        for other in [
            ".out.old",
            ".out.partial-123",
            ".out.partial-123-0123456789ABCDEF",
            ".out.partial-x-0123456789abcdef",
            ".other.partial-123-0123456789abcdef",
            "out.partial-123-0123456789abcdef",
        ] {
            assert_eq!(staged_pid(other, "out"), None, "{other}");
        }
    }

    #[test]
    fn suffixes_are_unique() {
        assert_ne!(unique_suffix(), unique_suffix());
    }
}
