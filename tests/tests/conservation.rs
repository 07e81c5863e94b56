//! Conservation laws: total momentum to round-off with noise and no body force;
//! the exact rate of change under the reverse-Poiseuille force; Galilean
//! invariance of the forces; no random numbers at zero temperature.

use sdpd::noise::NoiseVariant;
use sdpd::scene::{Lattice, Placement};
use sdpd::{BodyForce, Config, Particle, Real, Sim, Vec3, observe};
use sdpd_tests::{SINGLE, lattice_sim, particle_sim, reduced_2d, solvent};

fn momentum(sim: &Sim<'_>) -> Vec3 {
    observe::kinetic(sim).momentum
}

/// Sum of `m |v|`: the scale against which round-off in the momentum is judged.
fn scale(sim: &Sim<'_>) -> Real {
    sim.velocities()
        .iter()
        .enumerate()
        .map(|(i, v)| sim.mass(i) * v.norm())
        .sum()
}

fn with_chains(mut l: Lattice, chains: u32, beads: u32) -> Lattice {
    l.chains = chains;
    l.beads = beads;
    l.placement = Placement::Spread;
    l
}

#[test]
fn momentum_conserved_with_noise_2d_10k_steps() {
    for noise in NoiseVariant::ALL {
        let mut cfg = reduced_2d([12.0, 12.0]);
        cfg.noise = noise;
        // Unequal masses, but not so unequal that the beads' mass density (and
        // with gamma = 7 their pressure, 1.2^7 = 3.6 times the solvent's) blows
        // the chains apart in the first steps: a mass of 2 gives 2^7 = 128 times,
        // and whether a bond then survives is down to the random numbers.
        cfg.masses = [1.0, 1.2, 1.0, 1.0];
        let lattice = with_chains(solvent([12, 12, 1], 0.1), 3, 6);
        let mut sim = lattice_sim(cfg, &lattice);
        let p0 = momentum(&sim);
        sim.run(10_000).expect("stable run");
        let p = momentum(&sim);
        let tol = if SINGLE { 1e-4 } else { 1e-12 } * scale(&sim);
        assert!(
            (p - p0).norm() < tol,
            "{noise:?}: momentum moved from {p0:?} to {p:?} (tolerance {tol})"
        );
    }
}

#[test]
fn momentum_conserved_with_noise_3d() {
    for noise in NoiseVariant::ALL {
        let mut cfg = Config::reduced(9);
        cfg.noise = noise;
        cfg.masses = [1.0, 1.7, 1.0, 1.0];
        let lattice = with_chains(solvent([9, 9, 9], 0.1), 2, 8);
        let mut sim = lattice_sim(cfg, &lattice);
        let p0 = momentum(&sim);
        sim.run(1500).expect("stable run");
        let p = momentum(&sim);
        let tol = if SINGLE { 1e-4 } else { 1e-12 } * scale(&sim);
        assert!(
            (p - p0).norm() < tol,
            "{noise:?}: momentum moved from {p0:?} to {p:?}"
        );
        // The test can fail: the pair forces move particles a lot over the run.
        assert!(scale(&sim) > 100.0);
    }
}

/// `sum_i m_i g s(y_i)` with `s = +1` below `Ly/2` and `-1` above.
fn rp_force(sim: &Sim<'_>, g: Real) -> Real {
    let half = 0.5 * sim.params().config().box_len[1];
    sim.positions()
        .iter()
        .enumerate()
        .map(|(i, p)| sim.mass(i) * g * if p.y < half { 1.0 } else { -1.0 })
        .sum()
}

#[test]
fn reverse_poiseuille_changes_momentum_at_its_exact_rate() {
    let g = 0.3;
    let mut cfg = Config::reduced(9);
    cfg.body = BodyForce::ReversePoiseuille { g };
    cfg.masses = [1.0, 1.3, 1.0, 1.0];
    let lattice = with_chains(solvent([9, 10, 9], 0.2), 2, 6);
    let mut sim = lattice_sim(cfg, &lattice);
    let dt = cfg.dt;
    let mut imbalanced = 0;
    for _ in 0..400 {
        let (p0, b0) = (momentum(&sim), rp_force(&sim, g));
        sim.step().expect("stable");
        let (p1, b1) = (momentum(&sim), rp_force(&sim, g));
        // Velocity Verlet: v(t+dt) = v + dt/2 (a(t) + a(t+dt)); pair forces cancel.
        let want = 0.5 * dt * (b0 + b1);
        let tol = if SINGLE { 1e-4 } else { 1e-12 } * scale(&sim) + 1e-6 * want.abs();
        assert!(
            (p1.x - p0.x - want).abs() < tol,
            "dPx {} expected {want}",
            p1.x - p0.x
        );
        assert!(
            (p1.y - p0.y).abs() < tol && (p1.z - p0.z).abs() < tol,
            "dPy, dPz must vanish"
        );
        if b0 != 0.0 {
            imbalanced += 1;
        }
    }
    // Masses differ and particles cross Ly/2, so the rate is not identically zero.
    assert!(imbalanced > 0);
}

