//! Chunks sized by work, not by design count: a chunk of designs is what an evaluator
//! runs between two looks at the interrupt flag and two ticks of the progress bar, so
//! each should take about the same wall time (a tenth of a second) whatever a design costs (a fixed-
//! collective hover design costs microseconds, a mission design on a fine disk tens of
//! milliseconds). The first chunk is small; each next one is sized from the throughput
//! measured over the last one, growing at most twofold per chunk, up to the path's most.
//!
//! Results do not depend on the chunking: every design is evaluated on its own and
//! handed on in index order, so outputs are byte-identical whatever the sizes.

use std::cell::Cell;
use std::time::{Duration, Instant};

/// Chooses the size of each next chunk.
#[derive(Debug)]
pub struct ChunkSizer {
    target: Duration,
    least: u64,
    most: u64,
    size: Cell<u64>,
    last: Cell<Instant>,
}

impl ChunkSizer {
    /// Chunks of about `target` wall time each, from `first` designs, within
    /// `least ..= most` (`least` >= 1).
    pub fn new(target: Duration, first: u64, least: u64, most: u64) -> ChunkSizer {
        let least = least.clamp(1, most.max(1));
        ChunkSizer {
            target,
            least,
            most: most.max(least),
            size: Cell::new(first.clamp(least, most.max(least))),
            last: Cell::new(Instant::now()),
        }
    }

    /// Designs of the next chunk, when `left` designs remain.
    pub fn next(&self, left: u64) -> u64 {
        self.size.get().min(left)
    }

    /// Tells that a chunk of `n` designs is done (since the previous one was, or since
    /// the sizer was made): the next size follows the throughput.
    pub fn done(&self, n: u64) {
        let now = Instant::now();
        let took = now.duration_since(self.last.replace(now)).max(Duration::from_micros(1));
        let ideal = n as f64 * self.target.as_secs_f64() / took.as_secs_f64();
        let grown = n.max(self.size.get()).saturating_mul(2).min(self.most);
        self.size.set((ideal as u64).clamp(self.least, grown.max(self.least)));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grows_at_most_twofold() {
        // Chunks far quicker than the target: doubling, up to the most.
        let s = ChunkSizer::new(Duration::from_secs(100), 4, 2, 1000);
        assert_eq!((s.next(100), s.next(3)), (4, 3));
        for want in [8, 16, 32, 64, 128, 256, 512, 1000, 1000] {
            s.done(s.next(u64::MAX));
            assert_eq!(s.next(u64::MAX), want);
        }
    }

    #[test]
    fn shrinks_to_the_throughput_and_never_below_the_least() {
        // 1000 designs in >= 20 ms against a 1 ms target: at most 50 next.
        let s = ChunkSizer::new(Duration::from_millis(1), 1000, 2, 1000);
        std::thread::sleep(Duration::from_millis(20));
        s.done(1000);
        let n = s.next(u64::MAX);
        assert!((2..=50).contains(&n), "{n}");
        std::thread::sleep(Duration::from_millis(20));
        s.done(1);
        assert_eq!(s.next(u64::MAX), 2);
    }
}
