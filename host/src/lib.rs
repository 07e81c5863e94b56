//! The std frontend of sdpd: heap storage sized from the scene, scene files, MCAP
//! traces, checkpoints and the `sdpd` command line. No physics lives here: every
//! force, integrator, scene builder and observable comes from the core.

pub mod accuracy;
pub mod analyze;
pub mod checkpoint;
pub mod cli;
pub mod error;
pub mod export;
pub mod inspect;
pub mod keys;
pub mod lock;
pub mod parallel;
pub mod pool;
pub mod progress;
pub mod recover;
pub mod render;
pub mod run;
pub mod salvage;
pub mod scenefile;
pub mod setup;
pub mod source;
pub mod stability;
pub mod trace;

use sdpd::{Real, Sizes, Slices, Vec3, fene::Bond, storage::Chain};

/// The sdpd version and the git commit it was built from (`unknown` outside a
/// git checkout).
pub const VERSION: &str = sdpd::VERSION;
/// Git commit of the build, or `unknown`.
pub const COMMIT: &str = env!("SDPD_COMMIT");

/// Heap storage of the core's per-particle arrays, sized at run time.
#[derive(Debug, Default)]
pub struct HeapStore {
    id: Vec<u32>,
    kind: Vec<u8>,
    vecs: [Vec<Vec3>; 6],
    reals: [Vec<Real>; 3],
    near: [Vec<f32>; 3],
    order: Vec<u32>,
    slot: Vec<u32>,
    cell_start: Vec<u32>,
    bonds: Vec<Bond>,
    chains: Vec<Chain>,
}

impl HeapStore {
    /// Storage for the given capacities.
    pub fn new(s: Sizes) -> Self {
        let n = s.particles;
        let v = || vec![Vec3::zeros(); n];
        let r = || vec![0.0; n];
        HeapStore {
            id: vec![0; n],
            kind: vec![0; n],
            vecs: [v(), v(), v(), v(), v(), v()],
            reals: [r(), r(), r()],
            near: [vec![0.0; n], vec![0.0; n], vec![0.0; n]],
            order: vec![0; n],
            slot: vec![0; n],
            cell_start: vec![0; s.cells],
            bonds: vec![Bond::default(); s.bonds],
            chains: vec![Chain::default(); s.chains],
        }
    }

    /// Borrow as the core's slices.
    pub fn slices(&mut self) -> Slices<'_> {
        let [pos, pos_next, vel, vel_next, force, force_next] = &mut self.vecs;
        let [dens, inv_d, pterm] = &mut self.reals;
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
            dens,
            inv_d,
            pterm,
            near_x: &mut near_x[..],
            near_y: &mut near_y[..],
            near_z: &mut near_z[..],
            order: &mut self.order,
            slot: &mut self.slot,
            cell_start: &mut self.cell_start,
            bonds: &mut self.bonds,
            chains: &mut self.chains,
        }
    }
}
