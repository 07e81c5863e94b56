//! A multi-threaded runner of the core's pair passes that leaves the trajectory
//! unchanged: bit-identical to the serial step for any number of threads.
//!
//! The core splits each step's two pair passes (density, forces) into the work per
//! pair, which only reads the state, and the application of each pair's value to
//! its two particles, whose order fixes the floating-point sums ([`sdpd::exec`]).
//! [`Threads`] cuts the cell grid into a fixed sequence of chunks (consecutive cell
//! ranges), lets `threads - 1` worker threads and the calling thread compute the
//! pairs of the chunks into buffers, and applies the buffers on the calling thread
//! strictly in chunk order, so every sum
//! is formed in the serial order. The thread count changes who computes a pair,
//! never the order of any addition. At most `4 x threads` chunk buffers are in
//! flight, so the extra memory does not grow with the particle count.

use sdpd::exec::{PairPass, Runner, Serial};
use std::collections::BTreeMap;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Condvar, Mutex, mpsc};

/// Chunks per worker thread and pass: enough to balance the load.
const CHUNKS_PER_THREAD: usize = 16;
/// Chunk buffers in flight per worker thread.
const WINDOW_PER_THREAD: usize = 4;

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

type Buffer<V> = Vec<(u32, u32, V)>;

impl Runner for Threads {
    fn run<P: PairPass, A: FnMut(u32, u32, P::Value)>(&mut self, pass: &P, mut apply: A) {
        let cells = pass.cells();
        let t = self.threads;
        if t <= 1 || cells < 2 {
            return Serial.run(pass, apply);
        }
        let chunks = (t * CHUNKS_PER_THREAD).min(cells);
        // Chunk k covers cells [bound(k), bound(k + 1)).
        let bound = |k: usize| k * cells / chunks;
        let window = t * WINDOW_PER_THREAD;
        let next_ticket = AtomicUsize::new(0);
        // The number of chunks applied so far, for the in-flight window.
        let applied = Mutex::new(0usize);
        let moved = Condvar::new();
        let spare: Mutex<Vec<Buffer<P::Value>>> = Mutex::new(Vec::new());
        let (tx, rx) = mpsc::channel::<(usize, Buffer<P::Value>)>();
        let compute = |k: usize| {
            let mut buf = spare.lock().expect("lock").pop().unwrap_or_default();
            buf.clear();
            pass.visit(bound(k)..bound(k + 1), |i, j, v| buf.push((i, j, v)));
            buf
        };
        std::thread::scope(|s| {
            // The calling thread is one of the `t`: it applies, and computes chunks
            // itself whenever the next one to apply is not ready.
            for _ in 1..t {
                let tx = tx.clone();
                let (next_ticket, applied, moved) = (&next_ticket, &applied, &moved);
                let compute = &compute;
                s.spawn(move || {
                    loop {
                        let k = next_ticket.fetch_add(1, Ordering::Relaxed);
                        if k >= chunks {
                            break;
                        }
                        {
                            let mut done = applied.lock().expect("lock");
                            while k >= *done + window {
                                done = moved.wait(done).expect("lock");
                            }
                        }
                        if tx.send((k, compute(k))).is_err() {
                            break;
                        }
                    }
                });
            }
            drop(tx);
            let mut pending: BTreeMap<usize, Buffer<P::Value>> = BTreeMap::new();
            let mut next = 0usize;
            while next < chunks {
                let Some(buf) = pending.remove(&next) else {
                    match rx.try_recv() {
                        Ok((k, b)) => {
                            pending.insert(k, b);
                        }
                        Err(_) => {
                            let k = next_ticket.fetch_add(1, Ordering::Relaxed);
                            if k < chunks {
                                pending.insert(k, compute(k));
                            } else {
                                // Every chunk is taken and the next is still being
                                // computed: wait for it. An error means every worker
                                // ended early: one panicked, which the scope re-raises.
                                match rx.recv() {
                                    Ok((k, b)) => {
                                        pending.insert(k, b);
                                    }
                                    Err(_) => break,
                                }
                            }
                        }
                    }
                    continue;
                };
                for &(i, j, v) in &buf {
                    apply(i, j, v);
                }
                spare.lock().expect("lock").push(buf);
                next += 1;
                *applied.lock().expect("lock") = next;
                moved.notify_all();
            }
        });
    }
}
