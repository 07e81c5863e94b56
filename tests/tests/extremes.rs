//! Extreme parameters: what the model does at the edges of its range, asserted.
//!
//! Reduced units throughout (`dx = m = rho0 = 1`, Lucy `h = 2.7`, `c = 10`, `eta = 5`
//! unless a test says otherwise), 2D to stay fast. What is asserted:
//!
//! - kT = 0: every noise variant brings a jittered lattice to rest and uniform.
//! - kT = 100 (thermal speed = c): bounded at half the sound limit of its fastest
//!   particle, kinetic temperature within 5%.
//! - gamma = 1 and 7: the long-wave structure factor follows the compressibility
//!   of the model (with the self term of the summation density) within 20%.
//! - b = 0, -p0, -2 p0: the tensile instability at b < -p0 clumps the fluid until
//!   the pressure is zero, d = 2^(1/7); b = 0 and -p0 keep the lattice.
//! - Mach 0.3 reverse-Poiseuille flow: density variation below Ma^2 (and growing
//!   with Ma, about linearly: it is the packing of the sheared lattice).
//! - eta x 100 at its viscous limit: bounded, T within 10%; eta = 1e-3 without
//!   noise: the total energy never grows and falls (eta = 0: conservation.rs).
//! - bonds started at 0.95 and 0.99 R0: they snap back and run, up to a step that
//!   throws the partner beyond R0 in step 1 (BondBroken, start kept).
//! - a melt with no solvent (`melt-2d`): 2000 steps bounded, stretch < 0.9.
//! - 10^5 steps of a tiny fluid in every precision: energy drift (inviscid) and
//!   temperature drift (thermostatted) bounded and printed; 10^6-step versions and
//!   10^6 steps of the default scene are `#[ignore]`d (docs/stability.md).
//!
//! Not repeated here: one, two and zero particles, the minimal box, a bond driven
//! past `R0` and a blow-up reported as a typed error keeping the last good state
//! (`errors.rs`); equipartition per noise variant (`equipartition.rs`); energy
//! conservation to second order at eta = 0, kT = 0 (`conservation.rs`).

use sdpd::HeapStore;
use sdpd::noise::NoiseVariant;
use sdpd::{BodyForce, Chain, Config, Params, Particle, Real, Sim, StepError, Vec3, observe};
use sdpd_tests::{SINGLE, block_mean, lattice_sim, particle_sim, reduced_2d, solvent};

/// A 2D fluid of `n x n` lattice sites (jitter 0.05) under the reduced set changed by `f`.
fn fluid_2d(n: u32, f: impl FnOnce(&mut Config)) -> Sim<'static> {
    let mut c = reduced_2d([n as Real, n as Real]);
    f(&mut c);
    lattice_sim(c, &solvent([n, n, 1], 0.05))
}

/// The sound and viscous limits of the current state (fastest particle for `|v|max`).
fn limits(sim: &Sim<'_>) -> sdpd::Limits {
    sim.params().limits(sim.max_speed(), sim.max_bond_length())
}

/// Change the parameters of a running simulation.
fn reconfigure(sim: &mut Sim<'_>, f: impl FnOnce(&mut Config)) {
    let mut c = *sim.params().config();
    f(&mut c);
    sim.set_params(Params::new(&c).expect("valid parameters"))
        .expect("forces");
}

fn fmax(a: f64, b: f64) -> f64 {
    if b > a { b } else { a }
}

fn fmin(a: f64, b: f64) -> f64 {
    if b < a { b } else { a }
}

fn temperature(sim: &Sim<'_>) -> f64 {
    observe::kinetic(sim).mean_temperature(sim.params().config().dim) as f64
}

/// Mean number density and the smallest distance between two particles.
fn structure(sim: &Sim<'_>) -> (f64, f64) {
    let d = observe::density(sim).mean as f64;
    let len = sim.params().config().box_len;
    let p = sim.positions();
    let mut r2min = f64::INFINITY;
    for i in 0..p.len() {
        for j in 0..i {
            let r2 = sdpd::cells::min_image(p[i] - p[j], &len).norm_squared() as f64;
            if r2 < r2min {
                r2min = r2;
            }
        }
    }
    (d, r2min.sqrt())
}

