//! Lees-Edwards shear ([`sdpd::LeesEdwards`]): the sliding images in the cell
//! list (every pair within the support once, against a brute-force scan of the
//! sliding images), the steady linear profile and its start-up at kT = 0 with the
//! shear stress `eta gamma_dot`, and the peculiar temperature at kT > 0.
//!
//! Reduced units (`eta = 5`, `rho0 = 1`, `c = 10`, Lucy `h = 2.7`), lattice spacing 1.
//! At kT = 0 the lattice stays intact and the flow sees the lattice-sum viscosity
//! `eta_eff` ([`sdpd::analytic::lattice_viscosity`]).

use sdpd::cells::Shearing;
use sdpd::observe::{self, Slab, StressSlab};
use sdpd::{Config, LeesEdwards, Real, Sim, Vec3};
use sdpd_tests::{lattice_sim, reduced_2d, solvent};

/// Every pair within the support, by brute force over the sliding images.
fn brute(sim: &Sim<'_>, sh: &Shearing) -> Vec<(usize, usize, Vec3)> {
    let len = sim.params().config().box_len;
    let rc = sim.params().config().support;
    let pos = sim.positions();
    let mut out = Vec::new();
    for i in 0..pos.len() {
        for j in i + 1..pos.len() {
            let r = sh.min_image(pos[i] - pos[j], &len);
            if r.norm_squared() < rc * rc {
                out.push((i, j, r));
            }
        }
    }
    out
}

fn check_pairs(dim: u8) {
    let (mut cfg, n) = if dim == 2 {
        (reduced_2d([12.0, 9.0]), [12, 9, 1])
    } else {
        (Config::reduced(9), [12, 9, 9])
    };
    // No friction (the images' velocity jump would stir the lattice) and no
    // noise: the particles move a little under pressure while the images slide
    // through many offsets.
    cfg.eta = 0.0;
    cfg.kt = 0.0;
    cfg.dt = 0.01;
    cfg.shear = Some(LeesEdwards { gamma_dot: 3.1 });
    let mut sim = lattice_sim(cfg, &solvent(n, 0.45));
    let len = sim.params().config().box_len;
    for round in 0..12 {
        let sh = sim.shearing_at(sim.step_count()).unwrap();
        let mut got = Vec::new();
        sim.for_each_pair_force(|i, j, r, _| {
            let (a, b, r) = if i < j { (i, j, *r) } else { (j, i, -*r) };
            got.push((a, b, r));
        });
        let mut want = brute(&sim, &sh);
        got.sort_by_key(|x| (x.0, x.1));
        want.sort_by_key(|x| (x.0, x.1));
        assert_eq!(
            got.len(),
            want.len(),
            "{dim}D round {round}, offset {}: {} pairs visited, {} within the support",
            sh.offset,
            got.len(),
            want.len()
        );
        for (g, w) in got.iter().zip(&want) {
            assert_eq!((g.0, g.1), (w.0, w.1), "{dim}D offset {}", sh.offset);
            // The same separation up to rounding (the pass subtracts the image's
            // shift from r_i, the brute force from r_i - r_j).
            let tol = 64.0 * Real::EPSILON * len[0];
            assert!((g.2 - w.2).norm() < tol, "{dim}D: {g:?} vs {w:?}");
        }
        sim.run(7).expect("stable");
    }
}

#[test]
fn every_pair_across_the_sliding_boundary_is_visited_once() {
    check_pairs(2);
    check_pairs(3);
}

/// Mean `v_x` per lattice row.
fn rows(sim: &Sim<'_>, ny: usize) -> Vec<Slab> {
    let mut s = vec![Slab::default(); ny];
    observe::profile(sim, &mut s);
    s
}

