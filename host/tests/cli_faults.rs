//! The CLI when things go wrong: two runs on one output, existing outputs, a
//! killed run and its recovery, a damaged trace, a checkpoint that cannot be
//! written, a full disk (a 1 MiB tmpfs, where the test runs as root), thread
//! counts the machine cannot give, log times that would overflow, and the small
//! input checks. Each asserts the exit code, the message's key words, and what is
//! left on disk.

mod common;
use common::*;
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn code(o: &std::process::Output) -> Option<i32> {
    o.status.code()
}

fn files(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .map(|r| {
            r.filter_map(|e| e.ok())
                .map(|e| e.file_name().to_string_lossy().into_owned())
                .collect()
        })
        .unwrap_or_default();
    v.sort();
    v
}

/// Every message of a finished trace, read through its summary's chunk indexes
/// (as Python's reader does), and its end record.
fn read_indexed(path: &Path) -> (usize, std::collections::BTreeMap<String, String>) {
    let buf = std::fs::read(path).unwrap();
    let summary = mcap::Summary::read(&buf)
        .unwrap()
        .expect("a finished trace has a summary");
    let mut n = 0;
    for ci in &summary.chunk_indexes {
        for m in summary.stream_chunk(&buf, ci).unwrap() {
            m.unwrap();
            n += 1;
        }
    }
    let mut end = None;
    for mi in &summary.metadata_indexes {
        let m = mcap::read::metadata(&buf, mi).unwrap();
        if m.name == "sdpd.end" {
            end = Some(m.metadata);
        }
    }
    (n, end.expect("an sdpd.end record"))
}

fn wait_for(p: &Path, secs: u64) {
    let t = Instant::now();
    while !p.exists() {
        assert!(
            t.elapsed() < Duration::from_secs(secs),
            "{} never appeared",
            p.display()
        );
        std::thread::sleep(Duration::from_millis(20));
    }
}

#[test]
fn a_second_run_on_a_held_stem_is_refused_and_a_killed_run_is_recovered() {
    let dir = scratch();
    let d = dir.path();
    let mut first = Command::new(BIN)
        .args([
            "run", "default", "--steps", "1000000", "-q", "--out", "x.mcap",
        ])
        .args(["--checkpoint-every", "50"])
        .current_dir(d)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    wait_for(&d.join("x.ckpt"), 120);
    // Same trace, and a checkpoint at the same stem: both refused, nothing touched.
    for extra in [
        &["--out", "x.mcap"][..],
        &["--out", "other.mcap", "--checkpoint", "x.ckpt"],
    ] {
        let mut args = vec!["run", "golden", "--steps", "5", "-q", "--overwrite"];
        args.extend_from_slice(extra);
        let o = sdpd(d, &args);
        assert_eq!(code(&o), Some(2), "{}", stderr(&o));
        let e = stderr(&o);
        assert!(e.contains("in use by another run"), "{e}");
        assert!(e.contains(&format!("pid {}", first.id())), "{e}");
    }
    assert!(!d.join("other.mcap").exists() && !d.join("other.mcap.part").exists());
    // Let it write a few chunks, then kill -9.
    std::thread::sleep(Duration::from_millis(1500));
    first.kill().unwrap();
    first.wait().unwrap();
    let part = d.join("x.mcap.part");
    assert!(part.exists(), "{:?}", files(d));
    assert!(d.join("x.lock").exists());
    // A new run on it takes the stale lock over, and is refused, pointing at recover.
    let o = sdpd(
        d,
        &["run", "golden", "--steps", "5", "-q", "--out", "x.mcap"],
    );
    assert_eq!(code(&o), Some(2));
    let e = stderr(&o);
    assert!(
        e.contains("taking over the lock file x.lock left by pid"),
        "{e}"
    );
    assert!(e.contains("sdpd recover x.mcap.part"), "{e}");
    assert!(!d.join("x.lock").exists());
    // inspect reads the .part as unfinished, not damaged.
    let o = sdpd(d, &["inspect", "x.mcap.part"]);
    assert_eq!(code(&o), Some(0), "{}", stderr(&o));
    assert!(stdout(&o).contains("NOT finished"), "{}", stdout(&o));
    // recover: a finished, indexed trace with a `recovered` end record.
    let out = ok(d, &["recover", "x.mcap.part"]);
    assert!(out.contains("recovered x.mcap"), "{out}");
    assert!(part.exists(), "recover leaves its input");
    let (n, end) = read_indexed(&d.join("x.mcap"));
    assert!(n > 0);
    assert_eq!(end["status"], "recovered");
    assert_eq!(end["recovered_from"], "x.mcap.part");
    let last: u64 = end["last_step"].parse().unwrap();
    assert!(last >= 50, "{end:?}");
    let o = sdpd(d, &["inspect", "x.mcap"]);
    assert_eq!(code(&o), Some(0), "{}", stderr(&o));
    assert!(
        stdout(&o).contains(&format!("ended      recovered at step {last}")),
        "{}",
        stdout(&o)
    );
    // recover again onto the same output: refused without --overwrite.
    let o = sdpd(d, &["recover", "x.mcap.part"]);
    assert_eq!(code(&o), Some(2));
    assert!(stderr(&o).contains("--overwrite"), "{}", stderr(&o));
    // The last checkpoint resumes.
    let o = sdpd(
        d,
        &["resume", "x.ckpt", "--steps", "5", "-q", "--out", "y.mcap"],
    );
    assert_eq!(code(&o), Some(0), "{}", stderr(&o));
    ok(
        d,
        &[
            "run",
            "golden",
            "--steps",
            "5",
            "-q",
            "--out",
            "x.mcap",
            "--overwrite",
        ],
    );
    assert!(!d.join("x.lock").exists() && !d.join("y.lock").exists());
}

