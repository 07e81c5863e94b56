//! Ctrl-C / SIGTERM finish the trace (exit 130); a failed step leaves a valid trace
//! and the last good checkpoint (exit 3).

mod common;
use common::*;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn interrupt_with(signal: &str) {
    let d = scratch();
    let child = Command::new(BIN)
        .args([
            "run",
            "default",
            "--steps",
            "100000000",
            "--checkpoint-every",
            "0",
            "--out",
            "i.mcap",
        ])
        .current_dir(d.path())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Wait until the run is under way (the trace is open), then signal it.
    let start = Instant::now();
    while !d.path().join("i.mcap.part").exists() {
        assert!(
            start.elapsed() < Duration::from_secs(60),
            "the run never started"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
    std::thread::sleep(Duration::from_millis(300));
    let status = Command::new("kill")
        .args([signal, &child.id().to_string()])
        .status()
        .unwrap();
    assert!(status.success());
    let out = child.wait_with_output().unwrap();
    let e = String::from_utf8_lossy(&out.stderr).into_owned();
    assert_eq!(out.status.code(), Some(130), "{signal}: {e}");
    assert!(e.contains("interrupted at step"), "{e}");
    assert!(!d.path().join("i.mcap.part").exists());
    let buf = std::fs::read(d.path().join("i.mcap")).unwrap();
    assert!(
        mcap::Summary::read(&buf).unwrap().is_some(),
        "finished trace"
    );
    let info = sdpd_cli::inspect::read("i", &buf).unwrap();
    let end = &info.metadata["sdpd.end"];
    assert_eq!(end["status"], "interrupted");
    let step: u64 = end["last_step"].parse().unwrap();
    let ck = sdpd_cli::checkpoint::read(&d.path().join("i.ckpt")).unwrap();
    assert_eq!(ck.step, step);
    assert_eq!(end["state_hash"], format!("0x{:016x}", ck.state_hash));
    assert_eq!(info.steps.map(|s| s.1), Some(step));
}

#[test]
fn sigint_finishes_the_trace() {
    interrupt_with("-INT");
}

#[test]
fn sigterm_finishes_the_trace() {
    interrupt_with("-TERM");
}

#[test]
fn failed_step_leaves_a_valid_trace_and_the_last_good_checkpoint() {
    let d = scratch();
    // Far above every limit: the chains break within a few steps.
    let o = sdpd(
        d.path(),
        &[
            "run",
            "golden",
            "--set",
            "time.dt=0.3",
            "--force",
            "--steps",
            "50",
            "--observe-every",
            "1",
            "--out",
            "f.mcap",
        ],
    );
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(3), "{e}");
    let line: Vec<&str> = e.lines().filter(|l| l.starts_with("error:")).collect();
    assert_eq!(line.len(), 1, "{e}");
    assert!(line[0].contains("the simulation failed: step"), "{e}");
    assert!(line[0].contains("binding"), "{e}");
    assert!(line[0].contains("--set time.dt="), "{e}");
    let buf = std::fs::read(d.path().join("f.mcap")).unwrap();
    assert!(mcap::Summary::read(&buf).unwrap().is_some());
    let info = sdpd_cli::inspect::read("f", &buf).unwrap();
    let end = &info.metadata["sdpd.end"];
    assert_eq!(end["status"], "failed");
    assert!(end["error"].starts_with("step "), "{:?}", end);
    let ck = sdpd_cli::checkpoint::read(&d.path().join("f.ckpt")).unwrap();
    assert_eq!(end["last_step"], ck.step.to_string());
    assert_eq!(info.steps.map(|s| s.1), Some(ck.step));
    // The failing step is the one after the last good state.
    let failed_at: u64 = end["error"]
        .trim_start_matches("step ")
        .split(':')
        .next()
        .unwrap()
        .parse()
        .unwrap();
    assert_eq!(failed_at, ck.step + 1);
}
