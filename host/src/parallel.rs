//! A multi-threaded runner of the core's pair passes that leaves the trajectory
//! unchanged: bit-identical to the serial step for any number of threads.
//!
//! The core fixes the order in which each slot (cell order) receives its pairs'
//! shares by the cells alone: layers along the first axis, cut into slabs of two or
//! three layers ([`sdpd::exec`]). [`Threads`] gives each thread a group of
//! consecutive slabs, the groups balanced by particle count, and each thread runs
//! its group with [`sdpd::exec::run_group`]: the top layers of its slabs first, which
//! add shares to the lowest layer of the next group too, then the other layers from
//! the top down, its own lowest layer last. The lowest layer of each group is lent to
//! the thread before it until that thread has visited its top layers, and comes
//! back over a channel. Every pair is computed once, by one thread; nothing is
//! buffered and nothing is applied serially.
//!
//! The per-particle loops of the step (the integrator's two halves, the cells and
//! the `f32` copy of the binning, the equation of state, the gathers into particle
//! order, the checks and the clearing of the accumulators) are cut into one
//! consecutive chunk per thread ([`Runner::for_chunks`]); each item is computed
//! from itself alone, so the cut changes no bit. The threads are those of a
//! [`Pool`], started once per runner, so a step starts no thread.

use crate::pool::Pool;
use sdpd::exec::{Chunk, Handoff, PairPass, Part, Runner, Serial, Slabs, run_group};
use std::sync::mpsc::{Receiver, SyncSender, sync_channel};
use std::sync::{Mutex, MutexGuard, PoisonError};

/// Below this many particles per thread a pass runs serially: the threads would
/// cost more than they save.
const MIN_SLOTS_PER_THREAD: usize = 256;

/// Runs pair passes on `threads` threads: the calling thread and `threads - 1`
/// workers of a [`Pool`] started at the first pass that uses them (1: all on the
/// calling thread, as the serial step). A pass uses at most one thread per slab.
#[derive(Debug)]
pub struct Threads {
    threads: usize,
    pool: Option<Pool>,
}

impl Clone for Threads {
    /// A runner with as many threads (and a pool of its own, once it runs).
    fn clone(&self) -> Self {
        Threads::new(self.threads)
    }
}

impl Threads {
    /// A runner with `threads` workers; 0 means one per available core.
    pub fn new(threads: usize) -> Self {
        let threads = if threads == 0 {
            std::thread::available_parallelism().map_or(1, |n| n.get())
        } else {
            threads
        };
        Threads {
            threads,
            pool: None,
        }
    }

    /// The number of worker threads.
    pub fn count(&self) -> usize {
        self.threads
    }

    /// The pool, started on first use.
    fn pool(&mut self) -> &mut Pool {
        let workers = self.threads - 1;
        self.pool.get_or_insert_with(|| Pool::new(workers))
    }
}

/// Where [`Threads`] cuts the slabs of `pass` (with `n` slots) into `t` groups (at
/// most one per slab): group `g` is the slabs `cuts[g]..cuts[g + 1]`, cut at the
/// slab boundary nearest to `g n / t` slots, each group at least one slab.
pub fn cuts<P: PairPass>(pass: &P, n: usize, t: usize) -> Vec<usize> {
    let slabs = Slabs::of(pass);
    let s = slabs.count();
    let t = t.clamp(1, s);
    let slot = |k: usize| pass.first_slot(slabs.first_cell(k));
    let mut cuts = vec![0];
    for g in 1..t {
        let target = g * n / t;
        let mut k = (0..s).find(|&k| slot(k) >= target).unwrap_or(s);
        if k > 0 && target - slot(k - 1) < slot(k).saturating_sub(target) {
            k -= 1;
        }
        let lo = cuts[g - 1] + 1;
        cuts.push(k.clamp(lo, s - (t - g)));
    }
    cuts.push(s);
    cuts
}

/// The handoff of one thread's group: it sends the next group's lowest layer on
/// and receives its own from the thread before.
struct Relay<'a, A> {
    give: SyncSender<Part<'a, A>>,
    take: Receiver<Part<'a, A>>,
}

