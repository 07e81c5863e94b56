//! The `sdpd` command line: `run`, `check`, `scenes`, `inspect`, `resume`.

use crate::VERSION;
use crate::checkpoint;
use crate::error::{Code, Failure, InputContext, Result};
use crate::render::{physics_hash, to_toml};
use crate::run::{self, Job, Outputs, checkpoint_for, default_trace};
use crate::scenefile::{self, DtRule, Source, Spec, parse_set};
use crate::setup::{self, accelerates, bytes, memory_needed};
use clap::{Args, Parser, Subcommand};
use sdpd::HeapStore;
use sdpd::{Limits, Params, Real};
use std::path::{Path, PathBuf};
use std::time::Instant;

const ABOUT: &str = "Smoothed Dissipative Particle Dynamics of polymer chains: run scenes, write MCAP traces, checkpoint and resume.";

const AFTER: &str = "Exit codes: 0 success, 2 bad input (usage, scene, file), 3 the simulation failed, 130 interrupted.

Examples:
  sdpd run                                  # the default scene, trace in out/default.mcap
  sdpd scenes                               # list the built-in scenes
  sdpd scenes show melt-n5 > melt.toml      # a preset as an editable scene file
  sdpd check melt.toml                      # counts, time-step limits, memory, run time
  sdpd run melt.toml --steps 1000 --set fluid.kt=2e-14
  sdpd resume out/default.ckpt --steps 2000
  sdpd inspect out/default.mcap
  sdpd recover out/default.mcap.part        # the trace of a killed run";

/// The `sdpd` command line.
#[derive(Parser, Debug)]
#[command(name = "sdpd", version = VERSION, about = ABOUT, after_help = AFTER)]
pub struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Run a scene (a TOML file or a preset name; default: the built-in `default`).
    #[command(after_help = "Examples:
  sdpd run
  sdpd run golden --steps 100 --print-hash
  sdpd run scene.toml --set fluid.kt=0.5 --set box.n=[16,32,1] --out runs/a.mcap
  sdpd run single-chain --set chains.beads=40 --set time.dt_fraction=0.8")]
    Run(RunArgs),
    /// Validate a scene without running it: counts, time-step limits, memory, run time.
    #[command(after_help = "Examples:
  sdpd check default
  sdpd check scene.toml --set time.dt=0.01")]
    Check(CheckArgs),
    /// List the built-in scenes, or print one as a complete scene file.
    #[command(after_help = "Examples:
  sdpd scenes
  sdpd scenes show default > my.toml")]
    Scenes(ScenesArgs),
    /// Show the channels, message counts, step range and scene of a trace.
    #[command(after_help = "Example:
  sdpd inspect out/default.mcap")]
    Inspect {
        /// MCAP trace written by `sdpd run`.
        trace: PathBuf,
        /// Show what is readable of a damaged trace (with a warning) instead of
        /// refusing it.
        #[arg(long)]
        salvage: bool,
    },
    /// Make a finished trace of an unfinished or damaged one: every intact record
    /// up to the cut, and an end record saying so.
    #[command(after_help = "Examples:
  sdpd recover out/default.mcap.part          # writes out/default.mcap
  sdpd recover runs/a.mcap.part -o runs/a-recovered.mcap")]
    Recover(crate::recover::RecoverArgs),
    /// Continue a run from a checkpoint.
    #[command(after_help = "Examples:
  sdpd resume out/default.ckpt                # on to the scene's `steps`
  sdpd resume out/default.ckpt --steps 500    # 500 more steps
  sdpd resume out/a.ckpt --scene a.toml       # refuse unless a.toml is the checkpoint's scene")]
    Resume(ResumeArgs),
    /// Measure the paper's quantities from one or more traces.
    Analyze(crate::analyze::AnalyzeArgs),
    /// Run a scene over chain lengths and seeds, then analyze the traces.
    Sweep(crate::analyze::SweepArgs),
    /// Write a scene as the input of another engine (LAMMPS).
    Export(crate::export::ExportArgs),
}

