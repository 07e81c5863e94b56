//! Fixed-capacity storage: one type, [`StoreInner`], over two backings, as
//! heapless 0.9 splits its `VecInner` storage.
//!
//! - [`Store`] (backing [`OwnedStorage`]): const-generic arrays, for embedded and
//!   wasm builds. [`Store::new`] is a `const fn`, so a store can initialise a
//!   `static` (nothing large on the stack).
//! - `HeapStore` (backing `HeapStorage`, with the `alloc` feature): boxed slices
//!   sized at run time from the scene (`HeapStore::new`).
//!
//! A store holds what a checkpoint saves, the [`State`] (step, ids, kinds,
//! positions, velocities, forces, bonds, chains), apart from what the step
//! recomputes, the [`Scratch`] (the candidate state, densities, `1/d`, `p/d^2`, the
//! binning), and the parameters and clock of the simulation built in it. The engine
//! never sees the backing: [`StoreInner::view`] hands it slices ([`View`]), so its
//! code is not monomorphised per capacity, and [`StoreInner::sim`] finds the
//! simulation built in a store again (one `static` can hold both).
//!
//! Per particle a store holds id, kind, position, velocity and force, the candidate
//! position, velocity and forces of the step being computed (moved in when a step
//! succeeds, so a failed step leaves the last good state), number density, `1/d`,
//! `p/d^2`, its `f32` position in cell order, a slot of the cell order and its own
//! slot there: 193 bytes in f64, 109 in f32 ([`BYTES_PER_PARTICLE`]).

use crate::cells::CellGrid;
use crate::fene::Bond;
use crate::pairs::{Binning, Input, Work};
use crate::params::Params;
use crate::{Real, Vec3};
use core::fmt::Debug;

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
    /// Bytes of the storage arrays these capacities need (a store adds a header of
    /// fixed size: parameters, counts and clock).
    ///
    /// ```
    /// use sdpd::{Sizes, storage::BYTES_PER_PARTICLE};
    /// let s = Sizes { particles: 10, cells: 2, bonds: 1, chains: 1 };
    /// assert_eq!(s.bytes(), 10 * BYTES_PER_PARTICLE + 2 * 4 + 8 + 8);
    /// ```
    pub const fn bytes(&self) -> usize {
        self.particles * BYTES_PER_PARTICLE
            + self.cells * 4
            + self.bonds * core::mem::size_of::<Bond>()
            + self.chains * core::mem::size_of::<Chain>()
    }
}

/// The most particles a simulation holds: particle indices and slots are `u32`.
pub const MAX_PARTICLES: usize = u32::MAX as usize;

/// Storage bytes per particle: 193 in f64, 109 in f32.
///
/// ```
/// let f64_build = core::mem::size_of::<sdpd::Real>() == 8;
/// assert_eq!(sdpd::storage::BYTES_PER_PARTICLE, if f64_build { 193 } else { 109 });
/// ```
pub const BYTES_PER_PARTICLE: usize = 4
    + 1
    + 6 * core::mem::size_of::<Vec3>()
    + 3 * core::mem::size_of::<Real>()
    + 3 * core::mem::size_of::<f32>()
    + 2 * 4;

mod sealed {
    pub trait Sealed {}
}

/// A backing of [`StoreInner`]: the array types of its per-particle, per-cell,
/// per-bond and per-chain data ([`OwnedStorage`], or `HeapStorage` with `alloc`).
pub trait Storage: sealed::Sealed + Debug {
    /// One value per particle.
    type Particles<T: Copy + Debug>: AsRef<[T]> + AsMut<[T]> + Debug;
    /// One first slot per cell.
    type Cells: AsRef<[u32]> + AsMut<[u32]> + Debug;
    /// The bonds.
    type Bonds: AsRef<[Bond]> + AsMut<[Bond]> + Debug;
    /// The chains.
    type Chains: AsRef<[Chain]> + AsMut<[Chain]> + Debug;
}

/// The backing of [`Store`]: arrays of `N` particles, `C` cells, `B` bonds and `K`
/// chains.
#[derive(Debug)]
pub enum OwnedStorage<const N: usize, const C: usize, const B: usize, const K: usize> {}

