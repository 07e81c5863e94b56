//! `sdpd analyze` and `sdpd sweep` on short runs: the JSON fields exist and agree
//! with the trace and with exact relations (Rouse modes against Rg, the momentum
//! balance of reverse-Poiseuille flow), and bad input is refused with exit 2.

mod common;
use common::*;
use serde_json::Value;
use std::path::Path;

/// A small single chain with every chain output on: 10^3 sites, N = 8, all
/// `N - 1 = 7` Rouse modes, 8 wave numbers, an observation every 4 steps.
const CHAIN: &[&str] = &[
    "run",
    "single-chain",
    "--set",
    "box.n=[10,10,10]",
    "--set",
    "chains.beads=8",
    "--set",
    "output.chains=true",
    "--set",
    "output.rouse_modes=7",
    "--set",
    "output.structure_factor=8",
    "--observe-every",
    "4",
    "--frames-every",
    "0",
    "-q",
];

/// Run [`CHAIN`] for `steps` into `out`.
fn chain_run(dir: &Path, steps: &str, out: &str) {
    let mut run = CHAIN.to_vec();
    run.extend(["--steps", steps, "--out", out]);
    ok(dir, &run);
}

/// Continue the run of checkpoint `ckpt` for `steps` into `out`.
fn resume(dir: &Path, ckpt: &str, steps: &str, out: &str) {
    ok(dir, &["resume", ckpt, "--steps", steps, "--out", out, "-q"]);
}

/// `joined`, the report of a run's segments, is one run that measures what
/// `whole`, the report of the run in one piece, does: the same observations and
/// the same values of each of the chain's `keys`.
fn assert_joined_as_whole(joined: &Value, whole: &Value, path: &str, keys: &[&str]) {
    let (tj, tw) = (&joined["traces"], &whole["traces"]);
    assert_eq!(tj.as_array().unwrap().len(), 1, "{joined}");
    assert_eq!(tj[0]["path"], path);
    assert_eq!(tj[0]["observations"], tw[0]["observations"]);
    assert_eq!(tj[0]["steps"], tw[0]["steps"]);
    for key in keys {
        assert_eq!(tj[0]["chain"][key], tw[0]["chain"][key], "{key}");
    }
}

fn json(dir: &Path, args: &[&str]) -> Value {
    let out = ok(dir, args);
    serde_json::from_str(&out).unwrap_or_else(|e| panic!("not JSON ({e}):\n{out}"))
}

/// The JSON report of `traces` analysed whole (`--skip 0`).
fn report(dir: &Path, traces: &[&str]) -> Value {
    let mut args = vec!["analyze"];
    args.extend(traces);
    args.extend(["--json", "--skip", "0"]);
    json(dir, &args)
}

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

