//! How the pair passes of a step are executed, and the order that fixes their bits.
//!
//! A step has two pair passes over the cell list: the density sum and the pair
//! forces. Each is a [`PairPass`]: a computation per pair (the expensive part:
//! kernel, equation-of-state terms, friction, the pair's random numbers) that only
//! reads the state, and the shares of that value its two particles add to their
//! accumulators. Particles are addressed by their slot in the cell order of the
//! pass (the slots of a range of cells are a range of slots), and what fixes the
//! result is the order in which each slot's accumulator receives its shares.
//!
//! That order is set by the cells alone, never by who computes. The cells lie in
//! layers along the first axis, and a pair's second cell is in its first cell's
//! layer or the next one (the half stencil); the layers are cut into [`Slabs`] of
//! at least two layers (one slab below four layers). A layer's pairs are those whose
//! first cell lies in it, visited in the pass's order. Each slot receives
//!
//! - if its layer is the lowest of its slab: the pairs of the layer below (the top
//!   layer of the slab before, cyclically), then those of its own layer;
//! - otherwise: the pairs of its own layer, then those of the layer below.
//!
//! [`Serial`] keeps that order by visiting the top layer of the last slab first
//! (its pairs reach into the lowest layer of the first slab), then the slabs from the
//! last down, each from its top down, with the top layer of the slab below just
//! before each lowest layer. Slabs can run side by side: a group of consecutive slabs
//! touches only its own slots and the lowest layer of the next group, which it fills
//! first (the top layer of its last slab comes first) while the next group fills
//! that layer last (its lowest layer comes last). So [`run_group`] lends the next
//! group's lowest layer while it visits its top layer, hands it on, and takes its
//! own lowest layer back before it visits it: every pair is computed once, by one
//! thread, and the thread count changes who computes a pair, never the order of an
//! addition.
//!
//! The core has only [`Serial`] (it has no threads); the host's multi-threaded
//! runner gives each thread a group of slabs, handing the lowest layers between
//! threads.
//!
//! The step's per-particle loops go through the runner too
//! ([`Runner::for_chunks`]): each item of such a loop is computed from that item
//! alone, so a runner may cut the loop into chunks and run them anywhere, and the
//! first error is that of the first failing item, as in one pass.

use core::ops::Range;

/// One pair pass: pairs grouped by the cell the half stencil starts from.
pub trait PairPass: Sync {
    /// What a pair contributes (a density term, a force).
    type Value: Copy + Send;
    /// What a slot accumulates (a density, a force).
    type Acc: Copy + Send;

    /// Number of cells.
    fn cells(&self) -> usize;

    /// Number of layers (at least 1, dividing [`PairPass::cells`]): layer `x` is the
    /// cells `x m..(x + 1) m` with `m = cells() / layers()`, and the second cell of
    /// a pair lies in its first cell's layer or the next one (after the last layer,
    /// the first).
    fn layers(&self) -> usize;

    /// The first slot of cell `c` (the number of slots, i.e. particles, for
    /// `c = cells()`); increasing in `c`.
    fn first_slot(&self, c: usize) -> usize;

    /// Compute the pairs whose first cell is one of `cells`, cell after cell in the
    /// order given (increasing indices: the pass's order), as `emit(a, b, value)` with
    /// the slots `a`, `b` of the two particles. Pure: reads the state only.
    fn visit<I: Iterator<Item = usize>, F: FnMut(usize, usize, Self::Value)>(
        &self,
        cells: I,
        emit: F,
    );

    /// Add the first particle's share of `v` to its accumulator.
    fn add_first(acc: &mut Self::Acc, v: Self::Value);

    /// Add the second particle's share of `v` to its accumulator.
    fn add_second(acc: &mut Self::Acc, v: Self::Value);
}