#[derive(Args, Debug, Clone)]
struct SceneArgs {
    /// Override a scene key, typed like the file: --set fluid.kt=0.5 (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    set: Vec<String>,
    /// Number of steps (overrides `steps`).
    #[arg(long)]
    steps: Option<u64>,
    /// Seed of every random stream (overrides `seed`).
    #[arg(long)]
    seed: Option<u64>,
    /// Accept a time step above the binding limit.
    #[arg(long)]
    force: bool,
}

#[derive(Args, Debug, Clone)]
struct OutArgs {
    /// MCAP trace to write [default: run: out/<name>.mcap; resume:
    /// out/<name>-from-<step>.mcap].
    #[arg(long, value_name = "PATH")]
    out: Option<PathBuf>,
    /// Replace an existing trace or checkpoint at the output paths (else refused).
    #[arg(long)]
    overwrite: bool,
    /// Checkpoint to write [default: the trace path with .ckpt].
    #[arg(long, value_name = "PATH")]
    checkpoint: Option<PathBuf>,
    /// Steps between /particles and /chains frames (0: none).
    #[arg(long, value_name = "K")]
    frames_every: Option<u64>,
    /// Steps between /observables and /profiles (0: none).
    #[arg(long, value_name = "K")]
    observe_every: Option<u64>,
    /// Steps between checkpoints (0: only at the end).
    #[arg(long, value_name = "K")]
    checkpoint_every: Option<u64>,
    /// No progress and no summary (errors and --print-hash still print).
    #[arg(long, short)]
    quiet: bool,
    /// End stdout with `state-hash: 0x` and 16 hex digits.
    #[arg(long)]
    print_hash: bool,
}

#[derive(Args, Debug, Clone, Copy)]
struct ExecArgs {
    /// Threads of each step: the pair passes and the per-particle loops (0: one per
    /// core). The trajectory, trace and checkpoints are bit-identical for every count.
    #[arg(long, value_name = "N", default_value_t = 1)]
    threads: usize,
}

#[derive(Args, Debug)]
struct RunArgs {
    /// Scene file or preset name [default: default].
    scene: Option<String>,
    #[command(flatten)]
    scene_args: SceneArgs,
    #[command(flatten)]
    out: OutArgs,
    #[command(flatten)]
    exec: ExecArgs,
}

#[derive(Args, Debug)]
struct CheckArgs {
    /// Scene file or preset name.
    scene: String,
    #[command(flatten)]
    scene_args: SceneArgs,
    /// Steps of the timed trial run behind the run-time estimate (0: no trial).
    #[arg(long, value_name = "N")]
    trial_steps: Option<u64>,
}

#[derive(Args, Debug)]
struct ScenesArgs {
    #[command(subcommand)]
    show: Option<ScenesCmd>,
}

#[derive(Subcommand, Debug)]
enum ScenesCmd {
    /// Print a preset as a complete scene file.
    Show {
        /// Preset name.
        name: String,
    },
}

#[derive(Args, Debug)]
struct ResumeArgs {
    /// Checkpoint written by `sdpd run` or `sdpd resume`.
    checkpoint_file: PathBuf,
    /// Steps to run on from the checkpoint [default: on to the scene's `steps`].
    #[arg(long)]
    steps: Option<u64>,
    /// Refuse unless the checkpoint was written from this scene (file or preset).
    #[arg(long, value_name = "SCENE")]
    scene: Option<String>,
    #[command(flatten)]
    out: OutArgs,
    #[command(flatten)]
    exec: ExecArgs,
}

fn preset_names() -> String {
    sdpd::preset::PRESETS
        .iter()
        .map(|p| p.name)
        .collect::<Vec<_>>()
        .join(", ")
}

/// The scene text and its origin for a file path or preset name.
pub fn scene_text(arg: &str) -> Result<(String, String)> {
    let path = Path::new(arg);
    if path.is_file() {
        let text = std::fs::read_to_string(path).input(format!("scene file {arg}"))?;
        return Ok((arg.to_string(), text));
    }
    if let Some(p) = sdpd::preset::find(arg) {
        return Ok((format!("preset {arg}"), to_toml(&Spec::from_preset(p))));
    }
    let why = if path.exists() {
        "is not a file"
    } else {
        "no such file or preset"
    };
    Err(Failure::input(format!(
        "scene {arg}: {why}: allowed a readable TOML scene file or a preset name ({})",
        preset_names()
    )))
}