#[test]
fn single_chain_measurements_agree_with_the_trace() {
    let d = scratch();
    chain_run(d.path(), "400", "c.mcap");
    let r = report(d.path(), &["c.mcap"]);
    let c = &r["traces"][0]["chain"];
    assert_eq!(c["beads"], 8);
    let data = sdpd_cli::analyze::data::read(&d.path().join("c.mcap")).unwrap();
    // <Rg^2> and <Re^2> are the means of the trace's values.
    let n = data.obs.len() as f64;
    let rg2: f64 = data.obs.iter().map(|o| o.rg2[0]).sum::<f64>() / n;
    let re2: f64 = data.obs.iter().map(|o| o.re2[0]).sum::<f64>() / n;
    assert_eq!(r["traces"][0]["observations"], data.obs.len());
    assert!((f(&c["rg2"]["value"]) / rg2 - 1.0).abs() < 1e-12);
    assert!((f(&c["re2"]["value"]) / re2 - 1.0).abs() < 1e-12);
    assert!(f(&c["rg2"]["err"]) > 0.0);
    // With all N - 1 modes, Rg^2 = 2 sum_p |X_p|^2 exactly in every state.
    for o in &data.obs {
        let x = &o.rouse.as_ref().expect("rouse in the trace")[0];
        assert_eq!(x.len(), 7);
        let s: f64 = x
            .iter()
            .map(|v| v[0] * v[0] + v[1] * v[1] + v[2] * v[2])
            .sum();
        assert!((2.0 * s / o.rg2[0] - 1.0).abs() < 1e-6, "step {}", o.step);
    }
    let modes = c["rouse"].as_array().unwrap();
    assert_eq!(modes.len(), 7);
    let sum_x2: f64 = modes.iter().map(|m| f(&m["x2"]["value"])).sum();
    assert!((2.0 * sum_x2 / rg2 - 1.0).abs() < 1e-6);
    // Autocorrelations start at 1; the MSD is positive and grows on average.
    assert!((f(&c["c_g"][0]) - 1.0).abs() < 1e-12);
    assert!((f(&modes[0]["c"][0]) - 1.0).abs() < 1e-12);
    let msd = c["msd"].as_array().unwrap();
    assert!(msd.len() > 10 && msd.iter().all(|g| f(g) > 0.0));
    assert!(c["d_fit"]["a"]["value"].is_number());
    // S(k): k log-spaced from 2 pi / L to 2 pi / dx; S(k) <= N, S -> N as k -> 0.
    let k = c["k"].as_array().unwrap();
    assert_eq!(k.len(), 8);
    assert!((f(&k[0]) - 2.0 * std::f64::consts::PI / 10.0).abs() < 1e-12);
    assert!((f(&k[7]) - 2.0 * std::f64::consts::PI).abs() < 1e-12);
    let s = c["s_k"].as_array().unwrap();
    for w in s.windows(2) {
        assert!(f(&w[1]) < f(&w[0]) + 0.2);
    }
    // S(k) = (1/N) sum_ij sinc(k r_ij) lies below N, and falls to about the
    // one-bead value 1 at k = 2 pi / dx: with the preset's bonds of about 1.05 dx
    // (spread 0.3-2.6 dx) the pair terms average out there. Short bonds would
    // keep it higher (bonds of 0.35 dx, sinc(k b) = 0.4, give S = 2.0 for N = 8).
    assert!(f(&s[0]) < 8.0 && f(&s[0]) > f(&s[7]));
    assert!(f(&s[7]) > 0.8 && f(&s[7]) < 2.5, "{}", s[7]);
    // The ideal chain's value of the window fit, at this N, Rg and wave numbers.
    let ks: Vec<f64> = k.iter().map(f).collect();
    let rg = f(&c["rg2"]["value"]).sqrt();
    let ideal = sdpd_cli::analyze::estimate::nu_sk_ideal(&ks, 8, rg, f(&c["b"])).unwrap();
    assert!(c["nu_sk"]["value"].is_number(), "{}", c["nu_sk"]);
    assert_eq!(f(&c["nu_sk_ideal"]["value"]), ideal);
    assert!(ideal > 1.0, "{ideal}");
    // The group of one trace is that trace.
    assert_eq!(r["groups"][0]["traces"], 1);
    assert_eq!(r["groups"][0]["rg2"]["value"], c["rg2"]["value"]);
}

#[test]
fn summary_csv_and_plots_are_written() {
    let d = scratch();
    chain_run(d.path(), "100", "c.mcap");
    let out = ok(
        d.path(),
        &["analyze", "c.mcap", "--csv", "tables", "--plots", "plots"],
    );
    assert!(
        out.contains("<Rg^2> = ") && out.contains("Rouse p = 7"),
        "{out}"
    );
    for f in [
        "tables/groups.csv",
        "tables/rouse.csv",
        "tables/c-cg.csv",
        "tables/c-msd.csv",
        "tables/c-rouse.csv",
        "tables/c-sk.csv",
        "plots/fig1-rg2-vs-n.svg",
        "plots/c-fig2-sk.svg",
        "plots/c-cg.svg",
        "plots/c-msd.svg",
    ] {
        let text = std::fs::read_to_string(d.path().join(f)).unwrap_or_else(|_| panic!("{f}"));
        assert!(text.lines().count() > 1, "{f}");
    }
    let sk = std::fs::read_to_string(d.path().join("tables/c-sk.csv")).unwrap();
    assert_eq!(sk.lines().next(), Some("k,s_k"));
    assert_eq!(sk.lines().count(), 9);
}

