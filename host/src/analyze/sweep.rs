//! `sdpd sweep`: one scene over chain lengths times seeds, each run the ordinary
//! single-threaded `sdpd run` path (scene file, `--set` overrides, trace and
//! checkpoint), several at a time on threads, then `analyze` on all the traces.

use super::ReportArgs;
use crate::app::{self, Overrides, Sets};
use crate::error::{Failure, Result};
use crate::run::{self, Outputs};
use clap::Args;
use std::path::PathBuf;
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

/// Options of `sdpd sweep`.
#[derive(Args, Debug, Clone)]
pub struct SweepArgs {
    /// Scene file or preset name.
    pub scene: String,
    /// Chain lengths (`chains.beads`), comma separated.
    #[arg(long, value_delimiter = ',', required = true, value_name = "N,N,...")]
    pub beads: Vec<u32>,
    /// Seeds per chain length: the scene's seed, seed + 1, ...
    #[arg(long, default_value_t = 1, value_name = "K")]
    pub seeds: u32,
    /// Runs at a time [default: the machine's cores].
    #[arg(long, value_name = "N")]
    pub jobs: Option<usize>,
    #[command(flatten)]
    pub overrides: Overrides,
    /// Folder of the traces `n<N>-s<seed>.mcap` and their checkpoints.
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Replace existing traces and checkpoints in DIR (else refused).
    #[arg(long)]
    pub overwrite: bool,
    #[command(flatten)]
    pub report: ReportArgs,
}

/// One run of a sweep.
#[derive(Clone, Debug)]
pub struct SweepRun {
    /// Beads per chain.
    pub beads: u32,
    /// Seed.
    pub seed: u64,
    /// Trace path.
    pub trace: PathBuf,
}

/// The runs of a sweep, validated (every scene parses and fits) before any runs.
pub fn plan(a: &SweepArgs) -> Result<Vec<(SweepRun, Sets)>> {
    if a.beads.is_empty() || a.beads.contains(&0) {
        return Err(Failure::input(
            "--beads: allowed a comma-separated list of chain lengths >= 1",
        ));
    }
    if a.seeds == 0 {
        return Err(Failure::input("--seeds 0: allowed 1 or more"));
    }
    if a.jobs == Some(0) {
        return Err(Failure::input("--jobs 0: allowed 1 or more"));
    }
    let base = a.overrides.sets()?;
    let (spec0, _, _) = app::load(&a.scene, &base)?;
    let mut runs = Vec::new();
    for &n in &a.beads {
        for k in 0..a.seeds {
            let seed = spec0.config.seed + k as u64;
            let mut sets = base.clone();
            sets.push(("chains.beads".into(), toml::Value::Integer(n as i64)));
            sets.push(("seed".into(), toml::Value::Integer(seed as i64)));
            // Validate now: a bad length fails before anything runs.
            app::load(&a.scene, &sets)
                .map_err(|e| e.context(format!("sweep run N = {n}, seed {seed}")))?;
            runs.push((
                SweepRun {
                    beads: n,
                    seed,
                    trace: a.out.join(format!("n{n}-s{seed}.mcap")),
                },
                sets,
            ));
        }
    }
    Ok(runs)
}

fn outputs(r: &SweepRun, overwrite: bool) -> Outputs {
    Outputs {
        trace: r.trace.clone(),
        checkpoint: run::checkpoint_for(&r.trace),
        quiet: true,
        print_hash: false,
        overwrite,
        continues: None,
    }
}

fn one(scene: &str, sets: &[(String, toml::Value)], r: &SweepRun, overwrite: bool) -> Result<()> {
    let (spec, src, sizes) = app::load(scene, sets)?;
    let out = outputs(r, overwrite);
    // The sweep runs one scene per core already: one thread each.
    app::run_new(
        &spec,
        &src,
        sizes,
        &out,
        false,
        crate::parallel::Threads::new(1),
    )
}

/// Run `sdpd sweep`.
pub fn cmd_sweep(a: &SweepArgs) -> Result<()> {
    let runs = plan(a)?;
    // Refuse existing outputs before any run starts.
    for (r, _) in &runs {
        run::claim_outputs(&outputs(r, a.overwrite))
            .map_err(|e| e.context(format!("sweep run N = {} seed {}", r.beads, r.seed)))?;
    }
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let jobs = a.jobs.unwrap_or(cores).min(runs.len()).max(1);
    let next = AtomicUsize::new(0);
    let failure: Mutex<Option<Failure>> = Mutex::new(None);
    eprintln!(
        "sweep: {} runs ({} lengths x {} seeds), {jobs} at a time, traces in {}",
        runs.len(),
        a.beads.len(),
        a.seeds,
        a.out.display()
    );
    std::thread::scope(|s| {
        for _ in 0..jobs {
            s.spawn(|| {
                loop {
                    let i = next.fetch_add(1, Ordering::SeqCst);
                    if i >= runs.len() || failure.lock().map_or(true, |f| f.is_some()) {
                        break;
                    }
                    let (r, sets) = &runs[i];
                    let t0 = std::time::Instant::now();
                    match one(&a.scene, sets, r, a.overwrite) {
                        Ok(()) => eprintln!(
                            "sweep: N = {} seed {} done in {:.1} s: {}",
                            r.beads,
                            r.seed,
                            t0.elapsed().as_secs_f64(),
                            r.trace.display()
                        ),
                        Err(e) => {
                            let e = e.context(format!("sweep run N = {} seed {}", r.beads, r.seed));
                            if let Ok(mut f) = failure.lock() {
                                f.get_or_insert(e);
                            }
                        }
                    }
                }
            });
        }
    });
    if let Some(f) = failure.into_inner().ok().flatten() {
        return Err(f);
    }
    let traces: Vec<PathBuf> = runs.iter().map(|(r, _)| r.trace.clone()).collect();
    let report = super::analyze(&traces, a.report.skip)?;
    super::emit(&report, &a.report)
}