#[test]
fn an_existing_output_is_replaced_only_with_overwrite() {
    let dir = scratch();
    let d = dir.path();
    ok(
        d,
        &["run", "golden", "--steps", "10", "-q", "--out", "a.mcap"],
    );
    let before = std::fs::read(d.join("a.mcap")).unwrap();
    let o = sdpd(
        d,
        &["run", "golden", "--steps", "12", "-q", "--out", "a.mcap"],
    );
    assert_eq!(code(&o), Some(2));
    assert!(
        stderr(&o).contains("trace a.mcap: exists"),
        "{}",
        stderr(&o)
    );
    assert!(stderr(&o).contains("--overwrite"), "{}", stderr(&o));
    assert_eq!(std::fs::read(d.join("a.mcap")).unwrap(), before);
    // A new trace next to an existing checkpoint of the same stem: refused too.
    let o = sdpd(
        d,
        &[
            "run",
            "golden",
            "--steps",
            "12",
            "-q",
            "--out",
            "b.mcap",
            "--checkpoint",
            "a.ckpt",
        ],
    );
    assert_eq!(code(&o), Some(2));
    assert!(
        stderr(&o).contains("checkpoint a.ckpt: exists"),
        "{}",
        stderr(&o)
    );
    // resume onto the original trace: refused; with --overwrite it replaces it.
    let o = sdpd(
        d,
        &["resume", "a.ckpt", "--steps", "5", "-q", "--out", "a.mcap"],
    );
    assert_eq!(code(&o), Some(2));
    assert!(stderr(&o).contains("--overwrite"), "{}", stderr(&o));
    ok(
        d,
        &[
            "resume",
            "a.ckpt",
            "--steps",
            "5",
            "-q",
            "--out",
            "a.mcap",
            "--overwrite",
        ],
    );
    // resume may replace the checkpoint it continues from.
    ok(
        d,
        &[
            "resume",
            "a.ckpt",
            "--steps",
            "5",
            "-q",
            "--out",
            "c.mcap",
            "--checkpoint",
            "a.ckpt",
        ],
    );
    ok(
        d,
        &[
            "run",
            "golden",
            "--steps",
            "12",
            "-q",
            "--out",
            "a.mcap",
            "--overwrite",
        ],
    );
    assert_eq!(files(d), ["a.ckpt", "a.ckpt.prev", "a.mcap", "c.mcap"]);
}

