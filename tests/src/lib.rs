//! Shared helpers of the validation tests: build simulations from a configuration
//! and a lattice or a particle list, in leaked heap storage (tests only).

use sdpd::HeapStore;
use sdpd::kernel::Kernel;
use sdpd::noise::NoiseVariant;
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

/// The lattice-sum effective viscosity of a friction form on a square (2D) or
/// cubic (3D) lattice of spacing 1 at rest (kT = 0): the viscosity a slow shear
/// flow `v_x(y)` sees, whose force on a particle is `eta_eff v''/d`, summed over
/// the lattice neighbours (`x, y` the offset, `F` the kernel's `-W'/r`, `d` the
/// lattice density):
///
/// ```text
/// Morris           eta_eff = eta sum F y^2 / d
/// espanol-revenga  eta_eff = (a/2) sum F (1 + x^2/r^2) y^2 / d,  a = 2 eta (D+2)/(D+3)
/// central          eta_eff = (D+2) eta sum F x^2 y^2 / r^2 / d
/// ```
pub fn lattice_viscosity(cfg: &Config, noise: NoiseVariant) -> Real {
    let k = Kernel::new(cfg.kernel, cfg.support, cfg.dim);
    let (dim, eta) = (cfg.dim as Real, cfg.eta);
    let zr = if cfg.dim == 3 { -3..=3 } else { 0..=0 };
    let (mut d, mut s_y, mut s_xy) = (0.0, 0.0, 0.0);
    for x in -3i32..=3 {
        for y in -3i32..=3 {
            for z in zr.clone() {
                let r2 = (x * x + y * y + z * z) as Real;
                let r = r2.sqrt();
                d += k.w(r);
                if r2 > 0.0 {
                    let (x2, y2) = ((x * x) as Real, (y * y) as Real);
                    s_y += k.f(r) * y2;
                    s_xy += k.f(r) * x2 * y2 / r2;
                }
            }
        }
    }
    match noise {
        NoiseVariant::Paper | NoiseVariant::Full => eta * s_y / d,
        NoiseVariant::EspanolRevenga => eta * (dim + 2.0) / (dim + 3.0) * (s_y + s_xy) / d,
        NoiseVariant::Central => (dim + 2.0) * eta * s_xy / d,
    }
}