fn sets(a: &SceneArgs, out: Option<&OutArgs>) -> Result<Vec<(String, toml::Value)>> {
    let mut v = Vec::new();
    for s in &a.set {
        v.push(parse_set(s)?);
    }
    let int = |x: u64, key: &str| -> Result<toml::Value> {
        i64::try_from(x)
            .map(toml::Value::Integer)
            .map_err(|_| Failure::input(format!("--{key} {x}: allowed 0 to {}", i64::MAX)))
    };
    if let Some(s) = a.steps {
        v.push(("steps".into(), int(s, "steps")?));
    }
    if let Some(s) = a.seed {
        v.push(("seed".into(), int(s, "seed")?));
    }
    if let Some(o) = out {
        v.extend(output_sets(o)?);
    }
    Ok(v)
}

fn output_sets(o: &OutArgs) -> Result<Vec<(String, toml::Value)>> {
    let mut v = Vec::new();
    for (x, key, flag) in [
        (o.frames_every, "output.frames_every", "frames-every"),
        (o.observe_every, "output.observe_every", "observe-every"),
        (
            o.checkpoint_every,
            "output.checkpoint_every",
            "checkpoint-every",
        ),
    ] {
        if let Some(x) = x {
            let val = i64::try_from(x)
                .map_err(|_| Failure::input(format!("--{flag} {x}: allowed 0 to {}", i64::MAX)))?;
            v.push((key.to_string(), toml::Value::Integer(val)));
        }
    }
    Ok(v)
}

/// Parse, validate and resolve a scene (file or preset) with overrides.
pub fn load(arg: &str, sets: &[(String, toml::Value)]) -> Result<(Spec, Source, sdpd::Sizes)> {
    let (origin, text) = scene_text(arg)?;
    let (mut spec, src) = scenefile::parse(&origin, &text, sets)?;
    let sizes = setup::resolve(&mut spec, &src)?;
    Ok((spec, src, sizes))
}

fn outputs(o: &OutArgs, default: PathBuf, continues: Option<PathBuf>) -> Outputs {
    let trace = o.out.clone().unwrap_or(default);
    let checkpoint = o
        .checkpoint
        .clone()
        .unwrap_or_else(|| checkpoint_for(&trace));
    Outputs {
        trace,
        checkpoint,
        quiet: o.quiet,
        print_hash: o.print_hash,
        overwrite: o.overwrite,
        continues,
    }
}

/// The thread runner of `--threads n`: refused (exit 2) above
/// [`max_threads`].
pub fn threads(n: usize) -> Result<crate::parallel::Threads> {
    let most = max_threads();
    if n > most {
        let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
        return Err(Failure::input(format!(
            "--threads {n}: allowed 0 (one per core) to {most} (this machine has {cores} cores; more threads than cores only wait for one another)"
        )));
    }
    Ok(crate::parallel::Threads::new(n))
}

/// The most threads `--threads` accepts: four per core, at least 16.
pub fn max_threads() -> usize {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    (4 * cores).max(16)
}

fn same_path(a: &Path, b: &Path) -> bool {
    a == b
}

fn check_distinct(out: &Outputs) -> Result<()> {
    if same_path(&out.trace, &out.checkpoint) {
        return Err(Failure::input(format!(
            "--checkpoint {}: the same path as the trace: allowed a different file",
            out.checkpoint.display()
        )));
    }
    Ok(())
}

/// Print (stderr) the warning of an accuracy preset whose precision or maths backend
/// this binary lacks.
fn warn_build(spec: &Spec) {
    if let Some(w) = spec.accuracy.and_then(|a| a.build_warning()) {
        eprintln!("warning: {w}");
    }
}

fn cmd_run(a: &RunArgs) -> Result<()> {
    let arg = a.scene.as_deref().unwrap_or("default");
    let sets = sets(&a.scene_args, Some(&a.out))?;
    let (spec, src, sizes) = load(arg, &sets)?;
    warn_build(&spec);
    let threads = threads(a.exec.threads)?;
    let out = outputs(&a.out, default_trace(&spec.name), None);
    check_distinct(&out)?;
    run_new(&spec, &src, sizes, &out, a.scene_args.force, threads)
}