#[test]
fn forces_are_galilean_invariant() {
    for noise in NoiseVariant::ALL {
        let mut cfg = Config::reduced(9);
        cfg.noise = noise;
        let lattice = with_chains(solvent([9, 9, 9], 0.2), 1, 8);
        let a = lattice_sim(cfg, &lattice);
        let u = Vec3::new(3.0, -1.5, 0.7);
        let moved: Vec<Particle> = (0..a.len())
            .map(|i| Particle {
                id: a.ids()[i],
                kind: a.kinds()[i],
                pos: a.positions()[i],
                vel: a.velocities()[i] + u,
            })
            .collect();
        let b = particle_sim(
            &cfg,
            &moved,
            &[sdpd::Chain {
                first: a.ids()[a.chains()[0].first as usize],
                len: 8,
            }],
        )
        .expect("build");
        let fmax = a.forces().iter().map(|f| f.norm()).fold(0.0, Real::max);
        let tol = if SINGLE { 1e-4 } else { 1e-10 } * fmax;
        for (fa, fb) in a.forces().iter().zip(b.forces()) {
            assert!(
                (fa - fb).norm() < tol,
                "{noise:?}: force {fa:?} vs {fb:?} after a boost"
            );
        }
    }
}

#[test]
fn zero_temperature_draws_no_noise() {
    let mut cfg = Config::reduced(9);
    cfg.kt = 0.0;
    let lattice = solvent([9, 9, 9], 0.2);
    let base = lattice_sim(cfg, &lattice);
    let parts: Vec<Particle> = (0..base.len())
        .map(|i| Particle {
            id: base.ids()[i],
            kind: 0,
            pos: base.positions()[i],
            vel: Vec3::new(0.1 * (i % 7) as Real, 0.0, -0.05 * (i % 3) as Real),
        })
        .collect();
    let run = |seed: u64, kt: Real| {
        let mut c = cfg;
        c.seed = seed;
        c.kt = kt;
        let mut s = particle_sim(&c, &parts, &[]).expect("build");
        s.run(50).expect("stable");
        s.state_hash()
    };
    // At kT = 0 the seed cannot matter: no random number is drawn.
    assert_eq!(run(1, 0.0), run(2, 0.0));
    // With noise it does (so the comparison above can fail).
    assert_ne!(run(1, 1.0), run(2, 1.0));
}

/// Total energy (kinetic + the equation of state's internal energy) of an
/// inviscid, noiseless fluid is conserved up to the integrator's second-order
/// error: halving dt divides the drift by about 4.
#[test]
fn energy_is_conserved_to_second_order_without_friction_and_noise() {
    let drift = |dt: Real| {
        // Thermal velocities at kT = 1, then no friction and no noise.
        let mut cfg = Config::reduced(10);
        cfg.dt = dt;
        let mut sim = lattice_sim(cfg, &solvent([10, 10, 10], 0.1));
        cfg.kt = 0.0;
        cfg.eta = 0.0;
        sim.set_params(sdpd::Params::new(&cfg).unwrap()).unwrap();
        let (k0, e0) = observe::energy(&sim);
        sim.run((2.0 / dt) as u64).expect("stable");
        let (_, e1) = observe::energy(&sim);
        ((e1 - e0) / k0).abs()
    };
    let (a, b) = (drift(0.01), drift(0.005));
    println!("relative energy drift over 2 time units: dt 0.01: {a:.3e}, dt 0.005: {b:.3e}");
    if !SINGLE {
        assert!(a < 1e-4, "drift {a}");
        assert!(
            a / b > 3.0 && a / b < 5.5,
            "drift ratio {} for halved dt, expected ~4",
            a / b
        );
    } else {
        assert!(a < 1e-2, "drift {a}");
    }
}
