//! A multi-threaded runner of the core's pair passes that leaves the trajectory
//! unchanged: bit-identical to the serial step for any number of threads.
//!
//! The core splits each step's two pair passes (density, forces) into the work per
//! pair, which only reads the state, and the application of each pair's value to
//! its two particles, whose order fixes the floating-point sums ([`sdpd::exec`]).
//! [`Threads`] cuts the cell grid into a fixed sequence of chunks (consecutive cell
//! ranges), lets worker threads compute the pairs of the chunks into buffers, and
//! applies the buffers on the calling thread strictly in chunk order, so every sum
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

/// Runs pair passes on `threads` worker threads (1: on the calling thread).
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
        std::thread::scope(|s| {
            for _ in 0..t {
                let tx = tx.clone();
                let (next_ticket, applied, moved, spare) = (&next_ticket, &applied, &moved, &spare);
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
                        let mut buf = spare.lock().expect("lock").pop().unwrap_or_default();
                        buf.clear();
                        pass.visit(bound(k)..bound(k + 1), |i, j, v| buf.push((i, j, v)));
                        if tx.send((k, buf)).is_err() {
                            break;
                        }
                    }
                });
            }
            drop(tx);
            let mut pending: BTreeMap<usize, Buffer<P::Value>> = BTreeMap::new();
            let mut next = 0usize;
            while next < chunks {
                let buf = match pending.remove(&next) {
                    Some(b) => b,
                    None => match rx.recv() {
                        Ok((k, b)) if k == next => b,
                        Ok((k, b)) => {
                            pending.insert(k, b);
                            continue;
                        }
                        // Every worker ended early: a worker panicked, which the
                        // scope re-raises.
                        Err(_) => break,
                    },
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
