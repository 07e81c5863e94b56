//! Exclusive outputs: a run holds each of its output stems (`<stem>.lock`, the
//! trace `d/x.mcap` and its checkpoint `d/x.ckpt` share `d/x.lock`) for as long as
//! it writes there, so a second run on the same paths is refused instead of
//! interleaving its files with the first one's.
//!
//! The lock is an advisory `flock` on `<stem>.lock` (std's [`File::try_lock`]),
//! which the kernel releases when the process ends however it ends (exit, panic,
//! `kill -9`). The file holds the holder's PID and start time, for the refusal
//! message. A lock file left behind by a process that no longer runs is not
//! locked: the next run takes it over and says so on stderr. The file is removed
//! when the [`Lock`] is dropped.

use crate::error::{Failure, InputContext, Result};
use std::fs::{File, OpenOptions, TryLockError};
use std::io::{Read, Seek, Write};
use std::path::{Path, PathBuf};

/// The lock file of an output: the path with its extension replaced by `.lock`.
pub fn lock_path(output: &Path) -> PathBuf {
    output.with_extension("lock")
}

/// A held output stem; released (and its file removed) on drop.
#[derive(Debug)]
pub struct Lock {
    file: Option<File>,
    path: PathBuf,
}

impl Lock {
    /// The lock file.
    pub fn path(&self) -> &Path {
        &self.path
    }
}

impl Drop for Lock {
    fn drop(&mut self) {
        // Remove while still holding it: a run that opened the old file before the
        // removal sees that the path no longer names it and tries again.
        let _ = std::fs::remove_file(&self.path);
        drop(self.file.take());
    }
}

/// The holder as the lock file describes it (`pid 123, started ...`).
fn holder(f: &mut File) -> String {
    let mut s = String::new();
    let _ = f.rewind();
    let _ = f.read_to_string(&mut s);
    let s = s.trim();
    if s.is_empty() {
        "a run that has not written its PID yet".into()
    } else {
        s.to_string()
    }
}

#[cfg(unix)]
fn same_file(f: &File, path: &Path) -> bool {
    use std::os::unix::fs::MetadataExt;
    match (f.metadata(), std::fs::metadata(path)) {
        (Ok(a), Ok(b)) => a.dev() == b.dev() && a.ino() == b.ino(),
        _ => false,
    }
}

#[cfg(not(unix))]
fn same_file(_: &File, path: &Path) -> bool {
    path.exists()
}

fn now_secs() -> u64 {
    std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs())
}

/// Hold the stem of `output` (`what` names it in messages: `trace`,
/// `checkpoint`). Creates the folder. A stem held by another run (another process
/// or another thread of this one) is bad input (exit 2) naming the holder.
pub fn acquire(output: &Path, what: &str) -> Result<Lock> {
    if let Some(dir) = output.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).input(format!(
            "{what} {}: cannot create the folder {}",
            output.display(),
            dir.display()
        ))?;
    }
    let path = lock_path(output);
    for _ in 0..8 {
        let mut f = OpenOptions::new()
            .read(true)
            .write(true)
            .create(true)
            .truncate(false)
            .open(&path)
            .input(format!(
                "{what} {}: cannot write the lock file {}",
                output.display(),
                path.display()
            ))?;
        match f.try_lock() {
            Ok(()) => {}
            Err(TryLockError::WouldBlock) => {
                return Err(Failure::input(format!(
                    "{what} {}: in use by another run ({}; lock file {}): allowed an output that no running sdpd writes (wait for that run to end, or choose another --out)",
                    output.display(),
                    holder(&mut f),
                    path.display()
                )));
            }
            Err(TryLockError::Error(e)) => {
                return Err(Failure::input(format!(
                    "{what} {}: cannot lock {}: {e}",
                    output.display(),
                    path.display()
                )));
            }
        }
        if !same_file(&f, &path) {
            // Its holder removed it as it ended: lock the file now at the path.
            continue;
        }
        let mut old = String::new();
        let _ = f.rewind();
        let _ = f.read_to_string(&mut old);
        if !old.trim().is_empty() {
            eprintln!(
                "note: {what} {}: taking over the lock file {} left by {}, which no longer runs",
                output.display(),
                path.display(),
                old.trim()
            );
        }
        // What the file says is for messages only: the lock is held either way,
        // also when a full disk refuses these few bytes.
        let _ = f.set_len(0);
        let _ = f.rewind();
        let _ = writeln!(
            f,
            "pid {}, started at unix time {}",
            std::process::id(),
            now_secs()
        );
        let _ = f.flush();
        return Ok(Lock {
            file: Some(f),
            path,
        });
    }
    Err(Failure::input(format!(
        "{what} {}: the lock file {} keeps changing: allowed an output that no running sdpd writes",
        output.display(),
        path.display()
    )))
}

/// Hold the stems of every path in `outputs` (`(path, what)`), each once.
pub fn acquire_all(outputs: &[(&Path, &str)]) -> Result<Vec<Lock>> {
    let mut locks: Vec<Lock> = Vec::new();
    for (p, what) in outputs {
        if locks.iter().any(|l| l.path == lock_path(p)) {
            continue;
        }
        locks.push(acquire(p, what)?);
    }
    Ok(locks)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_held_stem_is_refused_with_the_holder_and_released_on_drop() {
        let dir = tempfile::tempdir().unwrap();
        let trace = dir.path().join("x.mcap");
        let a = acquire(&trace, "trace").unwrap();
        let text = std::fs::read_to_string(a.path()).unwrap();
        assert!(
            text.starts_with(&format!("pid {},", std::process::id())),
            "{text}"
        );
        // The checkpoint shares the stem.
        let e = acquire(&dir.path().join("x.ckpt"), "checkpoint").unwrap_err();
        assert_eq!(e.code, crate::error::Code::Input);
        assert!(e.msg.contains("in use by another run"), "{}", e.msg);
        assert!(
            e.msg.contains(&format!("pid {}", std::process::id())),
            "{}",
            e.msg
        );
        drop(a);
        assert!(!lock_path(&trace).exists());
        let b = acquire(&trace, "trace").unwrap();
        drop(b);
    }

    #[test]
    fn a_stale_lock_file_is_taken_over() {
        let dir = tempfile::tempdir().unwrap();
        let trace = dir.path().join("y.mcap");
        std::fs::write(lock_path(&trace), "pid 999999999, started at unix time 1\n").unwrap();
        let l = acquire(&trace, "trace").unwrap();
        let text = std::fs::read_to_string(l.path()).unwrap();
        assert!(
            text.contains(&format!("pid {}", std::process::id())),
            "{text}"
        );
    }

    #[test]
    fn distinct_stems_are_held_at_once() {
        let dir = tempfile::tempdir().unwrap();
        let a = dir.path().join("a.mcap");
        let b = dir.path().join("b.mcap");
        let l = acquire_all(&[(&a, "trace"), (&a.with_extension("ckpt"), "checkpoint")]).unwrap();
        assert_eq!(l.len(), 1);
        let m = acquire_all(&[(&b, "trace")]).unwrap();
        assert_eq!(m.len(), 1);
    }
}
