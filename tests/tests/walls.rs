//! Planar walls of frozen particles ([`sdpd::Walls`]): plane Poiseuille (2D and
//! 3D) and Couette flows at kT = 0 against their analytic profiles (steady and
//! start-up), the slip of the frozen-particle wall measured, the temperature at
//! kT > 0 next to walls, the reflection safety net, and the build rules.
//!
//! Reduced units (`eta = 5`, `rho0 = 1`, `c = 10`, Lucy `h = 2.7`), lattice spacing 1:
//! a channel of `H` fluid rows between walls of 3 rows each (3 >= h), 9 sites along x
//! (and z in 3D). As in the reverse-Poiseuille tests (`flow.rs`), at kT = 0 the
//! lattice stays intact and the flow sees the lattice-sum viscosity `eta_eff`
//! ([`sdpd::analytic::lattice_viscosity`]), within 1.5% of `eta` for the
//! espanol-revenga friction used here.

use sdpd::observe::{self, Slab};
use sdpd::scene::Lattice;
use sdpd::{BodyForce, BuildError, Config, Params, Particle, Real, Sim, Vec3, Walls};
use sdpd_tests::{lattice_sim, particle_sim, reduced_2d};

/// Wall rows on each side.
const NW: u32 = 3;

/// A channel of `h` fluid rows between two walls of `NW` rows moving at `u_lo`,
/// `u_hi`, in `dim` dimensions, with or without the velocity extrapolation.
fn channel(mut cfg: Config, h: u32, u: [Real; 2], extrapolate: bool) -> (Config, Lattice) {
    let ny = h + 2 * NW;
    let n = if cfg.dim == 2 { [9, ny, 1] } else { [9, ny, 9] };
    let lattice = Lattice::solvent(n, 1.0, 0.0);
    cfg.box_len = lattice.box_len();
    cfg.kinds = 2;
    cfg.walls = Some(Walls {
        kind: 1,
        lo: NW as Real,
        hi: (NW + h) as Real,
        u_lo: u[0],
        u_hi: u[1],
        extrapolate,
        repulsion: 0.0,
    });
    (cfg, lattice)
}

/// The wall particles (kind 1, at rest) of a 2D `lattice` walled by `w`.
fn wall_particles(lattice: &Lattice, w: &Walls) -> Vec<Particle> {
    (0..lattice.sites())
        .map(|k| (k, lattice.site(k)))
        .filter(|(_, s)| {
            let y = s[1] as Real + 0.5;
            y < w.lo || y >= w.hi
        })
        .map(|(k, s)| Particle {
            id: k as u32,
            kind: 1,
            pos: Vec3::new(s[0] as Real + 0.5, s[1] as Real + 0.5, 0.0),
            vel: Vec3::zeros(),
        })
        .collect()
}

/// The mean `v_x` of each fluid row (one slab per lattice row).
fn fluid_profile(sim: &Sim<'_>, h: u32) -> Vec<Slab> {
    let ny = (h + 2 * NW) as usize;
    let mut slabs = vec![Slab::default(); ny];
    observe::profile(sim, &mut slabs);
    slabs[NW as usize..(NW + h) as usize].to_vec()
}

/// Least-squares fit of `v = a + b y + c y^2`.
fn fit_quadratic(s: &[Slab]) -> [f64; 3] {
    let mut m = [[0.0f64; 4]; 3];
    for p in s {
        let (y, v) = (p.y as f64, p.vx as f64);
        let row = [1.0, y, y * y];
        for i in 0..3 {
            for j in 0..3 {
                m[i][j] += row[i] * row[j];
            }
            m[i][3] += row[i] * v;
        }
    }
    // Gauss-Jordan on the 3x3 normal equations.
    for c in 0..3 {
        let p = m[c][c];
        for j in 0..4 {
            m[c][j] /= p;
        }
        for r in 0..3 {
            if r != c {
                let f = m[r][c];
                for j in 0..4 {
                    m[r][j] -= f * m[c][j];
                }
            }
        }
    }
    [m[0][3], m[1][3], m[2][3]]
}

