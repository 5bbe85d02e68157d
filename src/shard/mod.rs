//! Deterministic shards of the design index space, shard folders, and their merge.
//!
//! **Assignment (block-cyclic).** The index space `0..len` is cut into blocks of
//! `B = clamp(floor(len / (64 N)), 1, 2^18)` designs; block `k` (designs
//! `k B .. (k + 1) B`) belongs to shard `k mod N`. Each shard thus holds at least 64
//! blocks spread over the whole grid when the grid is large enough, so expensive regions
//! (stall, descent, unreachable targets, which cluster along the axes) are shared out
//! evenly, while blocks stay long enough to fill a GPU chunk.
//!
//! **Shard folder.** `shard.json` (manifest, `manifest::Manifest`: layout version,
//! rotorsweep version, the sweep file's SHA-256, I, N, B, the design ranges and their
//! count, backend, the copies of the tables, and every other file with its SHA-256, size
//! and, for `points.csv`, row count), `sweep.toml` (the sweep file itself), `tables/` (a
//! copy of every table the sweep read), `state.json` (the state of the shard's reducers,
//! `state`: status counts and column ranges, its top designs with their results, every
//! heatmap's cells, for mission sweeps its Pareto front), `points.csv` (its rows, when
//! enabled) and, written last, the completion marker `COMPLETE` holding the manifest's
//! SHA-256. `merge` checks all of it (`verify`, then `Reducer::check` on each state) and
//! merges the states (`Reducer::merge`): nothing a shard wrote is parsed back from
//! formatted output but `points.csv`, whose rows are copied.

mod folder;
mod manifest;
mod merge;
mod state;
mod verify;

pub use folder::write_shard;
pub use merge::merge;

use std::ops::Range;

/// Largest block of the block-cyclic assignment (a full GPU chunk).
pub const MAX_BLOCK: u64 = 1 << 18;
/// Blocks each shard should receive at least, where the grid is large enough.
pub const BLOCKS_PER_SHARD: u64 = 64;
/// The manifest's file name.
pub const MANIFEST: &str = "shard.json";
/// The completion marker, written last.
pub const MARKER: &str = "COMPLETE";
/// The copy of the sweep file.
pub const SWEEP_COPY: &str = "sweep.toml";
/// Most shards of a sweep (the N of `--shard I/N`).
pub const MAX_SHARDS: u64 = 1 << 20;

/// Shard `index` of `count` (0-based).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ShardSpec {
    /// This shard, `0..count`.
    pub index: u64,
    /// Number of shards.
    pub count: u64,
}

impl ShardSpec {
    /// Parses `I/N` (0 <= I < N).
    pub fn parse(text: &str) -> Result<ShardSpec, String> {
        let (i, n) = text.split_once('/').ok_or_else(|| format!("--shard {text}: expected I/N, e.g. 0/8"))?;
        let index: u64 = i.trim().parse().map_err(|_| format!("--shard {text}: I is not a whole number"))?;
        let count: u64 = n.trim().parse().map_err(|_| format!("--shard {text}: N is not a whole number"))?;
        if count == 0 || index >= count {
            return Err(format!("--shard {text}: need 0 <= I < N"));
        }
        if count > MAX_SHARDS {
            return Err(format!("--shard {text}: at most {MAX_SHARDS} shards"));
        }
        Ok(ShardSpec { index, count })
    }

    /// Block size of the assignment for a grid of `len` designs.
    pub fn block(&self, len: u64) -> u64 {
        // 64 N overflows only where it exceeds every grid: one design per block then.
        BLOCKS_PER_SHARD.checked_mul(self.count).map_or(1, |d| (len / d.max(1)).clamp(1, MAX_BLOCK))
    }

    /// This shard's design ranges, in increasing order.
    pub fn ranges(&self, len: u64) -> Vec<Range<u64>> {
        let b = self.block(len);
        let blocks = len.div_ceil(b);
        (self.index..blocks).step_by(self.count as usize).map(|k| k * b..((k + 1) * b).min(len)).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_cover_every_design_exactly_once() {
        for len in [1u64, 7, 100, 1125, 100_003] {
            for n in [1u64, 3, 7, 64] {
                let mut seen = vec![0u8; len as usize];
                for i in 0..n {
                    for r in (ShardSpec { index: i, count: n }).ranges(len) {
                        for d in r {
                            seen[d as usize] += 1;
                        }
                    }
                }
                assert!(seen.iter().all(|&c| c == 1), "len {len}, n {n}");
            }
        }
    }

    #[test]
    fn shares_are_even_and_spread() {
        let len = 1_000_000;
        let s = ShardSpec { index: 2, count: 7 };
        let r = s.ranges(len);
        let total: u64 = r.iter().map(|r| r.end - r.start).sum();
        assert!((total as f64 - len as f64 / 7.0).abs() < s.block(len) as f64 + 1.0);
        assert!(r.len() >= 64);
        assert!(r.last().unwrap().end > len * 9 / 10, "reaches the end of the grid");
    }

    #[test]
    fn parses_i_of_n() {
        assert_eq!(ShardSpec::parse("2/7"), Ok(ShardSpec { index: 2, count: 7 }));
        assert!(ShardSpec::parse("7/7").is_err());
        assert!(ShardSpec::parse("x").is_err());
        assert!(ShardSpec::parse("0/288230376151711744").unwrap_err().contains("at most"));
    }

    #[test]
    fn block_sizes_never_overflow() {
        for count in [1, 3, MAX_SHARDS, 1 << 58, u64::MAX] {
            let s = ShardSpec { index: 0, count };
            for len in [0, 1, 12, 1 << 53] {
                assert!((1..=MAX_BLOCK).contains(&s.block(len)), "{count} {len}");
            }
        }
        let r = ShardSpec { index: 0, count: u64::MAX }.ranges(12);
        assert_eq!(r, vec![0..1]);
    }
}
