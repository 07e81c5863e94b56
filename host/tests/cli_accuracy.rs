//! Accuracy presets in scene files (`accuracy = "fast" | "balanced" | "accurate"`,
//! docs/tradeoffs.md): what they set, the precedence of keys given in the file, the
//! round trip through printed scenes and checkpoints, unknown names, and the
//! warning when the binary lacks the preset's precision or maths features.

mod common;
use common::*;
use sdpd::kernel::KernelKind;
use sdpd::noise::{NoiseVariant, NormalMethod};
use sdpd_cli::accuracy::{self, PRESETS};
use sdpd_cli::render::to_toml;
use sdpd_cli::scenefile::{self, DtRule, Spec};

/// `scenes show golden` with the numerics the presets cover taken out (normals,
/// time step, noise variant, kernel) and `accuracy = NAME` in.
fn bare(name: &str) -> String {
    let text = to_toml(&Spec::from_preset(sdpd::preset::find("golden").unwrap()));
    let mut out = String::new();
    let mut section = "";
    for line in text.lines() {
        let t = line.trim_start();
        if t.starts_with('[') {
            section = if t.starts_with("[kernel]") {
                "kernel"
            } else if t.starts_with("[noise]") {
                "noise"
            } else {
                ""
            };
            if !section.is_empty() {
                continue;
            }
        }
        if !section.is_empty() || t.starts_with("dt =") || t.starts_with("# accuracy") {
            continue;
        }
        out.push_str(line);
        out.push('\n');
        if t.starts_with("seed =") {
            out.push_str(&format!("accuracy = \"{name}\"\n"));
        }
    }
    out
}

fn parse(text: &str) -> Result<Spec, sdpd_cli::error::Failure> {
    scenefile::parse("s.toml", text, &[]).map(|(s, _)| s)
}

#[test]
fn a_preset_fills_every_choice_the_scene_leaves_out() {
    for a in &PRESETS {
        let spec = parse(&bare(a.name)).unwrap();
        let c = &spec.config;
        assert_eq!(spec.accuracy, Some(a));
        assert_eq!(c.normals, a.normals);
        assert_eq!(c.noise, a.noise);
        assert_eq!(c.kernel, a.kernel);
        assert_eq!(c.support, a.support_dx * c.dx);
        assert_eq!(spec.dt_rule, DtRule::Fraction(a.dt_fraction));
    }
    // The table of docs/tradeoffs.md.
    let fast = accuracy::find("fast").unwrap();
    assert_eq!(
        (fast.precision, fast.maths, fast.normals, fast.dt_fraction),
        ("f32", "micromath", NormalMethod::Uniform, 1.0)
    );
    let bal = accuracy::find("balanced").unwrap();
    assert_eq!(
        (bal.precision, bal.maths, bal.normals, bal.dt_fraction),
        ("f32", "libm", NormalMethod::Ziggurat, 0.5)
    );
    let acc = accuracy::find("accurate").unwrap();
    assert_eq!(
        (acc.precision, acc.maths, acc.normals, acc.dt_fraction),
        ("f64", "libm", NormalMethod::Ziggurat, 0.25)
    );
    for a in &PRESETS {
        assert_eq!(
            (a.noise, a.kernel, a.support_dx),
            (NoiseVariant::EspanolRevenga, KernelKind::Lucy, 2.7)
        );
    }
}

