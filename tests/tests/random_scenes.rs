//! Random scenes, valid and invalid: building and stepping never panics and never
//! hangs (at most 20 steps), and every failure is a typed error.
//!
//! - Valid lattice scenes (every kernel, noise variant, normal method, body force,
//!   chains, 2D and 3D small boxes, time steps up to 3x the binding limit) are
//!   accepted by `Params::new`, populate and build; a step either succeeds or
//!   returns a `StepError` that leaves the last good state (same step, finite,
//!   densities positive).
//! - Random particle lists (outside the box, duplicate ids and positions, unknown
//!   kinds, chains over missing ids, bonds beyond R0) give a `BuildError` or a
//!   simulation that steps as above.
//! - One parameter of a valid scene set to NaN, an infinity, zero, a negative, a
//!   huge or a tiny value: `Params::new` names the field, or the scene builds and
//!   steps into typed errors.
//!
//! Longer fuzzing: `PROPTEST_CASES=5000 cargo test --release -p sdpd-tests --test
//! random_scenes` (docs/stability.md).

use proptest::prelude::*;
use proptest::test_runner::TestCaseError;
use sdpd::kernel::KernelKind;
use sdpd::noise::{NoiseVariant, NormalMethod};

/// The normal methods a valid scene may name: a micromath build refuses
/// box-muller (its approximate ln, sin and cos bias the variance).
fn valid_normals() -> Vec<NormalMethod> {
    NormalMethod::ALL
        .iter()
        .copied()
        .filter(|&m| !(sdpd::BACKEND == "micromath" && m == NormalMethod::BoxMuller))
        .collect()
}
use sdpd::HeapStore;
use sdpd::scene::{Lattice, Placement};
use sdpd::{
    BodyForce, Builder, Chain, Config, ParamError, Params, Particle, Real, Sim, StepError, Vec3,
};
use sdpd_tests::particle_sim;

/// The model without the box: equation of state, friction, noise, integrator.
#[derive(Clone, Copy, Debug)]
struct Model {
    gamma: f64,
    c: f64,
    b_over_p0: f64,
    eta: f64,
    kt: f64,
    noise: NoiseVariant,
    normals: NormalMethod,
    lambda: f64,
    seed: u64,
}

prop_compose! {
    fn model()(
        int_gamma in any::<bool>(),
        gamma in 1.0f64..16.0,
        c in 0.5f64..30.0,
        b_over_p0 in -2.0f64..1.0,
        eta in prop_oneof![Just(0.0), 0.0f64..50.0],
        kt in prop_oneof![Just(0.0), 0.0f64..10.0],
        noise in prop::sample::select(NoiseVariant::ALL.to_vec()),
        normals in prop::sample::select(valid_normals()),
        lambda in 0.0f64..=1.0,
        seed in any::<u64>(),
    ) -> Model {
        let gamma = if int_gamma { gamma.floor() } else { gamma };
        Model { gamma, c, b_over_p0, eta, kt, noise, normals, lambda, seed }
    }
}

/// Box, kernel, lattice and chains.
#[derive(Clone, Copy, Debug)]
struct Geometry {
    dim: u8,
    kernel: KernelKind,
    support: f64,
    n: [u32; 3],
    jitter: f64,
    chains: u32,
    beads: u32,
    placement: Placement,
}

prop_compose! {
    fn geometry()(
        dim in 2u8..=3,
        kernel in prop::sample::select(KernelKind::ALL.to_vec()),
        support in 2.0f64..3.2,
        extra in [0u32..6, 0..6, 0..6],
        jitter in 0.0f64..0.2,
        chains in 0u32..5,
        beads in 1u32..12,
        packed in any::<bool>(),
    ) -> Geometry {
        // At least 3 cells of the support per axis; 3D boxes stay below ~1000 sites.
        let min = (3.0 * support).ceil() as u32;
        let mut n = [1; 3];
        for a in 0..dim as usize {
            n[a] = min + if dim == 3 { extra[a] % 3 } else { extra[a] };
        }
        Geometry {
            dim,
            kernel,
            support,
            n,
            jitter,
            chains,
            beads,
            placement: if packed { Placement::Packed } else { Placement::Spread },
        }
    }
}

