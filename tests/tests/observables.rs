//! The core's measurements against hand calculations and exact answers: the
//! Irving-Kirkwood slab stress of a hand-placed pair, the momentum balance of
//! reverse-Poiseuille flow, the peculiar temperature of a sheared flow, Rouse modes
//! of a pure cosine chain, and the structure factor of a dimer.

use sdpd::kernel::Kernel;
use sdpd::observe::{self, FlowSlab, StressSlab};
use sdpd::{BodyForce, Chain, Config, Particle, Real, Vec3};
use sdpd_tests::{SINGLE, lattice_sim, particle_sim, reduced_2d, solvent};

fn at(id: u32, kind: u8, x: Real, y: Real, z: Real) -> Particle {
    Particle {
        id,
        kind,
        pos: Vec3::new(x, y, z),
        vel: Vec3::zeros(),
    }
}

#[test]
fn slab_stress_of_a_hand_placed_pair() {
    let mut cfg = Config::reduced(9);
    cfg.kt = 0.0;
    // Particle 0 at y = 2.5, particle 1 at y = 4.0: the segment spans slab 0 over
    // [2.5, 3] and slab 1 over [3, 4]: shares 1/3 and 2/3 with 3 slabs of width 3.
    let parts = [at(0, 0, 4.0, 2.5, 4.0), at(1, 0, 4.6, 4.0, 4.0)];
    let sim = particle_sim(&cfg, &parts, &[]).unwrap();
    // By hand: d = W(0) + W(r), p = p0 (m d / rho0)^7 + b, f_10 = 2 p/d^2 F(r) r_10.
    let k = Kernel::new(cfg.kernel, cfg.support, 3);
    let r10 = Vec3::new(0.6, 1.5, 0.0);
    let r = r10.norm();
    let d = k.w(0.0) + k.w(r);
    let p = cfg.eos.pressure(cfg.masses[0] * d);
    let f10 = r10 * (2.0 * p / (d * d) * k.f(r));
    let m = r10 * f10.transpose();
    let mut slabs = [StressSlab::default(); 3];
    observe::stress_profile(&sim, &mut slabs);
    let tol = if SINGLE { 1e-5 } else { 1e-12 } * m.norm();
    assert!(
        (slabs[0].virial - m / 3.0).norm() < tol,
        "slab 0: {:?} vs {:?}",
        slabs[0].virial,
        m / 3.0
    );
    assert!((slabs[1].virial - m * (2.0 / 3.0)).norm() < tol, "slab 1");
    assert!(slabs[2].virial.norm() == 0.0);
    // At rest: no kinetic part; stress = -virial / volume.
    assert_eq!(slabs[0].kinetic.norm(), 0.0);
    assert!((slabs[1].stress() + m * (2.0 / 3.0) / (9.0 * 3.0 * 9.0)).norm() < tol);
    // The pair repels (p > 0 at this density? p < 0 here: d < rho0, b = -p0): the
    // sign of the virial follows the pressure.
    assert_eq!(m[(1, 1)] > 0.0, p > 0.0);
}

#[test]
fn fene_bond_virial_is_shared_too() {
    let mut cfg = Config::reduced(9);
    cfg.kt = 0.0;
    cfg.eos.b = 0.0;
    // Far from each other's kernels? No: a bond of 1.2 is inside the support, so the
    // virial is pair + bond; subtract the pair part computed without the bond.
    let parts = [at(0, 1, 4.0, 1.0, 4.0), at(1, 1, 4.0, 2.2, 4.0)];
    let bonded = particle_sim(&cfg, &parts, &[Chain { first: 0, len: 2 }]).unwrap();
    let free = particle_sim(&cfg, &parts, &[]).unwrap();
    let (mut a, mut b) = ([StressSlab::default(); 9], [StressSlab::default(); 9]);
    observe::stress_profile(&bonded, &mut a);
    observe::stress_profile(&free, &mut b);
    // FENE on 1 from 0: -k r_10 / (1 - (r/R0)^2), r_10 = (0, 1.2, 0); slabs of width 1:
    // [2.2, 1.0] covers slab 1 fully (1/1.2) and slab 2 over 0.2 (0.2/1.2).
    let r = 1.2 as Real;
    let fyy = -cfg.fene.k * r * r / (1.0 - r * r / (cfg.fene.r0 * cfg.fene.r0));
    let got1 = a[1].virial[(1, 1)] - b[1].virial[(1, 1)];
    let got2 = a[2].virial[(1, 1)] - b[2].virial[(1, 1)];
    let tol = if SINGLE { 1e-4 } else { 1e-10 } * fyy.abs();
    assert!(
        (got1 - fyy / 1.2).abs() < tol,
        "slab 1: {got1} vs {}",
        fyy / 1.2
    );
    assert!(
        (got2 - fyy * 0.2 / 1.2).abs() < tol,
        "slab 2: {got2} vs {}",
        fyy * 0.2 / 1.2
    );
}

