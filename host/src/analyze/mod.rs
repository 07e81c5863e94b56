//! `sdpd analyze` and `sdpd sweep`: the paper's measurements from traces.

use crate::error::{Failure, Result};
use clap::Args;
use std::path::PathBuf;

/// Options of `sdpd analyze`.
#[derive(Args, Debug)]
pub struct AnalyzeArgs {
    /// MCAP traces written by `sdpd run` (several: chain lengths, seeds).
    #[arg(required = true)]
    pub traces: Vec<PathBuf>,
    /// Print the results as JSON instead of the human summary.
    #[arg(long)]
    pub json: bool,
}

/// Options of `sdpd sweep`.
#[derive(Args, Debug)]
pub struct SweepArgs {
    /// Scene file or preset name.
    pub scene: String,
}

/// Run `sdpd analyze`.
pub fn cmd_analyze(_a: &AnalyzeArgs) -> Result<()> {
    Err(Failure::input("analyze: not built yet".to_string()))
}

/// Run `sdpd sweep`.
pub fn cmd_sweep(_a: &SweepArgs) -> Result<()> {
    Err(Failure::input("sweep: not built yet".to_string()))
}
