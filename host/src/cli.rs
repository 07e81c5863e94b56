//! The `sdpd` command surface: the commands, their help and the exit code; each
//! command's work is in `app`, `analyze`, `export`, `inspect` or `recover`.

use crate::VERSION;
use crate::app::{self, RunArgs, check::CheckArgs, preset_names, resume::ResumeArgs};
use crate::error::{Code, Failure, Result};
use crate::render::to_toml;
use crate::run;
use crate::scenefile::Spec;
use crate::setup;
use clap::{Args, Parser, Subcommand};
use std::path::PathBuf;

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
    /// Make an sdpd trace of another engine's run of an exported scene (LAMMPS).
    #[command(after_help = "Example:\n  sdpd import lammps run/ -o run.mcap")]
    Import(crate::export::ImportArgs),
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
        Command::Run(a) => app::cmd_run(a),
        Command::Check(a) => app::check::cmd_check(a),
        Command::Scenes(a) => cmd_scenes(a),
        Command::Inspect { trace, salvage } => {
            crate::inspect::report_with(trace, *salvage).map(|s| print!("{s}"))
        }
        Command::Recover(a) => crate::recover::cmd_recover(a),
        Command::Resume(a) => app::resume::cmd_resume(a),
        Command::Analyze(a) => crate::analyze::cmd_analyze(a),
        Command::Sweep(a) => crate::analyze::cmd_sweep(a),
        Command::Export(a) => crate::export::cmd_export(a),
        Command::Import(a) => crate::export::cmd_import(a),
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
