//! Bad input: each case runs the binary and expects exit code 2, one line on
//! stderr that names the field and the allowed range, no panic, and no output file.

mod common;
use common::*;
use std::path::Path;

/// The golden scene as a file, with `edit` applied to its text.
fn scene(dir: &Path, name: &str, edit: impl Fn(String) -> String) -> String {
    let text = ok(dir, &["scenes", "show", "golden"]);
    let f = dir.join(name);
    std::fs::write(&f, edit(text)).unwrap();
    f.to_str().unwrap().to_string()
}

/// Run `args` (with `--out o/t.mcap`) and check the failure; returns stderr.
fn refused(dir: &Path, args: &[&str], must: &[&str]) -> String {
    let mut a = args.to_vec();
    if a[0] == "run" {
        a.extend(["--out", "o/t.mcap"]);
    }
    let o = sdpd(dir, &a);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {e}");
    assert_eq!(e.lines().count(), 1, "{args:?}: not one line: {e}");
    assert!(e.starts_with("error: "), "{args:?}: {e}");
    assert!(!e.contains("panicked"), "{args:?}: {e}");
    for m in must {
        assert!(e.contains(m), "{args:?}: no {m:?} in {e}");
    }
    for f in ["o/t.mcap", "o/t.mcap.part", "o/t.ckpt", "o/t.ckpt.tmp"] {
        assert!(!dir.join(f).exists(), "{args:?} left {f}");
    }
    e
}

#[test]
fn missing_file() {
    let d = scratch();
    refused(
        d.path(),
        &["run", "nope.toml"],
        &["nope.toml", "allowed", "preset name"],
    );
    refused(d.path(), &["check", "no/such/scene.toml"], &["allowed"]);
}

#[test]
fn unknown_key() {
    let d = scratch();
    let f = scene(d.path(), "u.toml", |t| {
        t.replace("[fluid]\n", "[fluid]\nviscosity = 3.0\n")
    });
    let e = refused(
        d.path(),
        &["run", &f],
        &["unknown field `viscosity`", "expected `eta` or `kt`"],
    );
    // Line and column of the offending key.
    let text = std::fs::read_to_string(&f).unwrap();
    let line = text
        .lines()
        .position(|l| l.starts_with("viscosity"))
        .unwrap()
        + 1;
    assert!(e.contains(&format!("u.toml:{line}:1:")), "{e}");
    let f = scene(d.path(), "t.toml", |t| t + "\n[extra]\nx = 1\n");
    refused(d.path(), &["run", &f], &["unknown field `extra`"]);
    refused(
        d.path(),
        &["run", "golden", "--set", "fluid.viscosity=1"],
        &["unknown key `fluid.viscosity`", "allowed one of"],
    );
}

#[test]
fn wrong_type() {
    let d = scratch();
    let f = scene(d.path(), "w.toml", |t| {
        t.replace("eta = 5.0", "eta = \"thick\"")
    });
    let text = std::fs::read_to_string(&f).unwrap();
    let line = text.lines().position(|l| l.starts_with("eta")).unwrap() + 1;
    refused(
        d.path(),
        &["run", &f],
        &[
            &format!("w.toml:{line}:7: fluid.eta: invalid type: string \"thick\""),
            "allowed >= 0 and finite",
        ],
    );
    refused(
        d.path(),
        &["run", "golden", "--set", "box.n=7"],
        &["box.n", "allowed each >= 1"],
    );
    refused(
        d.path(),
        &["run", "golden", "--set", "kernel.kind=gauss"],
        &["kernel.kind = \"gauss\"", "allowed \"lucy\""],
    );
    let f = scene(d.path(), "s.toml", |t| t.replace("dim = 3", "dim = 3.5"));
    refused(d.path(), &["run", &f], &["dim", "allowed 2 or 3"]);
    let f = scene(d.path(), "syntax.toml", |t| t.replace("[box]", "[box"));
    refused(d.path(), &["run", &f], &["syntax.toml:"]);
}

