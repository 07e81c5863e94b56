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
//! before each lowest layer. But the order needs much less: each slab's pairs are
//! two tasks, its top layer ([`run_top`], which also adds shares to the lowest layer
//! of the next slab) and its other layers from the top down ([`run_rest`]), and the
//! order holds if the top of each slab runs before the rest of that slab and of the
//! next one. The tops of different slabs touch different slots, and so do the rests,
//! so a runner may hand the tasks out in any order that keeps that rule, to any
//! thread, as they come free: every pair is computed once, by one thread, and the
//! thread count and the schedule change who computes a pair, never the order of an
//! addition.
//!
//! The core has only [`Serial`] (it has no threads); the host's multi-threaded
//! runner hands the slab tasks to its threads as they come free.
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

    /// Number of layers.
    pub fn layers(&self) -> usize {
        self.layers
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

    /// All layers in the order [`Serial`] visits them: the top layer of the last
    /// slab, then the slabs from the last down, each from its top down, the top layer
    /// of the slab below just before the lowest layer.
    pub fn order(&self) -> impl Iterator<Item = usize> + '_ {
        let top = move |k: usize| self.layers_of(k).end - 1;
        // A slab of one layer (a grid of one layer) is its own top and lowest layer.
        let lowest = move |k: usize| {
            let layers = self.layers_of(k);
            (layers.len() > 1).then_some(layers.start)
        };
        core::iter::once(top(self.count - 1)).chain((0..self.count).rev().flat_map(move |k| {
            let layers = self.layers_of(k);
            let below = if k > 0 { Some(top(k - 1)) } else { None };
            (layers.start + 1..layers.end - 1)
                .rev()
                .chain(below)
                .chain(lowest(k))
        }))
    }

    /// The layers the top task of slab `k` ([`run_top`]) reaches, as two runs of
    /// consecutive layers: its top layer and the lowest layer of slab `k + 1`
    /// (cyclically) as one run where they follow on, the second run then empty.
    pub fn top_layers(&self, k: usize) -> [Range<usize>; 2] {
        let top = self.layers_of(k).end - 1;
        let next = self.layers_of((k + 1) % self.count).start;
        if next == top + 1 {
            [top..next + 1, next..next]
        } else if next == top {
            // A slab of one layer (a grid of one layer) is its own next slab.
            [top..top + 1, top..top]
        } else {
            [top..top + 1, next..next + 1]
        }
    }

    /// The layers the rest of slab `k` ([`run_rest`]) reaches, as two runs (the
    /// second empty): the layers of the slab.
    pub fn rest_layers(&self, k: usize) -> [Range<usize>; 2] {
        let layers = self.layers_of(k);
        [layers.clone(), layers.end..layers.end]
    }

    /// The slots of the cells of `layers` (consecutive layers) in `pass`.
    pub fn slots_of<P: PairPass>(&self, pass: &P, layers: Range<usize>) -> Range<usize> {
        let first = |x: usize| pass.first_slot(x * self.per_layer);
        first(layers.start)..first(layers.end)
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

/// Visit the pairs of layer `x`, adding their shares to `one` and `two`, which
/// together hold every slot the layer reaches. Where one of them holds them all
/// (the other empty) a share is one lookup, as in the serial visit; otherwise a
/// slot is looked for in `one` first.
fn visit_layer<P: PairPass>(
    pass: &P,
    slabs: &Slabs,
    x: usize,
    one: &mut Part<'_, P::Acc>,
    two: &mut Part<'_, P::Acc>,
) {
    if one.acc.is_empty() || two.acc.is_empty() {
        let (s, all) = if one.acc.is_empty() {
            (two.start, &mut *two.acc)
        } else {
            (one.start, &mut *one.acc)
        };
        pass.visit(slabs.cells_of(x), |a, b, v| {
            P::add_first(&mut all[a - s], v);
            P::add_second(&mut all[b - s], v);
        });
        return;
    }
    let (s1, one) = (one.start, &mut *one.acc);
    let (s2, two) = (two.start, &mut *two.acc);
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

/// The first of the two tasks of slab `k`: the pairs of its top layer, whose
/// shares reach the slots of [`Slabs::top_layers`]: `one` and `two` together hold
/// those slots (one of them all, the other empty, is the fastest). The slots of
/// the lowest layer of slab `k + 1` (cyclically) get these shares first.
///
/// With [`run_rest`], the tasks of all slabs add every share of the pass, each once,
/// in the order of the module documentation, if `run_top(k)` runs before
/// `run_rest(k)` and `run_rest(k + 1)` (cyclically) for every `k`; apart from that,
/// in any order, on any thread. The `run_top` of different slabs reach different
/// layers, and so do the `run_rest`; `run_top(k)` and `run_rest(j)` reach
/// different layers unless `j` is `k` or `k + 1`.
pub fn run_top<P: PairPass>(
    pass: &P,
    slabs: &Slabs,
    k: usize,
    one: &mut Part<'_, P::Acc>,
    two: &mut Part<'_, P::Acc>,
) {
    visit_layer(pass, slabs, slabs.layers_of(k).end - 1, one, two);
}

/// The second task of slab `k` (see [`run_top`]): the pairs of its other layers,
/// from the top down, its lowest layer last, whose shares reach the slots of
/// [`Slabs::rest_layers`] (the slab's): `one` and `two` together hold them.
pub fn run_rest<P: PairPass>(
    pass: &P,
    slabs: &Slabs,
    k: usize,
    one: &mut Part<'_, P::Acc>,
    two: &mut Part<'_, P::Acc>,
) {
    let layers = slabs.layers_of(k);
    // A slab of one layer: its top was all of it.
    for x in (layers.start..layers.end - 1).rev() {
        visit_layer(pass, slabs, x, one, two);
    }
}

/// Computes each pair and adds its shares in turn, on the calling thread.
#[derive(Clone, Copy, Debug, Default)]
pub struct Serial;

impl Runner for Serial {
    #[inline(always)]
    fn run<P: PairPass>(&mut self, pass: &P, acc: &mut [P::Acc]) {
        let slabs = Slabs::of(pass);
        // All slots are at hand: the tasks of every slab in one visit, in an order
        // that keeps their rule.
        let cells = slabs.order().flat_map(|x| slabs.cells_of(x));
        pass.visit(cells, |a, b, v| {
            P::add_first(&mut acc[a], v);
            P::add_second(&mut acc[b], v);
        });
    }
}