#[test]
fn zero_temperature_relaxes_the_jittered_lattice_to_rest_for_every_variant() {
    for noise in NoiseVariant::ALL {
        let mut sim = fluid_2d(12, |c| {
            c.kt = 0.0;
            c.noise = noise;
            c.dt = 0.01;
        });
        assert_eq!(observe::kinetic(&sim).energy, 0.0, "kT = 0 starts at rest");
        let spread0 = {
            let d = observe::density(&sim);
            d.max - d.min
        };
        let mut peak = 0.0;
        for _ in 0..200 {
            sim.run(10).expect("stable at kT = 0");
            peak = fmax(peak, observe::kinetic(&sim).energy as f64);
        }
        let last = observe::kinetic(&sim).energy as f64;
        let d = observe::density(&sim);
        println!(
            "{}: peak kinetic energy {peak:.3e}, after 2000 steps {last:.3e}, density spread {spread0:.4} -> {:.4}",
            noise.name(),
            d.max - d.min
        );
        // The jitter's pressure imbalance sets the fluid moving; friction alone
        // brings it back to rest on a uniform lattice.
        assert!(peak > 1e-4, "{}: nothing moved", noise.name());
        assert!(last < 1e-3 * peak, "{}: still moving", noise.name());
        assert!(
            d.max - d.min < 0.1 * spread0,
            "{}: density spread {spread0} -> {}",
            noise.name(),
            d.max - d.min
        );
    }
}

#[test]
fn kt_100_stays_bounded_at_temperature_with_the_sound_limit_of_its_speeds() {
    // Thermal speed sqrt(kT/m) = 10 = c: the sound limit with the fastest particle
    // is about 5x below the one at rest. Run at half of it.
    let mut sim = fluid_2d(16, |c| c.kt = 100.0);
    let dt = 0.5 * limits(&sim).sound;
    reconfigure(&mut sim, |c| c.dt = dt);
    sim.run(500).expect("stable");
    let mut t = Vec::new();
    let (mut lo, mut hi) = (f64::INFINITY, 0.0);
    for _ in 0..200 {
        sim.run(10).expect("stable");
        t.push(temperature(&sim) / 100.0);
        let d = observe::density(&sim);
        lo = fmin(lo, d.min as f64);
        hi = fmax(hi, d.max as f64);
    }
    let (m, e) = block_mean(&t, 10);
    println!("kT = 100, dt = {dt:.3e}: T/T_set = {m:.4} +- {e:.4}, density {lo:.2}-{hi:.2}");
    assert!((m - 1.0).abs() < 0.05, "T/T_set = {m} +- {e}");
    // Strongly compressible (kT/(m c^2) = 1) but no cavity and no clump.
    assert!(lo > 0.2 && hi < 2.5, "density {lo}-{hi}");
}

/// `S(k)` averaged over the four smallest wave vectors `(1,0), (0,1), (1,1), (1,-1)`
/// (times `2 pi / L`) of a 2D box.
fn s_k_min(sim: &Sim<'_>) -> f64 {
    let l = sim.params().config().box_len;
    let n = sim.len() as f64;
    let tau = 2.0 * std::f64::consts::PI;
    let mut s = 0.0;
    for (a, b) in [(1.0, 0.0), (0.0, 1.0), (1.0, 1.0), (1.0, -1.0)] {
        let k = [tau * a / l[0] as f64, tau * b / l[1] as f64];
        let (mut re, mut im) = (0.0, 0.0);
        for p in sim.positions() {
            let ph = k[0] * p.x as f64 + k[1] * p.y as f64;
            re += ph.cos();
            im += ph.sin();
        }
        s += (re * re + im * im) / n;
    }
    s / 4.0
}