#[test]
fn keys_given_in_the_file_win_over_the_preset() {
    let base = bare("fast");
    let with = base
        .replace(
            "[body]",
            "[noise]\nvariant = \"full\"\nnormals = \"box-muller\"\n\n[kernel]\nkind = \"quintic\"\nsupport = 3.0\n\n[body]",
        )
        .replace("lambda = ", "dt = 0.004\nlambda = ");
    let spec = parse(&with).unwrap();
    let c = &spec.config;
    assert_eq!(c.noise, NoiseVariant::Full);
    assert_eq!(c.normals, NormalMethod::BoxMuller);
    assert_eq!(c.kernel, KernelKind::Quintic);
    assert_eq!(c.support, 3.0);
    assert_eq!((spec.dt_rule, c.dt), (DtRule::Explicit, 0.004));
    // A dt_fraction given wins too.
    let spec = parse(&base.replace("lambda = ", "dt_fraction = 0.3\nlambda = ")).unwrap();
    assert_eq!(spec.dt_rule, DtRule::Fraction(0.3));
    // `check` lists where the scene departs from its preset.
    let d = scratch();
    std::fs::write(d.path().join("s.toml"), &with).unwrap();
    let out = ok(d.path(), &["check", "s.toml", "--trial-steps", "0"]);
    let line = out
        .lines()
        .find(|l| l.starts_with("accuracy   fast ("))
        .unwrap();
    for want in [
        "keys given in the scene win: noise.normals = \"box-muller\" (preset \"uniform\")",
        "noise.variant = \"full\" (preset \"espanol-revenga\")",
        "kernel.kind = \"quintic\" (preset \"lucy\")",
        "kernel.support = 3.0 (preset 2.7 dx = 2.7)",
        "of the binding limit (preset 1)",
    ] {
        assert!(line.contains(want), "{want}: {line}");
    }
    std::fs::write(d.path().join("b.toml"), &base).unwrap();
    let out = ok(d.path(), &["check", "b.toml", "--trial-steps", "0"]);
    assert!(out.contains("; the scene follows it\n"), "{out}");
    assert!(out.contains("dt is 1.000 of it"), "{out}");
}

#[test]
fn naming_a_preset_with_set_replaces_the_files_normals_and_time_step() {
    // golden gives ziggurat normals and dt = 0.015; noise and kernel stay the file's.
    let sets = vec![
        scenefile::parse_set("noise.variant=full").unwrap(),
        scenefile::parse_set("accuracy=fast").unwrap(),
    ];
    let text = to_toml(&Spec::from_preset(sdpd::preset::find("golden").unwrap()));
    let (spec, _) = scenefile::parse("golden", &text, &sets).unwrap();
    assert_eq!(spec.config.normals, NormalMethod::Uniform);
    assert_eq!(spec.dt_rule, DtRule::Fraction(1.0));
    assert_eq!(spec.config.noise, NoiseVariant::Full);
    // A later --set wins again.
    let mut later = sets.clone();
    later.push(scenefile::parse_set("time.dt=0.01").unwrap());
    let (spec, _) = scenefile::parse("golden", &text, &later).unwrap();
    assert_eq!((spec.dt_rule, spec.config.dt), (DtRule::Explicit, 0.01));
}

#[test]
fn without_a_preset_the_numerics_are_required() {
    let text = bare("fast").replace("accuracy = \"fast\"\n", "");
    let e = parse(&text).unwrap_err();
    assert_eq!(e.code as i32, 2);
    assert!(
        e.msg.contains("kernel.kind is missing: allowed"),
        "{}",
        e.msg
    );
    // A kernel of its own needs its own support.
    let text = bare("fast").replace("[body]", "[kernel]\nkind = \"quintic\"\n\n[body]");
    let e = parse(&text).unwrap_err();
    assert!(e.msg.contains("kernel.support is missing"), "{}", e.msg);
    assert!(e.msg.contains("quintic"), "{}", e.msg);
}

