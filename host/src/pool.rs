//! Worker threads that live as long as their [`Pool`] and run borrowed tasks.
//!
//! A pair pass takes a few tens of milliseconds and a step has two, with a few
//! milliseconds of serial work around them. Starting threads for each pass (as
//! `std::thread::scope` does) costs a thread start and the wake-up of an idle core
//! per pass, and the worker starts late by that much. A pool's workers are started
//! once; between tasks they spin for a short while (`SPIN`, 5 ms) before they sleep, so
//! a task that follows soon starts at once.
//!
//! [`Pool::broadcast`] runs one task on every thread (the caller's and each
//! worker's) and returns when all have finished, like a `std::thread::scope` that
//! spawns one thread per worker: the task may borrow from the caller's stack. The
//! standard library has no such scoped pool, so this module holds one of the two
//! pieces of `unsafe` in the host (the other lends a pass's accumulators to its
//! tasks, in `parallel`): the task's lifetime is erased while the workers hold it,
//! and `broadcast` does not return (nor unwind) before every worker has let go of
//! it.

use std::panic::{self, AssertUnwindSafe};
use std::sync::atomic::{AtomicBool, AtomicU64, AtomicUsize, Ordering};
use std::sync::{Arc, Condvar, Mutex, PoisonError};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

/// How long a waiting thread spins before it sleeps: longer than the serial work
/// between the passes of a step, so that a stepping run never puts its workers to
/// sleep, and short enough not to hold a core for long after a run.
const SPIN: Duration = Duration::from_millis(5);

/// A task: run with the index of the thread (0 the caller's, 1.. the workers').
type Task<'a> = dyn Fn(usize) + Sync + 'a;

/// What the caller and the workers share.
struct Shared {
    /// The task of the current round, while the round lasts.
    task: Mutex<Option<&'static Task<'static>>>,
    /// The rounds started so far.
    started: AtomicU64,
    /// The workers that have finished the current round.
    finished: AtomicUsize,
    /// Whether a worker's task panicked in the current round.
    panicked: AtomicBool,
    /// Set once, when the pool is dropped.
    exit: AtomicBool,
    /// Sleeping threads wait on `wake` under `sleep`.
    sleep: Mutex<()>,
    wake: Condvar,
}

impl Shared {
    /// Wait until `ready()`: spin for [`SPIN`], then sleep until notified.
    fn wait(&self, ready: impl Fn() -> bool) {
        let t = Instant::now();
        let mut spins = 0u32;
        // No `spin_loop` hint: in a virtual machine a run of PAUSE instructions
        // makes the hypervisor take the core away (pause-loop exiting), and the
        // waiting thread then starts late (two-thread steps up to 5% slower at the
        // median, measured).
        while !ready() {
            spins = spins.wrapping_add(1);
            if !spins.is_multiple_of(256) {
                continue;
            }
            // Let another thread on this core run (more threads than cores).
            std::thread::yield_now();
            if t.elapsed() > SPIN {
                let mut g = self.sleep.lock().unwrap_or_else(PoisonError::into_inner);
                while !ready() {
                    g = self.wake.wait(g).unwrap_or_else(PoisonError::into_inner);
                }
                return;
            }
        }
    }

    /// Wake the sleeping threads (after the state they wait on has changed).
    fn notify(&self) {
        drop(self.sleep.lock().unwrap_or_else(PoisonError::into_inner));
        self.wake.notify_all();
    }
}

/// A fixed number of worker threads, started on creation and joined on drop.
pub struct Pool {
    shared: Arc<Shared>,
    workers: Vec<JoinHandle<()>>,
}

impl std::fmt::Debug for Pool {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Pool")
            .field("workers", &self.workers.len())
            .finish()
    }
}

impl Pool {
    /// A pool of `workers` threads besides the caller's. Panics if the operating
    /// system refuses a thread: use [`Pool::try_new`] where that can happen.
    pub fn new(workers: usize) -> Self {
        Self::try_new(workers).expect("the operating system starts a worker thread")
    }

    /// A pool of `workers` threads besides the caller's, or the operating system's
    /// error when it refuses one (the threads started so far are ended).
    pub fn try_new(workers: usize) -> std::io::Result<Self> {
        let shared = Arc::new(Shared {
            task: Mutex::new(None),
            started: AtomicU64::new(0),
            finished: AtomicUsize::new(0),
            panicked: AtomicBool::new(false),
            exit: AtomicBool::new(false),
            sleep: Mutex::new(()),
            wake: Condvar::new(),
        });
        let mut pool = Pool {
            shared: Arc::clone(&shared),
            workers: Vec::with_capacity(workers.min(1024)),
        };
        for index in 1..=workers {
            let shared = Arc::clone(&shared);
            let w = std::thread::Builder::new()
                .name(format!("sdpd-worker-{index}"))
                .spawn(move || work(&shared, index))?;
            pool.workers.push(w);
        }
        Ok(pool)
    }

    /// The number of threads a task runs on: the caller's and the workers'.
    pub fn threads(&self) -> usize {
        self.workers.len() + 1
    }