impl<const N: usize, const C: usize, const B: usize, const K: usize> sealed::Sealed
    for OwnedStorage<N, C, B, K>
{
}

impl<const N: usize, const C: usize, const B: usize, const K: usize> Storage
    for OwnedStorage<N, C, B, K>
{
    type Particles<T: Copy + Debug> = [T; N];
    type Cells = [u32; C];
    type Bonds = [Bond; B];
    type Chains = [Chain; K];
}

/// The backing of [`HeapStore`]: boxed slices sized at run time.
#[cfg(feature = "alloc")]
#[derive(Debug)]
pub enum HeapStorage {}

#[cfg(feature = "alloc")]
impl sealed::Sealed for HeapStorage {}

#[cfg(feature = "alloc")]
impl Storage for HeapStorage {
    type Particles<T: Copy + Debug> = alloc::boxed::Box<[T]>;
    type Cells = alloc::boxed::Box<[u32]>;
    type Bonds = alloc::boxed::Box<[Bond]>;
    type Chains = alloc::boxed::Box<[Chain]>;
}

/// The step and the numbers of particles, bonds and chains in use.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(crate) struct Counts {
    pub step: u64,
    pub n: usize,
    pub nb: usize,
    pub nc: usize,
}

/// What a checkpoint saves: the step counter and, per particle in increasing id
/// order, id, kind, position, velocity and total force, then the bonds and chains
/// (as storage indices). The forces are state, not scratch: the step's
/// velocity-dependent forces are not recomputable from positions and velocities.
#[derive(Debug)]
pub struct State<S: Storage> {
    counts: Counts,
    id: S::Particles<u32>,
    kind: S::Particles<u8>,
    pos: S::Particles<Vec3>,
    vel: S::Particles<Vec3>,
    force: S::Particles<Vec3>,
    bonds: S::Bonds,
    chains: S::Chains,
}

/// What a step recomputes: the candidate positions and velocities, the new forces
/// (in slot order), densities, `1/d`, `p/d^2`, the `f32` coordinates in cell order,
/// the cell order, each particle's slot in it and each cell's first slot.
#[derive(Debug)]
pub struct Scratch<S: Storage> {
    pos_next: S::Particles<Vec3>,
    vel_next: S::Particles<Vec3>,
    force_next: S::Particles<Vec3>,
    dens: S::Particles<Real>,
    inv_d: S::Particles<Real>,
    pterm: S::Particles<Real>,
    near: [S::Particles<f32>; 3],
    order: S::Particles<u32>,
    slot: S::Particles<u32>,
    cell_start: S::Cells,
}

/// The parameters, cell grid and clock of the simulation built in a store.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Run {
    pub params: Params,
    pub grid: CellGrid,
    /// The step and time of the last change of `dt`, if `dt` changed since the
    /// simulation was built (time is then `t0 + (step - s0) dt`, else `step dt`).
    pub since: Option<(u64, Real)>,
    /// Fluid particles reflected at a wall since the simulation was built
    /// ([`crate::Sim::wall_reflections`]).
    pub reflections: u64,
}

/// Storage for one simulation over the backing `S`: the [`State`], the
/// [`Scratch`], and the parameters and clock of the simulation built in it.
#[derive(Debug)]
pub struct StoreInner<S: Storage> {
    /// The simulation built in the store, if any: a vector of at most one rather
    /// than an `Option`, so that a new store is zero bytes and uninitialised ones
    /// only (an owned store in a `static` then lands in `.bss`, not in the image).
    run: heapless::Vec<Run, 1>,
    state: State<S>,
    scratch: Scratch<S>,
}

/// Owned storage for `N` particles, `C` cells, `B` bonds and `K` chains.
pub type Store<const N: usize, const C: usize, const B: usize, const K: usize> =
    StoreInner<OwnedStorage<N, C, B, K>>;

/// Heap storage sized at run time.
#[cfg(feature = "alloc")]
pub type HeapStore = StoreInner<HeapStorage>;

const ZERO: Vec3 = Vec3::new(0.0, 0.0, 0.0);

impl<const N: usize, const C: usize, const B: usize, const K: usize> Default for Store<N, C, B, K> {
    fn default() -> Self {
        Self::new()
    }
}