/// Poiseuille between walls at kT = 0: run `t_end` (in decay times `tau =
/// H^2/(pi^2 nu)`) from rest, returning the configuration, `eta_eff` and the
/// fluid rows.
fn poiseuille(dim: u8, h: u32, t_end: Real, extrapolate: bool) -> (Config, Real, Vec<Slab>) {
    let base = if dim == 2 {
        reduced_2d([9.0, 9.0])
    } else {
        Config::reduced(9)
    };
    let (mut cfg, lattice) = channel(base, h, [0.0, 0.0], extrapolate);
    cfg.kt = 0.0;
    cfg.dt = 0.01;
    let hh = h as Real;
    // v_max = rho g H^2 / (8 eta) = 0.2 (Mach 0.02).
    let g = 0.2 * 8.0 * cfg.eta / (cfg.eos.rho0 * hh * hh);
    cfg.body = BodyForce::Constant(Vec3::new(g, 0.0, 0.0));
    let eta_eff = sdpd::analytic::lattice_viscosity(&cfg);
    let mut sim = lattice_sim(cfg, &lattice);
    let tau = hh * hh * cfg.eos.rho0 / (std::f64::consts::PI as Real).powi(2) / eta_eff;
    sim.run((t_end * tau / cfg.dt).round() as u64)
        .expect("stable");
    assert_eq!(sim.wall_reflections(), 0, "the safety net was used");
    let rows = fluid_profile(&sim, h);
    (cfg, eta_eff, rows)
}

/// The measured slip lengths (dx) of the frozen wall and of the extrapolated one.
const SLIP: [(bool, f64, f64); 2] = [(false, 0.45, 0.75), (true, 0.1, 0.35)];

#[test]
fn poiseuille_between_walls_matches_the_analytic_profile_2d() {
    for (extrapolate, slip_lo, slip_hi) in SLIP {
        poiseuille_profile(2, 20, extrapolate, slip_lo, slip_hi);
    }
}

#[test]
fn poiseuille_between_walls_matches_the_analytic_profile_3d() {
    for (extrapolate, slip_lo, slip_hi) in SLIP {
        poiseuille_profile(3, 12, extrapolate, slip_lo, slip_hi);
    }
}

fn poiseuille_profile(dim: u8, h: u32, extrapolate: bool, slip_lo: f64, slip_hi: f64) {
    let (cfg, eta_eff, rows) = poiseuille(dim, h, 8.0, extrapolate);
    let w = cfg.walls.unwrap();
    let g = match cfg.body {
        BodyForce::Constant(g) => g.x,
        _ => unreachable!(),
    };
    let [a, b, c] = fit_quadratic(&rows);
    // The fitted parabola's zeros are the planes where the fluid's velocity
    // extrapolates to the wall's: the slip length is how far beyond the surface.
    let disc = (b * b - 4.0 * a * c).sqrt();
    let (z0, z1) = ((-b + disc) / (2.0 * c), (-b - disc) / (2.0 * c));
    let (z0, z1) = (z0.min(z1), z0.max(z1));
    let slip = 0.5 * ((w.lo as f64 - z0) + (z1 - w.hi as f64));
    let vmax = cfg.eos.rho0 * g * (h * h) as Real / (8.0 * eta_eff);
    let peak = rows.iter().map(|s| s.vx).fold(0.0, Real::max);
    let mut worst: Real = 0.0;
    for s in &rows {
        let want = sdpd::analytic::channel_vx(cfg.eos.rho0, g, eta_eff, w.lo, w.hi, s.y);
        worst = worst.max((s.vx - want).abs() / vmax);
    }
    // The same parabola between the planes of zero velocity, z0 and z1.
    let (lo, hi) = (z0 as Real, z1 as Real);
    let mut worst_eff: Real = 0.0;
    for s in &rows {
        let want = sdpd::analytic::channel_vx(cfg.eos.rho0, g, eta_eff, lo, hi, s.y);
        worst_eff = worst_eff.max((s.vx - want).abs() / vmax);
    }
    println!(
        "{dim}D Poiseuille H = {h}, extrapolate {extrapolate}: zeros at {z0:.3}, {z1:.3} (walls {}, {}), slip {slip:.3} dx, \
         peak {peak:.5} vs v_max {vmax:.5}, worst row {:.2}% of v_max (with the slip {:.2}%)",
        w.lo,
        w.hi,
        100.0 * worst,
        100.0 * worst_eff
    );
    // Measured: the frozen wall's no-slip planes lie 0.60 dx beyond the surfaces,
    // close to the first row of wall particles (0.5 dx); the extrapolation brings
    // them to 0.23 dx (its factor is capped at 1.5). The same on both walls.
    assert!(
        (z0 + z1 - (w.lo + w.hi) as f64).abs() < 0.02,
        "asymmetric: {z0}, {z1}"
    );
    assert!(slip > slip_lo && slip < slip_hi, "slip length {slip} dx");
    // With it, the profile is the Newtonian parabola with the lattice viscosity.
    assert!(
        worst_eff < 0.01,
        "profile off by {:.2}% of v_max",
        100.0 * worst_eff
    );
}

