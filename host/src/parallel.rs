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
//! task changes no bit. A task holds the layers it reaches while it runs and adds
//! to them through one window of slots per run of layers (see `Held`), so a share
//! costs one lookup, as in the serial visit.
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
use std::sync::atomic::{AtomicBool, AtomicU8, AtomicUsize, Ordering};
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

    /// Start the worker threads now (else at the first pass that uses them), or
    /// return the operating system's error when it refuses one.
    pub fn start(&mut self) -> std::io::Result<()> {
        if self.threads > 1 && self.pool.is_none() {
            self.pool = Some(Pool::try_new(self.threads - 1)?);
        }
        Ok(())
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

/// The accumulators of a pass, lent out to its tasks by whole layers: each task
/// holds the layers it reaches ([`Slabs::top_layers`], [`Slabs::rest_layers`])
/// while it runs, as one window of slots per run of layers.
///
/// `unsafe` in the host, the second piece: a task's window is cut from the whole
/// `acc` by pointer, because its layers need not be at the ends of any piece a safe
/// split would leave (the top of a slab reaches the next slab, the rest of a slab
/// its own layers, so consecutive tasks' layers interleave). It is sound because a
/// task first marks its layers held, and panics if another task holds one of them,
/// before it makes its windows; it ends their use and releases the layers (release
/// ordering, matched by the acquire of the next holder) before it returns or
/// unwinds. So no slot is in two live windows, and a holder sees the writes of the
/// one before. The task rule keeps the tasks that run at the same time on
/// different layers, so the check never fires; it makes a fault of the schedule a
/// panic rather than a data race.
struct Held<'a, A> {
    base: *mut A,
    /// The first slot of each layer, and the number of slots (increasing: checked).
    bounds: Vec<usize>,
    layers: Vec<AtomicBool>,
    _acc: std::marker::PhantomData<&'a mut [A]>,
}

// SAFETY: `Held` hands out windows of `acc` only to holders of disjoint layers (see
// above), from any thread; `A: Send` lets a window's values move to that thread.
unsafe impl<A: Send> Sync for Held<'_, A> {}

impl<'a, A: Send> Held<'a, A> {
    /// Lend out `acc`, the accumulators of `pass`, for as long as `acc` is
    /// borrowed. Panics unless the layers' first slots increase to `acc.len()`.
    fn new<P: PairPass>(pass: &P, slabs: &Slabs, acc: &'a mut [A]) -> Self {
        let layers = slabs.layers();
        let bounds: Vec<usize> = (0..layers)
            .map(|x| slabs.slots_of(pass, x..x + 1).start)
            .chain([acc.len()])
            .collect();
        assert!(
            bounds.windows(2).all(|w| w[0] <= w[1]) && bounds[0] == 0,
            "the first slots of a pass's cells increase"
        );
        Held {
            base: acc.as_mut_ptr(),
            bounds,
            layers: (0..layers).map(|_| AtomicBool::new(false)).collect(),
            _acc: std::marker::PhantomData,
        }
    }

    /// Hold the layers of `runs` and call `f` with their windows (a part of an
    /// empty run is empty).
    fn run(&self, runs: [Range<usize>; 2], f: impl FnOnce(&mut Part<'_, A>, &mut Part<'_, A>)) {
        let _hold = Hold::new(&self.layers, &runs);
        let [mut one, mut two] = runs.map(|layers| {
            let slots = self.bounds[layers.start]..self.bounds[layers.end];
            // SAFETY: the slots lie in `acc` (the bounds increase to its length) and
            // in layers that this task holds (`_hold`) until the windows' use ends
            // below, and the slots of different layers differ (the bounds
            // increase), so no other window overlaps this one while it is used.
            let acc =
                unsafe { std::slice::from_raw_parts_mut(self.base.add(slots.start), slots.len()) };
            Part::new(slots.start, acc)
        });
        f(&mut one, &mut two);
    }
}

/// The layers a task holds, released when it is dropped (also when it unwinds).
struct Hold<'h> {
    layers: &'h [AtomicBool],
    runs: [Range<usize>; 2],
}

impl<'h> Hold<'h> {
    /// Mark the layers of `runs` held; panics if a layer is held already.
    fn new(layers: &'h [AtomicBool], runs: &[Range<usize>; 2]) -> Self {
        let mut hold = Hold {
            layers,
            runs: [0..0, 0..0],
        };
        for (r, run) in runs.iter().enumerate() {
            for x in run.clone() {
                if layers[x].swap(true, Ordering::Acquire) {
                    panic!("two tasks of a pass hold layer {x} at once");
                }
                // Held so far: released on drop, also by this panic's unwinding.
                hold.runs[r] = run.start..x + 1;
            }
        }
        hold
    }
}

impl Drop for Hold<'_> {
    fn drop(&mut self) {
        for x in self.runs.iter().flat_map(|r| r.clone()) {
            self.layers[x].store(false, Ordering::Release);
        }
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
        let held = Held::new(pass, &slabs, acc);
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
            held.run(slabs.top_layers(k), |one, two| {
                run_top(pass, slabs, k, one, two)
            });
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
                held.run(slabs.rest_layers(k), |one, two| {
                    run_rest(pass, slabs, k, one, two)
                });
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

#[cfg(test)]
mod tests {
    use super::Hold;
    use std::sync::atomic::{AtomicBool, Ordering};

    fn held(layers: &[AtomicBool]) -> Vec<usize> {
        (0..layers.len())
            .filter(|&x| layers[x].load(Ordering::Relaxed))
            .collect()
    }

    #[test]
    fn a_task_holds_its_layers_until_it_ends_and_no_layer_is_held_twice() {
        let layers: Vec<AtomicBool> = (0..8).map(|_| AtomicBool::new(false)).collect();
        let top = Hold::new(&layers, &[3..5, 5..5]);
        let wrap = Hold::new(&layers, &[7..8, 0..1]);
        assert_eq!(held(&layers), vec![0, 3, 4, 7]);
        // A task that reaches a held layer panics, and lets go of the layers it
        // took before it (here 1 and 2, not 3, which is the first task's).
        let clash = std::panic::catch_unwind(|| Hold::new(&layers, &[1..4, 4..4]));
        assert!(clash.is_err(), "layer 3 held twice");
        assert_eq!(held(&layers), vec![0, 3, 4, 7]);
        drop(top);
        assert_eq!(held(&layers), vec![0, 7]);
        let rest = Hold::new(&layers, &[2..5, 5..5]);
        assert_eq!(held(&layers), vec![0, 2, 3, 4, 7]);
        drop((rest, wrap));
        assert!(held(&layers).is_empty());
    }
}