/// Long-wave density fluctuations measure the compressibility: `S(0) = kT / (dP/dn)`
/// with `P = n kT + P_U`. With summation density `d = W(0) + sum_{j != i} W(r_ij)`
/// only the pair sum follows a compression, the self term `W0 = W(0)` does not: in
/// mean field (`g(r)` unchanged) `dP_U/dn = m c^2(rho) ((d - W0)/d)^2 + 2 p(rho) (d - W0) W0 / d^3`,
/// `rho = m <d>`, `c^2(rho) = c^2 (rho/rho0)^(gamma - 1)`. Lucy `h = 2.7` in 2D has
/// `W0 = 0.22`: the fluid is about 1.5 times softer than its equation of state. `c = 3`
/// (`kT/(m c^2) = 0.11`) makes `S` large enough to measure. Returns the measured
/// `S(k_min)`, the mean-field value and `kT/(kT + m c^2)`.
fn structure_factor(gamma: Real) -> (f64, f64, f64) {
    let cs: Real = 3.0;
    let mut sim = fluid_2d(24, |c| {
        c.eos.gamma = gamma;
        c.eos.p0 = sdpd::eos::Eos::p0_for_sound_speed(1.0, cs, gamma);
        c.eos.b = -c.eos.p0;
        c.eta = 5.0;
        c.dt = 0.02;
    });
    sim.run(500).expect("stable");
    let mut s = Vec::new();
    let mut dsum = 0.0;
    for _ in 0..400 {
        sim.run(25).expect("stable");
        s.push(s_k_min(&sim));
        dsum += observe::density(&sim).mean as f64;
    }
    let (m, e) = block_mean(&s, 10);
    let d = dsum / 400.0;
    let w0 = sim.params().kernel().w(0.0) as f64;
    let c2 = (cs * cs) as f64 * d.powf(gamma as f64 - 1.0);
    let p = sim.params().config().eos.pressure(d as Real) as f64;
    let kt = 1.0;
    let naive = kt / (kt + (cs * cs) as f64);
    let beta = (d - w0) / d;
    let want = kt / (kt + c2 * beta * beta + 2.0 * p * w0 * (d - w0) / (d * d * d));
    println!(
        "gamma {gamma}, c {cs}: S(k_min) = {m:.4} +- {e:.4}, <d> = {d:.4}; mean field with the self term \
         {want:.4} (ratio {:.3}); kT/(kT + m c^2) = {naive:.4} (ratio {:.3})",
        m / want,
        m / naive
    );
    assert!(
        (m / want - 1.0).abs() < 0.2,
        "gamma {gamma}: S = {m} +- {e}, expected {want} within 20%"
    );
    (m, want, naive)
}

#[test]
fn density_fluctuations_at_gamma_1_follow_the_compressibility_with_the_self_term() {
    // Linear pressure: c^2 is the same at every density, and the softening by the
    // self term alone puts S 40% above kT/(kT + m c^2).
    let (m, _, naive) = structure_factor(1.0);
    assert!(m / naive > 1.15, "no softening: S = {m}, EOS alone {naive}");
}

#[test]
fn density_fluctuations_at_gamma_7_follow_the_compressibility_with_the_self_term() {
    // At the same c, the thermal mean density (about 1.08) raises c^2 by half at
    // gamma = 7: a force that ignored gamma would be 40% off the mean-field value.
    structure_factor(7.0);
}