/// Forces beyond the fluid: body force, FENE, masses.
#[derive(Clone, Copy, Debug)]
struct Extras {
    body: u8,
    g: [f64; 3],
    fene_k: f64,
    fene_r0: f64,
    masses: [f64; 2],
}

prop_compose! {
    fn extras()(
        body in 0u8..3,
        g in [-5.0f64..5.0, -5.0f64..5.0, -5.0f64..5.0],
        fene_k in 0.0f64..200.0,
        // Above the longest start bond, sqrt(1.4^2 + 2 * 0.4^2) = 1.51 at jitter 0.2.
        fene_r0 in 1.6f64..3.0,
        masses in [0.5f64..2.0, 0.5f64..2.0],
    ) -> Extras {
        Extras { body, g, fene_k, fene_r0, masses }
    }
}

fn config(m: &Model, g: &Geometry, x: &Extras, dt: f64) -> (Config, Lattice) {
    let mut c = Config::reduced(9);
    c.dim = g.dim;
    c.kernel = g.kernel;
    c.support = g.support as Real;
    c.eos.gamma = m.gamma as Real;
    c.eos.p0 = sdpd::eos::Eos::p0_for_sound_speed(1.0, m.c as Real, m.gamma as Real);
    c.eos.b = (m.b_over_p0 as Real) * c.eos.p0;
    c.eta = m.eta as Real;
    c.kt = m.kt as Real;
    c.noise = m.noise;
    c.normals = m.normals;
    c.lambda = m.lambda as Real;
    c.seed = m.seed;
    c.body = match x.body {
        0 => BodyForce::None,
        1 => BodyForce::Constant(Vec3::new(x.g[0] as Real, x.g[1] as Real, x.g[2] as Real)),
        _ => BodyForce::ReversePoiseuille { g: x.g[0] as Real },
    };
    c.fene.k = x.fene_k as Real;
    c.fene.r0 = x.fene_r0 as Real;
    c.masses[0] = x.masses[0] as Real;
    c.masses[1] = x.masses[1] as Real;
    c.dt = dt as Real;
    let mut lattice = Lattice {
        n: g.n,
        dx: 1.0,
        jitter: g.jitter as Real,
        solvent_kind: 0,
        bead_kind: 1,
        chains: g.chains,
        beads: g.beads,
        placement: g.placement,
    };
    // Keep the chains inside the lattice (sites >= 81 > 4 * 11).
    if lattice.placement == Placement::Spread && g.chains > 0 {
        let per = (lattice.sites() / g.chains as u64) as u32;
        lattice.beads = lattice.beads.min(per);
    }
    c.box_len = lattice.box_len();
    (c, lattice)
}

