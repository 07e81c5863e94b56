//! Shared helpers of the validation tests: build simulations from a configuration
//! and a lattice or a particle list, in leaked heap storage (tests only).

use sdpd::HeapStore;
use sdpd::scene::Lattice;
use sdpd::{BuildError, Builder, Chain, Config, Params, Particle, Real, Sim, Sizes};

/// Storage with the given capacities that lives for the rest of the test.
pub fn leak(s: Sizes) -> &'static mut HeapStore {
    Box::leak(Box::new(HeapStore::new(s)))
}

/// A lattice of `n` sites with spacing 1, no chains, jitter `jitter`.
pub fn solvent(n: [u32; 3], jitter: Real) -> Lattice {
    Lattice::solvent(n, 1.0, jitter)
}

/// Build `lattice` under `cfg` (box lengths are set from the lattice), with
/// Maxwell velocities at `cfg.kt`.
pub fn lattice_sim(mut cfg: Config, lattice: &Lattice) -> Sim<'static> {
    cfg.box_len = lattice.box_len();
    cfg.dx = lattice.dx;
    let p = Params::new(&cfg).expect("valid parameters");
    let store = leak(lattice.sizes(p.cells()));
    lattice.build(p, store.view(), cfg.kt).expect("scene")
}

/// Build a simulation from explicit particles and chains.
pub fn particle_sim(
    cfg: &Config,
    particles: &[Particle],
    chains: &[Chain],
) -> Result<Sim<'static>, BuildError> {
    let p = Params::new(cfg)?;
    let bonds = chains
        .iter()
        .map(|c| c.len.saturating_sub(1) as usize)
        .sum();
    let store = leak(Sizes {
        particles: particles.len(),
        cells: p.cells(),
        bonds,
        chains: chains.len(),
    });
    let mut b = Builder::new(p, store.view())?;
    for &q in particles {
        b.add_particle(q).expect("capacity");
    }
    for &c in chains {
        b.add_chain(c).expect("capacity");
    }
    b.build()
}

/// The reduced-unit configuration in 2D with box `l`.
pub fn reduced_2d(l: [Real; 2]) -> Config {
    let mut c = Config::reduced(1);
    c.dim = 2;
    c.box_len = [l[0], l[1], 1.0];
    c
}

/// Mean and standard error of the mean from block averages of a series.
pub fn block_mean(x: &[f64], blocks: usize) -> (f64, f64) {
    let n = x.len() / blocks;
    let means: Vec<f64> = (0..blocks)
        .map(|b| x[b * n..(b + 1) * n].iter().sum::<f64>() / n as f64)
        .collect();
    let m = means.iter().sum::<f64>() / blocks as f64;
    let var = means.iter().map(|v| (v - m) * (v - m)).sum::<f64>() / (blocks as f64 - 1.0);
    (m, (var / blocks as f64).sqrt())
}

/// Whether the core was built in single precision (`--features f32` or `micromath`).
pub const SINGLE: bool = std::mem::size_of::<Real>() == 4;
