//! Reading and checking shard folders before anything is merged: the completion marker,
//! the manifest against the marker's checksum, every file against the manifest's
//! checksums and sizes, the set of shards (same sweep, tables and version, each of `0..N`
//! once), and each shard's design ranges against the sweep's grid. Every error names the
//! shard folder and the file. (The reducers' state is checked as it is merged,
//! `Reducer::check`.)

use crate::shard::folder::TABLES;
use crate::shard::manifest::{file_sum, marker_sha256, LayoutVersion, Manifest, Ranges, FORMAT};
use crate::shard::state::STATE;
use crate::shard::{ShardSpec, MANIFEST, MARKER, MAX_SHARDS, SWEEP_COPY};
use crate::sweep::files::{read_limited, sha256_hex};
use anyhow::{anyhow, bail};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Largest manifest read [bytes].
const MAX_MANIFEST_BYTES: u64 = 16 << 20;

/// One shard folder, its manifest checked against its marker.
pub struct ShardIn {
    /// The folder.
    pub dir: PathBuf,
    /// Its manifest.
    pub manifest: Manifest,
}

impl ShardIn {
    /// Path of file `name` of the folder.
    pub fn file(&self, name: &str) -> PathBuf {
        self.dir.join(name)
    }

    /// An error about file `name` of the folder.
    pub fn fault(&self, name: &str, msg: impl std::fmt::Display) -> anyhow::Error {
        anyhow!("{}: {msg}", self.file(name).display())
    }
}

/// Reads shard folder `dir`: its marker, and its manifest checked against the marker.
pub fn read_shard(dir: &Path) -> anyhow::Result<ShardIn> {
    let at = |name: &str| dir.join(name).display().to_string();
    if !dir.is_dir() {
        bail!("{}: not a shard folder (no such folder)", dir.display());
    }
    if !dir.join(MANIFEST).exists() {
        bail!("{}: not a shard folder (no {MANIFEST})", dir.display());
    }
    let marker = read_limited(&dir.join(MARKER), 4096, false).map_err(|why| {
        // Not trusted (no checksum to check it against), but it names the shard.
        let loose: Option<serde_json::Value> =
            std::fs::read(dir.join(MANIFEST)).ok().and_then(|b| serde_json::from_slice(&b).ok());
        let num = |k: &str| loose.as_ref().and_then(|v| v[k].as_u64()).map_or("?".into(), |n| n.to_string());
        anyhow!("{}: incomplete shard {}/{} ({why}): run it again", at(MARKER), num("shard"), num("of"))
    })?;
    let marker = String::from_utf8_lossy(&marker);
    let Some(expected) = marker_sha256(&marker) else {
        bail!(
            "{}: no checksum of {MANIFEST} (damaged, or written by an older rotorsweep): run the shard again",
            at(MARKER)
        );
    };
    let raw = read_limited(&dir.join(MANIFEST), MAX_MANIFEST_BYTES, false)
        .map_err(|why| anyhow!("{}: {why}", at(MANIFEST)))?;
    if sha256_hex(&raw) != expected {
        bail!("{}: does not match its checksum in {MARKER}: damaged or edited", at(MANIFEST));
    }
    // The layout version first: another layout's fields would make it unreadable.
    let unreadable = |e: serde_json::Error| anyhow!("{}: unreadable manifest: {e}", at(MANIFEST));
    let layout: LayoutVersion = serde_json::from_slice(&raw).map_err(unreadable)?;
    if layout.format != FORMAT {
        bail!(
            "{}: layout version {} (this rotorsweep reads {FORMAT}): run the shard again",
            at(MANIFEST),
            layout.format
        );
    }
    let manifest: Manifest = serde_json::from_slice(&raw).map_err(unreadable)?;
    let s = ShardIn { dir: dir.to_path_buf(), manifest };
    let m = &s.manifest;
    if m.of == 0 || m.of > MAX_SHARDS || m.shard >= m.of {
        return Err(s.fault(
            MANIFEST,
            format!("shard {} of {}: need 0 <= shard < of <= {MAX_SHARDS}", m.shard, m.of),
        ));
    }
    Ok(s)
}