#[test]
fn background_pressure_below_minus_p0_clumps_the_fluid_until_the_pressure_is_zero() {
    // Tensile instability, at kT = 0 so the outcome is clean. With b = 0 the
    // pressure is positive and with b = -p0 zero at rho0: the lattice stays. With
    // b = -2 p0 the pressure at rho0 is -p0: particles pull together into clumps
    // until the summed density reaches p = 0, d = rho0 (-b/p0)^(1/gamma) / m = 2^(1/7),
    // with neighbours far closer than dx. The core raises no error: the clumped
    // fluid is a valid state of the model, not a numerical failure.
    for (b, clumps) in [(0.0, false), (-1.0, false), (-2.0, true)] {
        let mut sim = fluid_2d(16, |c| {
            c.eos.b = b * c.eos.p0;
            c.kt = 0.0;
        });
        let (d0, r0) = structure(&sim);
        sim.run(2000)
            .expect("no step fails: clumping is not an error");
        let (d, r) = structure(&sim);
        let spread = observe::density(&sim);
        println!(
            "b = {b} p0: mean density {d0:.4} -> {d:.4} (min {:.4}, max {:.4}), closest pair {r0:.3} -> {r:.3} dx",
            spread.min, spread.max
        );
        if clumps {
            let target = 2f64.powf(1.0 / 7.0);
            assert!(
                (d / target - 1.0).abs() < 0.01,
                "b = {b} p0: mean density {d}, expected {target} (p = 0)"
            );
            assert!(r < 0.5 * r0, "b = {b} p0: no clumps (closest pair {r})");
        } else {
            assert!(
                (d / d0 - 1.0).abs() < 1e-3,
                "b = {b} p0: density {d0} -> {d}"
            );
            assert!(r > 0.8 * r0, "b = {b} p0: closest pair {r0} -> {r}");
        }
    }
}

/// Reverse-Poiseuille flow at kT = 0, c = 10, eta = 5 in a 16 x 32 box, driven to a
/// Newtonian peak of `ma c`, run six start-up times `tau_1 = L^2/(4 pi^2 nu)` at half
/// the sound limit at that speed; then the peak slab speed over c, and the mean
/// over the last start-up time of `(max - min)/mean` of the density.
fn mach_run(ma: Real) -> (Real, f64) {
    let (lx, ly) = (16u32, 32u32);
    let l = ly as Real;
    let (cs, eta) = (10.0, 5.0);
    let g = 32.0 * eta * ma * cs / (l * l);
    let mut c = reduced_2d([lx as Real, l]);
    c.kt = 0.0;
    c.eta = eta;
    c.body = BodyForce::ReversePoiseuille { g };
    c.dt = 0.5 * 0.25 / (cs + 0.3 * cs);
    let tau = l * l / (4.0 * sdpd::math::PI * sdpd::math::PI * eta);
    let steps = (tau / c.dt) as u64;
    let mut sim = lattice_sim(c, &solvent([lx, ly, 1], 0.05));
    sim.run(5 * steps).expect("stable");
    let mut var = 0.0;
    for _ in 0..20 {
        sim.run(steps / 20).expect("stable");
        let d = observe::density(&sim);
        var += ((d.max - d.min) / d.mean) as f64 / 20.0;
    }
    let mut slabs = [observe::Slab::default(); 16];
    observe::profile(&sim, &mut slabs);
    let vmax = slabs.iter().map(|s| s.vx.abs()).fold(0.0, sdpd::math::max);
    (vmax / cs, var)
}

#[test]
fn reverse_poiseuille_at_mach_0_3_keeps_density_variations_below_ma_squared() {
    let (m3, v3) = mach_run(0.3);
    let (m1, v1) = mach_run(0.1);
    println!(
        "Ma {m3:.3}: mean (max-min)/mean density {v3:.4} (Ma^2 = {:.4}); Ma {m1:.3}: {v1:.4} (Ma^2 = {:.4}); ratio {:.2}",
        m3 * m3,
        m1 * m1,
        v3 / v1
    );
    // The lattice viscosity differs from eta by a few percent (flow.rs).
    assert!((m3 / 0.3 - 1.0).abs() < 0.1, "Ma = {m3}");
    assert!(v3 < (m3 * m3) as f64, "density variation {v3} >= Ma^2");
    // A unidirectional shear flow needs no pressure gradient: what varies is the
    // packing of the sheared lattice, which grows about linearly with Ma (above Ma^2
    // at Ma 0.1, below it at 0.3).
    assert!(v1 < v3, "no growth with Ma: {v1} -> {v3}");
}

