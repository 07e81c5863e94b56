//! The run loop shared by `sdpd run` and `sdpd resume`: steps, trace messages at
//! their cadences, checkpoints (each flushes the trace), progress, and a clean end
//! on success, on Ctrl-C/SIGTERM and on a failed step.

use crate::checkpoint;
use crate::error::{Code, Failure, Result};
use crate::progress::Progress;
use crate::render::real;
use crate::scenefile::Spec;
use crate::trace::{End, Meta, Trace, probe_writable};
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
    /// Physics hash.
    pub scene_hash: u64,
    /// Step to stop at.
    pub until: u64,
    /// Checkpoint resumed from.
    pub resumed_from: Option<String>,
    /// Threads of each step (the trajectory is the same for any count).
    pub threads: crate::parallel::Threads,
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
    let o = spec.output;
    let meta = Meta {
        scene_toml: job.scene_toml.to_string(),
        name: spec.name.clone(),
        scene_hash: job.scene_hash,
        seed: spec.config.seed,
        units: spec.units.name(),
        first_step: sim.step_count(),
        dt: spec.config.dt,
        resumed_from: job.resumed_from.clone(),
    };
    probe_outputs(out)?;
    let ks = o.wave_numbers(&spec.config);
    let mut trace = Trace::create(&out.trace, &meta, &o, &ks)?;
    let first = sim.step_count();
    let mut progress = Progress::new(out.quiet, first, job.until);
    let dt = spec.config.dt;
    let mut warned = false;
    let mut checkpoints = 0u64;
    // The kinetic temperature of every observation, for the summary's time average.
    let mut temperature = sdpd::stats::BlockAverage::<64>::new();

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

    if let Some(t) = record(&mut trace, sim, o.frames_every > 0, o.observe_every > 0)? {
        progress.temperature(t as f64);
        temperature.push(t as f64);
    }
    let mut failure: Option<StepError> = None;
    let mut interrupted = false;
    while sim.step_count() < job.until {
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
        if let Some(t) = record(&mut trace, sim, due(o.frames_every, s), obs)? {
            progress.temperature(t as f64);
            temperature.push(t as f64);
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
        if due(o.checkpoint_every, s) && s < job.until {
            checkpoint::save(&out.checkpoint, job.scene_toml, job.scene_hash, sim)?;
            trace.flush()?;
            checkpoints += 1;
        }
        progress.update(s);
    }
    progress.finish();
    // The last state (the last good one after a failure) always ends the trace.
    record(&mut trace, sim, o.frames_every > 0, o.observe_every > 0)?;
    checkpoint::save(&out.checkpoint, job.scene_toml, job.scene_hash, sim)?;
    checkpoints += 1;
    let hash = sim.state_hash();
    let status = if failure.is_some() {
        "failed"
    } else if interrupted {
        "interrupted"
    } else {
        "completed"
    };
    let path = trace.path().to_path_buf();
    let counts = trace.counts;
    trace.finish(&End {
        status,
        last_step: sim.step_count(),
        state_hash: hash,
        error: failure.map(|e| e.to_string()),
    })?;
    let last = sim.step_count();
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
            counts[0],
            counts[2]
        );
        println!(
            "checkpoint {} at step {last} ({checkpoints} written)",
            out.checkpoint.display()
        );
        if let (Some(mean), Some(err)) = (temperature.mean(), temperature.error()) {
            println!(
                "kinetic temperature {} +- {} (mean of {} observations, block-averaged error; set kT = {})",
                crate::render::short(mean),
                crate::render::short(format!("{err:.1e}").parse().unwrap_or(err)),
                temperature.count(),
                real(spec.config.kt)
            );
        }
    }
    if out.print_hash {
        println!("state-hash: 0x{hash:016x}");
    }
    Ok(hash)
}
