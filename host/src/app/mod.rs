//! The application behind the commands: a scene loaded from a file or preset with
//! its `--set`/`--steps` overrides, the output and thread options every running
//! command shares (as flattened clap groups), and a new run from step 0. `run`,
//! `check`, `resume`, `sweep` and `export` all start here; the command surface
//! itself is `cli.rs`.

pub mod check;
pub mod resume;

use crate::error::{Failure, InputContext, Result};
use crate::render::to_toml;
use crate::run::{self, Job, Outputs, checkpoint_for, default_trace};
use crate::scenefile::{self, Source, Spec, parse_set};
use crate::setup;
use clap::Args;
use sdpd::HeapStore;
use std::path::{Path, PathBuf};

/// Scene overrides, in the order given (from `--set`, `--steps`, `--seed` and the
/// output flags).
pub type Sets = Vec<(String, toml::Value)>;

/// The overrides every scene-loading command takes: `--set` and `--steps`.
#[derive(Args, Debug, Clone)]
pub struct Overrides {
    /// Override a scene key, typed like the file: --set fluid.kt=0.5 (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// Number of steps (overrides `steps`).
    #[arg(long)]
    pub steps: Option<u64>,
}

impl Overrides {
    /// The overrides as scene keys: every `--set`, then `steps`.
    pub fn sets(&self) -> Result<Sets> {
        let mut v = Vec::new();
        for s in &self.set {
            v.push(parse_set(s)?);
        }
        if let Some(s) = self.steps {
            v.push(("steps".into(), integer(s, "steps")?));
        }
        Ok(v)
    }
}

/// `x` as a TOML integer, refused (naming `--flag`) above `i64::MAX`.
fn integer(x: u64, flag: &str) -> Result<toml::Value> {
    i64::try_from(x)
        .map(toml::Value::Integer)
        .map_err(|_| Failure::input(format!("--{flag} {x}: allowed 0 to {}", i64::MAX)))
}

/// The scene options of `run` and `check`: the overrides, `--seed` and `--force`.
#[derive(Args, Debug, Clone)]
pub struct SceneArgs {
    #[command(flatten)]
    overrides: Overrides,
    /// Seed of every random stream (overrides `seed`).
    #[arg(long)]
    seed: Option<u64>,
    /// Accept a time step above the binding limit.
    #[arg(long)]
    force: bool,
}

impl SceneArgs {
    /// The overrides, then `seed`, then those of the output flags `out`.
    fn sets(&self, out: Option<&OutArgs>) -> Result<Sets> {
        let mut v = self.overrides.sets()?;
        if let Some(s) = self.seed {
            v.push(("seed".into(), integer(s, "seed")?));
        }
        if let Some(o) = out {
            v.extend(o.sets()?);
        }
        Ok(v)
    }
}

/// Where and how a run writes: the options of `run` and `resume`.
#[derive(Args, Debug, Clone)]
pub struct OutArgs {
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

impl OutArgs {
    /// The `output.*` overrides of the `--*-every` flags.
    fn sets(&self) -> Result<Sets> {
        let mut v = Vec::new();
        for (x, key, flag) in [
            (self.frames_every, "output.frames_every", "frames-every"),
            (self.observe_every, "output.observe_every", "observe-every"),
            (
                self.checkpoint_every,
                "output.checkpoint_every",
                "checkpoint-every",
            ),
        ] {
            if let Some(x) = x {
                v.push((key.to_string(), integer(x, flag)?));
            }
        }
        Ok(v)
    }

