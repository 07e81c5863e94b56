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

use sdpd::exec::{Handoff, PairPass, Part, Runner, Serial, Slabs, run_group};
use std::sync::mpsc::{Receiver, SyncSender, sync_channel};

/// Below this many particles per thread a pass runs serially: the threads would
/// cost more than they save.
const MIN_SLOTS_PER_THREAD: usize = 256;

/// Runs pair passes on `threads` threads: the calling thread and `threads - 1`
/// workers (1: all on the calling thread, as the serial step). A pass uses at most
/// one thread per slab.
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
        let slabs = &slabs;
        std::thread::scope(|s| {
            let mut jobs = jobs.into_iter();
            let (group, own, next, mut relay) = jobs.next().expect("t >= 2 groups");
            for (group, own, next, mut relay) in jobs {
                s.spawn(move || run_group(pass, slabs, group, own, next, &mut relay));
            }
            run_group(pass, slabs, group, own, next, &mut relay);
        });
    }
}