#[test]
fn poiseuille_start_up_follows_its_series() {
    let h = 20;
    let (cfg, eta_eff, rows) = poiseuille(2, h, 0.25, false);
    let w = cfg.walls.unwrap();
    let g = match cfg.body {
        BodyForce::Constant(g) => g.x as f64,
        _ => unreachable!(),
    };
    // At the measured no-slip planes (slip 0.6 dx, see above), a quarter of the
    // slowest mode's decay time after the start from rest.
    let (lo, hi) = (w.lo as f64 - 0.6, w.hi as f64 + 0.6);
    let nu = eta_eff as f64 / cfg.eos.rho0 as f64;
    let hh = hi - lo;
    let tau = hh * hh / (std::f64::consts::PI.powi(2) * nu);
    let steps = (0.25 * (h * h) as f64 * cfg.eos.rho0 as f64
        / (std::f64::consts::PI.powi(2) * eta_eff as f64)
        / cfg.dt as f64)
        .round();
    let t = steps * cfg.dt as f64;
    let rho = cfg.eos.rho0 as f64;
    let vmax = rho * g * hh * hh / (8.0 * eta_eff as f64);
    let mut worst: f64 = 0.0;
    for s in &rows {
        let want = sdpd::analytic::channel_startup_vx(
            rho,
            g,
            eta_eff as f64,
            0.0,
            0.0,
            lo,
            hi,
            s.y as f64,
            t,
            200,
        );
        worst = worst.max((s.vx as f64 - want).abs() / vmax);
    }
    println!(
        "start-up at t = {:.3} tau: centre {:.5}, worst row {:.2}% of v_max",
        t / tau,
        rows[h as usize / 2].vx,
        100.0 * worst
    );
    assert!(
        worst < 0.02,
        "start-up off by {:.2}% of v_max",
        100.0 * worst
    );
}

#[test]
fn couette_between_walls_is_linear_with_the_wall_velocities() {
    for (extrapolate, slip_lo, slip_hi) in SLIP {
        couette_profile(extrapolate, slip_lo, slip_hi);
    }
}

fn couette_profile(extrapolate: bool, slip_lo: f64, slip_hi: f64) {
    let h = 16;
    let (mut cfg, lattice) = channel(reduced_2d([9.0, 9.0]), h, [-0.1, 0.1], extrapolate);
    cfg.kt = 0.0;
    cfg.dt = 0.01;
    let eta_eff = sdpd::analytic::lattice_viscosity(&cfg);
    let mut sim = lattice_sim(cfg, &lattice);
    let tau = (h * h) as Real / (std::f64::consts::PI as Real).powi(2) / eta_eff;
    sim.run((8.0 * tau / cfg.dt) as u64).expect("stable");
    assert_eq!(sim.wall_reflections(), 0);
    let rows = fluid_profile(&sim, h);
    // Least-squares line; its values at the planes where it meets the walls'
    // velocities give the slip.
    let n = rows.len() as f64;
    let (sy, sv) = rows
        .iter()
        .fold((0.0, 0.0), |(a, b), s| (a + s.y as f64, b + s.vx as f64));
    let (my, mv) = (sy / n, sv / n);
    let (sxy, sxx) = rows.iter().fold((0.0, 0.0), |(a, b), s| {
        let dy = s.y as f64 - my;
        (a + dy * (s.vx as f64 - mv), b + dy * dy)
    });
    let slope = sxy / sxx;
    let (z0, z1) = (my + (-0.1 - mv) / slope, my + (0.1 - mv) / slope);
    let w = cfg.walls.unwrap();
    let slip = 0.5 * ((w.lo as f64 - z0) + (z1 - w.hi as f64));
    let mut worst: f64 = 0.0;
    for s in &rows {
        let line = mv + slope * (s.y as f64 - my);
        worst = worst.max((s.vx as f64 - line).abs() / 0.1);
    }
    println!(
        "Couette H = {h}, extrapolate {extrapolate}: velocity -0.1 at {z0:.3}, 0.1 at {z1:.3}, slip {slip:.3} dx, \
         worst row off the line {:.3}% of u",
        100.0 * worst
    );
    assert!(mv.abs() < 1e-4, "mean flow {mv}");
    assert!(worst < 0.005, "not linear: {:.3}% of u", 100.0 * worst);
    // The same slip as the Poiseuille flow's (0.65 and 0.21 dx measured).
    assert!(slip > slip_lo && slip < slip_hi, "slip length {slip} dx");
}