#[test]
fn viscosity_100x_runs_bounded_and_thermal_at_its_viscous_limit() {
    let mut sim = fluid_2d(16, |c| c.eta = 500.0);
    let l = limits(&sim);
    assert_eq!(l.binding().0, "viscous");
    reconfigure(&mut sim, |c| c.dt = l.viscous);
    sim.run(500).expect("stable");
    let mut t = Vec::new();
    for _ in 0..200 {
        sim.run(10).expect("stable");
        t.push(temperature(&sim));
    }
    let (m, e) = block_mean(&t, 10);
    println!(
        "eta = 500, dt = {:.3e} (viscous limit): T/T_set = {m:.4} +- {e:.4}",
        l.viscous
    );
    assert!((m - 1.0).abs() < 0.1, "T/T_set = {m} +- {e}");
}

fn total_energy(sim: &Sim<'_>) -> f64 {
    observe::energy(sim).1 as f64
}

/// An inviscid, noise-free fluid (`eta = 0`, `kT = 0`) started with Maxwell
/// velocities at kT = 1: Hamiltonian, integrated by plain velocity Verlet. Returns
/// the largest `|E - E0|` over the run and the final `E - E0`, in units of the
/// initial kinetic energy.
fn energy_drift(n: u32, steps: u64) -> (f64, f64) {
    let mut sim = fluid_2d(n, |c| c.kt = 1.0);
    let dt = 0.5 * limits(&sim).sound;
    reconfigure(&mut sim, |c| {
        c.eta = 0.0;
        c.kt = 0.0;
        c.dt = dt;
    });
    let k0 = observe::kinetic(&sim).energy as f64;
    let e0 = total_energy(&sim);
    let every = (steps / 1000).max(1);
    let mut worst: f64 = 0.0;
    for _ in 0..steps / every {
        sim.run(every).expect("stable");
        let de = (total_energy(&sim) - e0).abs() / k0;
        worst = fmax(worst, de);
    }
    (worst, (total_energy(&sim) - e0) / k0)
}

#[test]
fn very_low_viscosity_without_noise_stays_bounded_and_only_dissipates() {
    // eta = 1e-3 (5000 times below the reduced set) and kT = 0 after a thermal start:
    // nearly inviscid. Energy conservation at eta = 0 is conservation.rs; here the
    // total energy must never grow beyond the integrator's error, and fall.
    let mut sim = fluid_2d(12, |c| c.kt = 1.0);
    let dt = 0.5 * limits(&sim).sound;
    reconfigure(&mut sim, |c| {
        c.eta = 1e-3;
        c.kt = 0.0;
        c.dt = dt;
    });
    let (k0, e0) = observe::energy(&sim);
    let (k0, e0) = (k0 as f64, e0 as f64);
    // The largest rise of E above its lowest value so far.
    let (mut low, mut worst) = (e0, 0.0);
    for _ in 0..100 {
        sim.run(100).expect("stable");
        let e = total_energy(&sim);
        low = fmin(low, e);
        worst = fmax(worst, (e - low) / k0);
    }
    let (k1, e1) = observe::energy(&sim);
    let (k1, e1) = (k1 as f64, e1 as f64);
    println!(
        "eta = 1e-3, kT = 0, 10^4 steps: largest rise of E above its lowest {worst:.2e} K0, E falls by {:.3} K0, K/K0 = {:.3}",
        (e0 - e1) / k0,
        k1 / k0
    );
    assert!(worst < 1e-3, "energy grew by {worst} K0");
    assert!(e1 < e0, "no dissipation");
    assert!(k1 > 0.1 * k0, "frozen: K/K0 = {}", k1 / k0);
}