/// Momentum balance on reverse-Poiseuille flow: a 2D solvent (24 x 48, eta = 5,
/// g = 0.05) at kT = 0 from rest for 4000 steps (about 5 start-up times
/// `L^2 / (4 pi^2 nu)`), the second half averaged. Tolerances: the measured
/// `tau_xy` within 5% (rms, of `rho g L/4`) of `rho g (L/4 - y)`, its slope on the
/// lower half within 5% of `-rho g`; the power-law fit Newtonian (`p` within 0.05
/// of 1) with `kappa` and the viscosity against shear rate within 5% of `eta`.
#[test]
fn reverse_poiseuille_momentum_balance_and_newtonian_fit() {
    let d = scratch();
    ok(
        d.path(),
        &[
            "run",
            "rpf-2d",
            "--steps",
            "4000",
            "--set",
            "chains.count=0",
            "--set",
            "fluid.kt=0.0",
            "--set",
            "output.stress=true",
            "--observe-every",
            "20",
            "--frames-every",
            "0",
            "--out",
            "rpf.mcap",
            "-q",
        ],
    );
    let r = json(
        d.path(),
        &["analyze", "rpf.mcap", "--json", "--skip", "0.5"],
    );
    let fl = &r["traces"][0]["flow"];
    assert!(r["traces"][0]["chain"].is_null());
    let (rho, g, l) = (f(&fl["number_mass_density"]), f(&fl["g"]), f(&fl["l"]));
    assert!((rho - 1.0).abs() < 1e-9 && g == 0.05 && l == 48.0);
    let b = &fl["balance"];
    assert!(f(&b["relative"]) < 0.05, "{b}");
    assert!(
        (f(&b["slope_lower"]["value"]) / (-rho * g) - 1.0).abs() < 0.05,
        "{b}"
    );
    let fit = &fl["fit"];
    assert!((f(&fit["p"]["value"]) - 1.0).abs() < 0.05, "{fit}");
    assert!(
        (f(&fit["kappa"]["value"]) / 5.0 - 1.0).abs() < 0.05,
        "{fit}"
    );
    let rh = fl["rheology"].as_array().unwrap();
    assert!(rh.len() >= 8);
    let mean: f64 = rh.iter().map(|x| f(&x["viscosity"])).sum::<f64>() / rh.len() as f64;
    assert!((mean / 5.0 - 1.0).abs() < 0.05, "{mean}");
    // 2D: no N2 and no Psi2.
    assert!(rh.iter().all(|x| x["psi2"].is_null()));
    // The profile columns have one entry per slab.
    let ns = fl["y"].as_array().unwrap().len();
    assert_eq!(ns, 24);
    for k in ["vx", "tau_xy", "n1", "n2"] {
        assert_eq!(fl[k].as_array().unwrap().len(), ns, "{k}");
    }
    let plots = ok(
        d.path(),
        &["analyze", "rpf.mcap", "--plots", "p", "--skip", "0.5"],
    );
    assert!(plots.contains("momentum balance"), "{plots}");
    for f in [
        "rpf-fig8-velocity.svg",
        "rpf-fig10-tau-xy.svg",
        "rpf-viscosity.svg",
    ] {
        assert!(d.path().join("p").join(f).is_file(), "{f}");
    }
}

fn refused(dir: &Path, args: &[&str], want: &str) {
    let o = sdpd(dir, args);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
    let e = stderr(&o);
    assert!(e.contains(want), "{args:?}: {e}");
    assert!(!e.contains("panicked"), "{e}");
}

#[test]
fn bad_input_is_refused_with_exit_2() {
    let d = scratch();
    refused(d.path(), &["analyze", "missing.mcap"], "trace missing.mcap");
    std::fs::write(d.path().join("x.mcap"), "not a trace").unwrap();
    refused(d.path(), &["analyze", "x.mcap"], "not an MCAP file");
    // A single chain and a flow cannot be analysed together.
    chain_run(d.path(), "8", "c.mcap");
    ok(
        d.path(),
        &[
            "run",
            "rpf-2d",
            "--steps",
            "10",
            "--observe-every",
            "5",
            "--out",
            "f.mcap",
            "-q",
        ],
    );
    refused(
        d.path(),
        &["analyze", "c.mcap", "f.mcap"],
        "allowed traces of one kind",
    );
    // No observations.
    ok(
        d.path(),
        &[
            "run",
            "rpf-2d",
            "--steps",
            "2",
            "--observe-every",
            "0",
            "--out",
            "n.mcap",
            "-q",
        ],
    );
    refused(d.path(), &["analyze", "n.mcap"], "no /observables");
    refused(d.path(), &["analyze", "c.mcap", "--skip", "1.5"], "--skip");
    refused(
        d.path(),
        &["sweep", "single-chain", "--beads", "0", "--out", "s"],
        "--beads",
    );
    refused(
        d.path(),
        &[
            "sweep",
            "single-chain",
            "--beads",
            "4",
            "--seeds",
            "0",
            "--out",
            "s",
        ],
        "--seeds",
    );
    // A length that does not fit the box fails before anything runs.
    refused(
        d.path(),
        &[
            "sweep",
            "single-chain",
            "--beads",
            "4,2000",
            "--set",
            "box.n=[9,9,9]",
            "--out",
            "s",
        ],
        "N = 2000",
    );
    assert!(!d.path().join("s").join("n4-s1.mcap").exists());
    refused(
        d.path(),
        &["run", "single-chain", "--set", "output.rouse_modes=5000"],
        "output.rouse_modes",
    );
}