/// The walls' repulsion in the kT > 0 scenes: 20 kT/dx (`Walls::repulsion`).
const REPULSION: Real = 20.0;

/// A kT = 1 channel of `h` rows between walls moving at `u`, run 1000 steps to
/// settle, then `samples` x 10 steps: the fluid's peculiar temperature per axis
/// (velocities less the steady profile; mean and block error) and the uses of the
/// safety net in the sampled steps.
fn thermal_channel(
    h: u32,
    u: [Real; 2],
    extrapolate: bool,
    repulsion: Real,
    samples: usize,
) -> ([(f64, f64); 2], (f64, f64), u64, Sim<'static>) {
    let (mut cfg, lattice) = channel(reduced_2d([9.0, 9.0]), h, u, extrapolate);
    if let Some(w) = &mut cfg.walls {
        w.repulsion = repulsion;
    }
    let p = Params::new(&cfg).unwrap();
    let mut sim = lattice_sim(cfg, &lattice);
    sim.run(1000).expect("stable");
    let before = sim.wall_reflections();
    let mut t = [Vec::new(), Vec::new()];
    let mut peculiar_y = Vec::new();
    let mut flow = vec![observe::FlowSlab::default(); h as usize];
    for _ in 0..samples {
        sim.run(10).expect("stable");
        peculiar_y.push(observe::peculiar_temperature(&sim, 1, &mut flow)[1] as f64);
        let mut sum = [0.0f64; 2];
        let mut count = 0;
        for (i, (x, v)) in sim.positions().iter().zip(sim.velocities()).enumerate() {
            if sim.kinds()[i] == 1 {
                continue;
            }
            let vx = v.x - sdpd::analytic::walls_vx(&p, x.y);
            let m = sim.mass(i) as f64;
            sum[0] += m * (vx as f64).powi(2);
            sum[1] += m * (v.y as f64).powi(2);
            count += 1;
        }
        for a in 0..2 {
            t[a].push(sum[a] / count as f64);
        }
    }
    let temps = [0, 1].map(|a| sdpd_tests::block_mean(&t[a], 10));
    let peculiar = sdpd_tests::block_mean(&peculiar_y, 10);
    (temps, peculiar, sim.wall_reflections() - before, sim)
}

#[test]
fn fluid_next_to_walls_keeps_the_set_temperature_per_axis() {
    // Resting walls and a moving pair (Couette), with the walls' repulsion: the
    // fluid's peculiar temperature (velocities minus the steady profile) is kT on
    // each axis, and no particle reaches the safety net.
    let h = 12;
    for (u, extrapolate) in [
        ([0.0, 0.0], false),
        ([-0.1, 0.1], false),
        ([-0.1, 0.1], true),
    ] {
        let (temps, peculiar, used, sim) = thermal_channel(h, u, extrapolate, REPULSION, 200);
        for (a, (m, e)) in temps.into_iter().enumerate() {
            println!(
                "walls moving at {u:?}: T_{} = {m:.4} +- {e:.4}",
                ["x", "y"][a]
            );
            assert!((m - 1.0).abs() < 0.03 + 4.0 * e, "T_{a} = {m} +- {e}");
        }
        assert_eq!(used, 0, "the safety net was used {used} times");
        // The observables leave the walls out: their kind has no temperature, and
        // the fluid's peculiar T_y (sdpd::observe, one slab a row) is kT.
        assert_eq!(observe::kind_temperatures(&sim)[1], 0.0);
        let (m, e) = peculiar;
        assert!((m - 1.0).abs() < 0.03 + 4.0 * e, "peculiar T_y {m} +- {e}");
    }
}