/// A 12 x 12 lattice at rest (no jitter) with one bond between the neighbours 77
/// and 78, the second moved along x so that the bond starts at `stretch * R0`.
fn bond_near_r0(stretch: Real, dt_of: impl FnOnce(&sdpd::Limits) -> Real) -> (Sim<'static>, Real) {
    let n = 12u32;
    let mut cfg = reduced_2d([n as Real, n as Real]);
    let r0 = cfg.fene.r0;
    let mut parts: Vec<Particle> = (0..n * n)
        .map(|id| Particle {
            id,
            kind: 0,
            pos: Vec3::new((id % n) as Real + 0.5, (id / n) as Real + 0.5, 0.0),
            vel: Vec3::zeros(),
        })
        .collect();
    parts[77].kind = 1;
    parts[78].kind = 1;
    parts[78].pos.x = parts[77].pos.x + stretch * r0;
    let chain = [Chain { first: 77, len: 2 }];
    let probe = particle_sim(&cfg, &parts, &chain).expect("bond below R0");
    let l = probe.params().limits(0.0, probe.max_bond_length());
    assert_eq!(l.binding().0, "fene");
    cfg.dt = dt_of(&l);
    (particle_sim(&cfg, &parts, &chain).expect("build"), cfg.dt)
}

#[test]
fn bonds_started_near_r0_snap_back_unless_the_step_overshoots_past_the_partner() {
    // The FENE limit at the start sees k_eff = k (1 + x^2)/(1 - x^2)^2, 200 k at
    // 0.95 R0, 5000 k at 0.99 R0; the contraction leaves that stiff region within a
    // step or two, so the start limit is conservative. At 0.95 R0 the run goes on at
    // every multiple of it up to 8 (dt = 0.05, twice the sound limit at rest).
    for m in [0.5, 2.0, 8.0] {
        let (mut sim, dt) = bond_near_r0(0.95, |l| m * l.fene);
        sim.run(10).expect("the bond snaps back");
        let mut worst: Real = 0.0;
        for _ in 0..200 {
            sim.run(10).expect("stable");
            worst = sdpd::math::max(worst, observe::max_stretch(&sim));
        }
        println!(
            "0.95 R0, {m} x the FENE limit (dt {dt:.3e}): largest stretch after 10 steps {worst:.3}"
        );
        assert!(worst < 0.95, "the bond stayed stretched: {worst}");
    }
    // At 0.99 R0, 16 x its limit still runs; at 32 x (dt = 0.04) the first step pulls
    // the partner through and out to beyond R0 on the other side: a typed error at
    // step 1, and the start is kept.
    let (mut sim, _) = bond_near_r0(0.99, |l| 16.0 * l.fene);
    sim.run(2000).expect("16 x the FENE limit at 0.99 R0 runs");
    let (mut sim, dt) = bond_near_r0(0.99, |l| 32.0 * l.fene);
    let start = sim.state_hash();
    let err = sim.run(2000).unwrap_err();
    println!("0.99 R0, 32 x the FENE limit (dt {dt:.3e}): {err}");
    match err {
        StepError::BondBroken {
            step: 1,
            bond: 0,
            length,
            r0,
        } => assert!(length >= r0),
        other => panic!("expected BondBroken at step 1, got {other}"),
    }
    assert_eq!((sim.step_count(), sim.state_hash()), (0, start));
}

#[test]
fn a_melt_without_solvent_runs_bounded() {
    let scene = sdpd::preset::find("melt-2d").expect("melt-2d preset");
    let mut store = HeapStore::new(scene.sizes().expect("sizes"));
    let mut sim = scene.build(store.view()).expect("build");
    assert!(
        sim.kinds().iter().all(|&k| k == scene.lattice.bead_kind),
        "all beads"
    );
    let mut t = Vec::new();
    let (mut stretch, mut lo, mut hi): (Real, Real, Real) = (0.0, Real::INFINITY, 0.0);
    for _ in 0..100 {
        sim.run(20).expect("stable");
        t.push(temperature(&sim));
        stretch = sdpd::math::max(stretch, observe::max_stretch(&sim));
        let d = observe::density(&sim);
        lo = sdpd::math::min(lo, d.min);
        hi = sdpd::math::max(hi, d.max);
    }
    let (m, e) = block_mean(&t[20..], 8);
    println!(
        "melt-2d, 2000 steps: T/T_set = {m:.4} +- {e:.4}, largest stretch {stretch:.3}, density {lo:.3}-{hi:.3}"
    );
    assert!((m - 1.0).abs() < 0.1, "T/T_set = {m}");
    assert!(stretch < 0.9, "stretch {stretch}");
    assert!(lo > 0.5 && hi < 2.0, "density {lo}-{hi}");
}

