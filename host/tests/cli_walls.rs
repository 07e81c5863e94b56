//! The `[walls]` and `[shear]` sections: a walled and a sheared scene file run from
//! the CLI to the trajectory of the same scene built with the core's API, `check`
//! states their limits and cost, and bad values exit 2 naming the key.

mod common;
use common::*;
use sdpd::preset::Scene;
use sdpd::{BodyForce, HeapStore, LeesEdwards, Walls};
use std::path::Path;

/// Steps of each run.
const STEPS: u64 = 12;

/// The golden scene as text with `edits` (`from`, `to`) applied and `extra`
/// appended; written to `dir/name`.
fn scene_file(dir: &Path, name: &str, edits: &[(&str, &str)], extra: &str) -> String {
    let mut text = ok(dir, &["scenes", "show", "golden"]);
    for (from, to) in edits {
        assert!(text.contains(from), "{from}");
        text = text.replacen(from, to, 1);
    }
    text.push_str(extra);
    let f = dir.join(name);
    std::fs::write(&f, text).unwrap();
    f.to_str().unwrap().to_string()
}

/// Golden without chains, with a third kind for the walls, between walls at y = 3
/// and 7 (Ly = 10), the top one moving.
const WALLED: &[(&str, &str)] = &[
    ("kinds = 2 ", "kinds = 3 "),
    ("masses = [1.0, 1.5]", "masses = [1.0, 1.5, 1.0]"),
    ("count = 3 ", "count = 0 "),
];
const WALLS: &str = "\n[walls]\nkind = 2\nlo = 3.0\nhi = 7.0\nu_lo = 0.0\nu_hi = 0.5\nextrapolate = true\nrepulsion = 20.0\n";

/// Golden without chains or body force, 12 sites along x, sheared.
const SHEARED: &[(&str, &str)] = &[
    ("n = [9, 10, 11]", "n = [12, 10, 11]"),
    ("count = 3 ", "count = 0 "),
    ("kind = \"reverse-poiseuille\"", "kind = \"none\""),
    ("g = 0.05 ", "# g = 0.05 "),
];
const SHEAR: &str = "\n[shear]\ngamma_dot = 0.05\n";

/// The state hash after [`STEPS`] steps of `scene`, built and stepped with the
/// core's API.
fn core_hash(scene: &Scene) -> String {
    let mut store = HeapStore::new(scene.sizes().unwrap());
    let mut sim = scene.build(store.view()).unwrap();
    for _ in 0..STEPS {
        sim.step().unwrap();
    }
    format!("state-hash: 0x{:016x}", sim.state_hash())
}

fn golden() -> Scene {
    let mut s = *sdpd::preset::find("golden").unwrap();
    s.lattice.chains = 0;
    s.steps = STEPS;
    s
}

#[test]
fn a_walled_scene_file_runs_as_the_core_builds_it() {
    let d = scratch();
    let f = scene_file(d.path(), "walled.toml", WALLED, WALLS);
    let steps = STEPS.to_string();
    let cli = run_hash(
        d.path(),
        &["run", &f, "--steps", &steps, "--out", "o/w.mcap"],
    );
    let mut s = golden();
    s.config.kinds = 3;
    s.config.masses = [1.0, 1.5, 1.0, 1.0];
    s.config.walls = Some(Walls {
        kind: 2,
        lo: 3.0,
        hi: 7.0,
        u_lo: 0.0,
        u_hi: 0.5,
        extrapolate: true,
        repulsion: 20.0,
    });
    assert_eq!(cli, core_hash(&s));
    // Every observation counts the uses of the safety net: none here (kT = 1 with
    // the repulsion).
    let counts = reflections(&d.path().join("o/w.mcap"));
    assert!(
        !counts.is_empty() && counts.iter().all(|c| *c == Some(0)),
        "{counts:?}"
    );
    // Printed back, the section is kept.
    let shown = ok(d.path(), &["check", &f, "--trial-steps", "0"]);
    assert!(shown.contains("walls      kind 2:"), "{shown}");
    assert!(shown.contains("wall particles"), "{shown}");
    assert!(shown.contains("Mach"), "{shown}");
    assert!(shown.contains("cost       "), "{shown}");
}

