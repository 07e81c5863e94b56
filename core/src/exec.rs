//! How the pair passes of a step are executed, without changing their result.
//!
//! A step has two pair passes over the cell list: the density sum and the pair
//! forces. Each is a [`PairPass`]: a computation per pair (the expensive part:
//! kernel, equation-of-state terms, friction, the pair's random numbers) that only
//! reads the state, and the shares of that value its two particles add to their
//! accumulators. Particles are addressed by their slot in the cell order of the
//! pass (the slots of a range of cells are a range of slots), and what fixes the
//! result is the order in which each slot's accumulator receives its shares: the
//! pass's own order, cells in index order, the half stencil, particles in bin
//! order, exactly as [`Serial`] delivers them. A runner that keeps that order for
//! every slot gives the same bits as [`Serial`], whatever it computes where, so a
//! trajectory does not depend on the thread count.
//!
//! The core has only [`Serial`] (it has no threads); the host's multi-threaded
//! runner gives each thread a range of slots, and each thread visits, in the
//! pass's order, every pair with a slot in its range (the pairs across two ranges
//! are computed by both threads) and adds the shares of its own slots.

use core::ops::Range;

/// One pair pass: pairs grouped by the cell the half stencil starts from.
pub trait PairPass: Sync {
    /// What a pair contributes (a density term, a force).
    type Value: Copy + Send;
    /// What a slot accumulates (a density, a force).
    type Acc: Copy + Send;

    /// Number of cells.
    fn cells(&self) -> usize;

    /// The first slot of cell `c` (the number of slots, i.e. particles, for
    /// `c = cells()`); increasing in `c`.
    fn first_slot(&self, c: usize) -> usize;

    /// Compute the pairs whose first cell is in `cells`, in the pass's order, as
    /// `emit(a, b, value)` with the slots `a`, `b` of the two particles; pairs with
    /// no slot in `touch` may be left out. Pure: reads the state only.
    fn visit<F: FnMut(usize, usize, Self::Value)>(
        &self,
        cells: Range<usize>,
        touch: Range<usize>,
        emit: F,
    );

    /// A range of cells in `cells` whose pairs (as first cell) have both slots in
    /// the slots of `cells`; an empty range is always correct.
    fn interior(&self, cells: Range<usize>) -> Range<usize> {
        cells.start..cells.start
    }

    /// Add the first particle's share of `v` to its accumulator.
    fn add_first(acc: &mut Self::Acc, v: Self::Value);

    /// Add the second particle's share of `v` to its accumulator.
    fn add_second(acc: &mut Self::Acc, v: Self::Value);
}

/// Executes pair passes: the accumulator of every slot receives the shares of all
/// its pairs, each once, in the order of `pass.visit(0..pass.cells(), ..)`.
pub trait Runner {
    /// Run `pass` into `acc`, one initialised accumulator per slot.
    fn run<P: PairPass>(&mut self, pass: &P, acc: &mut [P::Acc]);
}

/// Computes each pair and adds its shares in turn, on the calling thread.
#[derive(Clone, Copy, Debug, Default)]
pub struct Serial;

impl Runner for Serial {
    #[inline(always)]
    fn run<P: PairPass>(&mut self, pass: &P, acc: &mut [P::Acc]) {
        pass.visit(0..pass.cells(), 0..acc.len(), |a, b, v| {
            P::add_first(&mut acc[a], v);
            P::add_second(&mut acc[b], v);
        });
    }
}

/// Run `pass` for the slots `slots` only, into `acc` (one accumulator per slot of
/// `slots`, `acc[0]` for `slots.start`): every pair with a slot in the range is
/// computed and that slot's share added, in the pass's order, so each of these
/// accumulators ends exactly as under [`Serial`]. Disjoint ranges can run on
/// different threads.
///
/// The cells are visited in three consecutive runs, which keeps the pass's order:
/// the cells before the pass's [`PairPass::interior`] of the cells lying in `slots`,
/// that interior, whose every share is the range's own and is added untested, and
/// the cells after it.
#[inline(always)]
pub fn run_slots<P: PairPass>(pass: &P, slots: Range<usize>, acc: &mut [P::Acc]) {
    let nc = pass.cells();
    let own = first_cell_from(pass, slots.start)..first_cell_past(pass, slots.end);
    let inner = pass.interior(own);
    if inner.is_empty() {
        return run_tested(pass, 0..nc, slots, acc);
    }
    run_tested(pass, 0..inner.start, slots.clone(), acc);
    let s0 = slots.start;
    pass.visit(inner.clone(), slots.clone(), |a, b, v| {
        P::add_first(&mut acc[a - s0], v);
        P::add_second(&mut acc[b - s0], v);
    });
    run_tested(pass, inner.end..nc, slots, acc);
}

/// [`run_slots`] over the cells `cells`, testing which shares are the range's own.
#[inline(never)]
fn run_tested<P: PairPass>(pass: &P, cells: Range<usize>, slots: Range<usize>, acc: &mut [P::Acc]) {
    let s0 = slots.start;
    pass.visit(cells, slots, |a, b, v| {
        // One unsigned compare per side: below s0 wraps to a huge index.
        if let Some(x) = acc.get_mut(a.wrapping_sub(s0)) {
            P::add_first(x, v);
        }
        if let Some(x) = acc.get_mut(b.wrapping_sub(s0)) {
            P::add_second(x, v);
        }
    });
}

/// The first cell whose first slot is at least `slot` (cells are in slot order;
/// `pass.cells()` if none).
pub fn first_cell_from<P: PairPass>(pass: &P, slot: usize) -> usize {
    first_cell_where(pass, |c| pass.first_slot(c) >= slot)
}

/// The first cell whose slots do not all lie below `end` (`pass.cells()` if none).
fn first_cell_past<P: PairPass>(pass: &P, end: usize) -> usize {
    first_cell_where(pass, |c| pass.first_slot(c + 1) > end)
}

/// The first cell for which `past` holds (`pass.cells()` if none), by bisection:
/// `past` is false and then true along the cells, as slots grow with them.
fn first_cell_where<P: PairPass>(pass: &P, past: impl Fn(usize) -> bool) -> usize {
    let (mut lo, mut hi) = (0, pass.cells());
    while lo < hi {
        let mid = lo + (hi - lo) / 2;
        if past(mid) {
            hi = mid;
        } else {
            lo = mid + 1;
        }
    }
    lo
}