#[test]
fn a_damaged_trace_is_refused_unless_salvaged() {
    let dir = scratch();
    let d = dir.path();
    ok(
        d,
        &[
            "run",
            "single-chain",
            "--steps",
            "400",
            "--set",
            "box.n=[10,10,10]",
            "--set",
            "chains.beads=4",
            "-q",
            "--out",
            "t.mcap",
            "--observe-every",
            "2",
            "--frames-every",
            "20",
        ],
    );
    let p = d.join("t.mcap");
    let mut b = std::fs::read(&p).unwrap();
    let mid = b.len() / 2;
    b[mid] = if b[mid] == 0 { 1 } else { 0 };
    std::fs::write(&p, &b).unwrap();
    let o = sdpd(d, &["inspect", "t.mcap"]);
    assert_eq!(code(&o), Some(2), "{}", stdout(&o));
    let e = stderr(&o);
    assert!(
        e.contains("trace t.mcap is damaged") && e.contains("--salvage"),
        "{e}"
    );
    let o = sdpd(d, &["analyze", "t.mcap"]);
    assert_eq!(code(&o), Some(2));
    assert!(stderr(&o).contains("is damaged"), "{}", stderr(&o));
    let o = sdpd(d, &["inspect", "t.mcap", "--salvage"]);
    assert_eq!(code(&o), Some(0), "{}", stderr(&o));
    assert!(stderr(&o).contains("warning: trace t.mcap is damaged"));
    assert!(stdout(&o).contains("DAMAGED"), "{}", stdout(&o));
    let o = sdpd(d, &["analyze", "t.mcap", "--salvage", "--skip", "0"]);
    assert_eq!(code(&o), Some(0), "{}", stderr(&o));
    // recover writes a trace of the intact part, which reads clean.
    ok(d, &["recover", "t.mcap", "-o", "fixed.mcap"]);
    let (n, end) = read_indexed(&d.join("fixed.mcap"));
    assert!(n > 0);
    assert_eq!(end["status"], "recovered");
    ok(d, &["inspect", "fixed.mcap"]);
}

#[test]
fn a_checkpoint_that_cannot_be_written_still_finishes_the_trace() {
    let dir = scratch();
    let d = dir.path();
    // The checkpoint's temporary name is a folder: every checkpoint fails.
    std::fs::create_dir_all(d.join("ck/c.ckpt.tmp")).unwrap();
    let o = sdpd(
        d,
        &[
            "run",
            "golden",
            "--steps",
            "60",
            "-q",
            "--out",
            "t/x.mcap",
            "--checkpoint",
            "ck/c.ckpt",
            "--checkpoint-every",
            "20",
        ],
    );
    assert_eq!(code(&o), Some(3), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(
        e.contains("checkpoint ck/c.ckpt: cannot write") && e.contains("(at step 20)"),
        "{e}"
    );
    assert!(
        e.contains("kept: trace t/x.mcap finished to step 20"),
        "{e}"
    );
    assert!(e.contains("no checkpoint"), "{e}");
    let (_, end) = read_indexed(&d.join("t/x.mcap"));
    assert_eq!(end["status"], "failed");
    assert!(end["error"].contains("checkpoint ck/c.ckpt"), "{end:?}");
    assert_eq!(files(&d.join("t")), ["x.mcap"]);
    assert_eq!(files(&d.join("ck")), ["c.ckpt.tmp"]);
}

/// Mount a 1 MiB tmpfs at `dir` (root only); `None` with the reason otherwise.
fn tmpfs(dir: &Path) -> Result<(), String> {
    let o = Command::new("mount")
        .args(["-t", "tmpfs", "-o", "size=1m", "tmpfs"])
        .arg(dir)
        .output()
        .map_err(|e| format!("mount: {e}"))?;
    if o.status.success() {
        Ok(())
    } else {
        Err(format!(
            "mount -t tmpfs failed (not root?): {}",
            String::from_utf8_lossy(&o.stderr).trim()
        ))
    }
}

struct Unmount<'a>(&'a Path);

impl Drop for Unmount<'_> {
    fn drop(&mut self) {
        let _ = Command::new("umount").arg(self.0).status();
    }
}

