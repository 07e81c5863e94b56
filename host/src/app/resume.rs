//! `sdpd resume`: a run continued from a checkpoint, refused unless the checkpoint's
//! scene is intact (and, with `--scene`, the one given).

use super::{ExecArgs, OutArgs, load_resolved, warn_build};
use crate::checkpoint;
use crate::error::{Failure, Result};
use crate::identity::physics_hash;
use crate::render::{legacy_physics_hash, to_toml};
use crate::run::{self, Job};
use crate::scenefile::{self, DtRule};
use crate::setup::{self, bytes, memory_needed};
use clap::Args;
use sdpd::{HeapStore, Params};
use std::path::{Path, PathBuf};

/// Options of `sdpd resume`.
#[derive(Args, Debug)]
pub struct ResumeArgs {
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

/// Run `sdpd resume`.
pub fn cmd_resume(a: &ResumeArgs) -> Result<()> {
    let runner = a.exec.threads()?;
    let ck = checkpoint::read(&a.checkpoint_file)?;
    let name = a.checkpoint_file.display().to_string();
    let origin = format!("scene stored in checkpoint {name}");
    let sets = a.out.sets()?;
    let (spec, src) = scenefile::parse(&origin, &ck.scene_toml, &sets)?;
    if matches!(spec.dt_rule, DtRule::Fraction(_)) {
        return Err(Failure::input(format!(
            "checkpoint {name}: its scene has no explicit time.dt: allowed checkpoints written by sdpd run"
        )));
    }
    warn_build(&spec);
    // Checkpoints written before the hash of the configuration's bits hold the hash
    // of the physics text: either identifies the scene.
    let hash = physics_hash(&spec);
    if hash != ck.scene_hash && legacy_physics_hash(&spec) != ck.scene_hash {
        return Err(Failure::input(format!(
            "checkpoint {name}: its scene hashes to 0x{hash:016x}, not the recorded 0x{:016x}: allowed an intact checkpoint",
            ck.scene_hash
        )));
    }
    if let Some(other) = &a.scene {
        let (o, _, _) = load_resolved(other, &[])?;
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
    let out = a.out.outputs(default, Some(a.checkpoint_file.clone()))?;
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
        until,
        resumed_from: Some(format!("{name} at step {}", ck.step)),
        threads: runner,
    };
    run::run(&mut sim, &job, &out).map(|_| ())
}
