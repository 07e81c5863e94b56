//! Fixed-capacity storage: either owned const-generic arrays ([`Owned`], usable in
//! a `static`) or slices the caller hands in ([`Slices`], sized from the scene).
//!
//! The engine works on [`Slices`] only, so its code is not monomorphised per
//! capacity. Per particle it holds id, kind, two positions, two velocities and two
//! forces (the current state and the one being computed: positions and velocities
//! are swapped when a step succeeds, the new forces, computed in cell order, are
//! copied in then; so a failed step leaves the last good state), number density, `1/d`,
//! `p/d^2`, its `f32` position in cell order, a slot of the cell order and its own
//! slot there: 193 bytes in f64, 109 in f32.

use crate::fene::Bond;
use crate::pairs::{Binning, State, Work};
use crate::{Real, Vec3};

/// A chain: `len` beads with consecutive ids starting at `first`, bonded in order.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Chain {
    /// Id of the first bead (after building: its storage index).
    pub first: u32,
    /// Number of beads.
    pub len: u32,
}

/// Capacities of a simulation.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Sizes {
    /// Particles.
    pub particles: usize,
    /// Cells of the grid (see [`crate::Params::cells`]).
    pub cells: usize,
    /// Bonds.
    pub bonds: usize,
    /// Chains.
    pub chains: usize,
}

impl Sizes {
    /// Bytes of storage these capacities need.
    pub const fn bytes(&self) -> usize {
        self.particles * BYTES_PER_PARTICLE
            + self.cells * 4
            + self.bonds * core::mem::size_of::<Bond>()
            + self.chains * core::mem::size_of::<Chain>()
    }
}

/// The most particles a simulation holds: particle indices and slots are `u32`.
pub const MAX_PARTICLES: usize = u32::MAX as usize;

/// Storage bytes per particle.
pub const BYTES_PER_PARTICLE: usize = 4
    + 1
    + 6 * core::mem::size_of::<Vec3>()
    + 3 * core::mem::size_of::<Real>()
    + 3 * core::mem::size_of::<f32>()
    + 2 * 4;

/// Storage the caller hands in. Every per-particle slice has the same length, the
/// particle capacity.
#[derive(Debug)]
#[allow(missing_docs)]
pub struct Slices<'a> {
    pub id: &'a mut [u32],
    pub kind: &'a mut [u8],
    pub pos: &'a mut [Vec3],
    pub pos_next: &'a mut [Vec3],
    pub vel: &'a mut [Vec3],
    pub vel_next: &'a mut [Vec3],
    pub force: &'a mut [Vec3],
    pub force_next: &'a mut [Vec3],
    pub dens: &'a mut [Real],
    pub inv_d: &'a mut [Real],
    pub pterm: &'a mut [Real],
    /// The cell-ordered `f32` coordinates of the last binning ([`crate::cells::Near`]).
    pub near_x: &'a mut [f32],
    pub near_y: &'a mut [f32],
    pub near_z: &'a mut [f32],
    /// The particle in each slot of the cell order of the last binning.
    pub order: &'a mut [u32],
    /// The slot of each particle in that order (`order[slot[i]] == i`).
    pub slot: &'a mut [u32],
    /// One entry per cell.
    pub cell_start: &'a mut [u32],
    pub bonds: &'a mut [Bond],
    pub chains: &'a mut [Chain],
}

/// Which state a force evaluation reads. Its forces go to `force_next`, in the
/// slots of its binning ([`crate::pairs::forces`]).
#[derive(Clone, Copy, PartialEq, Eq)]
pub(crate) enum Eval {
    /// The current state.
    Current,
    /// The candidate state (`pos_next`, `vel_next`).
    Next,
}

