//! A multi-threaded runner of the core's pair passes that leaves the trajectory
//! unchanged: bit-identical to the serial step for any number of threads.
//!
//! The core delivers each pair's value to the accumulators of its two particles,
//! addressed by slot (cell order), and what fixes the floating-point sums is the
//! order in which each slot receives its shares ([`sdpd::exec`]). [`Threads`] cuts
//! the slots into `threads` ranges at cell boundaries, balanced by particle count,
//! and each thread (the calling thread is one) walks the whole pass in its order,
//! skipping cell pairs that do not meet its range, and adds the shares of its own
//! slots into its own part of the accumulators ([`sdpd::exec::run_slots`]). So each
//! slot's sum is formed by one thread, in the serial order, and the thread count
//! changes who computes a pair, never the order of any addition. Pairs across two
//! ranges are computed by both threads; nothing is buffered and nothing is applied
//! serially. The extra work is about one layer of cells per range boundary.

use sdpd::exec::{PairPass, Runner, Serial, first_cell_from, run_slots};

/// Below this many particles per thread a pass runs serially: the threads would
/// spend more time on their shared boundary than they save.
const MIN_SLOTS_PER_THREAD: usize = 256;

/// Runs pair passes on `threads` threads: the calling thread and `threads - 1`
/// workers (1: all on the calling thread, as the serial step).
#[derive(Clone, Copy, Debug)]
pub struct Threads {
    threads: usize,
}

impl Threads {
    /// A runner with `threads` workers; 0 means one per available core.
    pub fn new(threads: usize) -> Self {
        let threads = if threads == 0 {
            std::thread::available_parallelism().map_or(1, |n| n.get())
        } else {
            threads
        };
        Threads { threads }
    }

    /// The number of worker threads.
    pub fn count(&self) -> usize {
        self.threads
    }
}

/// Where [`Threads`] cuts the `n` slots of `pass` into `t` ranges: range `k` is
/// `cuts[k]..cuts[k + 1]`, the slots of the cells from the first one whose first slot
/// is at or after `k n / t` (`t + 1` entries, from 0 to `n`).
pub fn cuts<P: PairPass>(pass: &P, n: usize, t: usize) -> Vec<usize> {
    let mut cuts: Vec<usize> = (0..t)
        .map(|k| pass.first_slot(first_cell_from(pass, k * n / t)))
        .collect();
    cuts[0] = 0;
    cuts.push(n);
    cuts
}

impl Runner for Threads {
    fn run<P: PairPass>(&mut self, pass: &P, acc: &mut [P::Acc]) {
        let n = acc.len();
        let t = self.threads.min(n / MIN_SLOTS_PER_THREAD).min(pass.cells());
        if t <= 1 {
            return Serial.run(pass, acc);
        }
        let cuts = cuts(pass, n, t);
        let mut parts = Vec::with_capacity(t);
        let mut rest = acc;
        for k in 0..t {
            let (part, tail) = rest.split_at_mut(cuts[k + 1] - cuts[k]);
            parts.push((cuts[k]..cuts[k + 1], part));
            rest = tail;
        }
        // The first range on the calling thread, the others on workers.
        let mut parts = parts.into_iter();
        let (slots, part) = parts.next().expect("t >= 2 ranges");
        std::thread::scope(|s| {
            for (slots, part) in parts {
                s.spawn(move || run_slots(pass, slots, part));
            }
            run_slots(pass, slots, part);
        });
    }
}
