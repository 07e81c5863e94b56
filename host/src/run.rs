//! The run loop shared by `sdpd run` and `sdpd resume`: steps, trace messages at
//! their cadences, checkpoints (each flushes the trace), progress, and a clean end
//! on success, on Ctrl-C/SIGTERM, on a failed step and on a failed write (a full
//! disk, a folder made read-only): the outputs are held exclusively for the run
//! ([`crate::lock`]), and an existing output is replaced only when asked.

use crate::checkpoint;
use crate::error::{Code, Failure, Result};
use crate::number::real;
use crate::progress::Progress;
use crate::scenefile::Spec;
use crate::trace::{End, Meta, Topic, Trace, probe_writable};
use sdpd::{Real, Sim, StepError};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};

/// Set by the Ctrl-C / SIGTERM handler; the loop stops before the next step.
pub static STOP: AtomicBool = AtomicBool::new(false);

/// Where a run writes and how it reports.
#[derive(Clone, Debug)]
pub struct Outputs {
    /// Trace path.
    pub trace: PathBuf,
    /// Checkpoint path.
    pub checkpoint: PathBuf,
    /// No progress and no summary.
    pub quiet: bool,
    /// Print `state-hash: 0x...` as the last stdout line.
    pub print_hash: bool,
    /// Replace an existing trace or checkpoint (`--overwrite`).
    pub overwrite: bool,
    /// A checkpoint the run may replace without `overwrite`: the one a resume
    /// continues from.
    pub continues: Option<PathBuf>,
}

fn same_file(a: &Path, b: &Path) -> bool {
    match (a.canonicalize(), b.canonicalize()) {
        (Ok(x), Ok(y)) => x == y,
        _ => a == b,
    }
}

/// Refuse (exit 2) to replace an existing trace, an unfinished trace (`.part`) or
/// a checkpoint unless `out.overwrite`. Call with the stems held.
pub fn claim_outputs(out: &Outputs) -> Result<()> {
    check_names(out)?;
    if out.overwrite {
        return Ok(());
    }
    claim_existing(out)
}

/// Refuse output paths named like a lock file (before any lock is taken: the
/// lock of `x.lock` would be the file itself).
pub fn check_names(out: &Outputs) -> Result<()> {
    for (p, what) in [(&out.trace, "trace"), (&out.checkpoint, "checkpoint")] {
        if p.extension().is_some_and(|e| e == "lock") {
            return Err(Failure::input(format!(
                "{what} {}: ends in .lock, the name of a run's lock file: allowed another extension",
                p.display()
            )));
        }
        if p.is_dir() {
            return Err(Failure::input(format!(
                "{what} {}: is a folder: allowed a file path",
                p.display()
            )));
        }
    }
    Ok(())
}

fn claim_existing(out: &Outputs) -> Result<()> {
    let t = &out.trace;
    if t.exists() {
        return Err(Failure::input(format!(
            "trace {}: exists (the trace of an earlier run): allowed a path with no file, or --overwrite to replace it",
            t.display()
        )));
    }
    let part = crate::trace::part_path(t);
    if part.exists() {
        return Err(Failure::input(format!(
            "trace {}: an unfinished trace of an earlier run is there ({}): allowed a path with no file (keep what it holds with: sdpd recover {}), or --overwrite to replace it",
            t.display(),
            part.display(),
            part.display()
        )));
    }
    let c = &out.checkpoint;
    if c.exists() && !out.continues.as_deref().is_some_and(|k| same_file(k, c)) {
        return Err(Failure::input(format!(
            "checkpoint {}: exists (the checkpoint of an earlier run): allowed a path with no file, or --overwrite to replace it",
            c.display()
        )));
    }
    Ok(())
}

/// The default trace of a scene: `out/<name>.mcap`.
pub fn default_trace(name: &str) -> PathBuf {
    Path::new("out").join(format!("{name}.mcap"))
}

