//! Presets as scene files: `scenes`, `scenes show`, `examples/scenes/*.toml`, the
//! round trip file -> spec -> core config, and `check` on every preset.

mod common;
use common::*;
use sdpd::preset::PRESETS;
use sdpd_cli::identity::physics_hash;
use sdpd_cli::render::to_toml;
use sdpd_cli::scenefile::{self, Spec};

#[test]
fn scenes_lists_every_preset_once() {
    let d = scratch();
    let out = ok(d.path(), &["scenes"]);
    let names: Vec<&str> = out
        .lines()
        .map(|l| l.split_whitespace().next().unwrap())
        .collect();
    let want: Vec<&str> = PRESETS.iter().map(|p| p.name).collect();
    assert_eq!(names, want);
}

/// `examples/scenes/NAME.toml` is exactly `sdpd scenes show NAME`. Regenerate with
/// `SDPD_BLESS=1 cargo test -p sdpd-cli --release --test cli_scenes`. The files are
/// written by the f64 build (an f32 build prints its own, shorter-precision numbers).
#[cfg(not(feature = "f32"))]
#[test]
fn example_scene_files_equal_scenes_show() {
    let d = scratch();
    let dir = repo().join("examples/scenes");
    let bless = std::env::var_os("SDPD_BLESS").is_some();
    for p in PRESETS.iter() {
        let shown = ok(d.path(), &["scenes", "show", p.name]);
        let file = dir.join(format!("{}.toml", p.name));
        if bless {
            std::fs::write(&file, &shown).unwrap();
        }
        let on_disk = std::fs::read_to_string(&file).unwrap_or_default();
        assert!(
            on_disk == shown,
            "{} differs from `sdpd scenes show {}`; regenerate with SDPD_BLESS=1",
            file.display(),
            p.name
        );
    }
}

/// The config with the masses the core ignores (at and beyond `kinds`) zeroed.
fn used(mut c: sdpd::Config) -> sdpd::Config {
    for m in &mut c.masses[c.kinds as usize..] {
        *m = 0.0;
    }
    c
}

/// Printing a preset and parsing it back gives exactly the core's config, lattice
/// and steps (bit for bit), for every preset.
#[test]
fn printed_presets_parse_back_to_the_same_bits() {
    for p in PRESETS.iter() {
        let text = to_toml(&Spec::from_preset(p));
        let (spec, _) = scenefile::parse(p.name, &text, &[]).unwrap();
        assert_eq!(used(spec.config), used(p.config), "config of {}", p.name);
        assert_eq!(spec.lattice, p.lattice, "lattice of {}", p.name);
        assert_eq!(spec.steps, p.steps, "steps of {}", p.name);
        assert_eq!(spec.name, p.name);
        assert_eq!(
            to_toml(&spec),
            text,
            "printing is not a fixed point for {}",
            p.name
        );
    }
}

/// `eos.c` and `eos.p0 = rho0 c^2 / gamma` describe the same physics.
#[test]
fn sound_speed_and_p0_give_the_same_physics() {
    let p = sdpd::preset::find("golden").unwrap();
    let text = to_toml(&Spec::from_preset(p));
    let (a, _) = scenefile::parse("a", &text, &[]).unwrap();
    let c = scenefile::parse_set("eos.c=10").unwrap();
    let (b, _) = scenefile::parse("b", &text, &[c]).unwrap();
    let want = sdpd::eos::Eos::p0_for_sound_speed(1.0, 10.0, 7.0);
    assert_eq!(b.config.eos.p0, want);
    assert_eq!(a.config.eos.p0, p.config.eos.p0);
    // The preset's p0 is 100/7 computed the same way, so the physics is the same.
    assert_eq!(physics_hash(&a), physics_hash(&b));
    let other = scenefile::parse_set("eos.c=11").unwrap();
    let (e, _) = scenefile::parse("e", &text, &[other]).unwrap();
    assert_ne!(physics_hash(&a), physics_hash(&e));
}

