//! `sdpd export`: a scene as the input of another engine.
//!
//! The particles, kinds, masses, velocities, densities and bonds come from the core's
//! own scene builder (the same `Sim` that `sdpd run` starts from); this module only
//! writes them in the other engine's formats and refuses what that engine cannot
//! express exactly.

pub mod dump;
pub mod import;
pub mod lammps;
mod lammps_flow;
mod lammps_readme;
pub mod profiles;

use crate::app::{self, Overrides};
use crate::error::{Failure, Result};
use crate::setup;
use clap::Args;
use sdpd::HeapStore;
use std::path::PathBuf;

pub use import::{ImportArgs, cmd_import};

/// Options of `sdpd export`.
#[derive(Args, Debug)]
pub struct ExportArgs {
    /// Target engine: `lammps`.
    pub engine: String,
    /// Scene file or preset name.
    pub scene: String,
    /// Output folder.
    #[arg(short, long, value_name = "DIR")]
    pub out: PathBuf,
    #[command(flatten)]
    pub overrides: Overrides,
    /// Also write sdpd's total force on each particle of the exported state
    /// (`forces.sdpd.txt`: id fx fy fz), to check the mapping against LAMMPS's `run 0`.
    #[arg(long)]
    pub with_forces: bool,
}

/// Run `sdpd export`.
pub fn cmd_export(a: &ExportArgs) -> Result<()> {
    if a.engine != "lammps" {
        return Err(Failure::input(format!(
            "export engine `{}`: allowed lammps",
            a.engine
        )));
    }
    let (mut spec, src, sizes) = app::load(&a.scene, &a.overrides.sets()?)?;
    let mut store = HeapStore::new(sizes);
    let sim = setup::build_resolved(&mut spec, &src, &mut store)?;
    lammps::check(&spec, &src, &sim)?;
    let mut files = lammps::write(&spec, &sim, &a.out)?;
    if a.with_forces {
        files.push(lammps::write_forces(&sim, &a.out)?);
    }
    println!(
        "exported {} ({} particles, {} bonds) for LAMMPS into {}:",
        spec.name,
        sim.len(),
        sim.bonds().len(),
        a.out.display()
    );
    for f in &files {
        println!("  {}", f.display());
    }
    println!(
        "run: cd {} && mpirun -np N lmp -in in.lmp   (see README.txt)",
        a.out.display()
    );
    Ok(())
}