#[test]
fn without_the_repulsion_thermal_particles_slip_through_the_wall() {
    // Why the repulsion is there: SPH pairs repel weakly at short range (the Lucy
    // kernel's `F r` vanishes at contact), so at kT = 1 a few fluid particles per
    // thousand steps pass the first row of wall particles and are reflected.
    // Measured: 45 in 3000 steps of 108 particles (1.4e-4 per particle and step)
    // in 2D, 1.8e-4 in 3D; with the repulsion of 20 kT/dx none in 30,000 steps (2D)
    // and 6000 (3D). Neither changes the temperature.
    let h = 12;
    let (temps, _, used, _) = thermal_channel(h, [-0.1, 0.1], false, 0.0, 300);
    let rate = used as f64 / (3000.0 * (9 * h) as f64);
    println!("without repulsion: {used} reflections ({rate:.1e} per particle and step)");
    assert!(used > 0 && rate < 5e-4, "{used} reflections");
    for (m, e) in temps {
        assert!((m - 1.0).abs() < 0.03 + 4.0 * e, "T = {m} +- {e}");
    }
}

#[test]
fn the_repulsion_pushes_along_the_normal_within_half_a_spacing() {
    // Fluid particles at several distances d from each wall surface: the forces
    // with the repulsion A less those without it are A (1 - 2 d/dx) along the
    // normal within dx/2 of a surface, and exactly zero elsewhere.
    let (mut cfg, lattice) = channel(reduced_2d([9.0, 9.0]), 8, [0.0, 0.0], false);
    cfg.kt = 0.0;
    let w = cfg.walls.unwrap();
    let mut ps = wall_particles(&lattice, &w);
    let ds: [Real; 5] = [0.02, 0.1, 0.3, 0.5, 1.5];
    for (k, &d) in ds.iter().enumerate() {
        for (top, y) in [(false, w.lo + d), (true, w.hi - d)] {
            ps.push(Particle {
                id: 10_000 + 2 * k as u32 + top as u32,
                kind: 0,
                pos: Vec3::new(1.5 + 1.5 * k as Real, y, 0.0),
                vel: Vec3::zeros(),
            });
        }
    }
    let a = 7.0;
    let forces = |repulsion: Real| {
        let mut c = cfg;
        c.walls = Some(Walls { repulsion, ..w });
        let sim = particle_sim(&c, &ps, &[]).expect("valid");
        (
            sim.forces().to_vec(),
            sim.kinds().to_vec(),
            sim.positions().to_vec(),
        )
    };
    let (with, kinds, pos) = forces(a);
    let (without, _, _) = forces(0.0);
    for i in 0..with.len() {
        let df = with[i] - without[i];
        if kinds[i] == 1 {
            assert_eq!(df, Vec3::zeros(), "wall particle {i}");
            continue;
        }
        let (d_lo, d_hi) = (pos[i].y - w.lo, w.hi - pos[i].y);
        let want = if d_lo < 0.5 {
            a * (1.0 - 2.0 * d_lo)
        } else if d_hi < 0.5 {
            -a * (1.0 - 2.0 * d_hi)
        } else {
            0.0
        };
        assert_eq!(df.x, 0.0);
        assert!(
            (df.y - want).abs() <= 16.0 * Real::EPSILON * a,
            "at y = {}: {} against {want}",
            pos[i].y,
            df.y
        );
    }
}

#[test]
fn wall_particles_keep_their_velocity_and_move_with_it() {
    let (cfg, lattice) = channel(reduced_2d([9.0, 9.0]), 8, [-0.1, 0.2], false);
    let mut sim = lattice_sim(cfg, &lattice);
    let before: Vec<(Vec3, Vec3)> = sim
        .positions()
        .iter()
        .zip(sim.velocities())
        .map(|(p, v)| (*p, *v))
        .collect();
    let steps = 50;
    sim.run(steps).expect("stable");
    let lx = cfg.box_len[0];
    for (i, (p0, v0)) in before.iter().enumerate() {
        if sim.kinds()[i] != 1 {
            continue;
        }
        let (p, v) = (sim.positions()[i], sim.velocities()[i]);
        assert_eq!(v, *v0, "wall particle {i} changed velocity");
        assert_eq!(p.y, p0.y, "wall particle {i} moved across");
        let want = (p0.x + v0.x * cfg.dt * steps as Real).rem_euclid(lx);
        assert!(
            (p.x - want).abs() < 1e-4,
            "wall particle {i} at {} not {want}",
            p.x
        );
    }
}

