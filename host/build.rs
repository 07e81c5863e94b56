//! Records the git commit of the build in `SDPD_COMMIT` ("unknown" without git).

use std::path::Path;
use std::process::Command;

fn main() {
    let commit = Command::new("git")
        .args(["rev-parse", "--short=12", "HEAD"])
        .output()
        .ok()
        .filter(|o| o.status.success())
        .and_then(|o| String::from_utf8(o.stdout).ok())
        .map(|s| s.trim().to_string())
        .filter(|s| !s.is_empty() && s.chars().all(|c| c.is_ascii_hexdigit()))
        .unwrap_or_else(|| "unknown".to_string());
    println!("cargo:rustc-env=SDPD_COMMIT={commit}");
    println!("cargo:rerun-if-changed=build.rs");
    // Rebuild when HEAD moves (only name files that exist: a missing one would
    // make cargo rerun this script on every build).
    let git = Path::new("../.git");
    if git.is_dir() {
        let head = git.join("HEAD");
        if head.is_file() {
            println!("cargo:rerun-if-changed={}", head.display());
            if let Ok(h) = std::fs::read_to_string(&head)
                && let Some(r) = h.strip_prefix("ref: ")
                && git.join(r.trim()).is_file()
            {
                println!("cargo:rerun-if-changed={}", git.join(r.trim()).display());
            }
        }
        let packed = git.join("packed-refs");
        if packed.is_file() {
            println!("cargo:rerun-if-changed={}", packed.display());
        }
    }
}