impl<const N: usize, const C: usize, const B: usize, const K: usize> Store<N, C, B, K> {
    /// Zeroed storage. A `const fn`: build large stores in a `static`, never on the
    /// stack.
    ///
    /// ```
    /// use std::sync::Mutex;
    /// static STORE: Mutex<sdpd::Store<64, 8, 4, 1>> = Mutex::new(sdpd::Store::new());
    /// let store = STORE.lock().unwrap();
    /// assert_eq!(store.sizes().particles, 64);
    /// assert!(store.sizes().bytes() <= core::mem::size_of::<sdpd::Store<64, 8, 4, 1>>());
    /// ```
    pub const fn new() -> Self {
        StoreInner {
            run: heapless::Vec::new(),
            state: State {
                counts: Counts {
                    step: 0,
                    n: 0,
                    nb: 0,
                    nc: 0,
                },
                id: [0; N],
                kind: [0; N],
                pos: [ZERO; N],
                vel: [ZERO; N],
                force: [ZERO; N],
                bonds: [Bond { a: 0, b: 0 }; B],
                chains: [Chain { first: 0, len: 0 }; K],
            },
            scratch: Scratch {
                pos_next: [ZERO; N],
                vel_next: [ZERO; N],
                force_next: [ZERO; N],
                dens: [0.0; N],
                inv_d: [0.0; N],
                pterm: [0.0; N],
                near: [[0.0; N]; 3],
                order: [0; N],
                slot: [0; N],
                cell_start: [0; C],
            },
        }
    }
}

#[cfg(feature = "alloc")]
impl HeapStore {
    /// Zeroed storage with the capacities `s`.
    ///
    /// ```
    /// # #[cfg(feature = "alloc")] {
    /// let s = sdpd::Sizes { particles: 100, cells: 27, bonds: 4, chains: 1 };
    /// assert_eq!(sdpd::HeapStore::new(s).sizes(), s);
    /// # }
    /// ```
    pub fn new(s: Sizes) -> Self {
        use alloc::boxed::Box;
        use alloc::vec;
        fn each<T: Copy>(n: usize, v: T) -> Box<[T]> {
            vec![v; n].into_boxed_slice()
        }
        let n = s.particles;
        StoreInner {
            run: heapless::Vec::new(),
            state: State {
                counts: Counts::default(),
                id: each(n, 0),
                kind: each(n, 0),
                pos: each(n, ZERO),
                vel: each(n, ZERO),
                force: each(n, ZERO),
                bonds: each(s.bonds, Bond::default()),
                chains: each(s.chains, Chain::default()),
            },
            scratch: Scratch {
                pos_next: each(n, ZERO),
                vel_next: each(n, ZERO),
                force_next: each(n, ZERO),
                dens: each(n, 0.0),
                inv_d: each(n, 0.0),
                pterm: each(n, 0.0),
                near: [each(n, 0.0), each(n, 0.0), each(n, 0.0)],
                order: each(n, 0),
                slot: each(n, 0),
                cell_start: each(s.cells, 0),
            },
        }
    }
}

impl<S: Storage> StoreInner<S> {
    /// The capacities of this store.
    pub fn sizes(&self) -> Sizes {
        Sizes {
            particles: self.state.id.as_ref().len(),
            cells: self.scratch.cell_start.as_ref().len(),
            bonds: self.state.bonds.as_ref().len(),
            chains: self.state.chains.as_ref().len(),
        }
    }

    /// The saved part of the store: the state of the last simulation built in it.
    pub fn state(&self) -> &State<S> {
        &self.state
    }

    /// Borrow as slices, for [`crate::Builder::new`] (which forgets the simulation
    /// built in the store before).
    pub fn view(&mut self) -> View<'_> {
        let st = &mut self.state;
        let sc = &mut self.scratch;
        let [near_x, near_y, near_z] = &mut sc.near;
        View {
            run: &mut self.run,
            st: StateView {
                counts: &mut st.counts,
                id: st.id.as_mut(),
                kind: st.kind.as_mut(),
                pos: st.pos.as_mut(),
                vel: st.vel.as_mut(),
                force: st.force.as_mut(),
                bonds: st.bonds.as_mut(),
                chains: st.chains.as_mut(),
            },
            sc: ScratchView {
                pos_next: sc.pos_next.as_mut(),
                vel_next: sc.vel_next.as_mut(),
                force_next: sc.force_next.as_mut(),
                dens: sc.dens.as_mut(),
                inv_d: sc.inv_d.as_mut(),
                pterm: sc.pterm.as_mut(),
                near_x: near_x.as_mut(),
                near_y: near_y.as_mut(),
                near_z: near_z.as_mut(),
                order: sc.order.as_mut(),
                slot: sc.slot.as_mut(),
                cell_start: sc.cell_start.as_mut(),
            },
        }
    }
}

