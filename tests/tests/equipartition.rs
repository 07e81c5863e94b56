//! Equipartition: `m <|v - v_cm|^2> / (D kT)` for every noise variant at a time
//! step well below the limits (viscous limit / 30, sound limit / 6).
//!
//! For the FDT-exact variants (`full`, `espanol-revenga`, `central`, and `paper` in
//! 2D) the ratio must be within 2% of 1. The literal `paper` scheme in 3D has a noise
//! covariance `2 kT gamma (I + e e/3)` against a friction `gamma I`: its kinetic
//! temperature tends to 10/9 of the set one as dt -> 0. The test expects 10/9 within
//! 3% and prints what it measured.

use sdpd::noise::NoiseVariant;
use sdpd::{Config, Sim, observe};
use sdpd_tests::{block_mean, lattice_sim, reduced_2d, solvent};

/// Mean kinetic temperature over `samples` samples, `every` steps apart, after
/// `warm` steps, with its block-average standard error.
fn measure(sim: &mut Sim<'_>, warm: u64, samples: usize, every: u64) -> (f64, f64) {
    sim.run(warm).expect("stable");
    let dim = sim.params().config().dim;
    let kt = sim.params().config().kt as f64;
    let mut t = Vec::with_capacity(samples);
    for _ in 0..samples {
        sim.run(every).expect("stable");
        t.push(observe::kinetic(sim).mean_temperature(dim) as f64 / kt);
    }
    block_mean(&t, 10)
}

fn config_3d(noise: NoiseVariant) -> Config {
    let mut c = Config::reduced(9);
    c.noise = noise;
    c.eta = 1.0;
    c.dt = 0.004;
    c
}

#[test]
fn fdt_exact_variants_reach_the_set_temperature_3d() {
    for noise in [
        NoiseVariant::Full,
        NoiseVariant::EspanolRevenga,
        NoiseVariant::Central,
    ] {
        let mut sim = lattice_sim(config_3d(noise), &solvent([9, 9, 9], 0.05));
        let (t, err) = measure(&mut sim, 600, 150, 20);
        println!("{noise:?} 3D: T/T_set = {t:.4} +- {err:.4}");
        assert!(
            (t - 1.0).abs() < 0.02,
            "{noise:?}: T/T_set = {t} +- {err}, expected 1 within 2%"
        );
    }
}

#[test]
fn paper_noise_overheats_by_ten_ninths_in_3d() {
    let mut sim = lattice_sim(config_3d(NoiseVariant::Paper), &solvent([9, 9, 9], 0.05));
    let (t, err) = measure(&mut sim, 600, 150, 20);
    println!("paper 3D: T/T_set = {t:.4} +- {err:.4} (theory 10/9 = 1.1111 as dt -> 0)");
    assert!(
        (t / (10.0 / 9.0) - 1.0).abs() < 0.03,
        "paper 3D: T/T_set = {t} +- {err}, expected 10/9 within 3%"
    );
}

fn config_2d(noise: NoiseVariant) -> Config {
    let mut c = reduced_2d([20.0, 20.0]);
    c.noise = noise;
    c.eta = 1.0;
    c.dt = 0.004;
    c
}

#[test]
fn paper_noise_is_the_full_noise_in_2d() {
    // In 2D T e has covariance (1/2, 1/2) A^2: the same draws as the full variant.
    let lattice = solvent([20, 20, 1], 0.05);
    let mut a = lattice_sim(config_2d(NoiseVariant::Paper), &lattice);
    let mut b = lattice_sim(config_2d(NoiseVariant::Full), &lattice);
    a.run(200).expect("stable");
    b.run(200).expect("stable");
    assert_eq!(a.state_hash(), b.state_hash());
}