#[test]
fn a_tiny_sweep_runs_every_length_and_seed_and_fits_the_exponents() {
    let d = scratch();
    let r = json(
        d.path(),
        &[
            "sweep",
            "single-chain",
            "--beads",
            "3,6",
            "--seeds",
            "2",
            "--jobs",
            "2",
            "--steps",
            "60",
            "--set",
            "box.n=[9,9,9]",
            "--set",
            "output.observe_every=3",
            "--set",
            "output.frames_every=0",
            "--set",
            "output.chains=true",
            "--out",
            "sw",
            "--json",
        ],
    );
    let traces = r["traces"].as_array().unwrap();
    assert_eq!(traces.len(), 4);
    for (n, s) in [(3, 1), (3, 2), (6, 1), (6, 2)] {
        assert!(d.path().join(format!("sw/n{n}-s{s}.mcap")).is_file());
    }
    let g = r["groups"].as_array().unwrap();
    assert_eq!(g.len(), 2);
    assert_eq!(g[0]["beads"], 3);
    assert_eq!(g[1]["traces"], 2);
    // The group mean is the mean of its traces.
    let per: Vec<f64> = traces
        .iter()
        .filter(|t| t["chain"]["beads"] == 6)
        .map(|t| f(&t["chain"]["rg2"]["value"]))
        .collect();
    assert_eq!(per.len(), 2);
    assert!((f(&g[1]["rg2"]["value"]) - (per[0] + per[1]) / 2.0).abs() < 1e-12);
    // nu from two lengths: the slope of ln Rg^2 between them, halved.
    let want = (f(&g[1]["rg2"]["value"]) / f(&g[0]["rg2"]["value"])).ln() / (2.0f64).ln() / 2.0;
    assert!((f(&r["scaling"]["nu_rg"]["value"]) - want).abs() < 1e-12);
    // The seeds differ, so the runs do.
    assert_ne!(per[0], per[1]);
    // The caveats: an exponent outside [0.25, 1] is named under `warnings`.
    let warnings: Vec<&str> = r["warnings"]
        .as_array()
        .unwrap()
        .iter()
        .map(|w| w.as_str().unwrap())
        .collect();
    let nu = f(&r["scaling"]["nu_rg"]["value"]);
    assert_eq!(
        !(0.25..=1.0).contains(&nu),
        warnings.iter().any(|w| w.starts_with("nu(Rg) = ")),
        "nu(Rg) = {nu}: {warnings:?}"
    );
}

/// [`CHAIN`] with frames every 10 steps, so that the bond lengths are measured.
fn framed_run(dir: &Path, steps: &str, out: &str, extra: &[&str]) {
    let mut run: Vec<&str> = CHAIN
        .iter()
        .map(|&a| if a == "0" { "10" } else { a })
        .collect();
    run.extend(["--steps", steps, "--out", out]);
    run.extend(extra);
    ok(dir, &run);
}