#[test]
fn zero_or_negative_time_step() {
    let d = scratch();
    for dt in ["0", "-0.01", "0.0"] {
        refused(
            d.path(),
            &["run", "golden", "--set", &format!("time.dt={dt}")],
            &["time.dt", "allowed > 0"],
        );
    }
    let f = scene(d.path(), "n.toml", |t| {
        t.lines()
            .map(|l| {
                if l.starts_with("dt = ") {
                    "dt = -0.02"
                } else {
                    l
                }
            })
            .collect::<Vec<_>>()
            .join("\n")
    });
    let text = std::fs::read_to_string(&f).unwrap();
    let line = text.lines().position(|l| l.starts_with("dt =")).unwrap() + 1;
    refused(
        d.path(),
        &["run", &f],
        &[&format!("n.toml:{line}:6: time.dt = -0.02"), "allowed > 0"],
    );
    refused(
        d.path(),
        &["run", "golden", "--set", "time.dt_fraction=1.5"],
        &["time.dt_fraction", "allowed 0 < dt_fraction <= 1"],
    );
}

#[test]
fn time_step_above_the_binding_limit_needs_force() {
    let d = scratch();
    let e = refused(
        d.path(),
        &["run", "golden", "--set", "time.dt=0.03"],
        &[
            "time.dt = 0.03",
            "binding sound",
            "allowed time.dt <=",
            "--force",
        ],
    );
    // The limit named is the core's sound limit at the initial fastest particle
    // plus the flow peak, on the built golden scene.
    let p = sdpd::preset::find("golden").unwrap();
    let mut store = sdpd::HeapStore::new(p.sizes().unwrap());
    let sim = p.build(store.view()).unwrap();
    let (name, lim) = sim.start_limits().binding();
    assert_eq!(name, "sound");
    assert!(e.contains(&format!("limit {lim:.6e}")), "{e}");
    let vmax = sim.max_speed() + sdpd::analytic::flow_speed(sim.params());
    assert_eq!(lim, sim.params().limits(vmax, sim.max_bond_length()).sound);
    refused(
        d.path(),
        &["check", "golden", "--set", "time.dt=0.03"],
        &["binding"],
    );
    // With --force it runs (a few steps survive at this step).
    let out = ok(
        d.path(),
        &[
            "run",
            "golden",
            "--set",
            "time.dt=0.03",
            "--force",
            "--steps",
            "2",
            "-q",
            "--out",
            "f.mcap",
        ],
    );
    assert!(out.is_empty(), "{out}");
    assert!(d.path().join("f.mcap").exists());
}

#[test]
fn box_smaller_than_the_kernel_needs() {
    let d = scratch();
    refused(
        d.path(),
        &["run", "golden", "--set", "box.n=[8,10,11]"],
        &[
            "box.n[0] = 8",
            "smaller than the kernel needs",
            "allowed box.n[0] * box.dx >= 3 * kernel.support = 8.1",
        ],
    );
    refused(
        d.path(),
        &["run", "golden", "--set", "kernel.support=4"],
        &["box.n[0]", "allowed"],
    );
    refused(
        d.path(),
        &["run", "golden", "--set", "box.n=[9,10,0]"],
        &["box.n[2] = 0", "allowed each >= 1"],
    );
}

#[test]
fn chain_that_does_not_fit() {
    let d = scratch();
    refused(
        d.path(),
        &["run", "golden", "--set", "chains.beads=331"],
        &[
            "chains do not fit",
            "chains.count = 3",
            "chains.beads = 331",
            "330 are available",
            "allowed",
        ],
    );
    refused(
        d.path(),
        &[
            "run",
            "golden",
            "--set",
            "chains.placement=packed",
            "--set",
            "chains.count=100",
            "--set",
            "chains.beads=10",
        ],
        &["chains do not fit", "allowed count * beads <= sites"],
    );
    refused(
        d.path(),
        &["run", "golden", "--set", "chains.beads=0"],
        &["chains.beads = 0", "allowed >= 1"],
    );
}