    /// The output paths (the trace `default` unless `--out`) and flags of a run;
    /// `continues`: the checkpoint a resumed run starts from.
    fn outputs(&self, default: PathBuf, continues: Option<PathBuf>) -> Result<Outputs> {
        let trace = self.out.clone().unwrap_or(default);
        let checkpoint = self
            .checkpoint
            .clone()
            .unwrap_or_else(|| checkpoint_for(&trace));
        if trace == checkpoint {
            return Err(Failure::input(format!(
                "--checkpoint {}: the same path as the trace: allowed a different file",
                checkpoint.display()
            )));
        }
        Ok(Outputs {
            trace,
            checkpoint,
            quiet: self.quiet,
            print_hash: self.print_hash,
            overwrite: self.overwrite,
            continues,
        })
    }
}

/// The threads of each step: the option of `run` and `resume`.
#[derive(Args, Debug, Clone, Copy)]
pub struct ExecArgs {
    /// Threads of each step: the pair passes and the per-particle loops (0: one per
    /// core). The trajectory, trace and checkpoints are bit-identical for every count.
    #[arg(long, value_name = "N", default_value_t = 1)]
    threads: usize,
}

impl ExecArgs {
    /// The thread runner of `--threads n`: refused (exit 2) above [`max_threads`].
    fn threads(&self) -> Result<crate::parallel::Threads> {
        let n = self.threads;
        let most = max_threads();
        if n > most {
            let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
            return Err(Failure::input(format!(
                "--threads {n}: allowed 0 (one per core) to {most} (this machine has {cores} cores; more threads than cores only wait for one another)"
            )));
        }
        Ok(crate::parallel::Threads::new(n))
    }
}

/// The most threads `--threads` accepts: four per core, at least 16.
pub fn max_threads() -> usize {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    (4 * cores).max(16)
}

/// The preset names, comma separated.
pub fn preset_names() -> String {
    sdpd::preset::PRESETS
        .iter()
        .map(|p| p.name)
        .collect::<Vec<_>>()
        .join(", ")
}

/// A scene argument: a file's text, or a built-in preset.
enum SceneArg {
    /// A scene file: its path (the origin of messages) and text.
    File(String, String),
    /// A built-in preset.
    Preset(&'static sdpd::preset::Scene),
}

/// What a scene argument names: a readable file, else a preset.
fn scene_arg(arg: &str) -> Result<SceneArg> {
    let path = Path::new(arg);
    if path.is_file() {
        let text = std::fs::read_to_string(path).input(format!("scene file {arg}"))?;
        return Ok(SceneArg::File(arg.to_string(), text));
    }
    if let Some(p) = sdpd::preset::find(arg) {
        return Ok(SceneArg::Preset(p));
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

/// The scene text and its origin for a file path or preset name (a preset as
/// `sdpd scenes show` prints it).
pub fn scene_text(arg: &str) -> Result<(String, String)> {
    Ok(match scene_arg(arg)? {
        SceneArg::File(origin, text) => (origin, text),
        SceneArg::Preset(p) => (format!("preset {arg}"), to_toml(&Spec::from_preset(p))),
    })
}

/// Parse and validate a scene (file or preset) with overrides, without building
/// it. A preset without overrides is taken as it is ([`Spec::from_preset`]); with
/// overrides it goes through its scene file, so that a `--set` is checked exactly
/// as in a file. A `time.dt_fraction` is still unresolved: [`setup::build_resolved`]
/// resolves it on the run's own build (or [`setup::resolve`] on a probe build).
pub fn parse_scene(arg: &str, sets: &[(String, toml::Value)]) -> Result<(Spec, Source)> {
    match scene_arg(arg)? {
        SceneArg::Preset(p) if sets.is_empty() => {
            let spec = Spec::from_preset(p);
            // The text is what `sdpd scenes show` prints: messages point into it.
            let src = Source {
                origin: format!("preset {arg}"),
                text: to_toml(&spec),
                overridden: Vec::new(),
            };
            Ok((spec, src))
        }
        SceneArg::Preset(p) => scenefile::parse(
            &format!("preset {arg}"),
            &to_toml(&Spec::from_preset(p)),
            sets,
        ),
        SceneArg::File(origin, text) => scenefile::parse(&origin, &text, sets),
    }
}

/// Parse and validate a scene (file or preset) with overrides, and its storage
/// sizes (checked against memory). A `time.dt_fraction` is resolved when the scene
/// is built ([`setup::build_resolved`]); until then `config.dt` is provisional.
pub fn load(arg: &str, sets: &[(String, toml::Value)]) -> Result<(Spec, Source, sdpd::Sizes)> {
    let (spec, src) = parse_scene(arg, sets)?;
    let sizes = setup::sizes(&spec, &src)?;
    Ok((spec, src, sizes))
}

/// [`load`] with a `time.dt_fraction` resolved (by a probe build): for callers that
/// need the final time step without running the scene.
pub fn load_resolved(
    arg: &str,
    sets: &[(String, toml::Value)],
) -> Result<(Spec, Source, sdpd::Sizes)> {
    let (mut spec, src) = parse_scene(arg, sets)?;
    let sizes = setup::resolve(&mut spec, &src)?;
    Ok((spec, src, sizes))
}

/// Print (stderr) the warning of an accuracy preset whose precision or maths backend
/// this binary lacks.
fn warn_build(spec: &Spec) {
    if let Some(w) = spec.accuracy.and_then(|a| a.build_warning()) {
        eprintln!("warning: {w}");
    }
}

/// Options of `sdpd run`.
#[derive(Args, Debug)]
pub struct RunArgs {
    /// Scene file or preset name [default: default].
    scene: Option<String>,
    #[command(flatten)]
    scene_args: SceneArgs,
    #[command(flatten)]
    out: OutArgs,
    #[command(flatten)]
    exec: ExecArgs,
}

/// Run `sdpd run`.
pub fn cmd_run(a: &RunArgs) -> Result<()> {
    let arg = a.scene.as_deref().unwrap_or("default");
    let sets = a.scene_args.sets(Some(&a.out))?;
    let (spec, src, sizes) = load(arg, &sets)?;
    warn_build(&spec);
    let threads = a.exec.threads()?;
    let out = a.out.outputs(default_trace(&spec.name), None)?;
    run_new(&spec, &src, sizes, &out, a.scene_args.force, threads)
}

/// Build a loaded scene (resolving a `time.dt_fraction`), check its time step (`force`: accept one above the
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
    let mut spec = spec.clone();
    let mut store = HeapStore::new(sizes);
    let mut sim = setup::build_resolved(&mut spec, src, &mut store)?;
    let limits = sim.start_limits();
    setup::check_dt(&spec, src, &limits, force)?;
    let toml = to_toml(&spec);
    let job = Job {
        spec: &spec,
        scene_toml: &toml,
        until: spec.steps,
        resumed_from: None,
        threads,
    };
    run::run(&mut sim, &job, out).map(|_| ())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The typed route of a preset and the route through its scene file give the
    /// same scene, for every preset: the two cannot drift apart.
    #[test]
    fn a_preset_loads_as_its_scene_file_parses() {
        for p in sdpd::preset::PRESETS.iter() {
            let (typed, _) = parse_scene(p.name, &[]).unwrap();
            let text = to_toml(&Spec::from_preset(p));
            let (parsed, _) = scenefile::parse("s.toml", &text, &[]).unwrap();
            assert_eq!(typed, parsed, "preset {}", p.name);
            assert_eq!(to_toml(&typed), text, "preset {}", p.name);
        }
    }

    /// Resolving `time.dt_fraction` on the run's build gives the state of a build
    /// with the resolved step given explicitly, bit for bit.
    #[test]
    fn one_build_resolves_dt_fraction_as_two_did() {
        let sets = vec![("time.dt_fraction".to_string(), toml::Value::Float(0.5))];
        let (mut spec, src) = parse_scene("default", &sets).unwrap();
        let sizes = setup::sizes(&spec, &src).unwrap();
        let mut store = HeapStore::new(sizes);
        let mut once = setup::build_resolved(&mut spec, &src, &mut store).unwrap();
        let mut explicit = spec.clone();
        explicit.dt_rule = scenefile::DtRule::Explicit;
        let mut store2 = HeapStore::new(sizes);
        let mut fresh = setup::build(&explicit, &src, &mut store2).unwrap();
        assert_eq!(once.forces(), fresh.forces());
        for _ in 0..3 {
            once.step().unwrap();
            fresh.step().unwrap();
        }
        assert_eq!(once.state_hash(), fresh.state_hash());
        assert_eq!(once.time(), fresh.time());
    }
}