/// Executes pair passes: the accumulator of every slot receives the shares of all
/// its pairs, each once, in the order of the module documentation, as [`Serial`]
/// adds them.
pub trait Runner {
    /// Run `pass` into `acc`, one initialised accumulator per slot.
    fn run<P: PairPass>(&mut self, pass: &P, acc: &mut [P::Acc]);

    /// Run a per-particle loop: `f(start, chunk)` on consecutive chunks of `data`
    /// that together are all of it, `start` the index of the chunk's first item; the
    /// error of the first chunk (in index order) that fails, if any. `f` computes
    /// each item from that item alone and stops at its chunk's first error, so the
    /// result is that of one chunk, whatever the cut. By default: one chunk, on the
    /// calling thread.
    fn for_chunks<D: Chunk, E: Send, F: Fn(usize, D) -> Result<(), E> + Sync>(
        &mut self,
        data: D,
        f: F,
    ) -> Result<(), E> {
        f(0, data)
    }
}

/// What [`Runner::for_chunks`] cuts: a slice, shared or mutable, or a tuple of
/// them, each as long as the first.
pub trait Chunk: Sized + Send {
    /// The number of items (of the first member).
    fn items(&self) -> usize;
    /// The first `k` items, and the rest.
    fn cut(self, k: usize) -> (Self, Self);
}

impl<T: Send> Chunk for &mut [T] {
    fn items(&self) -> usize {
        self.len()
    }
    fn cut(self, k: usize) -> (Self, Self) {
        self.split_at_mut(k)
    }
}

impl<T: Sync> Chunk for &[T] {
    fn items(&self) -> usize {
        self.len()
    }
    fn cut(self, k: usize) -> (Self, Self) {
        self.split_at(k)
    }
}

impl<A: Chunk, B: Chunk> Chunk for (A, B) {
    fn items(&self) -> usize {
        self.0.items()
    }
    fn cut(self, k: usize) -> (Self, Self) {
        let (a0, a1) = self.0.cut(k);
        let (b0, b1) = self.1.cut(k);
        ((a0, b0), (a1, b1))
    }
}

/// The slabs of a pass: `layers / 2` runs of two or three consecutive layers (one
/// slab of all layers below four), fixed by the grid.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Slabs {
    layers: usize,
    count: usize,
    per_layer: usize,
}

impl Slabs {
    /// The slabs of `pass`.
    pub fn of<P: PairPass>(pass: &P) -> Self {
        let layers = if pass.layers() > 0 { pass.layers() } else { 1 };
        Slabs {
            layers,
            count: if layers >= 4 { layers / 2 } else { 1 },
            per_layer: pass.cells() / layers,
        }
    }

    /// Number of slabs.
    pub fn count(&self) -> usize {
        self.count
    }

    /// The layers of slab `k`.
    pub fn layers_of(&self, k: usize) -> Range<usize> {
        k * self.layers / self.count..(k + 1) * self.layers / self.count
    }

    /// The cells of layer `x`.
    pub fn cells_of(&self, x: usize) -> Range<usize> {
        x * self.per_layer..(x + 1) * self.per_layer
    }

    /// The first cell of slab `k` (the number of cells for `k = count()`).
    pub fn first_cell(&self, k: usize) -> usize {
        self.layers_of(k).start * self.per_layer
    }

    /// The layers of the slabs `group` in the order [`run_group`] visits them: the
    /// top layer of the last slab, then the slabs from the last down, each from its
    /// top down, the top layer of the slab below just before the lowest layer.
    pub fn order(&self, group: Range<usize>) -> impl Iterator<Item = usize> + '_ {
        let (first, last) = (group.start, group.end - 1);
        let top = move |k: usize| self.layers_of(k).end - 1;
        // A slab of one layer (a grid of one layer) is its own top and lowest layer.
        let lowest = move |k: usize| {
            let layers = self.layers_of(k);
            (layers.len() > 1).then_some(layers.start)
        };
        core::iter::once(top(last)).chain(group.rev().flat_map(move |k| {
            let layers = self.layers_of(k);
            let below = if k > first { Some(top(k - 1)) } else { None };
            (layers.start + 1..layers.end - 1)
                .rev()
                .chain(below)
                .chain(lowest(k))
        }))
    }

    /// The first cell past the lowest layer of slab `k`.
    pub fn past_lowest(&self, k: usize) -> usize {
        (self.layers_of(k).start + 1) * self.per_layer
    }
}

