//! Checkpoints: 2N steps equal N steps, checkpoint, resume N; the previous
//! checkpoint is kept; resume refuses other scenes, versions and damaged files.

mod common;
use common::*;
use sdpd_cli::checkpoint::{self, FORMAT, MAGIC};

#[test]
fn run_2n_equals_run_n_then_resume_n() {
    let d = scratch();
    for (scene, n) in [("golden", "20"), ("default", "15")] {
        let whole = run_hash(
            d.path(),
            &[
                "run",
                scene,
                "--steps",
                &(2 * n.parse::<u64>().unwrap()).to_string(),
                "-q",
                "--out",
                "whole.mcap",
                "--overwrite",
            ],
        );
        let half = run_hash(
            d.path(),
            &[
                "run",
                scene,
                "--steps",
                n,
                "-q",
                "--out",
                "half.mcap",
                "--overwrite",
            ],
        );
        assert_ne!(whole, half);
        let resumed = run_hash(
            d.path(),
            &[
                "resume",
                "half.ckpt",
                "--steps",
                n,
                "-q",
                "--out",
                "rest.mcap",
                "--overwrite",
            ],
        );
        assert_eq!(
            whole, resumed,
            "{scene}: a resumed run must continue bit for bit"
        );
        // The resumed trace starts at step N and says where it came from.
        let buf = std::fs::read(d.path().join("rest.mcap")).unwrap();
        let info = sdpd_cli::inspect::read("rest", &buf).unwrap();
        let n: u64 = n.parse().unwrap();
        assert_eq!(info.steps, Some((n, 2 * n)));
        assert!(info.metadata["sdpd"]["resumed_from"].contains("half.ckpt"));
    }
}

#[test]
fn resume_without_steps_runs_on_to_the_scene_steps() {
    let d = scratch();
    let whole = run_hash(
        d.path(),
        &["run", "golden", "--steps", "24", "-q", "--out", "w.mcap"],
    );
    // A checkpoint every 12 steps: the one at step 12 is kept as .prev when the
    // final one is written; resuming it without --steps runs on to step 24.
    ok(
        d.path(),
        &[
            "run",
            "golden",
            "--steps",
            "24",
            "--checkpoint-every",
            "12",
            "-q",
            "--out",
            "p.mcap",
        ],
    );
    let prev = checkpoint::read(&d.path().join("p.ckpt.prev")).unwrap();
    let last = checkpoint::read(&d.path().join("p.ckpt")).unwrap();
    assert_eq!(prev.step, 12, "the previous checkpoint is kept as .prev");
    assert_eq!(last.step, 24);
    assert!(!d.path().join("p.ckpt.tmp").exists());
    let resumed = run_hash(
        d.path(),
        &["resume", "p.ckpt.prev", "-q", "--out", "r.mcap"],
    );
    assert_eq!(whole, resumed);
    // At the end already: nothing to do without --steps.
    let o = sdpd(d.path(), &["resume", "p.ckpt", "-q", "--out", "z.mcap"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("nothing to do"));
}

#[test]
fn resume_refuses_another_scene() {
    let d = scratch();
    ok(
        d.path(),
        &["run", "golden", "--steps", "4", "-q", "--out", "g.mcap"],
    );
    // The same scene as a file is accepted; another preset, another seed are not.
    let text = ok(d.path(), &["scenes", "show", "golden"]);
    std::fs::write(
        d.path().join("g.toml"),
        text.replace("steps = 200", "steps = 4"),
    )
    .unwrap();
    ok(
        d.path(),
        &[
            "resume", "g.ckpt", "--steps", "2", "--scene", "g.toml", "-q", "--out", "ok.mcap",
        ],
    );
    for other in ["default", "chain-3d"] {
        let o = sdpd(
            d.path(),
            &[
                "resume", "g.ckpt", "--steps", "2", "--scene", other, "-q", "--out", "no.mcap",
            ],
        );
        assert_eq!(o.status.code(), Some(2));
        let e = stderr(&o);
        assert!(
            e.contains("allowed only the scene it was written from"),
            "{e}"
        );
        assert_eq!(e.lines().count(), 1, "{e}");
        assert!(!d.path().join("no.mcap").exists());
    }
}

fn rewrite(bytes: &mut [u8]) {
    let n = bytes.len() - 8;
    let sum = sdpd::hash::fnv1a(0xcbf2_9ce4_8422_2325, &bytes[..n]);
    bytes[n..].copy_from_slice(&sum.to_le_bytes());
}

#[test]
fn corrupt_or_foreign_checkpoints_are_refused() {
    let d = scratch();
    ok(
        d.path(),
        &["run", "golden", "--steps", "2", "-q", "--out", "g.mcap"],
    );
    let good = std::fs::read(d.path().join("g.ckpt")).unwrap();
    assert_eq!(&good[..8], MAGIC);
    assert!(checkpoint::decode("g", &good).is_ok());

    let mut cases: Vec<(&str, Vec<u8>, &str)> = Vec::new();
    let mut flipped = good.clone();
    let mid = flipped.len() / 2;
    flipped[mid] ^= 0x40;
    cases.push(("flipped", flipped, "checksum mismatch"));
    cases.push((
        "truncated",
        good[..good.len() / 3].to_vec(),
        "checksum mismatch",
    ));
    cases.push(("empty", Vec::new(), "not an sdpd checkpoint"));
    let mut magic = good.clone();
    magic[0] = b'X';
    cases.push(("magic", magic, "not an sdpd checkpoint"));
    let mut format = good.clone();
    format[8..12].copy_from_slice(&(FORMAT + 1).to_le_bytes());
    rewrite(&mut format);
    cases.push(("format", format, "format version 2: allowed 1"));
    // The other precision's reals (an f32 build's checkpoint in an f64 build).
    let other = if size_of::<sdpd::Real>() == 8 { 4 } else { 8 };
    let mut real = good.clone();
    real[12] = other;
    rewrite(&mut real);
    let msg = if other == 4 {
        "4-byte reals"
    } else {
        "8-byte reals"
    };
    cases.push(("precision", real, msg));
    // Another sdpd version: the version string is right after the header.
    let mut version = good.clone();
    let at = 64 + 4;
    version[at] = b'9';
    rewrite(&mut version);
    cases.push(("version", version, "written by sdpd 9"));
    // Another scene: a changed scene hash with a valid checksum.
    let mut scene = good.clone();
    scene[16] ^= 1;
    rewrite(&mut scene);
    cases.push(("scene hash", scene, "not the recorded"));
    cases.push((
        "a trace",
        std::fs::read(d.path().join("g.mcap")).unwrap(),
        "not an sdpd checkpoint",
    ));

    for (what, bytes, msg) in cases {
        let p = d
            .path()
            .join(format!("bad-{}.ckpt", what.replace(' ', "-")));
        std::fs::write(&p, &bytes).unwrap();
        let o = sdpd(
            d.path(),
            &[
                "resume",
                p.to_str().unwrap(),
                "--steps",
                "1",
                "-q",
                "--out",
                "bad.mcap",
            ],
        );
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{what}: {e}");
        assert!(e.contains(msg), "{what}: {e}");
        assert!(e.contains("allowed"), "{what}: {e}");
        assert_eq!(e.lines().count(), 1, "{what}: {e}");
        assert!(!e.contains("panicked"), "{what}: {e}");
        assert!(!d.path().join("bad.mcap").exists(), "{what}");
    }
    let o = sdpd(d.path(), &["resume", "missing.ckpt"]);
    assert_eq!(o.status.code(), Some(2));
}