impl<S: Storage> State<S> {
    /// The step counter.
    pub fn step(&self) -> u64 {
        self.counts.step
    }

    /// Particle ids, increasing.
    pub fn ids(&self) -> &[u32] {
        &self.id.as_ref()[..self.counts.n]
    }

    /// Particle kinds.
    pub fn kinds(&self) -> &[u8] {
        &self.kind.as_ref()[..self.counts.n]
    }

    /// Positions.
    pub fn positions(&self) -> &[Vec3] {
        &self.pos.as_ref()[..self.counts.n]
    }

    /// Velocities.
    pub fn velocities(&self) -> &[Vec3] {
        &self.vel.as_ref()[..self.counts.n]
    }

    /// Total forces.
    pub fn forces(&self) -> &[Vec3] {
        &self.force.as_ref()[..self.counts.n]
    }

    /// Bonds, as storage indices.
    pub fn bonds(&self) -> &[Bond] {
        &self.bonds.as_ref()[..self.counts.nb]
    }

    /// Chains, as storage index of the first bead and length.
    pub fn chains(&self) -> &[Chain] {
        &self.chains.as_ref()[..self.counts.nc]
    }
}

/// A store borrowed as slices, whatever its backing: what [`crate::Builder::new`]
/// builds a simulation in.
#[derive(Debug)]
pub struct View<'a> {
    pub(crate) run: &'a mut heapless::Vec<Run, 1>,
    pub(crate) st: StateView<'a>,
    pub(crate) sc: ScratchView<'a>,
}

impl View<'_> {
    /// The capacities of the store.
    pub fn sizes(&self) -> Sizes {
        Sizes {
            particles: self.st.id.len(),
            cells: self.sc.cell_start.len(),
            bonds: self.st.bonds.len(),
            chains: self.st.chains.len(),
        }
    }
}

/// The [`State`] as slices (each per-particle slice as long as the capacity).
#[derive(Debug)]
pub(crate) struct StateView<'a> {
    pub counts: &'a mut Counts,
    pub id: &'a mut [u32],
    pub kind: &'a mut [u8],
    pub pos: &'a mut [Vec3],
    pub vel: &'a mut [Vec3],
    pub force: &'a mut [Vec3],
    pub bonds: &'a mut [Bond],
    pub chains: &'a mut [Chain],
}

/// The [`Scratch`] as slices.
#[derive(Debug)]
pub(crate) struct ScratchView<'a> {
    pub pos_next: &'a mut [Vec3],
    pub vel_next: &'a mut [Vec3],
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

/// Split into the read-only input and the work arrays of one force evaluation over
/// the particles and bonds in use.
pub(crate) fn split<'s>(
    st: &'s StateView<'_>,
    sc: &'s mut ScratchView<'_>,
    which: Eval,
) -> (Input<'s>, Work<'s>) {
    let Counts { n, nb, .. } = *st.counts;
    let ScratchView {
        pos_next,
        vel_next,
        force_next,
        dens,
        inv_d,
        pterm,
        near_x,
        near_y,
        near_z,
        order,
        slot,
        cell_start,
    } = sc;
    let (pos, vel): (&[Vec3], &[Vec3]) = match which {
        Eval::Next => (&pos_next[..n], &vel_next[..n]),
        Eval::Current => (&st.pos[..n], &st.vel[..n]),
    };
    let input = Input {
        id: &st.id[..n],
        kind: &st.kind[..n],
        pos,
        vel,
        bonds: &st.bonds[..nb],
        shear: None,
    };
    let w = Work {
        force: force_next,
        dens,
        inv_d,
        pterm,
        bin: Binning {
            near_x,
            near_y,
            near_z,
            order,
            slot,
            cell_start,
        },
    };
    (input, w)
}