/// The accumulators of a range of slots: `acc[0]` is slot `start`'s.
#[derive(Debug)]
pub struct Part<'a, A> {
    start: usize,
    acc: &'a mut [A],
}

impl<'a, A> Part<'a, A> {
    /// The accumulators `acc` of the slots from `start` on.
    pub fn new(start: usize, acc: &'a mut [A]) -> Self {
        Part { start, acc }
    }
}

/// How a group passes the lowest layer of the next group on, and gets its own.
pub trait Handoff<'a, A> {
    /// Hand on the next group's lowest layer: this group has added its shares.
    fn give(&mut self, part: Part<'a, A>);
    /// The lowest layer of this group, once the group before has added its shares.
    fn take(&mut self) -> Part<'a, A>;
}

/// Run the pairs of the slabs `group` in the order of the module documentation:
/// `own` holds the group's slots but the lowest layer's, `next` the lowest layer of
/// the slab after the group (cyclically). The top layer of the group's last slab
/// first (its shares reach into `next`), then `next` is handed on; then the slabs
/// from the last down, each from its top down, the top layer of the slab below
/// visited just before the lowest layer it fills first; the group's lowest layer
/// (taken from `handoff`) last.
pub fn run_group<'a, P: PairPass, H: Handoff<'a, P::Acc>>(
    pass: &P,
    slabs: &Slabs,
    group: Range<usize>,
    own: Part<'_, P::Acc>,
    next: Part<'a, P::Acc>,
    handoff: &mut H,
) {
    let lowest_layer = slabs.layers_of(group.start).start;
    let order = slabs.order(group);
    // The slots outside `own` that the layer being visited reaches: `next` for the
    // first layer, none in between, the group's lowest layer for the last.
    let mut other = next;
    for (i, x) in order.enumerate() {
        if i == 1 {
            handoff.give(core::mem::replace(&mut other, Part::new(0, &mut [])));
        }
        let lowest = x == lowest_layer && i > 0;
        if lowest {
            other = handoff.take();
        }
        let (mut s1, mut one) = (own.start, &mut *own.acc);
        let (mut s2, mut two) = (other.start, &mut *other.acc);
        if lowest {
            // The first particle of each pair is in the lowest layer: look there first.
            core::mem::swap(&mut s1, &mut s2);
            core::mem::swap(&mut one, &mut two);
        }
        // One unsigned compare per share: below `s1` wraps to a huge index.
        pass.visit(slabs.cells_of(x), |a, b, v| {
            match one.get_mut(a.wrapping_sub(s1)) {
                Some(x) => P::add_first(x, v),
                None => P::add_first(&mut two[a - s2], v),
            }
            match one.get_mut(b.wrapping_sub(s1)) {
                Some(x) => P::add_second(x, v),
                None => P::add_second(&mut two[b - s2], v),
            }
        });
    }
}

/// Computes each pair and adds its shares in turn, on the calling thread.
#[derive(Clone, Copy, Debug, Default)]
pub struct Serial;

impl Runner for Serial {
    #[inline(always)]
    fn run<P: PairPass>(&mut self, pass: &P, acc: &mut [P::Acc]) {
        let slabs = Slabs::of(pass);
        // One group, all of whose slots are at hand: the order of `run_group`, in
        // one visit.
        let cells = slabs
            .order(0..slabs.count())
            .flat_map(|x| slabs.cells_of(x));
        pass.visit(cells, |a, b, v| {
            P::add_first(&mut acc[a], v);
            P::add_second(&mut acc[b], v);
        });
    }
}