/// Checks the set: same version, sweep file, tables and shard count; each index once.
pub fn check_set(shards: &[ShardIn]) -> anyhow::Result<()> {
    let first = &shards[0].manifest;
    let sum = |m: &Manifest, name: &str| m.files.get(name).map(|f| f.sha256.clone());
    let tables: Vec<_> = first.tables.iter().map(|t| (t.given.clone(), sum(first, &t.copy))).collect();
    let mut seen: BTreeMap<u64, &Path> = BTreeMap::new();
    for s in shards {
        let m = &s.manifest;
        if m.rotorsweep_version != first.rotorsweep_version {
            return Err(s.fault(
                MANIFEST,
                format!(
                    "foreign shard: made by rotorsweep {}, {} by {}",
                    m.rotorsweep_version,
                    shards[0].dir.display(),
                    first.rotorsweep_version
                ),
            ));
        }
        let these: Vec<_> = m.tables.iter().map(|t| (t.given.clone(), sum(m, &t.copy))).collect();
        if m.sweep_sha256 != first.sweep_sha256 || m.of != first.of || these != tables {
            return Err(s.fault(
                MANIFEST,
                format!(
                    "foreign shard: shard {}/{} of sweep {}, but {} is shard {}/{} of sweep {} (sweep file, tables or shard count differ)",
                    m.shard,
                    m.of,
                    &m.sweep_sha256[..12.min(m.sweep_sha256.len())],
                    shards[0].dir.display(),
                    first.shard,
                    first.of,
                    &first.sweep_sha256[..12.min(first.sweep_sha256.len())]
                ),
            ));
        }
        if let Some(other) = seen.insert(m.shard, &s.dir) {
            bail!("{}: duplicate shard {}/{} (also {})", s.dir.display(), m.shard, m.of, other.display());
        }
    }
    if seen.len() as u64 != first.of {
        let missing: Vec<String> = (0..first.of)
            .filter(|i| !seen.contains_key(i))
            .take(8)
            .map(|i| format!("{i}/{}", first.of))
            .collect();
        bail!(
            "missing shard(s) {}{}: merge needs every shard 0..{} exactly once ({} given)",
            missing.join(", "),
            if first.of - seen.len() as u64 > 8 { ", ..." } else { "" },
            first.of,
            shards.len()
        );
    }
    Ok(())
}

/// Whether `name` is a file of the shard folder itself: a plain name, or one in `tables/`.
fn own_name(name: &str) -> bool {
    let plain = |n: &str| !n.is_empty() && n != "." && n != ".." && !n.contains('/') && !n.contains('\\');
    plain(name) || name.strip_prefix(&format!("{TABLES}/")).is_some_and(plain)
}

/// Checks every file the manifest lists against its checksum and size.
pub fn check_sums(s: &ShardIn) -> anyhow::Result<()> {
    if let Some(name) =
        s.manifest.files.keys().chain(s.manifest.tables.iter().map(|t| &t.copy)).find(|n| !own_name(n))
    {
        return Err(s.fault(MANIFEST, format!("lists `{name}`, which is not a file of the shard folder")));
    }
    for (name, want) in &s.manifest.files {
        let (sha256, bytes) =
            file_sum(&s.file(name)).map_err(|e| s.fault(name, format!("cannot read it: {e}")))?;
        if bytes != want.bytes {
            return Err(s.fault(
                name,
                format!("{bytes} bytes, {MANIFEST} says {}: truncated or damaged", want.bytes),
            ));
        }
        if sha256 != want.sha256 {
            return Err(
                s.fault(name, format!("does not match its checksum in {MANIFEST}: damaged or edited"))
            );
        }
    }
    Ok(())
}

/// Checks that the manifest lists exactly the files a shard holds.
pub fn check_listing(s: &ShardIn) -> anyhow::Result<()> {
    let m = &s.manifest;
    let mut wanted = vec![SWEEP_COPY.to_string(), STATE.to_string()];
    if m.points {
        wanted.push("points.csv".into());
    }
    wanted.extend(m.tables.iter().map(|t| t.copy.clone()));
    if let Some(name) = wanted.iter().find(|n| !m.files.contains_key(*n)) {
        return Err(s.fault(MANIFEST, format!("lists no checksum of {name}")));
    }
    if let Some(name) = m.files.keys().find(|n| !wanted.contains(n)) {
        return Err(s.fault(MANIFEST, format!("lists {name}, which a shard of this sweep does not hold")));
    }
    Ok(())
}

/// Checks a shard's ranges and design count against the sweep's grid.
pub fn check_ranges(s: &ShardIn, len: u64) -> anyhow::Result<()> {
    let m = &s.manifest;
    let (ranges, designs) = Ranges::of(&ShardSpec { index: m.shard, count: m.of }, len);
    if m.ranges != ranges || m.block != ranges.block || m.designs != designs {
        return Err(s.fault(
            MANIFEST,
            format!(
                "design ranges {:?} ({} designs) are not those of shard {}/{} of this {len}-design sweep: {ranges:?} ({designs} designs)",
                m.ranges, m.designs, m.shard, m.of
            ),
        ));
    }
    Ok(())
}

/// Whether design `index` of a `len`-design grid belongs to shard `m`.
pub fn holds(m: &Manifest, index: u64, len: u64) -> bool {
    index < len && (index / m.block.max(1)) % m.of == m.shard
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn membership_follows_the_block_cyclic_assignment() {
        let len = 1000;
        let spec = ShardSpec { index: 2, count: 3 };
        let (ranges, _) = Ranges::of(&spec, len);
        let m = Manifest {
            format: FORMAT,
            rotorsweep_version: String::new(),
            sweep_sha256: String::new(),
            sweep_file: String::new(),
            shard: 2,
            of: 3,
            block: ranges.block,
            designs: 0,
            ranges,
            points: false,
            backend: String::new(),
            adapter: String::new(),
            precision: String::new(),
            wall_time_s: 0.0,
            tables: Vec::new(),
            files: BTreeMap::new(),
        };
        for r in spec.ranges(len) {
            assert!(r.clone().all(|i| holds(&m, i, len)));
        }
        let inside: u64 = spec.ranges(len).iter().map(|r| r.end - r.start).sum();
        assert_eq!((0..len + 10).filter(|&i| holds(&m, i, len)).count() as u64, inside);
    }
}