    /// Run `task(i)` for every thread `i` (0 on the calling thread, the workers'
    /// at the same time) and return when all have finished. A panic in any of them
    /// is raised here once all have finished.
    pub fn broadcast<'a>(&mut self, task: &(dyn Fn(usize) + Sync + 'a)) {
        let shared = &*self.shared;
        // SAFETY: only the lifetime changes. The workers use the task only between
        // the start of this round and their `finished` count, and `Round::drop`
        // (which runs on return and on unwind) waits for every worker's count before
        // it clears the task, so no worker touches it once `task`'s borrow ends.
        // `&mut self` keeps rounds from overlapping.
        let erased = unsafe { std::mem::transmute::<&Task<'a>, &'static Task<'static>>(task) };
        *shared.task.lock().unwrap_or_else(PoisonError::into_inner) = Some(erased);
        shared.finished.store(0, Ordering::Relaxed);
        shared.panicked.store(false, Ordering::Relaxed);
        shared.started.fetch_add(1, Ordering::Release);
        shared.notify();
        let round = Round {
            shared,
            workers: self.workers.len(),
        };
        task(0);
        drop(round);
        if shared.panicked.load(Ordering::Acquire) {
            panic!("a worker thread of the pool panicked");
        }
    }
}

/// The end of a round: waits for the workers and takes the task back.
struct Round<'p> {
    shared: &'p Shared,
    workers: usize,
}

impl Drop for Round<'_> {
    fn drop(&mut self) {
        let s = self.shared;
        s.wait(|| s.finished.load(Ordering::Acquire) == self.workers);
        *s.task.lock().unwrap_or_else(PoisonError::into_inner) = None;
    }
}

/// A worker's loop: run each round's task once, until the pool is dropped.
fn work(shared: &Shared, index: usize) {
    let mut seen = 0;
    loop {
        shared.wait(|| {
            shared.started.load(Ordering::Acquire) != seen || shared.exit.load(Ordering::Acquire)
        });
        if shared.exit.load(Ordering::Acquire) {
            return;
        }
        seen = shared.started.load(Ordering::Acquire);
        let task = *shared.task.lock().unwrap_or_else(PoisonError::into_inner);
        if let Some(task) = task
            && panic::catch_unwind(AssertUnwindSafe(|| task(index))).is_err()
        {
            shared.panicked.store(true, Ordering::Release);
        }
        shared.finished.fetch_add(1, Ordering::Release);
        shared.notify();
    }
}

impl Drop for Pool {
    fn drop(&mut self) {
        self.shared.exit.store(true, Ordering::Release);
        self.shared.notify();
        for w in self.workers.drain(..) {
            // A worker catches its tasks' panics, so it ends normally.
            let _ = w.join();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_thread_runs_each_task_once_and_may_borrow() {
        let mut pool = Pool::new(3);
        assert_eq!(pool.threads(), 4);
        for round in 0..200u64 {
            // A borrowed, per-round buffer: each thread writes its own entry.
            let seen: Vec<AtomicU64> = (0..4).map(|_| AtomicU64::new(0)).collect();
            pool.broadcast(&|i| {
                seen[i].fetch_add(round + 1, Ordering::Relaxed);
            });
            let got: Vec<u64> = seen.iter().map(|s| s.load(Ordering::Relaxed)).collect();
            assert_eq!(got, vec![round + 1; 4], "round {round}");
        }
    }

    #[test]
    fn rounds_after_the_workers_slept_still_run() {
        let mut pool = Pool::new(1);
        let count = AtomicUsize::new(0);
        for _ in 0..3 {
            std::thread::sleep(SPIN * 3);
            pool.broadcast(&|_| {
                count.fetch_add(1, Ordering::Relaxed);
            });
        }
        assert_eq!(count.load(Ordering::Relaxed), 6);
    }

    /// Run a round on `workers + 1` threads in which thread `failing` panics: the
    /// panic reaches the caller only after the other threads finished (they sleep
    /// first), and the pool runs the next round.
    fn panic_on(failing: usize, workers: usize) {
        let mut pool = Pool::new(workers);
        let finished = AtomicUsize::new(0);
        let caught = panic::catch_unwind(AssertUnwindSafe(|| {
            pool.broadcast(&|i| {
                if i == failing {
                    panic!("thread {i} fails");
                }
                // Longer than printing the panic's message and backtrace.
                std::thread::sleep(Duration::from_millis(300));
                finished.fetch_add(1, Ordering::Relaxed);
            })
        }));
        assert!(caught.is_err(), "the panic of thread {failing} was lost");
        assert_eq!(finished.load(Ordering::Relaxed), workers, "returned early");
        let count = AtomicUsize::new(0);
        pool.broadcast(&|_| {
            count.fetch_add(1, Ordering::Relaxed);
        });
        assert_eq!(count.load(Ordering::Relaxed), workers + 1);
    }

    #[test]
    fn a_panic_on_a_worker_is_raised_after_every_thread_finished() {
        panic_on(1, 2);
    }

    #[test]
    fn a_panic_on_the_caller_waits_for_the_workers() {
        panic_on(0, 1);
    }
}