#[test]
fn fdt_exact_variants_reach_the_set_temperature_2d() {
    for noise in [
        NoiseVariant::Full,
        NoiseVariant::EspanolRevenga,
        NoiseVariant::Central,
    ] {
        let mut sim = lattice_sim(config_2d(noise), &solvent([20, 20, 1], 0.05));
        let (t, err) = measure(&mut sim, 600, 300, 20);
        println!("{noise:?} 2D: T/T_set = {t:.4} +- {err:.4}");
        assert!(
            (t - 1.0).abs() < 0.02,
            "{noise:?} 2D: T/T_set = {t} +- {err}, expected 1 within 2%"
        );
    }
}

/// Chains of `N = 10` in a 9^3 box (80 beads), `beads` of mass `mass` on FENE
/// bonds `(k, r0)`: the mean kinetic temperature of the solvent and of the beads
/// (`observe::kind_temperatures`) over 400 samples, with block errors.
fn chain_temperatures(mass: f64, k: f64, r0: f64) -> ((f64, f64), (f64, f64)) {
    use sdpd::scene::{Lattice, Placement};
    let mut cfg = config_3d(NoiseVariant::EspanolRevenga);
    cfg.masses[1] = mass as _;
    cfg.fene.k = k as _;
    cfg.fene.r0 = r0 as _;
    let lattice = Lattice {
        n: [9, 9, 9],
        dx: 1.0,
        jitter: 0.05,
        solvent_kind: 0,
        bead_kind: 1,
        chains: 8,
        beads: 10,
        placement: Placement::Spread,
    };
    let mut sim = lattice_sim(cfg, &lattice);
    sim.run(600).expect("stable");
    let kt = sim.params().config().kt as f64;
    let (mut solvent, mut beads) = (Vec::new(), Vec::new());
    for _ in 0..400 {
        sim.run(20).expect("stable");
        let t = observe::kind_temperatures(&sim);
        solvent.push(t[0] as f64 / kt);
        beads.push(t[1] as f64 / kt);
    }
    (block_mean(&solvent, 10), block_mean(&beads, 10))
}

/// The thermostat near chains: the beads of the `single-chain` preset's chain
/// model (mass 1, `R0 = 3 dx`, `k = 20 kT/R0^2`, docs/paper.md), bonded and inside
/// the solvent's kernel support, reach the solvent's kinetic temperature. A noise
/// or friction that missed bonded pairs would leave them at another temperature.
#[test]
fn chain_beads_share_the_solvent_temperature() {
    let ((ts, es), (tb, eb)) = chain_temperatures(1.0, 20.0 / 9.0, 3.0);
    println!("solvent T/T_set = {ts:.4} +- {es:.4}, beads {tb:.4} +- {eb:.4}");
    assert!((ts - 1.0).abs() < 0.02, "solvent T/T_set = {ts} +- {es}");
    assert!(
        (tb - ts).abs() < 0.04 && (tb - ts).abs() < 4.0 * eb.hypot(es),
        "beads T/T_set = {tb} +- {eb} against the solvent's {ts} +- {es}"
    );
}

/// Heavy beads (mass 2) on stiff bonds (`k = 50 kT/R0^2`, `R0 = 1.4`) measured
/// 3-5% above the solvent (f64 1.027-1.033 +- 0.012-0.014, f32 1.051 +- 0.013),
/// where equal masses on the same bonds and heavy beads on soft bonds do not:
/// an open question (see the issue tracker), kept here as the check that will
/// pass once it is understood.
#[test]
#[ignore = "heavy beads on stiff bonds run 3-5% hot: under investigation"]
fn heavy_beads_on_stiff_bonds_share_the_solvent_temperature() {
    let ((ts, es), (tb, eb)) = chain_temperatures(2.0, 50.0 / (1.4 * 1.4), 1.4);
    println!("solvent T/T_set = {ts:.4} +- {es:.4}, beads (mass 2) {tb:.4} +- {eb:.4}");
    assert!(
        (tb - ts).abs() < 0.04 && (tb - ts).abs() < 4.0 * eb.hypot(es),
        "beads T/T_set = {tb} +- {eb} against the solvent's {ts} +- {es}"
    );
}
