//! `sdpd recover TRACE [-o OUT]`: a finished, indexed trace of every intact
//! record of an unfinished (`.part`, from a killed run) or damaged trace, with an
//! `sdpd.end` record `status = "recovered"` naming the step it reaches and the
//! file it came from. The input is not changed.

use crate::error::{Failure, InputContext, Result, WriteContext};
use clap::Args;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Options of `sdpd recover`.
#[derive(Args, Debug, Clone)]
pub struct RecoverArgs {
    /// The unfinished (`.part`) or damaged trace.
    pub trace: PathBuf,
    /// The trace to write [default: TRACE without `.part`].
    #[arg(short = 'o', long = "out", value_name = "OUT.mcap")]
    pub out: Option<PathBuf>,
    /// Replace an existing file at OUT.
    #[arg(long)]
    pub overwrite: bool,
}

/// The default output of `recover`: the path without `.part`.
pub fn default_out(trace: &Path) -> Option<PathBuf> {
    let s = trace.to_str()?;
    s.strip_suffix(".part").map(PathBuf::from)
}

/// What a recovery kept.
#[derive(Clone, Debug)]
pub struct Recovered {
    /// Messages kept.
    pub messages: u64,
    /// The last step kept.
    pub last_step: Option<u64>,
    /// Bytes of the input kept, of all.
    pub kept: (u64, u64),
    /// Why the rest was dropped.
    pub problem: Option<String>,
}

/// The recovered trace of `buf` (named `name` in the end record).
pub fn recover_bytes(name: &str, buf: &[u8]) -> Result<(Vec<u8>, Recovered)> {
    let s = crate::salvage::scan(buf);
    if buf.len() < 8 || &buf[..8] != mcap::MAGIC {
        return Err(Failure::input(format!(
            "trace {name}: not an MCAP file (wrong magic): allowed a trace written by sdpd run"
        )));
    }
    if s.meta().is_none() {
        return Err(Failure::input(format!(
            "trace {name}: no sdpd metadata record in its first {} intact bytes: nothing to recover (allowed a trace written by sdpd run)",
            s.cut
        )));
    }
    let last = s.step_reached();
    let mut end = BTreeMap::new();
    end.insert("status".to_string(), "recovered".to_string());
    end.insert(
        "last_step".to_string(),
        last.map_or("none".to_string(), |k| k.to_string()),
    );
    end.insert("recovered_from".to_string(), name.to_string());
    end.insert(
        "recovered_bytes".to_string(),
        format!("{} of {}", crate::salvage::seal_at(&s), s.len),
    );
    if let Some(e) = s.end() {
        // The run's own end record (a run cut off while finishing).
        for (k, v) in &e.map {
            end.insert(format!("run_{k}"), v.clone());
        }
    }
    if let Some(p) = &s.problem {
        end.insert("cut".to_string(), p.clone());
    }
    let out = crate::salvage::sealed(buf, &s, &end);
    Ok((
        out,
        Recovered {
            messages: s.messages(),
            last_step: last,
            kept: (crate::salvage::seal_at(&s), s.len),
            problem: s.problem.clone(),
        },
    ))
}

/// Run `sdpd recover`.
pub fn cmd_recover(a: &RecoverArgs) -> Result<()> {
    let name = a.trace.display().to_string();
    let out = match &a.out {
        Some(o) => o.clone(),
        None => default_out(&a.trace).ok_or_else(|| {
            Failure::input(format!(
                "trace {name}: not named .part, so there is no default output: allowed -o OUT.mcap"
            ))
        })?,
    };
    if out.extension().is_some_and(|e| e == "lock") {
        return Err(Failure::input(format!(
            "-o {}: ends in .lock, the name of a run's lock file: allowed another extension",
            out.display()
        )));
    }
    if out == a.trace {
        return Err(Failure::input(format!(
            "-o {}: the input itself: allowed another path (recover does not change its input)",
            out.display()
        )));
    }
    let buf = std::fs::read(&a.trace).input(format!("trace {name}"))?;
    let (bytes, r) = recover_bytes(&name, &buf)?;
    let _lock = crate::lock::acquire(&out, "trace")?;
    if out.exists() && !a.overwrite {
        return Err(Failure::input(format!(
            "-o {}: exists: allowed a path with no file, or --overwrite to replace it",
            out.display()
        )));
    }
    let mut tmp = out.as_os_str().to_owned();
    tmp.push(format!(".recover.{}", std::process::id()));
    let tmp = PathBuf::from(tmp);
    let ctx = format!("trace {}: cannot write", out.display());
    let written = (|| {
        use std::io::Write;
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(&bytes)?;
        f.sync_all()?;
        std::fs::rename(&tmp, &out)
    })();
    if written.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    written.written(&ctx)?;
    let steps = r
        .last_step
        .map_or("no steps".to_string(), |k| format!("up to step {k}"));
    println!(
        "recovered {}: {} messages, {steps}, {} of {} bytes of {name} kept{}",
        out.display(),
        r.messages,
        r.kept.0,
        r.kept.1,
        r.problem
            .as_ref()
            .map_or(String::new(), |p| format!(" (the rest: {p})"))
    );
    Ok(())
}