/// `sdpd scenes show NAME > f.toml && sdpd run f.toml` is `sdpd run NAME`.
#[test]
fn shown_scene_file_reproduces_the_preset_run() {
    let d = scratch();
    for name in ["golden", "default"] {
        let text = ok(d.path(), &["scenes", "show", name]);
        let f = d.path().join(format!("{name}-copy.toml"));
        std::fs::write(&f, text).unwrap();
        let a = run_hash(
            d.path(),
            &[
                "run",
                name,
                "--steps",
                "20",
                "-q",
                "--out",
                "a.mcap",
                "--overwrite",
            ],
        );
        let b = run_hash(
            d.path(),
            &[
                "run",
                f.to_str().unwrap(),
                "--steps",
                "20",
                "-q",
                "--out",
                "b.mcap",
                "--overwrite",
            ],
        );
        assert_eq!(a, b, "{name}");
        // A different seed must change the trajectory (the hash is not constant).
        let c = run_hash(
            d.path(),
            &[
                "run",
                name,
                "--steps",
                "20",
                "--seed",
                "7",
                "-q",
                "--out",
                "c.mcap",
                "--overwrite",
            ],
        );
        assert_ne!(a, c, "{name}");
    }
}

/// Every preset passes `sdpd check` (one timed trial step for the large ones).
#[test]
fn every_preset_passes_check() {
    let d = scratch();
    for p in PRESETS.iter() {
        let out = ok(d.path(), &["check", p.name, "--trial-steps", "1"]);
        assert!(out.lines().last() == Some("ok"), "{}: {out}", p.name);
        let particles = p.lattice.sites();
        assert!(
            out.contains(&format!("particles  {particles} ")),
            "{}: {out}",
            p.name
        );
        let bonds = p.lattice.chains as u64 * (p.lattice.beads.max(1) as u64 - 1);
        assert!(
            out.contains(&format!("bonds      {bonds}\n")),
            "{}: {out}",
            p.name
        );
        for limit in [
            "sound",
            "viscous",
            "body-force",
            "fene",
            "binding",
            "memory",
            "estimate",
        ] {
            assert!(out.contains(limit), "{}: no {limit} in {out}", p.name);
        }
    }
}

/// `check` names the binding limit and warns within 20% of it; it reports memory
/// from `Sizes::bytes`.
#[test]
fn check_reports_binding_limit_and_warns_near_it() {
    let d = scratch();
    let p = sdpd::preset::find("golden").unwrap();
    let params = sdpd::Params::new(&p.config).unwrap();
    // golden's viscous limit is 0.125 dx^2 rho0 / eta = 0.025; its sound limit binds.
    assert_eq!(params.limits(0.0, 0.0).viscous, 0.025);
    let out = ok(d.path(), &["check", "golden", "--trial-steps", "1"]);
    assert!(out.contains("binding    sound"), "{out}");
    let dt = sdpd_cli::number::real(p.config.dt);
    assert!(
        out.contains(&format!("warning    time.dt = {dt} is within 20%")),
        "{out}"
    );
    let far = ok(
        d.path(),
        &[
            "check",
            "golden",
            "--set",
            "time.dt=0.01",
            "--trial-steps",
            "0",
        ],
    );
    assert!(!far.contains("within 20%"), "{far}");
    let sizes = sdpd::preset::find("golden").unwrap().sizes().unwrap();
    let core = sdpd_cli::setup::bytes(sizes.bytes() as u128);
    let total = sdpd_cli::setup::bytes(sdpd_cli::setup::memory_needed(&sizes));
    assert!(
        out.contains(&format!("memory     {total} ({core} of core storage")),
        "{out}"
    );
}

/// `time.dt_fraction` resolves to that fraction of the binding limit, and the
/// resolved scene stored in the trace runs the same trajectory.
#[test]
fn dt_fraction_resolves_from_the_binding_limit() {
    let d = scratch();
    let out = ok(
        d.path(),
        &[
            "check",
            "golden",
            "--set",
            "time.dt_fraction=0.5",
            "--trial-steps",
            "0",
        ],
    );
    assert!(out.contains("dt is 0.500 of it"), "{out}");
    let a = run_hash(
        d.path(),
        &[
            "run",
            "golden",
            "--set",
            "time.dt_fraction=0.5",
            "--steps",
            "10",
            "-q",
            "--out",
            "f.mcap",
        ],
    );
    // The trace holds the resolved scene with an explicit dt.
    let buf = std::fs::read(d.path().join("f.mcap")).unwrap();
    let info = sdpd_cli::inspect::read("f.mcap", &buf).unwrap();
    let scene = &info.metadata["sdpd"]["scene"];
    assert!(scene.contains("\ndt = "), "{scene}");
    assert!(!scene.contains("\ndt_fraction"), "{scene}");
    let f = d.path().join("resolved.toml");
    std::fs::write(&f, scene).unwrap();
    let b = run_hash(
        d.path(),
        &[
            "run",
            f.to_str().unwrap(),
            "--steps",
            "10",
            "-q",
            "--out",
            "g.mcap",
        ],
    );
    assert_eq!(a, b);
}