/// The checkpoint next to a trace: `<trace without .mcap>.ckpt`.
pub fn checkpoint_for(trace: &Path) -> PathBuf {
    trace.with_extension("ckpt")
}

/// What the run is.
pub struct Job<'s> {
    /// Resolved scene.
    pub spec: &'s Spec,
    /// Resolved scene file (stored in the trace and the checkpoints).
    pub scene_toml: &'s str,
    /// Step to stop at.
    pub until: u64,
    /// Checkpoint resumed from.
    pub resumed_from: Option<String>,
    /// Threads of each step (the trajectory is the same for any count).
    pub threads: crate::parallel::Threads,
}

/// A write that failed during a run.
struct Fault {
    /// Whether the trace failed (else the checkpoint).
    trace: bool,
    /// The message, with the cause in words.
    msg: String,
    /// The step being written.
    step: u64,
}

impl Fault {
    fn trace(e: Failure, step: u64) -> Self {
        Fault {
            trace: true,
            msg: e.msg,
            step,
        }
    }
    fn checkpoint(e: Failure, step: u64) -> Self {
        Fault {
            trace: false,
            msg: e.msg,
            step,
        }
    }
}

fn due(every: u64, step: u64) -> bool {
    every > 0 && step.is_multiple_of(every)
}

/// Check before building anything that the outputs can be written.
pub fn probe_outputs(out: &Outputs) -> Result<()> {
    probe_writable(&out.trace, "trace")?;
    probe_writable(&out.checkpoint, "checkpoint")
}

fn suggestion(sim: &Sim<'_>, e: &StepError) -> String {
    let c = sim.params().config();
    let dt = c.dt;
    let limits = sim.limits();
    let (name, lim) = limits.binding();
    // The stability map's safe step for the last good state, when it is below the
    // one that failed.
    let rs = crate::stability::readings(c.dim, c.noise, c.kernel, &limits, dt);
    let (map_dt, note) = match crate::stability::safe_dt(&rs) {
        Some((s, r)) if s < dt as f64 && s <= lim as f64 => (
            Some(s),
            format!(
                " (0.8 of the stability map's edge of the {} limit for {}D, {}, {}: {} x it)",
                r.limit,
                c.dim,
                c.noise.name(),
                c.kernel.name(),
                crate::stability::num(r.edge.map_or(0.0, |e| e.bounded_up_to))
            ),
        ),
        _ => (None, String::new()),
    };
    let fix = if dt > lim {
        let want = map_dt.unwrap_or(0.5 * lim as f64);
        format!(
            "time.dt = {} is above the binding {name} limit {lim:.3e} of the last good state: rerun with --set time.dt={want:.3e}{note} (or a smaller time.dt_fraction)",
            real(dt),
        )
    } else {
        let want = map_dt.unwrap_or(0.5 * dt as f64);
        format!(
            "the binding limit of the last good state is {name} {lim:.3e} (time.dt = {}): rerun with a smaller step, e.g. --set time.dt={want:.3e}{note}",
            real(dt),
        )
    };
    match e {
        StepError::BondBroken { .. } => {
            format!("{fix}, or soften the chains (chains.k, chains.r0)")
        }
        _ => fix,
    }
}