/// Build a loaded scene, check its time step (`force`: accept one above the
/// binding limit) and run it from step 0 to its `steps` into `out`: what
/// `sdpd run` and each run of `sdpd sweep` do.
pub fn run_new(
    spec: &Spec,
    src: &Source,
    sizes: sdpd::Sizes,
    out: &Outputs,
    force: bool,
    threads: crate::parallel::Threads,
) -> Result<()> {
    let mut store = HeapStore::new(sizes);
    let mut sim = setup::build(spec, src, &mut store)?;
    let limits = sim.start_limits();
    setup::check_dt(spec, src, &limits, force)?;
    let toml = to_toml(spec);
    let job = Job {
        spec,
        scene_toml: &toml,
        scene_hash: physics_hash(spec),
        until: spec.steps,
        resumed_from: None,
        threads,
    };
    run::run(&mut sim, &job, out).map(|_| ())
}

fn cmd_resume(a: &ResumeArgs) -> Result<()> {
    let runner = threads(a.exec.threads)?;
    let ck = checkpoint::read(&a.checkpoint_file)?;
    let name = a.checkpoint_file.display().to_string();
    let origin = format!("scene stored in checkpoint {name}");
    let sets = output_sets(&a.out)?;
    let (spec, src) = scenefile::parse(&origin, &ck.scene_toml, &sets)?;
    if matches!(spec.dt_rule, DtRule::Fraction(_)) {
        return Err(Failure::input(format!(
            "checkpoint {name}: its scene has no explicit time.dt: allowed checkpoints written by sdpd run"
        )));
    }
    warn_build(&spec);
    let hash = physics_hash(&spec);
    if hash != ck.scene_hash {
        return Err(Failure::input(format!(
            "checkpoint {name}: its scene hashes to 0x{hash:016x}, not the recorded 0x{:016x}: allowed an intact checkpoint",
            ck.scene_hash
        )));
    }
    if let Some(other) = &a.scene {
        let (o, _, _) = load(other, &[])?;
        let h = physics_hash(&o);
        if h != hash {
            return Err(Failure::input(format!(
                "checkpoint {name} is of scene `{}` (physics hash 0x{hash:016x}), not of {other} (0x{h:016x}): allowed only the scene it was written from",
                spec.name
            )));
        }
    }
    let params =
        Params::new(&spec.config).map_err(|e| scenefile::param_failure(&e, &spec, &src))?;
    let sizes = ck.sizes(&params);
    let need = memory_needed(&sizes);
    if need > setup::memory_limit() as u128 {
        return Err(Failure::input(format!(
            "checkpoint {name}: needs {} but {} are available",
            bytes(need),
            bytes(setup::memory_limit() as u128)
        )));
    }
    let until = match a.steps {
        Some(n) => ck.step.checked_add(n).ok_or_else(|| {
            Failure::input(format!(
                "--steps {n}: allowed at most {}",
                u64::MAX - ck.step
            ))
        })?,
        None => spec.steps,
    };
    if until <= ck.step && a.steps.is_none() {
        return Err(Failure::input(format!(
            "checkpoint {name} is at step {} and its scene has steps = {}: nothing to do; allowed --steps N to run N more",
            ck.step, spec.steps
        )));
    }
    let default = Path::new("out").join(format!("{}-from-{}.mcap", spec.name, ck.step));
    let out = outputs(&a.out, default, Some(a.checkpoint_file.clone()));
    check_distinct(&out)?;
    let mut store = HeapStore::new(sizes);
    let mut sim = ck
        .restore(params, &mut store)
        .map_err(|e| e.context(&name))?;
    let mut resumed = spec.clone();
    resumed.steps = until;
    let toml = to_toml(&resumed);
    let job = Job {
        spec: &resumed,
        scene_toml: &toml,
        scene_hash: hash,
        until,
        resumed_from: Some(format!("{name} at step {}", ck.step)),
        threads: runner,
    };
    run::run(&mut sim, &job, &out).map(|_| ())
}

fn fmt_limit(x: Real) -> String {
    if x.is_finite() {
        format!("{x:.4e}")
    } else {
        "none".into()
    }
}