#[test]
fn reverse_poiseuille_shear_stress_balances_the_body_force() {
    // Steady reverse-Poiseuille flow at kT = 0 (as in flow.rs): sigma_xy = rho g (L/4 - y)
    // whatever the fluid (momentum balance). Measured: within 0.1% of rho g L/4.
    let (lx, ly) = (9u32, 40u32);
    let l = ly as Real;
    let g: Real = 0.025;
    let mut cfg = reduced_2d([lx as Real, l]);
    cfg.kt = 0.0;
    cfg.dt = 0.01;
    cfg.body = BodyForce::ReversePoiseuille { g };
    let mut sim = lattice_sim(cfg, &solvent([lx, ly, 1], 0.0));
    sim.run(5500).expect("stable");
    let mut slabs = vec![StressSlab::default(); 20];
    observe::stress_profile(&sim, &mut slabs);
    let rho = 1.0; // one particle of mass 1 per unit area
    let scale = rho * g * l / 4.0;
    let mut worst: Real = 0.0;
    for s in &slabs {
        let want = if s.y < l / 2.0 {
            rho * g * (l / 4.0 - s.y)
        } else {
            -rho * g * (3.0 * l / 4.0 - s.y)
        };
        worst = worst.max((s.tau_xy() - want).abs() / scale);
        println!(
            "y = {:5.1}  tau_xy = {:+.5}  rho g (L/4 - y) = {:+.5}",
            s.y,
            s.tau_xy(),
            want
        );
    }
    println!("worst deviation {:.2}% of rho g L/4", 100.0 * worst);
    assert!(
        worst < 0.03,
        "momentum balance off by {:.2}% of rho g L / 4",
        100.0 * worst
    );
}

#[test]
fn peculiar_temperature_removes_a_shear_flow() {
    // Three slabs of width 3 along y in a 9^3 box, four particles at each slab's
    // centre: v = (gamma y, 0, 0) + thermal velocities (+-a, +-b, +-c) that sum to
    // zero in each slab. The slab means are then exactly gamma y, and the peculiar
    // temperature is sum d^2 / (N - S) = 12 a^2 / 9 per axis; the plain kinetic
    // temperature also counts the flow along x.
    let cfg = Config::reduced(9);
    let (gamma, a, b, c): (Real, Real, Real, Real) = (0.4, 0.75, 0.5, 1.25);
    let signs = [
        [1.0, 1.0, 1.0],
        [-1.0, -1.0, 1.0],
        [1.0, -1.0, -1.0],
        [-1.0, 1.0, -1.0],
    ];
    let mut parts = Vec::new();
    for k in 0..3 {
        let y = 1.5 + 3.0 * k as Real;
        for (j, s) in signs.iter().enumerate() {
            let mut p = at(
                parts.len() as u32,
                0,
                1.0 + 2.0 * j as Real,
                y,
                2.0 + k as Real,
            );
            p.vel = Vec3::new(gamma * y + s[0] * a, s[1] * b, s[2] * c);
            parts.push(p);
        }
    }
    let sim = particle_sim(&cfg, &parts, &[]).unwrap();
    let mut slabs = [FlowSlab::default(); 3];
    let t = observe::peculiar_temperature(&sim, 1, &mut slabs);
    let tol: Real = if SINGLE { 1e-5 } else { 1e-12 };
    let want = [12.0 * a * a / 9.0, 12.0 * b * b / 9.0, 12.0 * c * c / 9.0];
    for ax in 0..3 {
        assert!(
            (t[ax] - want[ax]).abs() < tol,
            "T_{ax} = {} vs {}",
            t[ax],
            want[ax]
        );
    }
    for (k, s) in slabs.iter().enumerate() {
        let y = 1.5 + 3.0 * k as Real;
        assert!(
            (s.mean_v - Vec3::new(gamma * y, 0.0, 0.0)).norm() < tol,
            "slab {k}"
        );
        assert_eq!(s.mass, 4.0);
    }
    // The plain kinetic temperature includes the flow: along x the shear adds
    // 4 sum_k (gamma (y_k - 4.5))^2 / 11 = 8 (3 gamma)^2 / 11.
    let kin = observe::kinetic(&sim).temperature;
    let flow = 8.0 * (3.0 * gamma) * (3.0 * gamma) / 11.0;
    assert!(
        (kin[0] - (12.0 * a * a / 11.0 + flow)).abs() < tol,
        "kinetic T_x {}",
        kin[0]
    );
    assert!(kin[0] > t[0] + 0.5);
    // One slab: the mean flow is the centre-of-mass velocity, as `kinetic`.
    let mut one = [FlowSlab::default(); 1];
    let t1 = observe::peculiar_temperature(&sim, 1, &mut one);
    for ax in 0..3 {
        assert!((t1[ax] - kin[ax]).abs() < tol, "one slab, axis {ax}");
    }
}

