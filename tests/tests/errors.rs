//! Errors, not panics: invalid parameters, capacity, a box too small for the
//! kernel, bonds at or beyond R0 at start and while running, non-finite input,
//! and a failed step that leaves the last good state readable.

use sdpd::fene::Bond;
use sdpd::{
    BuildError, Builder, Chain, Config, ParamError, Params, Particle, Sizes, StepError, Vec3,
};
use sdpd_tests::{leak, particle_sim};

fn bead(id: u32, x: f64, vx: f64) -> Particle {
    Particle {
        id,
        kind: 1,
        pos: Vec3::new(x as sdpd::Real, 4.5, 4.5),
        vel: Vec3::new(vx as sdpd::Real, 0.0, 0.0),
    }
}

#[test]
fn every_invalid_parameter_is_named_with_its_value() {
    let base = Config::reduced(9);
    let cases: Vec<(&str, Box<dyn Fn(&mut Config)>)> = vec![
        ("dim", Box::new(|c| c.dim = 4)),
        ("dx", Box::new(|c| c.dx = 0.0)),
        ("support", Box::new(|c| c.support = -1.0)),
        ("eos.p0", Box::new(|c| c.eos.p0 = f64::NAN as sdpd::Real)),
        ("eos.rho0", Box::new(|c| c.eos.rho0 = 0.0)),
        ("eos.gamma", Box::new(|c| c.eos.gamma = 0.5)),
        ("eta", Box::new(|c| c.eta = -1.0)),
        ("kt", Box::new(|c| c.kt = -1.0)),
        ("fene.r0", Box::new(|c| c.fene.r0 = 0.0)),
        ("kinds", Box::new(|c| c.kinds = 0)),
        ("mass[1]", Box::new(|c| c.masses[1] = 0.0)),
        ("dt", Box::new(|c| c.dt = 0.0)),
        ("dt", Box::new(|c| c.dt = -0.1)),
        ("lambda", Box::new(|c| c.lambda = 1.5)),
        (
            "body.g",
            Box::new(|c| {
                c.body = sdpd::BodyForce::ReversePoiseuille {
                    g: f64::INFINITY as sdpd::Real,
                }
            }),
        ),
    ];
    for (field, break_it) in cases {
        let mut c = base;
        break_it(&mut c);
        match Params::new(&c) {
            Err(e @ ParamError::OutOfRange { field: f, .. }) => {
                assert_eq!(f, field);
                let msg = e.to_string();
                assert!(
                    msg.contains(field) && msg.contains("allowed"),
                    "message: {msg}"
                );
            }
            other => panic!("{field}: expected an out-of-range error, got {other:?}"),
        }
    }
}

#[test]
fn box_muller_normals_are_refused_only_by_micromath_builds() {
    let mut c = Config::reduced(9);
    c.normals = sdpd::noise::NormalMethod::BoxMuller;
    let r = Params::new(&c);
    if sdpd::BACKEND == "micromath" {
        match r {
            Err(
                e @ ParamError::Unsupported {
                    field: "normals", ..
                },
            ) => {
                let msg = e.to_string();
                assert!(
                    msg.contains("box-muller") && msg.contains("allowed"),
                    "{msg}"
                );
            }
            other => panic!("expected the micromath build to refuse box-muller, got {other:?}"),
        }
        // Without noise no deviate is drawn: nothing to refuse.
        c.kt = 0.0;
        assert!(Params::new(&c).is_ok());
    } else {
        assert!(r.is_ok(), "{r:?}");
    }
}

#[test]
fn box_smaller_than_three_kernel_supports_is_rejected() {
    let mut c = Config::reduced(9);
    c.box_len[1] = 8.0; // 3 * 2.7 = 8.1 needed
    match Params::new(&c) {
        Err(e @ ParamError::BoxTooSmall { axis: 1, .. }) => {
            assert!(e.to_string().contains("box.y"))
        }
        other => panic!("expected BoxTooSmall on y, got {other:?}"),
    }
    // Exactly the minimal size works.
    c.box_len = [3.0 * c.support; 3];
    let p = Params::new(&c).expect("minimal box");
    assert_eq!(p.grid().shape(), [3, 3, 3]);
}

#[test]
fn capacity_errors_hand_the_item_back() {
    let cfg = Config::reduced(9);
    let p = Params::new(&cfg).unwrap();
    let store = leak(Sizes {
        particles: 1,
        cells: p.cells(),
        bonds: 0,
        chains: 1,
    });
    let mut b = Builder::new(p, store.view()).unwrap();
    b.add_particle(bead(0, 1.0, 0.0)).unwrap();
    let extra = bead(7, 2.0, 0.5);
    let e = b.add_particle(extra).unwrap_err();
    assert_eq!((e.item, e.capacity), (extra, 1));
    let e = b.add_bond(Bond { a: 0, b: 1 }).unwrap_err();
    assert_eq!(e.item, Bond { a: 0, b: 1 });
    // A chain needs bond room too: nothing is added.
    let e = b.add_chain(Chain { first: 0, len: 2 }).unwrap_err();
    assert_eq!(e.item, Chain { first: 0, len: 2 });
}

#[test]
fn too_few_cells_in_storage_is_an_error() {
    let p = Params::new(&Config::reduced(9)).unwrap();
    let store = leak(Sizes {
        particles: 1,
        cells: 2,
        bonds: 0,
        chains: 0,
    });
    assert!(matches!(
        Builder::new(p, store.view()),
        Err(BuildError::Storage {
            field: "cell_start",
            needed: 27,
            ..
        })
    ));
}