impl Slices<'_> {
    /// Split into the read-only state and the work arrays of one force evaluation
    /// over the first `n` particles and `nb` bonds.
    pub(crate) fn split(&mut self, n: usize, nb: usize, which: Eval) -> (State<'_>, Work<'_>) {
        let (pos, vel) = match which {
            Eval::Next => (&self.pos_next[..n], &self.vel_next[..n]),
            Eval::Current => (&self.pos[..n], &self.vel[..n]),
        };
        let st = State {
            id: &self.id[..n],
            kind: &self.kind[..n],
            pos,
            vel,
            bonds: &self.bonds[..nb],
        };
        let w = Work {
            force: self.force_next,
            dens: self.dens,
            inv_d: self.inv_d,
            pterm: self.pterm,
            bin: Binning {
                near_x: self.near_x,
                near_y: self.near_y,
                near_z: self.near_z,
                order: self.order,
                slot: self.slot,
                cell_start: self.cell_start,
            },
        };
        (st, w)
    }

    /// The capacities these slices provide.
    pub fn sizes(&self) -> Sizes {
        Sizes {
            particles: self.id.len(),
            cells: self.cell_start.len(),
            bonds: self.bonds.len(),
            chains: self.chains.len(),
        }
    }

    /// The first per-particle slice whose length differs from `id`'s, if any.
    pub(crate) fn mismatch(&self) -> Option<(&'static str, usize)> {
        let n = self.id.len();
        let lens = [
            ("kind", self.kind.len()),
            ("pos", self.pos.len()),
            ("pos_next", self.pos_next.len()),
            ("vel", self.vel.len()),
            ("vel_next", self.vel_next.len()),
            ("force", self.force.len()),
            ("force_next", self.force_next.len()),
            ("dens", self.dens.len()),
            ("inv_d", self.inv_d.len()),
            ("pterm", self.pterm.len()),
            ("near_x", self.near_x.len()),
            ("near_y", self.near_y.len()),
            ("near_z", self.near_z.len()),
            ("order", self.order.len()),
            ("slot", self.slot.len()),
        ];
        lens.into_iter().find(|&(_, l)| l != n)
    }
}

const ZERO: Vec3 = Vec3::new(0.0, 0.0, 0.0);

/// Owned storage for `N` particles, `C` cells, `B` bonds and `K` chains. `new` is a
/// `const fn`, so it can initialise a `static` (nothing large on the stack).
#[derive(Debug)]
pub struct Owned<const N: usize, const C: usize, const B: usize, const K: usize> {
    id: [u32; N],
    kind: [u8; N],
    pos: [[Vec3; N]; 2],
    vel: [[Vec3; N]; 2],
    force: [[Vec3; N]; 2],
    dens: [Real; N],
    inv_d: [Real; N],
    pterm: [Real; N],
    near: [[f32; N]; 3],
    order: [u32; N],
    slot: [u32; N],
    cell_start: [u32; C],
    bonds: [Bond; B],
    chains: [Chain; K],
}

impl<const N: usize, const C: usize, const B: usize, const K: usize> Default for Owned<N, C, B, K> {
    fn default() -> Self {
        Self::new()
    }
}

impl<const N: usize, const C: usize, const B: usize, const K: usize> Owned<N, C, B, K> {
    /// Zeroed storage.
    pub const fn new() -> Self {
        Owned {
            id: [0; N],
            kind: [0; N],
            pos: [[ZERO; N]; 2],
            vel: [[ZERO; N]; 2],
            force: [[ZERO; N]; 2],
            dens: [0.0; N],
            inv_d: [0.0; N],
            pterm: [0.0; N],
            near: [[0.0; N]; 3],
            order: [0; N],
            slot: [0; N],
            cell_start: [0; C],
            bonds: [Bond { a: 0, b: 0 }; B],
            chains: [Chain { first: 0, len: 0 }; K],
        }
    }

    /// Borrow as slices for [`crate::Builder::new`].
    pub fn slices(&mut self) -> Slices<'_> {
        let [pos, pos_next] = &mut self.pos;
        let [vel, vel_next] = &mut self.vel;
        let [force, force_next] = &mut self.force;
        let [near_x, near_y, near_z] = &mut self.near;
        Slices {
            id: &mut self.id,
            kind: &mut self.kind,
            pos,
            pos_next,
            vel,
            vel_next,
            force,
            force_next,
            dens: &mut self.dens,
            inv_d: &mut self.inv_d,
            pterm: &mut self.pterm,
            near_x,
            near_y,
            near_z,
            order: &mut self.order,
            slot: &mut self.slot,
            cell_start: &mut self.cell_start,
            bonds: &mut self.bonds,
            chains: &mut self.chains,
        }
    }
}