/// A tiny 2D fluid (9 x 9 sites, the smallest box for h = 2.7) with noise at kT = 1:
/// mean kinetic temperature over the first and the last tenth of `steps` steps.
fn temperature_drift(steps: u64) -> (f64, f64) {
    let mut sim = fluid_2d(9, |c| c.dt = 0.015);
    let tenth = steps / 10;
    let mut blocks = [0.0; 10];
    for b in &mut blocks {
        let mut sum = 0.0;
        for _ in 0..tenth / 10 {
            sim.run(10).expect("stable");
            sum += temperature(&sim);
        }
        *b = sum / (tenth / 10) as f64;
    }
    (blocks[0], blocks[9])
}

fn precision() -> &'static str {
    if SINGLE { "single" } else { "double" }
}

fn long_energy(steps: u64, tol: f64) {
    let (worst, last) = energy_drift(9, steps);
    println!(
        "{steps} steps, {} precision: inviscid energy max |dE|/K0 = {worst:.3e}, final {last:.3e}",
        precision()
    );
    assert!(worst < tol, "energy drift {worst}");
}

fn long_temperature(steps: u64) {
    let (t0, t1) = temperature_drift(steps);
    println!(
        "{steps} steps, {} precision: thermostatted T/T_set first tenth {t0:.4}, last tenth {t1:.4}, drift {:.4}",
        precision(),
        t1 - t0
    );
    assert!(
        (t0 - 1.0).abs() < 0.05 && (t1 - 1.0).abs() < 0.05,
        "T {t0} -> {t1}"
    );
}

#[test]
fn long_run_1e5_steps_energy_drift_is_bounded() {
    long_energy(100_000, 1e-3);
}

#[test]
fn long_run_1e5_steps_temperature_drift_is_bounded() {
    long_temperature(100_000);
}

/// Ten times longer than the 10^5 version (one to a few minutes).
#[test]
#[ignore = "10^6 steps: run with --ignored"]
fn long_run_1e6_steps_energy_drift_is_bounded() {
    long_energy(1_000_000, 2e-3);
}

/// Ten times longer than the 10^5 version (one to a few minutes).
#[test]
#[ignore = "10^6 steps: run with --ignored"]
fn long_run_1e6_steps_temperature_drift_is_bounded() {
    long_temperature(1_000_000);
}

/// The default scene for 10^6 steps without a failure. Too long for CI (about 20
/// minutes of one core): run with `--ignored` (docs/stability.md).
#[test]
#[ignore = "10^6 steps of the default scene: about 20 minutes"]
fn default_scene_runs_1e6_steps() {
    let scene = sdpd::preset::default_scene();
    let mut store = HeapStore::new(scene.sizes().expect("sizes"));
    let mut sim = scene.build(store.view()).expect("build");
    let start = std::time::Instant::now();
    for k in 1..=100 {
        sim.run(10_000).expect("no failure in 10^6 steps");
        if k % 10 == 0 {
            let d = observe::density(&sim);
            println!(
                "step {}: kinetic T/T_set (flow included) {:.4}, largest stretch {:.3}, density {:.3}-{:.3}, {:.0} s",
                sim.step_count(),
                temperature(&sim),
                observe::max_stretch(&sim),
                d.min,
                d.max,
                start.elapsed().as_secs_f64()
            );
        }
    }
    assert_eq!(sim.step_count(), 1_000_000);
    println!("state hash 0x{:016x}", sim.state_hash());
}