fn cmd_check(a: &CheckArgs) -> Result<()> {
    let sets = sets(&a.scene_args, None)?;
    let (spec, src, sizes) = load(&a.scene, &sets)?;
    let mut store = HeapStore::new(sizes);
    let mut sim = setup::build(&spec, &src, &mut store)?;
    let limits: Limits = sim.start_limits();
    let (bname, blim) = limits.binding();
    crate::trace::log_time_scale(spec.config.dt, spec.steps)
        .map_err(|e| Failure::input(format!("{}: {e}", src.origin)))?;
    let c = &spec.config;
    let l = &spec.lattice;
    let dt = c.dt;
    let beads = l.chains as u64 * if l.chains > 0 { l.beads as u64 } else { 0 };
    println!(
        "scene      {} ({}, units {})",
        spec.name,
        src.origin,
        spec.units.name()
    );
    if !spec.about.is_empty() {
        println!("about      {}", spec.about);
    }
    println!(
        "particles  {} ({} solvent, {beads} beads in {} chains of {})",
        sim.len(),
        sim.len() as u64 - beads,
        l.chains,
        l.beads
    );
    println!("bonds      {}", sim.bonds().len());
    let nz = if c.dim == 3 {
        format!(" x {}", l.n[2])
    } else {
        String::new()
    };
    println!(
        "box        {} x {}{nz} sites, dx = {}, {}D, {} cells",
        l.n[0],
        l.n[1],
        crate::render::real(l.dx),
        c.dim,
        sizes.cells
    );
    let rule = match spec.dt_rule {
        DtRule::Explicit => "given".to_string(),
        DtRule::Fraction(f) => format!("dt_fraction {f} of the binding limit"),
    };
    println!(
        "time step  {} ({rule}), {} steps, simulated time {:.6e}",
        crate::render::real(dt),
        spec.steps,
        spec.steps as f64 * dt as f64
    );
    let vflow = sdpd::analytic::flow_speed(sim.params());
    println!(
        "limits     sound {} (|v|max = {:.4e}: fastest initial particle {:.4e} + flow peak {:.4e}), viscous {}, body-force {}, fene {} (longest bond {:.4e})",
        fmt_limit(limits.sound),
        sim.start_speed(),
        sim.max_speed(),
        vflow,
        fmt_limit(limits.viscous),
        fmt_limit(limits.body),
        fmt_limit(limits.fene),
        sim.max_bond_length()
    );
    println!(
        "binding    {bname} {}: dt is {:.3} of it",
        fmt_limit(blim),
        dt / blim,
    );
    let (map_line, map_warnings) = crate::stability::report(c.dim, c.noise, c.kernel, &limits, dt);
    println!("stability  {map_line}");
    if let Some(acc) = spec.accuracy {
        let dep = crate::accuracy::departures(acc, c, dt as f64 / blim as f64);
        let follows = if dep.is_empty() {
            "the scene follows it".to_string()
        } else {
            format!("keys given in the scene win: {}", dep.join(", "))
        };
        println!("accuracy   {} ({}); {follows}", acc.name, acc.describe());
    }
    println!(
        "memory     {} ({} of core storage, Sizes::bytes)",
        bytes(memory_needed(&sizes)),
        bytes(sizes.bytes() as u128)
    );
    let mut warnings = Vec::new();
    if dt > blim {
        if !a.scene_args.force {
            setup::check_dt(&spec, &src, &limits, false)?;
        }
        warnings.push(format!(
            "time.dt is above the binding {bname} limit (--force)"
        ));
    } else if dt > 0.8 * blim {
        warnings.push(format!(
            "time.dt = {} is within 20% of the binding {bname} limit {}",
            crate::render::real(dt),
            fmt_limit(blim)
        ));
    }
    warnings.extend(map_warnings);
    warnings.extend(spec.accuracy.and_then(|a| a.build_warning()));
    if accelerates(&spec) {
        warnings.push(
            "a constant body force accelerates the whole box: the sound limit shrinks as |v| grows"
                .to_string(),
        );
    }
    if !c.noise.fdt_exact(c.dim) {
        warnings.push(format!(
            "noise.variant = \"{}\" breaks the fluctuation-dissipation theorem in {}D",
            c.noise.name(),
            c.dim
        ));
    }
    // Run time from a short timed trial (on a copy of the state: the check leaves
    // nothing behind).
    let trial = a.trial_steps.unwrap_or(u64::MAX).min(spec.steps.max(1));
    if trial > 0 {
        let start = Instant::now();
        let mut done = 0u64;
        while done < trial {
            sim.step().map_err(|e| {
                Failure::sim(format!(
                    "the trial run failed: {e}; the binding limit is {bname} {}",
                    fmt_limit(blim)
                ))
            })?;
            done += 1;
            let t = start.elapsed().as_secs_f64();
            if a.trial_steps.is_none() && (t > 0.5 || done >= 50) && done >= 2 {
                break;
            }
        }
        let secs = crate::error::fmax(start.elapsed().as_secs_f64(), 1e-9);
        let rate = done as f64 / secs;
        println!(
            "estimate   {:.1} s for {} steps ({rate:.1} steps/s over {done} timed steps; outputs not counted)",
            spec.steps as f64 / rate,
            spec.steps
        );
    } else {
        println!("estimate   skipped (--trial-steps 0)");
    }
    for w in &warnings {
        println!("warning    {w}");
    }
    println!("ok");
    Ok(())
}

