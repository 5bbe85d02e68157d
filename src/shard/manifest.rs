//! `shard.json`, the manifest of a shard folder, and the checksums that tie the folder
//! together: the manifest lists every other file with its SHA-256, size and row count,
//! and the completion marker `COMPLETE`, written last, holds the manifest's own SHA-256.

use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};
use std::collections::BTreeMap;
use std::io::Read;
use std::path::Path;

/// Version of the shard-folder layout (1: no checksums; 2: candidates, cells and front
/// as CSV and JSON; both refused by `merge`).
pub const FORMAT: u32 = 3;

/// Just the layout version of a versioned file (`shard.json`, `state.json`), read before
/// the rest so that another layout is refused as such.
#[derive(Deserialize)]
pub struct LayoutVersion {
    /// Its layout version.
    pub format: u32,
}

/// The design ranges of a shard: blocks `shard, shard + of, ...` of `block` designs.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Ranges {
    /// Designs per block (the last block of the grid may be shorter).
    pub block: u64,
    /// Blocks of this shard.
    pub blocks: u64,
    /// First design of its first block (0 when it has none).
    pub first: u64,
    /// One past the last design of its last block (0 when it has none).
    pub end: u64,
}

impl Ranges {
    /// The ranges of `spec` over a grid of `len` designs, summed up.
    pub fn of(spec: &super::ShardSpec, len: u64) -> (Ranges, u64) {
        let r = spec.ranges(len);
        let designs = r.iter().map(|r| r.end - r.start).sum();
        let ranges = Ranges {
            block: spec.block(len),
            blocks: r.len() as u64,
            first: r.first().map_or(0, |r| r.start),
            end: r.last().map_or(0, |r| r.end),
        };
        (ranges, designs)
    }
}

/// A file of the shard folder, as written.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FileSum {
    /// SHA-256 of its bytes, hex.
    pub sha256: String,
    /// Its size [bytes].
    pub bytes: u64,
    /// Data rows (`points.csv`, without the header); none for the others.
    pub rows: Option<u64>,
}

/// A copy of a table the sweep read, kept in the shard folder.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TableCopy {
    /// The sweep-file key naming it (`airfoil.table`).
    pub key: String,
    /// The path as the sweep file gives it.
    pub given: String,
    /// The copy's name in the shard folder.
    pub copy: String,
}

/// The manifest `shard.json`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Manifest {
    /// Layout version ([`FORMAT`]).
    pub format: u32,
    /// The rotorsweep version that wrote it.
    pub rotorsweep_version: String,
    /// SHA-256 of the sweep file.
    pub sweep_sha256: String,
    /// The sweep file's path when the shard ran.
    pub sweep_file: String,
    /// This shard's index I.
    pub shard: u64,
    /// The number of shards N.
    pub of: u64,
    /// Designs per block of the assignment.
    pub block: u64,
    /// Designs evaluated by this shard.
    pub designs: u64,
    /// Its design ranges.
    pub ranges: Ranges,
    /// Whether `points.csv` was written.
    pub points: bool,
    /// Backend (`cpu`, `gpu`).
    pub backend: String,
    /// Adapter.
    pub adapter: String,
    /// Precision of the results (`f32`, `f64`).
    pub precision: String,
    /// Wall time [s].
    pub wall_time_s: f64,
    /// Copies of the tables the sweep read.
    pub tables: Vec<TableCopy>,
    /// Every other file of the folder.
    pub files: BTreeMap<String, FileSum>,
}

/// SHA-256 (hex) and size of the file at `path`, streamed.
pub fn file_sum(path: &Path) -> std::io::Result<(String, u64)> {
    let mut f = std::fs::File::open(path)?;
    let mut h = Sha256::new();
    let mut buf = vec![0u8; 1 << 16];
    let mut bytes = 0u64;
    loop {
        let n = f.read(&mut buf)?;
        if n == 0 {
            break;
        }
        h.update(&buf[..n]);
        bytes += n as u64;
    }
    Ok((h.finalize().iter().map(|b| format!("{b:02x}")).collect(), bytes))
}

/// The text of the completion marker for a manifest of SHA-256 `sha256`.
pub fn marker_text(sha256: &str) -> String {
    format!("complete\n{} sha256 {sha256}\n", super::MANIFEST)
}

/// The manifest's SHA-256 a marker's text records, if it records one.
pub fn marker_sha256(text: &str) -> Option<&str> {
    let rest = text.lines().nth(1)?.strip_prefix(super::MANIFEST)?.strip_prefix(" sha256 ")?;
    (rest.len() == 64 && rest.bytes().all(|b| b.is_ascii_hexdigit())).then_some(rest)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_marker_records_the_manifest_checksum() {
        let sha = "ab".repeat(32);
        assert_eq!(marker_sha256(&marker_text(&sha)), Some(sha.as_str()));
        assert_eq!(marker_sha256("complete\n"), None);
        assert_eq!(marker_sha256("complete\nshard.json sha256 xyz\n"), None);
    }
}
