//! A multi-threaded runner of the core's pair passes that leaves the trajectory
//! unchanged: bit-identical to the serial step for any number of threads.
//!
//! The core fixes the order in which each slot (cell order) receives its pairs'
//! shares by the cells alone: layers along the first axis, cut into slabs of two or
//! three layers, and each slab's pairs are two tasks, its top layer and the rest,
//! which may run in any order, on any thread, as long as the top of each slab runs
//! before the rest of that slab and of the next ([`sdpd::exec`]). [`Threads`] cuts
//! the slabs into one lane of consecutive slabs per thread, balanced by particle
//! count, and each thread runs its lane's tasks in the serial order ([`lane`]), so
//! that it reads much of what it read just before. A thread that ends its lane
//! takes the tasks left in the other lanes, from their far ends, so a core that the
//! host slows down does less of the pass. Before the rest of a slab a thread runs
//! the tops that it needs and no thread has taken yet, or waits for them to end (a
//! top needs nothing, so every wait ends). Every pair is computed once, by one
//! thread; nothing is buffered and nothing is applied serially, and who computes a
//! task changes no bit.
//!
//! The per-particle loops of the step (the integrator's two halves, the cells and
//! the `f32` copy of the binning, the equation of state, the gathers into particle
//! order, the checks and the clearing of the accumulators) are cut into a few
//! consecutive chunks per thread, which the threads take in turn as they come free
//! ([`Runner::for_chunks`]); each item is computed from itself alone, so the cut
//! changes no bit. The threads are those of a
//! [`Pool`], started once per runner, so a step starts no thread.

use crate::pool::Pool;
use sdpd::exec::{Chunk, PairPass, Part, Runner, Serial, Slabs, run_rest, run_top};
use std::ops::Range;
use std::sync::atomic::{AtomicU8, AtomicUsize, Ordering};
use std::sync::{Mutex, MutexGuard, PoisonError};

/// Below this many particles per thread a pass runs serially: the threads would
/// cost more than they save.
const MIN_SLOTS_PER_THREAD: usize = 256;

/// The chunks per thread of a per-particle loop: a thread that comes free takes the
/// next, so a slower core does less of the loop.
const CHUNKS_PER_THREAD: usize = 4;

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

/// The threads that [`Threads`] runs a pass of `n` slots on, given `threads`: at
/// most one per slab (of two or more) and per 256 slots; 1 means serially.
pub fn pass_threads<P: PairPass>(pass: &P, n: usize, threads: usize) -> usize {
    let slabs = Slabs::of(pass).count();
    if slabs < 2 {
        return 1;
    }
    threads.min(n / MIN_SLOTS_PER_THREAD).min(slabs)
}

/// A task of a pass: the top layer of a slab, or the rest of it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Task {
    /// [`run_top`] of slab `k`.
    Top(usize),
    /// [`run_rest`] of slab `k`.
    Rest(usize),
}

/// Where [`Threads`] cuts the slabs of `pass` (with `n` slots) into `t` lanes (at
/// most one per slab): lane `g` is the slabs `cuts[g]..cuts[g + 1]`, cut at the
/// slab boundary nearest to `g n / t` slots, each lane at least one slab.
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

/// The tasks of the slabs `lane` in the order their thread runs them: the top of
/// the last slab, then, from the last slab down, the top of the slab below (if in
/// the lane) and the rest of the slab. Slab by slab this follows the serial visit
/// (which, in a slab of three layers, visits the middle layer before the top of the
/// slab below), so each task finds in the cache much of what the one before read.
pub fn lane(lane: Range<usize>) -> impl Iterator<Item = Task> {
    let (first, last) = (lane.start, lane.end - 1);
    core::iter::once(Task::Top(last)).chain(lane.rev().flat_map(move |k| {
        let below = (k > first).then(|| Task::Top(k - 1));
        below.into_iter().chain(core::iter::once(Task::Rest(k)))
    }))
}

/// A task not yet taken by any thread.
const FREE: u8 = 0;
/// A task taken by a thread.
const TAKEN: u8 = 1;
/// A task that has ended.
const DONE: u8 = 2;

/// Marks a top done when dropped: at the task's end, also when it unwinds (so
/// that no thread waits for it for ever; the pool raises the panic).
struct Done<'a>(&'a AtomicU8);

impl Drop for Done<'_> {
    fn drop(&mut self) {
        self.0.store(DONE, Ordering::Release);
    }
}