#[test]
fn bond_longer_than_r0_at_start() {
    let d = scratch();
    refused(
        d.path(),
        &["run", "golden", "--set", "chains.r0=1.0"],
        &["chains.r0 = 1", "at or beyond R0", "allowed chains.r0 >"],
    );
}

#[test]
fn capacity_beyond_memory() {
    let d = scratch();
    refused(
        d.path(),
        &["run", "golden", "--set", "box.n=[2000,2000,1000]"],
        &[
            "box.n = [2000, 2000, 1000]",
            "needs",
            "available",
            "allowed box.n[0] * box.n[1] * box.n[2] <=",
        ],
    );
    refused(
        d.path(),
        &["check", "golden", "--set", "box.n=[100000,100000,1000]"],
        &["particles", "allowed at most 4294967295"],
    );
    refused(
        d.path(),
        &["run", "golden", "--set", "box.n=[9,10,99999999999]"],
        &["box.n", "allowed"],
    );
    refused(
        d.path(),
        &["run", "golden", "--set", "kernel.support=1e-9"],
        &["kernel.support = 1e-9", "allowed", "2^32 cells"],
    );
}

#[test]
fn unwritable_output_path() {
    let d = scratch();
    std::fs::write(d.path().join("file"), b"x").unwrap();
    for out in ["file/t.mcap", "file/sub/t.mcap"] {
        let o = sdpd(
            d.path(),
            &["run", "golden", "--steps", "2", "-q", "--out", out],
        );
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{out}: {e}");
        assert_eq!(e.lines().count(), 1, "{e}");
        assert!(e.contains(&format!("trace {out}")), "{e}");
        assert_eq!(std::fs::read(d.path().join("file")).unwrap(), b"x");
    }
    std::fs::create_dir(d.path().join("dir")).unwrap();
    let o = sdpd(
        d.path(),
        &["run", "golden", "--steps", "2", "-q", "--out", "dir"],
    );
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("is a folder"), "{}", stderr(&o));
    let o = sdpd(
        d.path(),
        &[
            "run",
            "golden",
            "--steps",
            "2",
            "-q",
            "--out",
            "a.mcap",
            "--checkpoint",
            "file/c.ckpt",
        ],
    );
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("checkpoint file/c.ckpt"),
        "{}",
        stderr(&o)
    );
    assert!(!d.path().join("a.mcap").exists());
}

#[test]
fn usage_errors_exit_2() {
    let d = scratch();
    for args in [
        &["frobnicate"][..],
        &["run", "--steps", "many"],
        &["check"],
        &["scenes", "show", "nope"],
    ] {
        let o = sdpd(d.path(), args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(!stderr(&o).contains("panicked"));
    }
    let o = sdpd(d.path(), &["--help"]);
    assert_eq!(o.status.code(), Some(0));
    for cmd in ["run", "check", "scenes", "inspect", "resume"] {
        let h = ok(d.path(), &[cmd, "--help"]);
        assert!(h.contains("Example"), "{cmd} --help has no examples");
    }
}

#[test]
fn a_closed_stdout_ends_quietly_without_a_panic() {
    for args in [
        &["check", "default", "--trial-steps", "0"][..],
        &["scenes", "show", "default"][..],
        &["scenes"][..],
    ] {
        let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_sdpd"))
            .args(args)
            .stdout(std::process::Stdio::piped())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .expect("sdpd starts");
        // Close the reading end before sdpd writes (it is still starting up).
        drop(child.stdout.take());
        let out = child.wait_with_output().expect("sdpd ends");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!err.contains("panicked"), "{args:?}: {err}");
        assert!(
            matches!(out.status.code(), Some(0) | Some(141)),
            "{args:?}: {:?}",
            out.status
        );
    }
}
