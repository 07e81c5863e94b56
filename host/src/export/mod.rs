//! `sdpd export`: a scene as the input of another engine.

use crate::error::{Failure, Result};
use clap::Args;
use std::path::PathBuf;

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
}

/// Run `sdpd export`.
pub fn cmd_export(_a: &ExportArgs) -> Result<()> {
    Err(Failure::input("export: not built yet".to_string()))
}