#[test]
fn bond_statistics_and_kind_temperatures_agree_with_the_trace() {
    let d = scratch();
    framed_run(d.path(), "200", "c.mcap", &[]);
    let r = report(d.path(), &["c.mcap"]);
    let t = &r["traces"][0];
    let b = &t["chain"]["bonds"];
    let data = sdpd_cli::analyze::data::read(&d.path().join("c.mcap")).unwrap();
    // Frames at steps 0, 10, ..., 200 (the final one on beat), 7 bonds each.
    assert_eq!(data.bond_frames.len(), 21);
    assert!(data.bond_frames.iter().all(|f| f.1.len() == 7));
    assert_eq!(data.bond_frames[3].0, 30);
    assert_eq!(b["frames"], 21);
    assert_eq!(b["samples"], 147);
    let all: Vec<f64> = data.bond_frames.iter().flat_map(|f| f.1.clone()).collect();
    let mean = all.iter().sum::<f64>() / all.len() as f64;
    let rms = (all.iter().map(|x| x * x).sum::<f64>() / all.len() as f64).sqrt();
    assert!((f(&b["mean"]["value"]) / mean - 1.0).abs() < 1e-12);
    assert!((f(&b["rms"]["value"]) / rms - 1.0).abs() < 1e-12);
    // The frames at steps 0, 20, 40, ... are observed states too (every 4
    // steps), so the run's largest bond is at least theirs.
    // The preset's bond (docs/paper.md, the chain model).
    let r0 = f(&b["r0"]);
    assert_eq!(r0, 3.0);
    assert_eq!(f(&t["chain"]["fene_r0"]), 3.0);
    let max_frames = all
        .iter()
        .cloned()
        .fold(0.0, |a: f64, x: f64| if x > a { x } else { a });
    assert!((f(&b["max_frames"]) - max_frames).abs() < 1e-12);
    let max_obs = data
        .obs
        .iter()
        .map(|o| o.max_bond_stretch)
        .fold(0.0, |a: f64, x: f64| if x > a { x } else { a });
    assert!((f(&b["max_run"]) - max_obs * r0).abs() < 1e-12);
    let max_shared = data
        .bond_frames
        .iter()
        .filter(|fr| fr.0 % 20 == 0)
        .flat_map(|fr| fr.1.iter().cloned())
        .fold(0.0, |a: f64, x: f64| if x > a { x } else { a });
    assert!(f(&b["max_run"]) >= max_shared * (1.0 - 1e-12));
    let hist = b["histogram"].as_array().unwrap();
    assert_eq!(hist.len(), 40);
    assert!((hist.iter().map(f).sum::<f64>() - 1.0).abs() < 1e-12);
    let above = all.iter().filter(|&&x| x > 0.9 * r0).count() as f64 / all.len() as f64;
    assert_eq!(f(&b["beyond_0_9_r0"]), above);
    // Swelling: <Rg^2> over the ideal chain of the measured rms bond, N = 8.
    let ideal = rms * rms * 63.0 / 48.0;
    let sw = f(&t["chain"]["swelling"]["value"]);
    assert!((sw * ideal / f(&t["chain"]["rg2"]["value"]) - 1.0).abs() < 1e-12);
    // Kinetic temperature by kind: the mean of the observations' values.
    let kt = t["kind_temperature"].as_array().unwrap();
    assert_eq!(kt.len(), 2);
    for k in 0..2 {
        let n = data.obs.len() as f64;
        let m: f64 = data.obs.iter().map(|o| o.kind_temperature[k]).sum::<f64>() / n;
        assert!((f(&kt[k]["value"]) / m - 1.0).abs() < 1e-12);
    }
}

#[test]
fn a_resumed_run_is_joined_to_the_run_it_continues() {
    let d = scratch();
    framed_run(d.path(), "400", "full.mcap", &[]);
    framed_run(d.path(), "160", "a.mcap", &[]);
    resume(d.path(), "a.ckpt", "240", "b.mcap");
    let full = report(d.path(), &["full.mcap"]);
    let joined = report(d.path(), &["b.mcap", "a.mcap"]);
    // Resume is bit-identical: the joined series are the uninterrupted run's.
    let keys = ["rg2", "re2", "c_g", "msd", "bonds"];
    assert_joined_as_whole(&joined, &full, "a.mcap + b.mcap", &keys);
    // Its tables are named after the run's folder and first segment, so that the
    // segments of several runs (each a `seg-0.mcap`, ...) do not overwrite them.
    let (a, b) = (d.path().join("a.mcap"), d.path().join("b.mcap"));
    let (a, b) = (a.to_str().unwrap(), b.to_str().unwrap());
    ok(d.path(), &["analyze", a, b, "--skip", "0", "--csv", "t"]);
    let folder = d.path().file_name().unwrap().to_string_lossy().to_string();
    assert!(d.path().join(format!("t/{folder}-a-cg.csv")).exists());
    // Another seed is another run: kept apart.
    framed_run(d.path(), "160", "s.mcap", &["--seed", "9"]);
    let two = report(d.path(), &["a.mcap", "s.mcap"]);
    assert_eq!(two["traces"].as_array().unwrap().len(), 2);
}

