//! `sdpd analyze` on Lees-Edwards traces: the steady shear viscosity of the
//! kT = 0 solvent against the lattice's effective viscosity, its normal-stress
//! differences near zero (N1 in 2D, N1 and N2 in 3D), the kT > 0 viscosity
//! against the kT = 0 one within its error, and no `shear_viscosity` without
//! stresses or shear.

mod common;
use common::*;
use serde_json::Value;
use std::path::Path;

/// `shear-solvent` in a 12 x 12 box (x at 4 supports) from rest, lattice
/// unjittered, an observation every 4 steps: the slowest mode decays in
/// `Ly^2 / (4 pi^2 nu) = 0.73` time units (49 steps), so the second half of
/// 800 steps is steady.
const SHEAR: &[&str] = &[
    "run",
    "shear-solvent",
    "--set",
    "box.n=[12,12,1]",
    "--set",
    "box.jitter=0",
    "--set",
    "output.profile_slabs=6",
    "--observe-every",
    "4",
    "--frames-every",
    "0",
    "-q",
];

/// Run [`SHEAR`] for `steps` into `out`, with the extra arguments `more`.
fn shear_run(dir: &Path, steps: &str, out: &str, more: &[&str]) {
    let mut run = SHEAR.to_vec();
    run.extend(["--steps", steps, "--out", out]);
    run.extend(more);
    ok(dir, &run);
}

fn json(dir: &Path, args: &[&str]) -> Value {
    let out = ok(dir, args);
    serde_json::from_str(&out).unwrap_or_else(|e| panic!("not JSON ({e}):\n{out}"))
}

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

/// The effective viscosity of the preset's lattice at kT = 0.
fn eta_lattice() -> f64 {
    let s = sdpd::preset::find("shear-solvent").expect("the preset");
    sdpd::analytic::lattice_viscosity(&s.config) as f64
}

/// eta within 2% of the lattice viscosity (a wrong factor or sign fails), the
/// measured rate within 0.5% of the imposed, `N1` below 5% of `tau_xy` (its
/// value is 1.5% of it: the sliding rows' structure, not a fluid property),
/// `N2` absent in 2D; every error block-averaged or propagated.
#[test]
fn steady_solvent_shear_has_the_lattice_viscosity_and_no_normal_stresses() {
    let d = scratch();
    shear_run(d.path(), "800", "s.mcap", &["--set", "output.stress=true"]);
    let r = json(d.path(), &["analyze", "s.mcap", "--json", "--skip", "0.5"]);
    let s = &r["traces"][0]["shear_viscosity"];
    let gd = f(&s["gamma_dot_imposed"]);
    assert_eq!(gd, 0.02);
    let gm = &s["gamma_dot_measured"];
    assert!((f(&gm["value"]) / gd - 1.0).abs() < 0.005, "{gm}");
    assert_eq!(gm["method"], "block averaging, 10 blocks");
    let eta = &s["eta"];
    let want = eta_lattice();
    println!("eta {eta} vs lattice {want}; N1 {}", s["n1"]);
    assert!(
        (f(&eta["value"]) / want - 1.0).abs() < 0.02,
        "{eta} vs {want}"
    );
    assert!(
        f(&eta["err"]) > 0.0 && f(&eta["err"]) < 0.01 * want,
        "{eta}"
    );
    // eta is tau_xy over the imposed rate, with tau_xy's block error.
    let tau = &s["tau_xy"];
    let gi = f(&s["gamma_dot_imposed"]);
    assert!((f(&tau["value"]) / (f(&eta["value"]) * gi) - 1.0).abs() < 1e-12);
    assert_eq!(eta["method"], tau["method"]);
    assert_eq!(tau["method"], "block averaging, 10 blocks");
    let n1 = &s["n1"];
    assert!(
        f(&n1["value"]).abs() < 0.05 * f(&tau["value"]),
        "{n1} vs {tau}"
    );
    assert!(f(&n1["err"]) > 0.0, "{n1}");
    assert!(s["n2"].is_null(), "2D: {}", s["n2"]);
    assert!(
        r["warnings"].as_array().unwrap().is_empty(),
        "{}",
        r["warnings"]
    );
    let text = ok(d.path(), &["analyze", "s.mcap", "--skip", "0.5"]);
    assert!(
        text.contains("shear viscosity eta = <tau_xy> / measured gamma_dot = 4.9"),
        "{text}"
    );
}