#[test]
fn a_fluid_particle_that_crosses_a_wall_is_reflected_and_counted() {
    // One fluid particle just above the bottom wall surface, flying into it faster
    // than the wall's pressure can stop it within one step.
    let (mut cfg, lattice) = channel(reduced_2d([9.0, 9.0]), 4, [0.0, 0.0], false);
    cfg.kt = 0.0;
    let w = cfg.walls.unwrap();
    let mut ps = wall_particles(&lattice, &w);
    let speed = 80.0;
    ps.push(Particle {
        id: 10_000,
        kind: 0,
        pos: Vec3::new(4.0, w.lo + 0.05, 0.0),
        vel: Vec3::new(0.0, -speed, 0.0),
    });
    let mut sim = particle_sim(&cfg, &ps, &[]).expect("valid");
    sim.step().expect("stable");
    let i = sim.len() - 1;
    let (p, v) = (sim.positions()[i], sim.velocities()[i]);
    println!("after one step: y = {}, v_y = {}", p.y, v.y);
    assert_eq!(sim.wall_reflections(), 1);
    assert!(p.y >= w.lo - 0.5 && p.y < w.hi + 0.5, "y = {}", p.y);
    assert!(v.y > 0.0, "v_y = {}", v.y);
}

#[test]
fn walls_are_checked_when_built() {
    let (cfg, _) = channel(reduced_2d([9.0, 9.0]), 8, [0.0, 0.1], false);
    let w = cfg.walls.unwrap();
    let fluid = |y: Real| Particle {
        id: 1,
        kind: 0,
        pos: Vec3::new(1.0, y, 0.0),
        vel: Vec3::zeros(),
    };
    let wall = |y: Real, u: Real| Particle {
        id: 2,
        kind: 1,
        pos: Vec3::new(1.0, y, 0.0),
        vel: Vec3::new(u, 0.0, 0.0),
    };
    let rule = |ps: &[Particle]| match particle_sim(&cfg, ps, &[]) {
        Err(BuildError::Wall { rule, .. }) => rule,
        other => panic!("built: {other:?}"),
    };
    assert!(rule(&[fluid(w.lo - 0.5)]).starts_with("a fluid particle inside a wall"));
    assert!(rule(&[wall(w.lo + 0.5, 0.0)]).starts_with("a wall particle between"));
    assert!(rule(&[wall(w.hi + 0.5, 0.0)]).starts_with("a wall particle not moving"));
    assert!(particle_sim(&cfg, &[fluid(w.lo + 0.5), wall(w.hi + 0.5, 0.1)], &[]).is_ok());
    // Parameters: a wall thinner than the support, a kind not in use.
    let mut bad = cfg;
    bad.walls = Some(Walls { lo: 2.0, ..w });
    let e = Params::new(&bad).unwrap_err();
    assert!(format!("{e}").contains("walls.lo"), "{e}");
    bad.walls = Some(Walls { kind: 2, ..w });
    assert!(format!("{}", Params::new(&bad).unwrap_err()).contains("walls.kind"));
    // A scene whose chain falls on wall rows.
    let l = Lattice {
        chains: 1,
        beads: 20,
        placement: sdpd::scene::Placement::Packed,
        bead_kind: 0,
        ..Lattice::solvent([9, 14, 1], 1.0, 0.0)
    };
    let mut c = cfg;
    c.box_len = l.box_len();
    c.walls = Some(Walls {
        lo: 3.0,
        hi: 11.0,
        ..w
    });
    let p = Params::new(&c).unwrap();
    let store = sdpd_tests::leak(l.sizes(p.cells()));
    match l.build(p, store.view(), 0.0) {
        Err(sdpd::scene::SetupError::Scene(sdpd::scene::SceneError::ChainInWall { chain: 0 })) => {}
        other => panic!("{other:?}"),
    }
}