/// A segment killed hard ends at its last complete record, which may be the grid
/// step before a checkpoint that is not on the observation grid; the resume from
/// that checkpoint starts past the segment's end but misses no grid step, so it
/// is joined: the joined run measures what the run in one piece does. A resume
/// that leaves a grid step out is kept apart.
#[test]
fn a_resume_from_a_checkpoint_off_the_grid_joins_without_a_missing_step() {
    let d = scratch();
    chain_run(d.path(), "400", "full.mcap");
    // Observations every 4 steps: `a` ends at 161 (its last grid step 160), the
    // checkpoints at 162 (the next grid step 164 still to come) and 166 (past it).
    chain_run(d.path(), "161", "a.mcap");
    chain_run(d.path(), "162", "k.mcap");
    chain_run(d.path(), "166", "g.mcap");
    resume(d.path(), "k.ckpt", "238", "b.mcap");
    resume(d.path(), "g.ckpt", "234", "c.mcap");
    let full = report(d.path(), &["full.mcap"]);
    let joined = report(d.path(), &["a.mcap", "b.mcap"]);
    let keys = ["rg2", "re2", "c_g", "msd", "rouse"];
    assert_joined_as_whole(&joined, &full, "a.mcap + b.mcap", &keys);
    let gap = report(d.path(), &["a.mcap", "c.mcap"]);
    assert_eq!(gap["traces"].as_array().unwrap().len(), 2, "{gap}");
}

/// A small 2D solvent with 64 one-bead chains: the solvent tracers' `D` agrees
/// with the one-bead chains' (the same particles but for their kind) within
/// their combined errors, each error the scatter of tracer groups; a run without
/// tracers writes the same trace as one with `output.tracers = 0`; too many
/// tracers are refused.
#[test]
fn solvent_tracers_diffuse_like_one_bead_chains() {
    let d = scratch();
    let scene = [
        "run",
        "melt-2d",
        "--set",
        "box.n=[16,16,1]",
        "--set",
        "chains.beads=1",
        "--set",
        "chains.count=64",
        "--set",
        "output.chains=true",
        "--steps",
        "2000",
        "--observe-every",
        "5",
        "--frames-every",
        "0",
        "-q",
    ];
    let with = |extra: &[&'static str], out: &'static str| {
        let mut a = scene.to_vec();
        a.extend(extra);
        a.extend(["--out", out]);
        ok(d.path(), &a);
    };
    with(&["--set", "output.tracers=64"], "t.mcap");
    let r = json(d.path(), &["analyze", "t.mcap", "--json"]);
    let t = &r["traces"][0];
    let sol = &t["solvent"]["d"];
    let bead = &t["chain"]["d_l"];
    assert_eq!(t["solvent"]["tracers"], 64);
    assert_eq!(sol["method"], "scatter of 8 independent tracer groups");
    let (a, b) = (f(&sol["value"]), f(&bead["value"]));
    let err = f(&sol["err"]).hypot(f(&bead["err"]));
    assert!(a > 0.0 && err > 0.0 && err < 0.5 * a, "{sol} {bead}");
    assert!(
        (a - b).abs() < 3.0 * err,
        "solvent {sol} vs one-bead chains {bead}"
    );
    // Without tracers: no field, the same bytes as with zero tracers.
    with(&[], "none.mcap");
    with(&["--set", "output.tracers=0"], "zero.mcap");
    let size = |n: &str| std::fs::metadata(d.path().join(n)).unwrap().len();
    assert_eq!(size("none.mcap"), size("zero.mcap"));
    assert!(size("none.mcap") < size("t.mcap"));
    let r = json(d.path(), &["analyze", "none.mcap", "--json"]);
    assert!(r["traces"][0]["solvent"].is_null());
    // More tracers than solvent particles (256 - 64).
    let mut a = scene.to_vec();
    a.extend(["--set", "output.tracers=193", "--out", "bad.mcap"]);
    let o = sdpd(d.path(), &a);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("output.tracers = 193: allowed 0 to 192"),
        "{}",
        stderr(&o)
    );
}