#[test]
fn bad_particles_and_bonds_are_rejected_at_build() {
    let cfg = Config::reduced(9);
    let dup = [bead(3, 1.0, 0.0), bead(3, 2.0, 0.0)];
    assert_eq!(
        particle_sim(&cfg, &dup, &[]).unwrap_err(),
        BuildError::DuplicateId(3)
    );
    let nan = [bead(0, f64::NAN, 0.0)];
    assert_eq!(
        particle_sim(&cfg, &nan, &[]).unwrap_err(),
        BuildError::NonFinite { id: 0 }
    );
    let mut odd = bead(0, 1.0, 0.0);
    odd.kind = 3;
    assert_eq!(
        particle_sim(&cfg, &[odd], &[]).unwrap_err(),
        BuildError::UnknownKind { id: 0, kind: 3 }
    );
    // A bond at 1.5 > R0 = 1.4 at start.
    let far = [bead(0, 1.0, 0.0), bead(1, 2.5, 0.0)];
    match particle_sim(&cfg, &far, &[Chain { first: 0, len: 2 }]) {
        Err(BuildError::BondTooLong {
            bond: 0,
            length,
            r0,
        }) => {
            assert!((length - 1.5).abs() < 1e-6 && (r0 - 1.4).abs() < 1e-6)
        }
        other => panic!("expected BondTooLong, got {other:?}"),
    }
    // A chain over missing ids.
    let gap = [bead(0, 1.0, 0.0), bead(2, 2.0, 0.0)];
    assert!(matches!(
        particle_sim(&cfg, &gap, &[Chain { first: 0, len: 2 }]),
        Err(BuildError::BadBond { .. })
    ));
}

#[test]
fn one_two_and_zero_particles_run() {
    let cfg = Config::reduced(9);
    let mut empty = particle_sim(&cfg, &[], &[]).expect("empty box");
    empty.run(10).unwrap();
    assert_eq!(empty.step_count(), 10);
    let mut one = particle_sim(&cfg, &[bead(0, 1.0, 0.3)], &[]).unwrap();
    one.run(100).unwrap();
    // Alone, a particle feels no force: it drifts at constant velocity.
    assert_eq!(one.velocities()[0].x, 0.3 as sdpd::Real);
    let mut two = particle_sim(&cfg, &[bead(0, 4.0, 0.0), bead(1, 5.0, 0.0)], &[]).unwrap();
    two.run(100).unwrap();
    // A lone pair conserves its (zero) momentum and does interact.
    let v = two.velocities();
    assert!((v[0] + v[1]).norm() < 1e-6 * v[0].norm());
    assert!(v[0].norm() > 0.0);
}

#[test]
fn a_bond_driven_past_r0_stops_the_run_and_keeps_the_last_good_state() {
    let mut cfg = Config::reduced(9);
    cfg.kt = 0.0;
    cfg.eta = 0.0;
    // The pair pulls apart at 2 (relative), against a weak spring.
    cfg.fene.k = 0.1;
    // No background pressure: two lone particles would otherwise attract (p = -p0).
    cfg.eos.b = 0.0;
    let parts = [bead(0, 4.0, -1.0), bead(1, 5.0, 1.0)];
    let mut sim = particle_sim(&cfg, &parts, &[Chain { first: 0, len: 2 }]).unwrap();
    let mut last = (sim.step_count(), sim.state_hash());
    let err = loop {
        match sim.step() {
            Ok(()) => last = (sim.step_count(), sim.state_hash()),
            Err(e) => break e,
        }
        assert!(sim.step_count() < 1000, "the bond never broke");
    };
    match err {
        StepError::BondBroken {
            step,
            bond: 0,
            length,
            r0,
        } => {
            assert_eq!(step, last.0 + 1);
            assert!(length >= r0 && (r0 - 1.4).abs() < 1e-6);
        }
        other => panic!("expected BondBroken, got {other:?}"),
    }
    // The state is the last good one, and stays readable.
    assert_eq!((sim.step_count(), sim.state_hash()), last);
    assert!(sim.max_bond_length() < cfg.fene.r0);
    assert!(sim.densities().iter().all(|d| *d > 0.0));
}

#[test]
fn a_blow_up_is_reported_as_a_typed_error() {
    // A time step 40 times the sound limit with a strongly compressed start.
    let mut cfg = Config::reduced(9);
    cfg.dt = 1.0;
    let parts: Vec<Particle> = (0..27)
        .map(|i| Particle {
            id: i,
            kind: 0,
            pos: Vec3::new(
                3.0 + 0.3 * (i % 3) as sdpd::Real,
                3.0 + 0.3 * ((i / 3) % 3) as sdpd::Real,
                3.0 + 0.3 * (i / 9) as sdpd::Real,
            ),
            vel: Vec3::zeros(),
        })
        .collect();
    let mut sim = particle_sim(&cfg, &parts, &[]).unwrap();
    let err = sim.run(1000).unwrap_err();
    assert!(
        matches!(err, StepError::TooFast { .. } | StepError::NonFinite { .. }),
        "expected a speed or non-finite error, got {err:?}"
    );
    assert!(sim.velocities().iter().all(|v| v.norm().is_finite()));
}