/// The key table of docs/cli.md is generated from `sdpd_cli::keys` (regenerate with
/// `SDPD_BLESS=1`).
#[test]
fn docs_list_every_key() {
    let path = repo().join("docs/cli.md");
    let text = std::fs::read_to_string(&path).unwrap();
    let (begin, end) = ("<!-- keys:begin -->\n", "<!-- keys:end -->");
    let a = text.find(begin).expect("keys:begin marker") + begin.len();
    let b = text.find(end).expect("keys:end marker");
    let table = sdpd_cli::keys::markdown_table();
    if std::env::var_os("SDPD_BLESS").is_some() {
        let new = format!("{}{table}{}", &text[..a], &text[b..]);
        std::fs::write(&path, new).unwrap();
        return;
    }
    assert!(
        text[a..b] == table,
        "docs/cli.md key table is stale; regenerate with SDPD_BLESS=1"
    );
    // Every key a printed scene file has is in the table.
    let shown = to_toml(&Spec::from_preset(sdpd::preset::find("golden").unwrap()));
    let mut section = String::new();
    for line in shown.lines() {
        let line = line.split('#').next().unwrap().trim();
        if line.starts_with('[') {
            section = line.trim_matches(['[', ']']).to_string();
        } else if let Some((k, _)) = line.split_once('=') {
            let k = k.trim();
            let path = if section.is_empty() {
                k.to_string()
            } else {
                format!("{section}.{k}")
            };
            assert!(
                sdpd_cli::keys::find(&path).is_some(),
                "{path} is not documented"
            );
            assert!(table.contains(&format!("| `{path}` |")), "{path}");
        }
    }
}

/// An SI scene (kT = 1.38e-14 J) reports its kinetic temperature as the ratio to
/// the set one, near 1, with the absolute value in scientific notation; never as
/// `0.0000` or a row of zeros.
#[test]
fn si_run_reports_temperature_as_a_ratio() {
    let d = scratch();
    let out = ok(
        d.path(),
        &[
            "run",
            "rpf-solvent",
            "--set",
            "box.n=[9,9,9]",
            "--set",
            "output.observe_every=1",
            "--steps",
            "3",
            "--out",
            "t.mcap",
        ],
    );
    let line = out
        .lines()
        .find(|l| l.starts_with("kinetic temperature"))
        .unwrap_or_else(|| panic!("no temperature line in {out}"));
    let ratio: f64 = line
        .split("T/kT = ")
        .nth(1)
        .and_then(|r| r.split_whitespace().next())
        .and_then(|r| r.parse().ok())
        .unwrap_or_else(|| panic!("no T/kT ratio in {line}"));
    assert!((0.7..1.3).contains(&ratio), "{line}");
    assert!(line.contains("e-14 +- "), "{line}");
    assert!(line.contains("set kT = 1.38e-14"), "{line}");
    assert!(!line.contains("0.0000"), "{line}");
}

/// Near the binding viscous limit `check` says what `time.lambda` means for the
/// temperature (docs/model.md section 6.3): `lambda = 1` runs cold at the paper's
/// step, `lambda = 0.5` (the presets) has no resolved bias.
#[test]
fn check_says_what_lambda_means_for_the_temperature() {
    let d = scratch();
    let warning = |extra: &[&str]| {
        let mut a = vec!["check", "rpf-solvent", "--trial-steps", "0"];
        a.extend_from_slice(extra);
        let out = ok(d.path(), &a);
        out.lines()
            .find(|l| l.contains("within 20% of the binding viscous limit"))
            .unwrap_or_else(|| panic!("no viscous warning in {out}"))
            .to_string()
    };
    let one = warning(&["--set", "time.lambda=1"]);
    assert!(
        one.contains("; lambda = 1: expect T/kT_set ~0.84 at this dt (0.850 measured at the viscous limit, docs/model.md 6.3); lambda = 0.5 removes the bias"),
        "{one}"
    );
    let half = warning(&[]);
    assert!(
        half.contains("; lambda = 0.5: no resolved temperature bias up to twice the viscous limit (docs/model.md 6.3)"),
        "{half}"
    );
}
