//! `sdpd check` against the measured stability map (docs/stability.csv): it names
//! the map's edge for the binding limit, warns near or beyond a measured edge with
//! the safe step, says "not mapped" for a case the map lacks; a failed run suggests
//! the map's safe step.

mod common;
use common::*;
use sdpd::kernel::KernelKind;
use sdpd::noise::NoiseVariant;
use sdpd_cli::stability;

/// melt-2d with the central friction and the quintic kernel at eta = 50: the
/// viscous limit `0.125 dx^2 rho0 / eta = 2.5e-3` binds, and the map's 2D central
/// quintic viscous edge is the tightest it has.
const CENTRAL_QUINTIC: [&str; 8] = [
    "--set",
    "noise.variant=central",
    "--set",
    "kernel.kind=quintic",
    "--set",
    "kernel.support=3.0",
    "--set",
    "fluid.eta=50",
];

fn check(extra: &[&str]) -> String {
    let d = scratch();
    let mut a = vec!["check", "melt-2d", "--trial-steps", "0"];
    a.extend_from_slice(&CENTRAL_QUINTIC);
    a.extend_from_slice(extra);
    ok(d.path(), &a)
}

fn viscous_edge() -> f64 {
    stability::edge(2, "viscous", NoiseVariant::Central, KernelKind::Quintic)
        .expect("mapped")
        .bounded_up_to
}

const VISCOUS: f64 = 0.125 * 1.0 * 1.0 / 50.0;

fn line<'a>(out: &'a str, head: &str) -> &'a str {
    out.lines()
        .find(|l| l.starts_with(head))
        .unwrap_or_else(|| panic!("no {head:?} line in {out}"))
}

#[test]
fn a_scene_near_the_measured_edge_warns_with_the_safe_step() {
    let out = check(&["--set", "time.dt_fraction=0.9"]);
    assert!(
        line(&out, "binding").starts_with("binding    viscous"),
        "{out}"
    );
    let edge = viscous_edge();
    let stab = line(&out, "stability  ");
    assert!(
        stab.contains(&format!(
            "viscous limit, 2D, central, quintic: measured stable up to {} x it (dt {:.4e}",
            stability::num(edge),
            edge * VISCOUS
        )),
        "{out}"
    );
    let of_edge = 0.9 / edge;
    assert!(
        stab.contains(&format!("dt is {of_edge:.3} of that edge")),
        "{out}"
    );
    let w: Vec<&str> = out
        .lines()
        .filter(|l| l.contains("of the measured stable edge of the viscous limit"))
        .collect();
    assert_eq!(w.len(), 1, "{out}");
    assert!(w[0].starts_with("warning    time.dt = "), "{out}");
    let safe = stability::NEAR * edge * VISCOUS;
    assert!(
        w[0].contains(&format!("a safe time.dt is <= {safe:.4e}")),
        "{out}"
    );
    // The safe step is quiet.
    let out = check(&["--set", &format!("time.dt={safe}")]);
    assert!(!out.contains("measured stable edge"), "{out}");
}

#[test]
fn a_scene_well_inside_the_edge_does_not_warn() {
    let out = check(&["--set", "time.dt_fraction=0.5"]);
    let of_edge = 0.5 / viscous_edge();
    assert!(
        line(&out, "stability  ").contains(&format!("dt is {of_edge:.3} of that edge")),
        "{out}"
    );
    assert!(!out.contains("measured stable edge"), "{out}");
    assert!(!out.contains("not mapped"), "{out}");
}

#[test]
fn a_step_beyond_the_edge_says_so_under_force() {
    // The default scene: 2D, espanol-revenga, Lucy; the sound limit binds.
    let d = scratch();
    let out = ok(d.path(), &["check", "default", "--trial-steps", "0"]);
    let b = line(&out, "binding    sound ");
    let sound: f64 = b["binding    sound ".len()..]
        .split(':')
        .next()
        .unwrap()
        .parse()
        .unwrap();
    let edge = stability::edge(2, "sound", NoiseVariant::EspanolRevenga, KernelKind::Lucy)
        .unwrap()
        .bounded_up_to;
    assert!(!out.contains("measured stable edge"), "{out}");
    let dt = format!("time.dt={}", 1.1 * edge * sound);
    let out = ok(
        d.path(),
        &[
            "check",
            "default",
            "--trial-steps",
            "0",
            "--force",
            "--set",
            &dt,
        ],
    );
    let w = line(&out, "warning    time.dt = ");
    assert!(w.contains("(beyond it) of the sound limit"), "{out}");
    assert!(w.contains("2D, espanol-revenga, lucy"), "{out}");
    // The map's safe step is above the binding limit here: the limit is suggested.
    assert!(
        w.contains(&format!(
            "a safe time.dt is <= {sound:.4e} (the binding sound limit; 0.8 of the map's "
        )),
        "{out}"
    );
    // Without --force the step above the binding limit is refused, as before.
    let o = sdpd(
        d.path(),
        &["check", "default", "--trial-steps", "0", "--set", &dt],
    );
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
}

#[test]
fn an_unmapped_combination_says_so() {
    // golden is 3D; the map has 3D rows for Lucy only.
    assert!(!stability::mapped(
        3,
        NoiseVariant::EspanolRevenga,
        KernelKind::Quintic
    ));
    let d = scratch();
    let out = ok(
        d.path(),
        &[
            "check",
            "golden",
            "--trial-steps",
            "0",
            "--set",
            "kernel.kind=quintic",
            "--set",
            "kernel.support=3.0",
        ],
    );
    assert!(
        line(&out, "stability  ").starts_with(
            "stability  not mapped: docs/stability.csv has no row for the sound limit in 3D, espanol-revenga, quintic"
        ),
        "{out}"
    );
    assert!(!out.contains("measured stable edge"), "{out}");
}

#[test]
fn a_failed_run_suggests_the_maps_safe_step() {
    let d = scratch();
    // Four times the viscous limit: far beyond the 2D central quintic edge.
    let dt = format!("time.dt={}", 4.0 * VISCOUS);
    let mut a = vec![
        "run", "melt-2d", "--force", "--steps", "300", "-q", "--set", &dt,
    ];
    a.extend_from_slice(&CENTRAL_QUINTIC);
    let o = sdpd(d.path(), &a);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(3), "{e}");
    let err = line(&e, "error: ");
    assert!(err.contains("stability map's edge of the"), "{e}");
    let want: f64 = err
        .split("--set time.dt=")
        .nth(1)
        .unwrap()
        .split(' ')
        .next()
        .unwrap()
        .parse()
        .unwrap();
    // At most 0.8 of the viscous edge (a faster last state may bind the sound limit
    // tighter).
    assert!(
        want > 0.0 && want <= stability::NEAR * viscous_edge() * VISCOUS * 1.001,
        "{e}"
    );
}