#[test]
fn a_chain_across_the_boundary_is_drawn_in_one_piece() {
    // Beads at x = 8.0, 8.8, 0.6, 1.4 in a box of 9: unwrapped 8.0 .. 10.4, centre
    // of mass 9.2, shifted by -9 into the box: -1.0, -0.2, 0.6, 1.4.
    let cfg = Config::reduced(9);
    let xs = [8.0, 8.8, 0.6, 1.4];
    let parts: Vec<Particle> = (0..4).map(|i| at(i, 1, xs[i as usize], 4.0, 4.0)).collect();
    let sim = particle_sim(&cfg, &parts, &[Chain { first: 0, len: 4 }]).unwrap();
    let mut got = Vec::new();
    observe::for_each_unwrapped_centred(&sim, 0, |k, r| got.push((k, r)));
    let want = [-1.0, -0.2, 0.6, 1.4];
    let tol: Real = if SINGLE { 1e-5 } else { 1e-12 };
    assert_eq!(got.len(), 4);
    for (k, r) in &got {
        assert!((r.x - want[*k]).abs() < tol, "bead {k}: x = {}", r.x);
        assert_eq!((r.y, r.z), (4.0, 4.0));
    }
    let com: Real = got.iter().map(|(_, r)| r.x).sum::<Real>() / 4.0;
    assert!(
        (0.0..9.0).contains(&com),
        "centre of mass {com} outside the box"
    );
}

#[test]
fn rouse_modes_of_a_cosine_chain() {
    // r_n = A cos(q pi (n - 1/2) / N) x: X_p = A/2 for p = q, 0 otherwise (DCT-II
    // orthogonality), here for N = 12, q = 3, laid along x at y, z fixed.
    let (n, q, a) = (12u32, 3usize, 0.6 as Real);
    let cfg = Config::reduced(9);
    let parts: Vec<Particle> = (0..n)
        .map(|k| {
            let x = a * (q as Real * sdpd::math::PI * (k as Real + 0.5) / n as Real).cos();
            at(k, 1, 4.5 + x, 1.0 + 0.6 * k as Real, 4.5)
        })
        .collect();
    let sim = particle_sim(&cfg, &parts, &[Chain { first: 0, len: n }]).unwrap();
    let mut modes = [Vec3::zeros(); 8];
    observe::rouse_modes(&sim, 0, &mut modes);
    // The cosines come from the maths shim: micromath's are approximate.
    let tol = if SINGLE { 1e-5 } else { 1e-12 } + 4.0 * a * sdpd::math::ACCURACY;
    for (p, x) in modes.iter().enumerate() {
        let want = if p + 1 == q { a / 2.0 } else { 0.0 };
        assert!(
            (x.x - want).abs() < tol,
            "X_{} . x = {}, expected {want}",
            p + 1,
            x.x
        );
        assert!(x.z.abs() < tol);
    }
}

#[test]
fn structure_factor_of_a_dimer_and_its_limits() {
    let cfg = Config::reduced(9);
    let parts = [at(0, 1, 4.0, 4.0, 4.0), at(1, 1, 4.0, 5.1, 4.0)];
    let sim = particle_sim(&cfg, &parts, &[Chain { first: 0, len: 2 }]).unwrap();
    let ks = [1e-6, 0.5, 2.0, 7.0];
    let mut out = [0.0; 4];
    let mut scratch = [Vec3::zeros(); 2];
    assert!(observe::structure_factor(
        &sim,
        0,
        &ks,
        &mut scratch,
        &mut out
    ));
    for (k, s) in ks.iter().zip(out) {
        let x = k * 1.1;
        let want = 1.0 + x.sin() / x;
        let tol = 1e-5 + 4.0 * sdpd::math::ACCURACY;
        assert!((s - want).abs() < tol, "S({k}) = {s}, expected {want}");
    }
    // S(0) -> N; too small a scratch is refused.
    assert!((out[0] - 2.0).abs() < 1e-6 + 4.0 * sdpd::math::ACCURACY);
    assert!(!observe::structure_factor(
        &sim,
        0,
        &ks,
        &mut [Vec3::zeros(); 1],
        &mut out
    ));
}
