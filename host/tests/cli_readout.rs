//! The run summary's temperatures: averaged after the stated skip, and in a scene
//! that drives a flow named as including the flow, with the peculiar temperature
//! per axis beside it.

mod common;
use common::*;

/// The number after `key` in `line` (up to the next space or comma).
fn number_after(line: &str, key: &str) -> f64 {
    let at = line
        .find(key)
        .unwrap_or_else(|| panic!("{key:?} in {line}"))
        + key.len();
    let tail = &line[at..];
    let end = tail.find([' ', ',']).unwrap_or(tail.len());
    tail[..end]
        .parse()
        .unwrap_or_else(|e| panic!("{e}: {line}"))
}

#[test]
fn a_flow_reports_the_peculiar_temperature_per_axis_after_the_skip() {
    let d = scratch();
    // The default scene is a 2D reverse-Poiseuille flow, observed every 5 steps.
    let out = ok(
        d.path(),
        &["run", "--steps", "100", "--set", "output.observe_every=5"],
    );
    let plain = out
        .lines()
        .find(|l| l.starts_with("kinetic temperature, mean flow included, T/kT = "))
        .unwrap_or_else(|| panic!("no plain temperature line:\n{out}"));
    // Steps 10, 15, ..., 100: the first 10% of the run's 100 steps skipped.
    assert!(
        plain.contains("mean of 19 observations from step 10 on, the first 10% of the run skipped"),
        "{plain}"
    );
    let peculiar = out
        .lines()
        .find(|l| l.starts_with("peculiar temperature T/kT (the mean flow of "))
        .unwrap_or_else(|| panic!("no peculiar temperature line:\n{out}"));
    for key in [": x ", ", y "] {
        let t = number_after(peculiar, key);
        assert!((0.8..1.2).contains(&t), "{key}{t}: {peculiar}");
    }
    assert!(
        !peculiar.contains(", z "),
        "a 2D scene has no z: {peculiar}"
    );
}

#[test]
fn a_scene_without_flow_reports_one_temperature() {
    let d = scratch();
    let out = ok(
        d.path(),
        &[
            "run",
            "chain-3d",
            "--steps",
            "20",
            "--set",
            "output.observe_every=2",
        ],
    );
    assert!(
        out.contains("kinetic temperature T/kT = ")
            && out.contains("mean of 10 observations from step 2 on"),
        "{out}"
    );
    assert!(!out.contains("peculiar"), "{out}");
}