#[test]
fn a_full_disk_is_exit_3_with_the_cause_the_step_and_what_was_kept() {
    let dir = scratch();
    let small = dir.path().join("small");
    std::fs::create_dir_all(&small).unwrap();
    if let Err(why) = tmpfs(&small) {
        println!("skipped: {why}");
        return;
    }
    let _unmount = Unmount(&small);
    let o = sdpd(
        dir.path(),
        &[
            "run",
            "rpf-2d",
            "--steps",
            "4000",
            "-q",
            "--out",
            "small/x.mcap",
            "--checkpoint-every",
            "200",
        ],
    );
    assert_eq!(code(&o), Some(3), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(e.contains("No space left on device"), "{e}");
    assert!(e.contains("(at step "), "{e}");
    assert!(
        e.contains("kept: trace small/x.mcap finished to step") || e.contains("unfinished"),
        "{e}"
    );
    assert!(e.contains("checkpoint small/x.ckpt at step"), "{e}");
    let left = files(&small);
    assert!(
        left.iter()
            .all(|f| !f.contains(".tmp") && !f.ends_with(".lock")),
        "{left:?}"
    );
    if left.contains(&"x.mcap".to_string()) {
        let (n, end) = read_indexed(&small.join("x.mcap"));
        assert!(n > 0);
        assert_eq!(end["status"], "failed");
        assert!(end["error"].contains("No space left on device"));
        ok(dir.path(), &["inspect", "small/x.mcap"]);
    } else {
        assert!(left.contains(&"x.mcap.part".to_string()), "{left:?}");
    }
    // The checkpoint named resumes (onto a disk with room).
    let ck = e.split("checkpoint small/x.ckpt at step ").nth(1).unwrap();
    let step: u64 = ck.split(' ').next().unwrap().parse().unwrap();
    let o = sdpd(
        dir.path(),
        &[
            "resume",
            "small/x.ckpt",
            "--steps",
            "1",
            "-q",
            "--out",
            "big/y.mcap",
        ],
    );
    assert_eq!(code(&o), Some(0), "{}", stderr(&o));
    let info = ok(dir.path(), &["inspect", "big/y.mcap"]);
    assert!(info.contains(&format!("at step {step}")), "{info}");
}

#[test]
fn thread_counts_out_of_range_are_refused_before_anything_is_written() {
    let dir = scratch();
    let o = sdpd(
        dir.path(),
        &["run", "golden", "--threads", "100000", "--out", "t.mcap"],
    );
    assert_eq!(code(&o), Some(2));
    let e = stderr(&o);
    assert!(
        e.contains("--threads 100000: allowed 0 (one per core) to"),
        "{e}"
    );
    assert!(files(dir.path()).is_empty(), "{:?}", files(dir.path()));
    let o = sdpd(
        dir.path(),
        &["resume", "nothing.ckpt", "--threads", "100000"],
    );
    assert_eq!(code(&o), Some(2));
    assert!(stderr(&o).contains("--threads 100000"));
}

#[test]
fn a_run_whose_log_time_cannot_fit_is_refused_with_the_reason() {
    let dir = scratch();
    for cmd in ["check", "run"] {
        let o = sdpd(
            dir.path(),
            &[
                cmd,
                "golden",
                "--set",
                "time.dt=0.009",
                "--steps",
                "9000000000000000000",
                "--trial-steps",
                "0",
            ][..if cmd == "check" { 8 } else { 6 }],
        );
        assert_eq!(code(&o), Some(2), "{cmd}: {}", stderr(&o));
        let e = stderr(&o);
        assert!(
            e.contains("log time") && e.contains("allowed steps <="),
            "{cmd}: {e}"
        );
    }
    assert!(files(dir.path()).is_empty(), "{:?}", files(dir.path()));
}

#[test]
fn small_input_checks_name_what_is_wrong() {
    let dir = scratch();
    let d = dir.path();
    // A duplicate key names the key.
    let scene = ok(d, &["scenes", "show", "golden"]);
    let dup = scene.replacen("[box]\n", "[box]\ndx = 1.0\n", 1);
    std::fs::write(d.join("dup.toml"), dup).unwrap();
    let o = sdpd(d, &["check", "dup.toml", "--trial-steps", "0"]);
    assert_eq!(code(&o), Some(2));
    assert!(
        stderr(&o).contains("box.dx is given twice"),
        "{}",
        stderr(&o)
    );
    // SDPD_MAX_MEMORY that is not a number.
    let o = Command::new(BIN)
        .args(["check", "golden", "--trial-steps", "0"])
        .env("SDPD_MAX_MEMORY", "abc")
        .current_dir(d)
        .output()
        .unwrap();
    assert_eq!(code(&o), Some(2));
    let e = stderr(&o);
    assert!(
        e.contains("SDPD_MAX_MEMORY = \"abc\"") && e.contains("allowed a whole number of bytes"),
        "{e}"
    );
    // Tiny and huge reals in scientific notation.
    for (set, want) in [
        ("box.dx=1e-300", "3.2e-299"),
        ("eos.c=1e308", "eos.c = 1e308"),
    ] {
        let o = sdpd(d, &["check", "default", "--set", set, "--trial-steps", "0"]);
        assert_eq!(code(&o), Some(2));
        let e = stderr(&o);
        assert!(
            e.contains(want) && !e.contains("00000000000000000000"),
            "{e}"
        );
    }
    // resume --help gives its real default output.
    let h = ok(d, &["resume", "--help"]);
    assert!(h.contains("out/<name>-from-<step>.mcap"), "{h}");
}