/// Step up to `steps` times. Each step succeeds or fails with a typed error that
/// keeps the last good state.
fn step_checked(sim: &mut Sim<'_>, steps: u32) -> Result<Option<StepError>, TestCaseError> {
    for _ in 0..steps {
        let before = (sim.step_count(), sim.state_hash());
        match sim.step() {
            Ok(()) => prop_assert_eq!(sim.step_count(), before.0 + 1),
            Err(e) => {
                prop_assert_eq!(e.step(), before.0 + 1, "{}", e);
                prop_assert_eq!((sim.step_count(), sim.state_hash()), before);
                prop_assert!(!e.to_string().is_empty());
                prop_assert!(
                    sim.positions()
                        .iter()
                        .chain(sim.velocities())
                        .all(|v| v.iter().all(|x| x.is_finite())),
                    "the kept state is not finite after {}",
                    e
                );
                return Ok(Some(e));
            }
        }
    }
    Ok(None)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn valid_scenes_build_and_step_into_success_or_typed_errors(
        m in model(),
        g in geometry(),
        x in extras(),
        dt_fraction in 0.05f64..3.0,
        steps in 1u32..=20,
    ) {
        let (mut cfg, lattice) = config(&m, &g, &x, 1e-3);
        let params = Params::new(&cfg).map_err(|e| TestCaseError::fail(format!("valid rejected: {e}")))?;
        let mut store = HeapStore::new(lattice.sizes(params.cells()));
        let mut b = Builder::new(params, store.view())
            .map_err(|e| TestCaseError::fail(format!("storage: {e}")))?;
        lattice
            .populate(&mut b, cfg.kt)
            .map_err(|e| TestCaseError::fail(format!("populate: {e}")))?;
        let mut sim = b.build().map_err(|e| TestCaseError::fail(format!("build: {e}")))?;
        // The time step as a fraction of the binding limit at the start.
        let (_, limit) = sim
            .params()
            .limits(sim.max_speed(), sim.max_bond_length())
            .binding();
        prop_assert!(limit > 0.0 && limit.is_finite());
        cfg.dt = limit * dt_fraction as Real;
        let p = Params::new(&cfg).map_err(|e| TestCaseError::fail(format!("dt rejected: {e}")))?;
        if let Err(e) = sim.set_params(p) {
            // Only the forces at the new parameters can fail, and typed.
            prop_assert!(matches!(e, sdpd::BuildError::Step(_)), "{}", e);
            return Ok(());
        }
        step_checked(&mut sim, steps)?;
    }

    #[test]
    fn random_particles_build_into_typed_errors_or_step(
        m in model(),
        g in geometry(),
        x in extras(),
        raw in prop::collection::vec(
            (
                0u32..200,
                0u8..200,
                [-1.0f64..2.0, -1.0f64..2.0, -1.0f64..2.0],
                [-3.0f64..3.0, -3.0f64..3.0, -3.0f64..3.0],
            ),
            0..80,
        ),
        twins in prop::collection::vec((0usize..80, 0usize..80), 0..4),
        chains in prop::collection::vec((0u32..80, 0u32..6), 0..4),
        steps in 1u32..=20,
    ) {
        let (cfg, _) = config(&m, &g, &x, 1e-3);
        let l = cfg.box_len;
        let mut parts: Vec<Particle> = raw
            .iter()
            .enumerate()
            .map(|(i, &(dup, kind, p, v))| Particle {
                // Unique ids, except now and then a repeat of an earlier one.
                id: if dup == 0 && i > 0 { i as u32 - 1 } else { i as u32 },
                // Kinds 0 and 1, now and then 2 (which has no mass).
                kind: if kind == 0 { 2 } else { kind % 2 },
                pos: Vec3::new(
                    (p[0] * l[0] as f64) as Real,
                    (p[1] * l[1] as f64) as Real,
                    (p[2] * l[2] as f64) as Real,
                ),
                vel: Vec3::new(v[0] as Real, v[1] as Real, v[2] as Real),
            })
            .collect();
        // Some particles exactly on top of others.
        for &(a, b) in &twins {
            if a < parts.len() && b < parts.len() {
                parts[a].pos = parts[b].pos;
            }
        }
        let chains: Vec<Chain> = chains.iter().map(|&(first, len)| Chain { first, len }).collect();
        match particle_sim(&cfg, &parts, &chains) {
            Err(e) => prop_assert!(!e.to_string().is_empty()),
            Ok(mut sim) => {
                step_checked(&mut sim, steps)?;
            }
        }
    }

    #[test]
    fn one_bad_parameter_is_named_or_steps_into_typed_errors(
        m in model(),
        g in geometry(),
        x in extras(),
        field in 0usize..FIELDS.len(),
        bad in prop::sample::select(BAD.to_vec()),
        steps in 1u32..=5,
    ) {
        let (mut cfg, lattice) = config(&m, &g, &x, 1e-3);
        let name = FIELDS[field];
        set_field(&mut cfg, name, bad);
        let params = match Params::new(&cfg) {
            Err(e) => {
                let msg = e.to_string();
                match e {
                    ParamError::OutOfRange { field, .. } => {
                        prop_assert!(msg.contains(field) && msg.contains("allowed"), "{}", msg)
                    }
                    ParamError::BoxTooSmall { .. } => prop_assert!(msg.contains("box."), "{}", msg),
                    ParamError::Unsupported { field, .. } => {
                        prop_assert!(msg.contains(field) && msg.contains("allowed"), "{}", msg)
                    }
                }
                return Ok(());
            }
            Ok(p) => p,
        };
        // The cell count Params::new lets through. Above u32::MAX it overflows: the
        // known core bug of `a_box_with_more_cells_than_u32_indices_is_rejected`.
        // Above 10^6 the storage alone is too big for a quick test.
        let c = params.config();
        let cells: f64 = (0..c.dim as usize)
            .map(|a| (c.box_len[a] as f64 / c.support as f64).floor())
            .product();
        if cells > 1e6 {
            return Ok(());
        }
        // Accepted (zero viscosity, a huge dt, a tiny mass, ...): it must build
        // or fail typed, and step into typed errors.
        let mut store = HeapStore::new(lattice.sizes(params.cells()));
        let mut b = Builder::new(params, store.view())
            .map_err(|e| TestCaseError::fail(format!("storage: {e}")))?;
        if let Err(e) = lattice.populate(&mut b, cfg.kt) {
            prop_assert!(!e.to_string().is_empty());
            return Ok(());
        }
        match b.build() {
            Err(e) => prop_assert!(!e.to_string().is_empty()),
            Ok(mut sim) => {
                step_checked(&mut sim, steps)?;
            }
        }
    }
}

