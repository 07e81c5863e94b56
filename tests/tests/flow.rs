//! Reverse-Poiseuille flow at kT = 0 in a thin periodic box converges to the
//! analytic Newtonian profile (model reference, section 8), for every friction
//! form (Morris: `paper`/`full`; `espanol-revenga`; `central`), in 2D and 3D.
//!
//! Reduced units (`eta = 5`, `rho0 = 1`, `c = 10`), box `9 x L (x 9)` lattice sites,
//! `g` chosen so that `v_max = rho g L^2/(32 eta) = 0.2` (Mach 0.02), run for 8
//! start-up times `tau_1 = L^2/(4 pi^2 nu)`.
//!
//! Effective-viscosity correction: at kT = 0 the lattice stays intact, so the
//! viscosity the flow sees is the lattice sum of each friction form rather than its
//! continuum value `eta`. For a shear flow `v_x(y)` the force on a particle is
//! `eta_eff v''/d` with, over the lattice neighbours `j` (`x, y` the offset, `F` the
//! kernel's `-W'/r`, `d` the lattice density):
//!
//! ```text
//! Morris           eta_eff = eta sum F y^2 / d
//! espanol-revenga  eta_eff = (a/2) sum F (1 + x^2/r^2) y^2 / d,  a = 2 eta (D+2)/(D+3)
//! central          eta_eff = (D+2) eta sum F x^2 y^2 / r^2 / d
//! ```
//!
//! which all tend to `eta` in the continuum (`sum -> integral`), and on the lattice
//! differ from it by +1.5% to -8% (central is the most anisotropic). The analytic
//! profile with `eta_eff` is the expectation. Tolerance: 2% of `v_max` in every slab
//! and on the fastest slab; the residual (about 1%) is the smoothing of the cusps at
//! `y = 0` and `L/2` over a kernel radius, which shrinks with `h/L`.

use sdpd::noise::NoiseVariant;
use sdpd::observe::{self, Slab};
use sdpd::{BodyForce, Config, Real};
use sdpd_tests::{lattice_sim, reduced_2d, solvent};

fn check(dim: u8, noise: NoiseVariant, ly: u32) {
    let l = ly as Real;
    let mut cfg = if dim == 2 {
        reduced_2d([9.0, l])
    } else {
        Config::reduced(9)
    };
    let n = if dim == 2 { [9, ly, 1] } else { [9, ly, 9] };
    cfg.kt = 0.0;
    cfg.dt = 0.01;
    cfg.noise = noise;
    let g = 0.2 * 32.0 * cfg.eta / (cfg.eos.rho0 * l * l);
    cfg.body = BodyForce::ReversePoiseuille { g };
    let mut sim = lattice_sim(cfg, &solvent(n, 0.0));
    let d = observe::density(&sim).mean;
    let eta_eff = sdpd::analytic::lattice_viscosity(&cfg);
    let nu = eta_eff / cfg.eos.rho0;
    let pi = std::f64::consts::PI as Real;
    let tau1 = l * l / (4.0 * pi * pi * nu);
    sim.run((8.0 * tau1 / cfg.dt) as u64).expect("stable");
    let mut slabs = vec![Slab::default(); ly as usize];
    observe::profile(&sim, &mut slabs);
    let vmax = cfg.eos.rho0 * g * l * l / (32.0 * eta_eff);
    let mut worst: Real = 0.0;
    let mut peak: Real = 0.0;
    for s in &slabs {
        let want = sdpd::analytic::rpf_vx(cfg.eos.rho0, g, eta_eff, l, s.y);
        worst = worst.max((s.vx - want).abs() / vmax);
        peak = peak.max(s.vx);
    }
    // Lattice rows sit at half-integers: the fastest row is 1/2 from the centre line.
    let want_peak = sdpd::analytic::rpf_vx(cfg.eos.rho0, g, eta_eff, l, l / 4.0 + 0.5);
    println!(
        "{dim}D {noise:?}: d = {d:.5}, eta_eff/eta = {:.4}, worst slab error {:.2}% of v_max, peak {peak:.5} vs {want_peak:.5}",
        eta_eff / cfg.eta,
        100.0 * worst
    );
    assert!(
        worst < 0.02,
        "{dim}D {noise:?}: profile off by {:.2}% of v_max",
        100.0 * worst
    );
    assert!(
        (peak / want_peak - 1.0).abs() < 0.015,
        "{dim}D {noise:?}: peak {peak} vs {want_peak}"
    );
}

const FORMS: [NoiseVariant; 3] = [
    NoiseVariant::Full,
    NoiseVariant::EspanolRevenga,
    NoiseVariant::Central,
];

#[test]
fn reverse_poiseuille_2d_matches_the_analytic_profile() {
    for v in FORMS {
        check(2, v, 40);
    }
}

#[test]
fn reverse_poiseuille_3d_matches_the_analytic_profile() {
    for v in FORMS {
        check(3, v, 24);
    }
}