/// Run `sim` to `job.until`, writing the trace and checkpoints. Returns the state
/// hash at the end; a failed step is exit 3, an interrupt exit 130, both after the
/// trace and a checkpoint of the last good state are written.
pub fn run(sim: &mut Sim<'_>, job: &Job<'_>, out: &Outputs) -> Result<u64> {
    let spec = job.spec;
    let mut threads = job.threads.clone();
    threads.start().map_err(|e| {
        Failure::input(format!(
            "--threads {}: the operating system refused a thread ({e}): allowed fewer threads",
            threads.count()
        ))
    })?;
    let o = spec.output;
    let meta = Meta {
        scene_toml: job.scene_toml.to_string(),
        name: spec.name.clone(),
        scene_hash: crate::render::legacy_physics_hash(spec),
        seed: spec.config.seed,
        units: spec.units.name(),
        first_step: sim.step_count(),
        dt: spec.config.dt,
        last_step: job.until,
        resumed_from: job.resumed_from.clone(),
    };
    // Refuse what cannot be written before anything is: the log-time scale, a
    // held stem, an existing output, an unwritable folder.
    crate::trace::log_time_scale(spec.config.dt, job.until).map_err(Failure::input)?;
    check_names(out)?;
    let _locks = crate::lock::acquire_all(&[
        (out.trace.as_path(), "trace"),
        (out.checkpoint.as_path(), "checkpoint"),
    ])?;
    claim_outputs(out)?;
    probe_outputs(out)?;
    let ks = o.wave_numbers(&spec.config);
    let mut trace = Trace::create(&out.trace, &meta, &o, &ks)?;
    let first = sim.step_count();
    let mut progress = Progress::new(out.quiet, first, job.until, spec.config.kt as f64);
    let dt = spec.config.dt;
    let mut warned = false;
    let mut checkpoints = 0u64;
    // The step of the last checkpoint this run wrote.
    let mut saved: Option<u64> = None;
    // The first write that failed (`Fault::Trace` leaves the trace unwritable).
    let mut fault: Option<Fault> = None;
    // The summary's temperature averages.
    let mut temperature = crate::readout::Temperatures::new(sim, first, job.until);

    let record =
        |trace: &mut Trace, sim: &Sim<'_>, frame: bool, obs: bool| -> Result<Option<Real>> {
            if frame {
                trace.frame(sim)?;
            }
            if obs {
                return Ok(Some(trace.observe(sim)?));
            }
            Ok(None)
        };

    match record(&mut trace, sim, o.frames_every > 0, o.observe_every > 0) {
        Ok(Some(t)) => {
            progress.temperature(t as f64);
            temperature.observe(sim, t as f64);
        }
        Ok(None) => {}
        Err(e) => fault = Some(Fault::trace(e, sim.step_count())),
    }
    let mut failure: Option<StepError> = None;
    let mut interrupted = false;
    while fault.is_none() && sim.step_count() < job.until {
        if STOP.load(Ordering::Relaxed) {
            interrupted = true;
            break;
        }
        if let Err(e) = sim.step_with(&mut threads) {
            failure = Some(e);
            break;
        }
        let s = sim.step_count();
        let obs = due(o.observe_every, s);
        match record(&mut trace, sim, due(o.frames_every, s), obs) {
            Ok(Some(t)) => {
                progress.temperature(t as f64);
                temperature.observe(sim, t as f64);
                let (name, lim) = sim.limits().binding();
                if dt > lim && !warned {
                    warned = true;
                    progress.note(&format!(
                        "warning: step {s}: time.dt = {} is above the binding {name} limit {lim:.3e} of the current state (|v|max = {:.3e})",
                        real(dt),
                        sim.max_speed()
                    ));
                }
            }
            Ok(None) => {}
            Err(e) => {
                fault = Some(Fault::trace(e, s));
                break;
            }
        }
        if due(o.checkpoint_every, s) && s < job.until {
            if let Err(e) = checkpoint::save(
                &out.checkpoint,
                job.scene_toml,
                crate::identity::physics_hash(job.spec),
                sim,
            ) {
                fault = Some(Fault::checkpoint(e, s));
                break;
            }
            saved = Some(s);
            checkpoints += 1;
            if let Err(e) = trace.flush() {
                fault = Some(Fault::trace(e, s));
                break;
            }
        }
        progress.update(s);
    }
    progress.finish();
    let last = sim.step_count();
    // The last state (the last good one after a failure) always ends the trace.
    if !fault.as_ref().is_some_and(|f| f.trace)
        && let Err(e) = record(&mut trace, sim, o.frames_every > 0, o.observe_every > 0)
    {
        fault.get_or_insert(Fault::trace(e, last));
    }
    // And a checkpoint of it, unless the checkpoint's folder refused one already.
    let mut checkpoint_error = None;
    if fault.as_ref().is_none_or(|f| f.trace) {
        match checkpoint::save(
            &out.checkpoint,
            job.scene_toml,
            crate::identity::physics_hash(job.spec),
            sim,
        ) {
            Ok(()) => {
                saved = Some(last);
                checkpoints += 1;
            }
            Err(e) => {
                checkpoint_error = Some(e.msg.clone());
                fault.get_or_insert(Fault::checkpoint(e, last));
            }
        }
    }
    let hash = sim.state_hash();
    let status = if failure.is_some() || fault.is_some() {
        "failed"
    } else if interrupted {
        "interrupted"
    } else {
        "completed"
    };
    let path = trace.path().to_path_buf();
    let part = trace.part().to_path_buf();
    let counts = trace.counts;
    let end = End {
        status,
        last_step: last,
        state_hash: hash,
        error: match (&failure, &fault) {
            (Some(e), _) => Some(e.to_string()),
            (None, Some(f)) => Some(f.msg.clone()),
            (None, None) => None,
        },
    };
    let finished = if fault.as_ref().is_some_and(|f| f.trace) {
        trace.abandon();
        Err(())
    } else {
        trace.finish(&end).map_err(|e| {
            fault.get_or_insert(Fault::trace(e, last));
        })
    };
    if let Some(f) = fault {
        // What was kept, in words.
        let mut end = end.record();
        end.insert("status".into(), "failed".into());
        end.insert("error".into(), f.msg.clone());
        end.remove("state_hash");
        let kept_trace = match finished {
            Ok(p) => format!("trace {} finished to step {last}", p.display()),
            Err(()) => match crate::trace::seal(&part, &path, &end) {
                Ok(k) => format!(
                    "trace {} finished to step {k} (after the last record that fit)",
                    path.display()
                ),
                Err(e) => format!(
                    "trace {} is unfinished ({e}); it holds what was written before (keep it with: sdpd recover {})",
                    part.display(),
                    part.display()
                ),
            },
        };
        let kept_checkpoint = match saved {
            Some(k) => format!(
                "checkpoint {} at step {k} (continue with: sdpd resume {})",
                out.checkpoint.display(),
                out.checkpoint.display()
            ),
            None => match &job.resumed_from {
                Some(r) => format!("no checkpoint of this run (it continued from {r})"),
                None => "no checkpoint".into(),
            },
        };
        let also = match checkpoint_error {
            Some(e) if f.trace => format!("; the last checkpoint failed too: {e}"),
            _ => String::new(),
        };
        return Err(Failure::sim(format!(
            "{} (at step {}){also}; kept: {kept_trace}; {kept_checkpoint}",
            f.msg, f.step
        )));
    }
    let held = format!(
        "trace {} and checkpoint {} hold the run to step {last}",
        path.display(),
        out.checkpoint.display()
    );
    if let Some(e) = failure {
        return Err(Failure::sim(format!(
            "the simulation failed: {e}; {held}; {}",
            suggestion(sim, &e)
        )));
    }
    if interrupted {
        return Err(Failure {
            code: Code::Interrupted,
            msg: format!(
                "interrupted at step {last}; {held} (continue with: sdpd resume {})",
                out.checkpoint.display()
            ),
        });
    }
    if !out.quiet {
        let secs = progress.elapsed();
        println!(
            "{}: steps {first} to {last} in {secs:.2} s ({:.1} steps/s)",
            spec.name,
            progress.rate(last)
        );
        println!(
            "trace {}: {} frames, {} observations",
            path.display(),
            counts[Topic::Particles.index()],
            counts[Topic::Observables.index()]
        );
        println!(
            "checkpoint {} at step {last} ({checkpoints} written)",
            out.checkpoint.display()
        );
        for line in temperature.summary() {
            println!("{line}");
        }
    }
    if out.print_hash {
        println!("state-hash: 0x{hash:016x}");
    }
    Ok(hash)
}