#[test]
fn shear_flow_starts_up_as_its_series_and_becomes_linear_with_stress_eta_gamma_dot() {
    let (lx, ly) = (12u32, 20u32);
    let mut cfg = reduced_2d([lx as Real, ly as Real]);
    cfg.kt = 0.0;
    cfg.dt = 0.01;
    // The images slide at gamma_dot Ly = 0.2 (Mach 0.02).
    let gd = 0.2 / ly as Real;
    cfg.shear = Some(LeesEdwards { gamma_dot: gd });
    let eta_eff = sdpd::analytic::lattice_viscosity(&cfg);
    let mut sim = lattice_sim(cfg, &solvent([lx, ly, 1], 0.0));
    let l = ly as f64;
    let nu = eta_eff as f64 / cfg.eos.rho0 as f64;
    // Slowest mode: wavelength Ly, tau = Ly^2 / (4 pi^2 nu).
    let tau = l * l / (4.0 * std::f64::consts::PI.powi(2) * nu);
    // Start-up from rest: v = gd (y - L/2) + sum_n gd L/(n pi) sin(2 n pi y / L)
    // exp(-4 n^2 pi^2 nu t / L^2) (the sawtooth's sine series, decaying).
    let series = |y: f64, t: f64| {
        let mut v = gd as f64 * (y - l / 2.0);
        for n in 1..400 {
            let k = 2.0 * n as f64 * std::f64::consts::PI / l;
            v += gd as f64 * l / (n as f64 * std::f64::consts::PI)
                * (k * y).sin()
                * (-k * k * nu * t).exp();
        }
        v
    };
    let u = 0.5 * gd as f64 * l;
    let steps_quarter = (0.25 * tau / cfg.dt as f64).round() as u64;
    sim.run(steps_quarter).expect("stable");
    let t = sim.time() as f64;
    let mut worst: f64 = 0.0;
    for s in rows(&sim, ly as usize) {
        worst = worst.max((s.vx as f64 - series(s.y as f64, t)).abs() / u);
    }
    println!(
        "start-up at t = {:.3} tau: worst row {:.2}% of gd L/2",
        t / tau,
        100.0 * worst
    );
    assert!(
        worst < 0.03,
        "start-up off by {:.2}% of gd L/2",
        100.0 * worst
    );
    sim.run((8.0 * tau / cfg.dt as f64) as u64).expect("stable");
    let mut worst: f64 = 0.0;
    for s in rows(&sim, ly as usize) {
        let want = gd as f64 * (s.y as f64 - l / 2.0);
        worst = worst.max((s.vx as f64 - want).abs() / u);
    }
    let mut slabs = vec![StressSlab::default(); 4];
    observe::stress_profile(&sim, &mut slabs);
    let tau_xy: f64 = slabs.iter().map(|s| s.tau_xy() as f64).sum::<f64>() / 4.0;
    let want = (eta_eff * gd) as f64;
    println!(
        "steady: worst row {:.3}% of gd L/2, tau_xy {tau_xy:.6} vs eta_eff gd {want:.6}",
        100.0 * worst
    );
    assert!(worst < 0.005, "not linear: {:.3}% of gd L/2", 100.0 * worst);
    assert!(
        (tau_xy / want - 1.0).abs() < 0.02,
        "tau_xy {tau_xy} vs {want}"
    );
}

#[test]
fn peculiar_temperature_under_shear_is_kt_per_axis() {
    let (lx, ly) = (12u32, 16u32);
    let mut cfg = reduced_2d([lx as Real, ly as Real]);
    let gd = 0.3 / ly as Real;
    cfg.shear = Some(LeesEdwards { gamma_dot: gd });
    let mut sim = lattice_sim(cfg, &solvent([lx, ly, 1], 0.0));
    sim.run(1500).expect("stable");
    let mut t = [Vec::new(), Vec::new()];
    for _ in 0..200 {
        sim.run(10).expect("stable");
        let mut sum = [0.0f64; 2];
        for (i, (x, v)) in sim.positions().iter().zip(sim.velocities()).enumerate() {
            let m = sim.mass(i) as f64;
            let vx = v.x - gd * (x.y - 0.5 * ly as Real);
            sum[0] += m * (vx as f64).powi(2);
            sum[1] += m * (v.y as f64).powi(2);
        }
        for a in 0..2 {
            t[a].push(sum[a] / sim.len() as f64);
        }
    }
    for a in 0..2 {
        let (m, e) = sdpd_tests::block_mean(&t[a], 10);
        println!("T_{} = {m:.4} +- {e:.4}", ["x", "y"][a]);
        assert!((m - 1.0).abs() < 0.03 + 4.0 * e, "T_{a} = {m} +- {e}");
    }
}
