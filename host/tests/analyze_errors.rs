//! The error bars of `sdpd analyze` on fitted estimates are statistical errors:
//! over independent seeds of one scene, the error each run reports for the
//! relaxation time `tau_G` (chain groups) and the reverse-Poiseuille power-law
//! index `p` (time blocks) is of the size of the actual scatter of the estimate
//! between the seeds, and the summary prints no fit residual as `±`.

mod common;
use common::*;
use serde_json::Value;
use std::path::Path;

fn json(dir: &Path, args: &[&str]) -> Value {
    let out = ok(dir, args);
    serde_json::from_str(&out).unwrap_or_else(|e| panic!("not JSON ({e}):\n{out}"))
}

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

/// The sample standard deviation of `x` and the mean of `e`.
fn sd_and_mean(x: &[f64], e: &[f64]) -> (f64, f64) {
    let n = x.len() as f64;
    let m = x.iter().sum::<f64>() / n;
    let sd = (x.iter().map(|v| (v - m) * (v - m)).sum::<f64>() / (n - 1.0)).sqrt();
    (sd, e.iter().sum::<f64>() / e.len() as f64)
}

const SEEDS: u64 = 6;

/// 8 chains of 8 beads in a 10^3 box, 1500 steps, 6 seeds, the first 20%
/// skipped: each run's `tau_G` error is the scatter of 8 chain groups; their
/// mean is within a factor 2.5 of the standard deviation of `tau_G` over the
/// seeds (6 seeds fix that to about 30%); the seeds combined carry the
/// scatter over runs.
#[test]
fn the_tau_g_error_is_the_scatter_between_seeds() {
    let d = scratch();
    let mut paths = Vec::new();
    for s in 1..=SEEDS {
        let out = format!("c{s}.mcap");
        let seed = s.to_string();
        ok(
            d.path(),
            &[
                "run",
                "single-chain",
                "--seed",
                &seed,
                "--set",
                "box.n=[10,10,10]",
                "--set",
                "chains.beads=8",
                "--set",
                "chains.count=8",
                "--observe-every",
                "4",
                "--frames-every",
                "0",
                "--steps",
                "1500",
                "--out",
                &out,
                "-q",
            ],
        );
        paths.push(out);
    }
    let mut args: Vec<&str> = vec!["analyze", "--json", "--skip", "0.2"];
    args.extend(paths.iter().map(String::as_str));
    let r = json(d.path(), &args);
    let (mut v, mut e) = (Vec::new(), Vec::new());
    for t in r["traces"].as_array().unwrap() {
        let tau = &t["chain"]["tau_g"];
        assert_eq!(
            tau["method"], "scatter of 8 independent tracer groups",
            "{tau}"
        );
        v.push(f(&tau["value"]));
        e.push(f(&tau["err"]));
    }
    let (sd, err) = sd_and_mean(&v, &e);
    println!("tau_G over {SEEDS} seeds: {v:.3?}; sd {sd:.3}, mean reported error {err:.3}");
    assert!((0.4..2.5).contains(&(err / sd)), "{err} vs {sd}");
    let g = &r["groups"][0]["tau_g"];
    assert_eq!(g["method"], format!("combined over {SEEDS} runs"));
    let text = ok(
        d.path(),
        &args[..1]
            .iter()
            .chain(&args[4..])
            .copied()
            .collect::<Vec<_>>(),
    );
    assert!(!text.contains("fit residual"), "{text}");
    assert!(text.contains("tau_G (C_G on [0.1, 1]) = "), "{text}");
}

/// `rpf-2d` without chains at kT = 1, 4000 steps, 6 seeds, the second half
/// used: each run's errors of `p` and of the momentum balance's slope are
/// from 10 time blocks; their mean is within a factor 2.5 of the scatter of
/// the estimate over the seeds.
#[test]
fn the_power_law_fit_error_is_the_scatter_between_seeds() {
    let d = scratch();
    let (mut p, mut pe, mut sl, mut se) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for s in 1..=SEEDS {
        let out = format!("r{s}.mcap");
        let seed = s.to_string();
        ok(
            d.path(),
            &[
                "run",
                "rpf-2d",
                "--seed",
                &seed,
                "--steps",
                "4000",
                "--set",
                "chains.count=0",
                "--set",
                "output.stress=true",
                "--observe-every",
                "20",
                "--frames-every",
                "0",
                "--out",
                &out,
                "-q",
            ],
        );
        let r = json(d.path(), &["analyze", &out, "--json", "--skip", "0.5"]);
        let fl = &r["traces"][0]["flow"];
        for (k, x) in [
            ("p", &fl["fit"]["p"]),
            ("slope", &fl["balance"]["slope_lower"]),
        ] {
            assert_eq!(x["method"], "block averaging, 10 blocks", "{k}: {x}");
        }
        p.push(f(&fl["fit"]["p"]["value"]));
        pe.push(f(&fl["fit"]["p"]["err"]));
        sl.push(f(&fl["balance"]["slope_lower"]["value"]));
        se.push(f(&fl["balance"]["slope_lower"]["err"]));
        if s == 1 {
            let text = ok(d.path(), &["analyze", &out, "--skip", "0.5"]);
            assert!(!text.contains("fit residual"), "{text}");
        }
    }
    let (sd_p, err_p) = sd_and_mean(&p, &pe);
    let (sd_s, err_s) = sd_and_mean(&sl, &se);
    println!("p over {SEEDS} seeds: {p:.3?}; sd {sd_p:.3}, mean reported error {err_p:.3}");
    println!("slope: {sl:.4?}; sd {sd_s:.4}, mean reported error {err_s:.4}");
    assert!((0.4..2.5).contains(&(err_p / sd_p)), "{err_p} vs {sd_p}");
    assert!((0.4..2.5).contains(&(err_s / sd_s)), "{err_s} vs {sd_s}");
    // Newtonian within the errors.
    let (mp, n) = (
        p.iter().sum::<f64>() / p.len() as f64,
        (p.len() as f64).sqrt(),
    );
    assert!((mp - 1.0).abs() < 4.0 * sd_p / n, "{mp}");
}