/// The `wall_reflections` of every `/observables` message of a trace.
fn reflections(trace: &Path) -> Vec<Option<u64>> {
    let buf = std::fs::read(trace).unwrap();
    mcap::MessageStream::new(&buf)
        .unwrap()
        .map(|m| m.unwrap())
        .filter(|m| m.channel.topic == "/observables")
        .map(|m| {
            let v: serde_json::Value = serde_json::from_slice(&m.data).unwrap();
            v.get("wall_reflections").map(|c| c.as_u64().unwrap())
        })
        .collect()
}

#[test]
fn a_sheared_scene_file_runs_as_the_core_builds_it() {
    let d = scratch();
    let f = scene_file(d.path(), "sheared.toml", SHEARED, SHEAR);
    let steps = STEPS.to_string();
    let cli = run_hash(
        d.path(),
        &["run", &f, "--steps", &steps, "--out", "o/s.mcap"],
    );
    let mut s = golden();
    s.lattice.n = [12, 10, 11];
    s.config.box_len = s.lattice.box_len();
    s.config.body = BodyForce::None;
    s.config.shear = Some(LeesEdwards { gamma_dot: 0.05 });
    assert_eq!(cli, core_hash(&s));
    // Without walls the observations carry no count.
    let counts = reflections(&d.path().join("o/s.mcap"));
    assert!(
        !counts.is_empty() && counts.iter().all(Option::is_none),
        "{counts:?}"
    );
    let shown = ok(d.path(), &["check", &f, "--trial-steps", "0"]);
    assert!(shown.contains("shear      gamma_dot = 0.05"), "{shown}");
    assert!(shown.contains("gamma_dot Ly / 2"), "{shown}");
}

/// Scenes without the sections print no such section.
#[test]
fn scenes_without_walls_or_shear_print_neither() {
    let d = scratch();
    let shown = ok(d.path(), &["scenes", "show", "golden"]);
    assert!(!shown.contains("[walls]") && !shown.contains("[shear]"));
}

/// Each refusal names the key, its value and the allowed range; exit code 2.
#[test]
fn bad_walls_and_shear_exit_2_naming_the_key() {
    let d = scratch();
    let walled = |name: &str, walls: &str| scene_file(d.path(), name, WALLED, walls);
    let cases: Vec<(String, Vec<&str>)> = vec![
        (
            walled("k.toml", "\n[walls]\nkind = 0\nlo = 3.0\nhi = 7.0\n"),
            vec!["walls.kind = 0", "allowed"],
        ),
        (
            walled("off.toml", "\n[walls]\nkind = 2\nlo = 3.5\nhi = 7.0\n"),
            vec![
                "walls.lo = 3.5",
                "lattice plane",
                "allowed a whole number of box.dx",
            ],
        ),
        (
            walled("thin.toml", "\n[walls]\nkind = 2\nlo = 1.0\nhi = 7.0\n"),
            vec!["walls.lo = 1", "allowed at least one support"],
        ),
        (
            walled("hi.toml", "\n[walls]\nkind = 2\nlo = 3.0\nhi = 9.0\n"),
            vec!["walls.hi = 9", "allowed"],
        ),
        (
            walled(
                "both.toml",
                "\n[walls]\nkind = 2\nlo = 3.0\nhi = 7.0\n\n[shear]\ngamma_dot = 0.1\n",
            ),
            vec![
                "shear.gamma_dot = 0.1",
                "allowed [shear] only without walls",
            ],
        ),
        (
            scene_file(d.path(), "short.toml", &SHEARED[1..], SHEAR),
            vec![
                "box.n[0]",
                "shear.gamma_dot",
                "allowed box.n[0] * box.dx >= 4 * kernel.support",
            ],
        ),
    ];
    for (f, must) in &cases {
        let o = sdpd(d.path(), &["check", f, "--trial-steps", "0"]);
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{f}: {e}");
        for m in must {
            assert!(e.contains(m), "{f}: `{m}` not in {e}");
        }
    }
}
