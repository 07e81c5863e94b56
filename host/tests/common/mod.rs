//! Running the `sdpd` binary in a scratch folder.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The binary under test.
pub const BIN: &str = env!("CARGO_BIN_EXE_sdpd");

/// The repository root (for `examples/scenes`).
pub fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// A scratch folder, removed when dropped.
pub fn scratch() -> tempfile::TempDir {
    tempfile::tempdir().expect("temporary folder")
}

/// Run `sdpd args...` in `dir`.
pub fn sdpd(dir: &Path, args: &[&str]) -> Output {
    Command::new(BIN)
        .args(args)
        .current_dir(dir)
        .output()
        .expect("run sdpd")
}

/// Stdout as text.
pub fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// Stderr as text.
pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Run and require exit 0; returns stdout.
pub fn ok(dir: &Path, args: &[&str]) -> String {
    let o = sdpd(dir, args);
    assert_eq!(
        o.status.code(),
        Some(0),
        "sdpd {args:?} failed:\n{}\n{}",
        stdout(&o),
        stderr(&o)
    );
    stdout(&o)
}

/// The `state-hash: 0x...` of the last stdout line.
pub fn hash_of(out: &str) -> String {
    let last = out.lines().last().unwrap_or("");
    assert!(
        last.starts_with("state-hash: 0x") && last.len() == "state-hash: 0x".len() + 16,
        "last line is not a state hash: {last:?}"
    );
    last.to_string()
}

/// Run with `--print-hash` and return the hash line.
pub fn run_hash(dir: &Path, args: &[&str]) -> String {
    let mut a = args.to_vec();
    a.push("--print-hash");
    hash_of(&ok(dir, &a))
}

/// The data lines of section `title` of a LAMMPS data file (`data.lmp`), up to
/// the blank line that ends it.
pub fn section<'a>(text: &'a str, title: &str) -> Vec<&'a str> {
    let mut out = Vec::new();
    let mut inside = false;
    for line in text.lines() {
        let t = line.trim();
        if !inside {
            inside = t == title || t.starts_with(&format!("{title} #"));
            continue;
        }
        if t.is_empty() {
            if out.is_empty() {
                continue;
            }
            break;
        }
        out.push(t);
    }
    out
}