/// The 3D box 12^3 (x at 4 supports), 400 steps from rest, the second half:
/// eta within 2% of the kT = 0 value of the 2D box (the lattice viscosity
/// does not depend on the third axis at this accuracy), `N1` and `N2` reported
/// with block errors and below 5% of `tau_xy` (measured: 0.8% and 0.24%).
#[test]
fn three_d_shear_reports_small_normal_stress_differences() {
    let d = scratch();
    let mut run = SHEAR.to_vec();
    run.retain(|a| *a != "box.n=[12,12,1]");
    let i = run.iter().position(|a| *a == "--set").unwrap();
    run.remove(i);
    run.extend([
        "--set",
        "dim=3",
        "--set",
        "box.n=[12,12,12]",
        "--set",
        "output.stress=true",
        "--steps",
        "400",
        "--out",
        "s3.mcap",
    ]);
    ok(d.path(), &run);
    let r = json(d.path(), &["analyze", "s3.mcap", "--json", "--skip", "0.5"]);
    let s = &r["traces"][0]["shear_viscosity"];
    let (tau, n1, n2) = (&s["tau_xy"], &s["n1"], &s["n2"]);
    println!("3D: eta {}, N1 {n1}, N2 {n2}", s["eta"]);
    for x in [tau, n1, n2] {
        assert_eq!(x["method"], "block averaging, 10 blocks", "{x}");
        assert!(f(&x["err"]) > 0.0, "{x}");
    }
    let t = f(&tau["value"]);
    assert!(t > 0.0, "{tau}");
    assert!(f(&n1["value"]).abs() < 0.05 * t, "{n1} vs {tau}");
    assert!(f(&n2["value"]).abs() < 0.05 * t, "{n2} vs {tau}");
    let want = eta_lattice();
    assert!(
        (f(&s["eta"]["value"]) / want - 1.0).abs() < 0.02,
        "{} vs {want}",
        s["eta"]
    );
    let text = ok(d.path(), &["analyze", "s3.mcap", "--skip", "0.5"]);
    assert!(
        text.contains("N2 = ") && !text.contains("N2 = n/a"),
        "{text}"
    );
}

/// [`SHEAR`] at gamma_dot = 0.1 for 2000 steps, the last 75%: at kT = 0.01 over
/// 6 seeds, each `eta` within 4 of its reported (block) errors of the kT = 0
/// value, the errors below 10% of eta (so the check has teeth; measured: 3%)
/// and their mean within a factor 2.5 of the scatter of eta over the seeds.
#[test]
fn thermal_shear_viscosity_agrees_with_the_athermal_one_within_its_error() {
    let d = scratch();
    let eta = |kt: &str, seed: &str, out: &str| -> (f64, f64) {
        let kt = format!("fluid.kt={kt}");
        shear_run(
            d.path(),
            "2000",
            out,
            &[
                "--set",
                "output.stress=true",
                "--set",
                "shear.gamma_dot=0.1",
                "--set",
                &kt,
                "--seed",
                seed,
            ],
        );
        let r = json(d.path(), &["analyze", out, "--json", "--skip", "0.25"]);
        let e = &r["traces"][0]["shear_viscosity"]["eta"];
        assert_eq!(e["method"], "block averaging, 10 blocks", "{e}");
        (f(&e["value"]), f(&e["err"]))
    };
    let (eta0, err0) = eta("0", "1", "a.mcap");
    let (mut v, mut e) = (Vec::new(), Vec::new());
    for s in 1..=6 {
        let (x, err) = eta("0.01", &s.to_string(), &format!("t{s}.mcap"));
        println!("kT = 0.01 seed {s}: eta {x:.4} ± {err:.4} vs kT = 0 {eta0:.4} ± {err0:.1e}");
        assert!(err > 0.0 && err < 0.1 * eta0, "{err}");
        assert!(
            (x - eta0).abs() < 4.0 * err.hypot(err0),
            "{x} ± {err} vs {eta0}"
        );
        v.push(x);
        e.push(err);
    }
    let n = v.len() as f64;
    let m = v.iter().sum::<f64>() / n;
    let sd = (v.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / (n - 1.0)).sqrt();
    let err = e.iter().sum::<f64>() / n;
    println!("kT = 0.01: sd {sd:.4} over 6 seeds, mean reported error {err:.4}");
    assert!((0.4..2.5).contains(&(err / sd)), "{err} vs {sd}");
}

