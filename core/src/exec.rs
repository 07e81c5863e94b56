//! How the pair passes of a step are executed, without changing their result.
//!
//! A step has two pair passes over the cell list: the density sum and the pair
//! forces. Each is a [`PairPass`]: a computation per pair (the expensive part:
//! kernel, equation-of-state terms, friction, the pair's random numbers) that only
//! reads the state, and an `apply` that adds the pair's value to its two particles.
//! The pairs of any range of cells can be computed anywhere, in any order, on any
//! thread; what fixes the result is the order in which the values are applied, and
//! a [`Runner`] must apply them in the pass's own order: cells in index order, the
//! half stencil, particles in bin order, exactly as [`Serial`] does. A runner that
//! keeps that contract gives the same bits as [`Serial`], whatever it computes
//! where, so a trajectory does not depend on the thread count.
//!
//! The core has only [`Serial`] (it has no threads); the host's multi-threaded
//! runner computes ranges of cells on worker threads into buffers and applies
//! the buffers in cell order.

use core::ops::Range;

/// One pair pass: pairs grouped by the cell the half stencil starts from.
pub trait PairPass: Sync {
    /// What a pair contributes (a density term, a force).
    type Value: Copy + Send;

    /// Number of cells.
    fn cells(&self) -> usize;

    /// Compute the pairs whose first cell is in `cells`, in the pass's order, as
    /// `emit(i, j, value)`. Pure: reads the state only.
    fn visit<F: FnMut(u32, u32, Self::Value)>(&self, cells: Range<usize>, emit: F);
}

/// Executes pair passes: every pair's value reaches `apply` exactly once, in the
/// order of `pass.visit(0..pass.cells(), ..)`.
pub trait Runner {
    /// Run `pass`, handing every pair's value to `apply` in the pass's order.
    fn run<P: PairPass, A: FnMut(u32, u32, P::Value)>(&mut self, pass: &P, apply: A);
}

/// Computes and applies each pair in turn on the calling thread.
#[derive(Clone, Copy, Debug, Default)]
pub struct Serial;

impl Runner for Serial {
    #[inline(always)]
    fn run<P: PairPass, A: FnMut(u32, u32, P::Value)>(&mut self, pass: &P, apply: A) {
        pass.visit(0..pass.cells(), apply);
    }
}