/// Wait until `ready()`, letting another thread on this core run now and then.
fn wait_for(ready: impl Fn() -> bool) {
    let mut spins = 0u32;
    while !ready() {
        spins = spins.wrapping_add(1);
        if spins.is_multiple_of(256) {
            std::thread::yield_now();
        }
    }
}

/// Take the part out of `m` (each part is held by one task at a time).
fn take<'a, A>(m: &Mutex<Option<Part<'a, A>>>) -> Part<'a, A> {
    lock(m)
        .take()
        .expect("a part is held by one task at a time")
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
        // Chunk g is the items g n / c .. (g + 1) n / c; results in chunk order. The
        // threads take the chunks in turn as they come free.
        let c = (t * CHUNKS_PER_THREAD).min(n / MIN_SLOTS_PER_THREAD);
        let mut chunks = Vec::with_capacity(c);
        let mut rest = data;
        for g in 0..c - 1 {
            let (start, end) = (g * n / c, (g + 1) * n / c);
            let (chunk, more) = rest.cut(end - start);
            chunks.push(Mutex::new(Some((start, chunk))));
            rest = more;
        }
        chunks.push(Mutex::new(Some(((c - 1) * n / c, rest))));
        let results: Vec<Mutex<Option<Result<(), E>>>> = (0..c).map(|_| Mutex::new(None)).collect();
        let claimed = AtomicUsize::new(0);
        self.pool().broadcast(&|g: usize| {
            if g >= t {
                return;
            }
            loop {
                let i = claimed.fetch_add(1, Ordering::Relaxed);
                let Some((start, chunk)) = chunks.get(i).and_then(|c| lock(c).take()) else {
                    break;
                };
                *lock(&results[i]) = Some(f(start, chunk));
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
        let count = slabs.count();
        let t = pass_threads(pass, n, self.threads);
        if t <= 1 {
            return Serial.run(pass, acc);
        }
        let (lowest, upper): (Vec<_>, Vec<_>) = slabs
            .parts(pass, acc)
            .map(|(low, up)| (Mutex::new(Some(low)), Mutex::new(Some(up))))
            .unzip();
        // Thread g runs the tasks of lane g in order, then takes those left in the
        // other lanes from their ends. Before the rest of a slab, a thread runs the
        // tops it needs that no thread has taken yet, or waits for them to end: a top
        // needs nothing, so every wait ends.
        let slabs = &slabs;
        let cuts = cuts(pass, n, t);
        let lanes: Vec<Vec<Task>> = (0..t)
            .map(|g| lane(cuts[g]..cuts[g + 1]).collect())
            .collect();
        let state: Vec<AtomicU8> = (0..2 * count).map(|_| AtomicU8::new(FREE)).collect();
        let index = |task: Task| match task {
            Task::Top(k) => k,
            Task::Rest(k) => count + k,
        };
        let take_task = |task: Task| {
            state[index(task)]
                .compare_exchange(FREE, TAKEN, Ordering::Acquire, Ordering::Relaxed)
                .is_ok()
        };
        let top = |k: usize| {
            let _done = Done(&state[k]);
            let next = (k + 1) % count;
            let (mut up, mut low) = (take(&upper[k]), take(&lowest[next]));
            run_top(pass, slabs, k, &mut up, &mut low);
            *lock(&upper[k]) = Some(up);
            *lock(&lowest[next]) = Some(low);
        };
        let run = |task: Task| match task {
            Task::Top(k) => top(k),
            Task::Rest(k) => {
                // No thread waits for a rest, so its state stays taken.
                for j in [k, (k + count - 1) % count] {
                    if take_task(Task::Top(j)) {
                        top(j);
                    } else {
                        wait_for(|| state[j].load(Ordering::Acquire) == DONE);
                    }
                }
                let (mut up, mut low) = (take(&upper[k]), take(&lowest[k]));
                run_rest(pass, slabs, k, &mut up, &mut low);
            }
        };
        self.pool().broadcast(&|g: usize| {
            if g >= t {
                return;
            }
            let own = lanes[g].iter();
            let others = (1..t).flat_map(|h| lanes[(g + h) % t].iter().rev());
            for &task in own.chain(others) {
                if take_task(task) {
                    run(task);
                }
            }
        });
    }
}

/// Lock `m`, also after a panic on another thread (which the pool raises anyway).
fn lock<T>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    m.lock().unwrap_or_else(PoisonError::into_inner)
}