fn cmd_scenes(a: &ScenesArgs) -> Result<()> {
    match &a.show {
        None => {
            let w = sdpd::preset::PRESETS
                .iter()
                .map(|p| p.name.len())
                .max()
                .unwrap_or(8);
            for p in sdpd::preset::PRESETS.iter() {
                println!("{:<w$}  {}", p.name, p.about);
            }
            Ok(())
        }
        Some(ScenesCmd::Show { name }) => match sdpd::preset::find(name) {
            Some(p) => {
                print!("{}", to_toml(&Spec::from_preset(p)));
                Ok(())
            }
            None => Err(Failure::input(format!(
                "scenes show {name}: no such preset: allowed one of {}",
                preset_names()
            ))),
        },
    }
}

/// Run the command line; returns the exit code.
pub fn main() -> i32 {
    quiet_on_closed_stdout();
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            let code = if e.use_stderr() {
                Code::Input as i32
            } else {
                0
            };
            let _ = e.print();
            return code;
        }
    };
    install_signal_handler();
    if let Err(f) = setup::check_memory_env() {
        eprintln!("error: {}", f.msg);
        return f.code as i32;
    }
    let r = match &cli.command {
        Command::Run(a) => cmd_run(a),
        Command::Check(a) => cmd_check(a),
        Command::Scenes(a) => cmd_scenes(a),
        Command::Inspect { trace, salvage } => {
            crate::inspect::report_with(trace, *salvage).map(|s| print!("{s}"))
        }
        Command::Recover(a) => crate::recover::cmd_recover(a),
        Command::Resume(a) => cmd_resume(a),
        Command::Analyze(a) => crate::analyze::cmd_analyze(a),
        Command::Sweep(a) => crate::analyze::cmd_sweep(a),
        Command::Export(a) => crate::export::cmd_export(a),
    };
    match r {
        Ok(()) => 0,
        Err(f) => {
            eprintln!("error: {}", f.msg);
            f.code as i32
        }
    }
}

/// `sdpd check x | head` closes stdout early: end quietly as a program killed by
/// SIGPIPE would (exit 141) instead of panicking in `println!`. Every command
/// prints to stdout only after its files are complete (a run's summary comes after
/// the trace and checkpoint are finished), so nothing is lost.
fn quiet_on_closed_stdout() {
    let default = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        let payload = info.payload();
        let msg = payload
            .downcast_ref::<String>()
            .map(String::as_str)
            .or_else(|| payload.downcast_ref::<&str>().copied())
            .unwrap_or("");
        if msg.starts_with("failed printing to stdout") {
            std::process::exit(141);
        }
        default(info)
    }));
}

fn install_signal_handler() {
    let _ = ctrlc::set_handler(|| {
        if run::STOP.swap(true, std::sync::atomic::Ordering::SeqCst) {
            // A second Ctrl-C: stop now.
            std::process::exit(Code::Interrupted as i32);
        }
    });
}