impl<'a, A> Handoff<'a, A> for Relay<'a, A> {
    fn give(&mut self, part: Part<'a, A>) {
        // The receiver lives until its thread has taken the part.
        self.give
            .send(part)
            .expect("the next group's thread is running");
    }

    fn take(&mut self) -> Part<'a, A> {
        self.take
            .recv()
            .expect("the thread before hands the lowest layer on")
    }
}

impl Runner for Threads {
    fn for_chunks<D: Chunk, E: Send, F: Fn(usize, D) -> Result<(), E> + Sync>(
        &mut self,
        data: D,
        f: F,
    ) -> Result<(), E> {
        let n = data.items();
        let t = self.threads.min(n / MIN_SLOTS_PER_THREAD);
        if t <= 1 {
            return f(0, data);
        }
        // Chunk g is the items g n / t .. (g + 1) n / t; results in chunk order.
        let mut chunks = Vec::with_capacity(t);
        let mut rest = data;
        for g in 0..t - 1 {
            let (start, end) = (g * n / t, (g + 1) * n / t);
            let (chunk, more) = rest.cut(end - start);
            chunks.push(Mutex::new(Some((start, chunk))));
            rest = more;
        }
        chunks.push(Mutex::new(Some(((t - 1) * n / t, rest))));
        let results: Vec<Mutex<Option<Result<(), E>>>> = (0..t).map(|_| Mutex::new(None)).collect();
        self.pool().broadcast(&|g: usize| {
            if let Some((start, chunk)) = chunks.get(g).and_then(|c| lock(c).take()) {
                *lock(&results[g]) = Some(f(start, chunk));
            }
        });
        results
            .into_iter()
            .map(|r| r.into_inner().unwrap_or_else(PoisonError::into_inner))
            .find(|r| matches!(r, Some(Err(_))))
            .flatten()
            .unwrap_or(Ok(()))
    }

    fn run<P: PairPass>(&mut self, pass: &P, acc: &mut [P::Acc]) {
        let n = acc.len();
        let slabs = Slabs::of(pass);
        let t = self
            .threads
            .min(n / MIN_SLOTS_PER_THREAD)
            .min(slabs.count());
        if t <= 1 {
            return Serial.run(pass, acc);
        }
        let cuts = cuts(pass, n, t);
        // Each group's slots: its lowest layer, then the rest.
        let mut lowest = Vec::with_capacity(t);
        let mut rest = Vec::with_capacity(t);
        let mut tail = acc;
        let mut at = 0;
        for g in 0..t {
            let h = pass.first_slot(slabs.past_lowest(cuts[g]));
            let end = pass.first_slot(slabs.first_cell(cuts[g + 1]));
            let (low, more) = tail.split_at_mut(h - at);
            let (own, more) = more.split_at_mut(end - h);
            lowest.push(Some(Part::new(at, low)));
            rest.push(Part::new(h, own));
            tail = more;
            at = end;
        }
        // Channel g carries group g's lowest layer from thread g - 1 to thread g.
        let (mut senders, receivers): (Vec<_>, Vec<_>) =
            (0..t).map(|_| sync_channel::<Part<'_, P::Acc>>(1)).unzip();
        senders.rotate_left(1);
        let mut jobs = Vec::with_capacity(t);
        let relays = senders.into_iter().zip(receivers);
        for (g, (own, (give, take))) in rest.into_iter().zip(relays).enumerate() {
            let next = lowest[(g + 1) % t].take().expect("each lowest layer once");
            jobs.push((cuts[g]..cuts[g + 1], own, next, Relay { give, take }));
        }
        // Thread g takes job g (each once); threads past the groups have none.
        let jobs: Vec<_> = jobs.into_iter().map(|j| Mutex::new(Some(j))).collect();
        let slabs = &slabs;
        self.pool().broadcast(&|g: usize| {
            if let Some((group, own, next, mut relay)) = jobs.get(g).and_then(|j| lock(j).take()) {
                run_group(pass, slabs, group, own, next, &mut relay);
            }
        });
    }
}

/// Lock `m`, also after a panic on another thread (which the pool raises anyway).
fn lock<T>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    m.lock().unwrap_or_else(PoisonError::into_inner)
}