/// The peculiar temperature of a sheared thermal solvent: [`SHEAR`] at
/// kT = 0.05, gamma_dot = 0.1, 12 slabs, 2000 steps, the last 75%. The mean
/// flow puts `m (gamma_dot Ly)^2 / 12 = 0.12 = 2.4 kT` into `T_x`; the slab
/// means removed leave the variation within a slab of width `w`,
/// `m (gamma_dot w)^2 / 12`: the peculiar `T_x / kT` is
/// `1 + (gamma_dot w)^2 / (12 kT)` within 3% (measured 1.0098 ± 0.0057
/// against 1.0167; the slab means' thermal share left in, as before, made it
/// 0.932) and `T_y / kT` 1 within 5% (1.014 ± 0.011).
#[test]
fn a_sheared_thermal_solvent_has_the_peculiar_temperature_of_its_kt() {
    let d = scratch();
    shear_run(
        d.path(),
        "2000",
        "p.mcap",
        &[
            "--set",
            "shear.gamma_dot=0.1",
            "--set",
            "fluid.kt=0.05",
            "--set",
            "output.profile_slabs=12",
        ],
    );
    let r = json(d.path(), &["analyze", "p.mcap", "--json", "--skip", "0.25"]);
    let t = &r["traces"][0]["temperature"];
    println!("axes {}, peculiar {}", t["axes"], t["peculiar_axes"]);
    assert_eq!(t["includes_mean_flow"], true);
    let (kt, gd, w) = (0.05, 0.1, 1.0);
    let flow = (gd * 12.0f64).powi_free(2) / 12.0 / kt;
    let within = (gd * w).powi_free(2) / 12.0 / kt;
    // Without the correction T_x holds the whole mean flow.
    assert!(
        (f(&t["axes"][0]["value"]) - 1.0 - flow).abs() < 0.1 * flow,
        "{}",
        t["axes"]
    );
    let px = f(&t["peculiar_axes"][0]["value"]);
    let py = f(&t["peculiar_axes"][1]["value"]);
    assert!((px / (1.0 + within) - 1.0).abs() < 0.03, "{px}");
    assert!((py - 1.0).abs() < 0.05, "{py}");
}

trait PowiFree {
    fn powi_free(self, n: u32) -> f64;
}
impl PowiFree for f64 {
    fn powi_free(self, n: u32) -> f64 {
        (0..n).fold(1.0, |a, _| a * self)
    }
}

#[test]
fn a_sheared_trace_without_stresses_says_why_it_has_no_viscosity() {
    let d = scratch();
    shear_run(d.path(), "40", "n.mcap", &[]);
    let r = json(d.path(), &["analyze", "n.mcap", "--json"]);
    assert!(
        r["traces"][0].get("shear_viscosity").is_none(),
        "{}",
        r["traces"][0]
    );
    let w = r["warnings"].as_array().unwrap();
    assert!(
        w.iter().any(|w| w
            .as_str()
            .is_some_and(|w| w.contains("no shear_viscosity") && w.contains("output.stress=true"))),
        "{w:?}"
    );
    let text = ok(d.path(), &["analyze", "n.mcap"]);
    assert!(
        text.contains("warning: trace n.mcap: a Lees-Edwards scene but no shear_viscosity"),
        "{text}"
    );
}

#[test]
fn a_trace_without_shear_has_no_viscosity_key() {
    let d = scratch();
    ok(
        d.path(),
        &[
            "run",
            "couette-walls",
            "--steps",
            "40",
            "--set",
            "output.stress=true",
            "--observe-every",
            "4",
            "--frames-every",
            "0",
            "--out",
            "c.mcap",
            "-q",
        ],
    );
    let r = json(d.path(), &["analyze", "c.mcap", "--json"]);
    let t = &r["traces"][0];
    assert!(t.get("shear_viscosity").is_none(), "{t}");
    assert!(
        !r["warnings"].to_string().contains("shear"),
        "{}",
        r["warnings"]
    );
}