/// Values that break or stress a parameter.
const BAD: [f64; 9] = [
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    0.0,
    -1.0,
    -1e300,
    1e300,
    1e-300,
    1e30,
];

const FIELDS: [&str; 22] = [
    "dim",
    "dx",
    "support",
    "box.x",
    "box.y",
    "box.z",
    "eos.p0",
    "eos.rho0",
    "eos.gamma",
    "eos.b",
    "eta",
    "kt",
    "fene.k",
    "fene.r0",
    "kinds",
    "mass[0]",
    "mass[1]",
    "dt",
    "lambda",
    "body.g",
    "body.gy",
    "seed",
];

fn set_field(c: &mut Config, name: &str, v: f64) {
    let r = v as Real;
    // Saturating: NaN and negatives to 0, large values to 255.
    let small_int = |v: f64| -> u8 { v as u8 };
    match name {
        "dim" => c.dim = small_int(v),
        "dx" => c.dx = r,
        "support" => c.support = r,
        "box.x" => c.box_len[0] = r,
        "box.y" => c.box_len[1] = r,
        "box.z" => c.box_len[2] = r,
        "eos.p0" => c.eos.p0 = r,
        "eos.rho0" => c.eos.rho0 = r,
        "eos.gamma" => c.eos.gamma = r,
        "eos.b" => c.eos.b = r,
        "eta" => c.eta = r,
        "kt" => c.kt = r,
        "fene.k" => c.fene.k = r,
        "fene.r0" => c.fene.r0 = r,
        "kinds" => c.kinds = small_int(v),
        "mass[0]" => c.masses[0] = r,
        "mass[1]" => c.masses[1] = r,
        "dt" => c.dt = r,
        "lambda" => c.lambda = r,
        "body.g" => c.body = BodyForce::ReversePoiseuille { g: r },
        "body.gy" => c.body = BodyForce::Constant(Vec3::new(0.0, r, 0.0)),
        "seed" => {
            c.seed = if v.is_finite() {
                v.abs() as u64
            } else {
                u64::MAX
            }
        }
        _ => unreachable!("{name}"),
    }
}

/// Found by the invalid-parameter fuzzing above: the cell grid has
/// `prod floor(L_a / h)` cells, which for a huge box or a tiny support overflowed
/// `usize` and the `u32` cell indices. `Params::new` now rejects a grid of 2^32 cells
/// or more, naming the support.
#[test]
fn a_box_with_more_cells_than_u32_indices_is_rejected() {
    let mut c = Config::reduced(9);
    c.box_len = [1e4; 3]; // 3704^3 = 5.1e10 cells
    assert!(Params::new(&c).is_err(), "5e10 cells accepted");
    let mut c = Config::reduced(9);
    c.box_len[0] = 1e30; // floor(L / h) saturates usize, the product overflows
    assert!(
        Params::new(&c).is_err(),
        "an overflowing cell count accepted"
    );
}
