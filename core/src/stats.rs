//! Streaming statistics in fixed memory: a time average with a block-averaging
//! error bar (Flyvbjerg & Petersen 1989), for live read-outs on every target.
//!
//! Samples are summed into blocks of `block_len` consecutive samples. When all `B`
//! block slots are full, neighbouring blocks are merged pairwise and the block
//! length doubles, so the memory stays `B` numbers however long the run. The error
//! bar is the standard error of the block means, `s_blocks / sqrt(n_blocks)`, which
//! is the standard error of the mean once blocks are longer than the correlation
//! time of the series; with `n` samples blocks hold at least `n / B` of them.
//! Accumulation is in `f64` in every build.

use crate::math;

/// A running mean with a block-averaging error bar over at most `B` blocks
/// (`B` >= 2, even).
///
/// ```
/// use sdpd::stats::BlockAverage;
/// let mut a = BlockAverage::<8>::new();
/// for x in [1.0, 2.0, 3.0, 4.0] {
///     a.push(x);
/// }
/// assert_eq!(a.mean(), Some(2.5));
/// assert_eq!(a.count(), 4);
/// ```
#[derive(Clone, Debug)]
pub struct BlockAverage<const B: usize> {
    /// Sums of the full blocks, oldest first.
    blocks: heapless::Vec<f64, B>,
    block_len: u64,
    partial: f64,
    partial_n: u64,
    total: f64,
    n: u64,
}

impl<const B: usize> Default for BlockAverage<B> {
    fn default() -> Self {
        Self::new()
    }
}

impl<const B: usize> BlockAverage<B> {
    const EVEN: () = assert!(
        B >= 2 && B.is_multiple_of(2),
        "B must be even and at least 2"
    );

    /// An empty average (blocks of one sample).
    pub const fn new() -> Self {
        #[allow(clippy::let_unit_value)]
        let () = Self::EVEN;
        BlockAverage {
            blocks: heapless::Vec::new(),
            block_len: 1,
            partial: 0.0,
            partial_n: 0,
            total: 0.0,
            n: 0,
        }
    }

    /// Add one sample.
    pub fn push(&mut self, x: f64) {
        self.total += x;
        self.n += 1;
        self.partial += x;
        self.partial_n += 1;
        if self.partial_n < self.block_len {
            return;
        }
        if self.blocks.is_full() {
            // Merge neighbours: B/2 blocks of twice the length.
            let half = B / 2;
            for k in 0..half {
                self.blocks[k] = self.blocks[2 * k] + self.blocks[2 * k + 1];
            }
            self.blocks.truncate(half);
            self.block_len *= 2;
            // The finished block is now half of a new-length block.
            if self.partial_n < self.block_len {
                return;
            }
        }
        // Cannot fail: the vector has room after the merge above.
        let _ = self.blocks.push(self.partial);
        self.partial = 0.0;
        self.partial_n = 0;
    }

    /// Number of samples.
    pub fn count(&self) -> u64 {
        self.n
    }

    /// Mean of all samples, `None` before the first.
    pub fn mean(&self) -> Option<f64> {
        (self.n > 0).then(|| self.total / self.n as f64)
    }

    /// Samples per block.
    pub fn block_len(&self) -> u64 {
        self.block_len
    }

    /// Number of full blocks.
    pub fn blocks(&self) -> usize {
        self.blocks.len()
    }

    /// Standard error of the mean from the full blocks' means; `None` with fewer
    /// than 2 full blocks.
    pub fn error(&self) -> Option<f64> {
        let nb = self.blocks.len();
        if nb < 2 {
            return None;
        }
        let len = self.block_len as f64;
        let mean = self.blocks.iter().sum::<f64>() / (nb as f64 * len);
        let var = self
            .blocks
            .iter()
            .map(|&s| {
                let d = s / len - mean;
                d * d
            })
            .sum::<f64>()
            / (nb - 1) as f64;
        Some(math::sqrt_f64(var / nb as f64))
    }
}