#[test]
fn an_unknown_preset_is_exit_2_naming_the_allowed_ones() {
    let d = scratch();
    std::fs::write(d.path().join("s.toml"), bare("turbo")).unwrap();
    let o = sdpd(d.path(), &["check", "s.toml"]);
    assert_eq!(o.status.code(), Some(2));
    let e = stderr(&o);
    let line = bare("turbo")
        .lines()
        .position(|l| l.starts_with("accuracy"))
        .unwrap()
        + 1;
    assert!(
        e.starts_with(&format!(
            "error: s.toml:{line}:12: accuracy = \"turbo\" is unknown: allowed \"fast\", \"balanced\" or \"accurate\""
        )),
        "{e}"
    );
    let o = sdpd(d.path(), &["check", "golden", "--set", "accuracy=1"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--set accuracy=1"), "{}", stderr(&o));
}

#[test]
fn the_key_round_trips_through_printed_scenes_and_checkpoints() {
    for a in &PRESETS {
        let text = bare(a.name);
        let (mut spec, src) = scenefile::parse("s.toml", &text, &[]).unwrap();
        sdpd_cli::setup::resolve(&mut spec, &src).unwrap();
        let printed = to_toml(&spec);
        assert!(
            printed.contains(&format!("accuracy = \"{}\"", a.name)),
            "{printed}"
        );
        let back = parse(&printed).unwrap();
        assert_eq!(back.accuracy, Some(a));
        // The same bits, the resolved step included.
        assert_eq!(back.config, spec.config);
        let again = to_toml(&back);
        assert_eq!(
            to_toml(&parse(&again).unwrap()),
            again,
            "printing is not a fixed point"
        );
    }
    // `scenes show` prints the key as a comment; uncommented, it changes nothing
    // the file gives (every key is given) but is kept.
    let d = scratch();
    let shown = ok(d.path(), &["scenes", "show", "golden"]);
    let on = shown.replacen("# accuracy = \"balanced\"", "accuracy = \"balanced\"", 1);
    assert_ne!(on, shown);
    let a = parse(&shown).unwrap();
    let b = parse(&on).unwrap();
    assert_eq!(b.accuracy, accuracy::find("balanced"));
    assert_eq!(a.config, b.config);
    assert_eq!(
        sdpd_cli::identity::physics_hash(&a),
        sdpd_cli::identity::physics_hash(&b)
    );
    // A run stores the resolved scene with the key; resume reads it back.
    std::fs::write(d.path().join("s.toml"), bare("accurate")).unwrap();
    ok(
        d.path(),
        &["run", "s.toml", "--steps", "4", "-q", "--out", "a.mcap"],
    );
    let ck = sdpd_cli::checkpoint::read(&d.path().join("a.ckpt")).unwrap();
    assert!(
        ck.scene_toml.contains("accuracy = \"accurate\""),
        "{}",
        ck.scene_toml
    );
    let stored = parse(&ck.scene_toml).unwrap();
    let fresh = parse(&bare("accurate")).unwrap();
    assert_eq!(stored.config.normals, fresh.config.normals);
    assert_eq!(stored.dt_rule, DtRule::Explicit);
    ok(
        d.path(),
        &["resume", "a.ckpt", "--steps", "2", "-q", "--out", "b.mcap"],
    );
}

#[test]
fn check_and_run_warn_when_the_build_lacks_the_presets_features() {
    let d = scratch();
    for a in &PRESETS {
        let f = format!("{}.toml", a.name);
        std::fs::write(d.path().join(&f), bare(a.name)).unwrap();
        let out = ok(d.path(), &["check", &f, "--trial-steps", "0"]);
        let warn = format!(
            "warning    accuracy = \"{}\" wants an {} + {} build but this binary is {} + {}: build it with `cargo build --release -p sdpd-cli {}`",
            a.name,
            a.precision,
            a.maths,
            accuracy::build_precision(),
            accuracy::build_maths(),
            a.features()
        );
        assert_eq!(out.contains(&warn), !a.matches_build(), "{}: {out}", a.name);
        assert!(out.ends_with("ok\n"), "{out}");
        let o = sdpd(
            d.path(),
            &[
                "run",
                &f,
                "--steps",
                "2",
                "-q",
                "--out",
                "r.mcap",
                "--overwrite",
            ],
        );
        assert_eq!(o.status.code(), Some(0));
        assert_eq!(
            stderr(&o).contains(&format!("warning: accuracy = \"{}\" wants", a.name)),
            !a.matches_build(),
            "{}",
            stderr(&o)
        );
    }
    // The build is one of the three.
    assert_eq!(PRESETS.iter().filter(|a| a.matches_build()).count(), 1);
}
