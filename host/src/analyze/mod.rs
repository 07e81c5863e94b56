//! `sdpd analyze` and `sdpd sweep`: the paper's measurements from traces.
//!
//! [`data`] reads traces, [`estimate`] holds the estimators on plain time series,
//! [`measure`] applies them to one trace and combines traces by chain length,
//! [`caveats`] warns where a number is not to be read as a result, [`output`]
//! prints the summary, JSON, CSV tables and SVG plots, and [`sweep`] runs a scene
//! over chain lengths and seeds.

pub mod caveats;
pub mod data;
pub mod estimate;
pub mod measure;
pub mod output;
pub mod svg;
pub mod sweep;

use crate::error::{Failure, Result};
use clap::Args;
use measure::{Group, Scaling, Settings, TraceResult};
use serde::Serialize;
use std::path::PathBuf;

/// Options of `sdpd analyze`.
#[derive(Args, Debug, Clone)]
pub struct AnalyzeArgs {
    /// MCAP traces written by `sdpd run` (several: chain lengths, seeds).
    #[arg(required = true)]
    pub traces: Vec<PathBuf>,
    /// Use what is readable of a damaged trace (with a warning) instead of
    /// refusing it.
    #[arg(long)]
    pub salvage: bool,
    #[command(flatten)]
    pub out: ReportArgs,
}

/// Where and how `analyze` (and `sweep`) report.
#[derive(Args, Debug, Clone, Default)]
pub struct ReportArgs {
    /// Print the results as JSON instead of the human summary.
    #[arg(long)]
    pub json: bool,
    /// Write CSV tables into this folder.
    #[arg(long, value_name = "DIR")]
    pub csv: Option<PathBuf>,
    /// Write SVG plots into this folder.
    #[arg(long, value_name = "DIR")]
    pub plots: Option<PathBuf>,
    /// Fraction of each trace's observations discarded at the start (equilibration).
    #[arg(long, value_name = "FRACTION", default_value_t = 0.1)]
    pub skip: f64,
}

/// Everything `analyze` measured.
#[derive(Clone, Debug, Serialize)]
pub struct Report {
    /// sdpd version.
    pub sdpd_version: &'static str,
    /// Fraction of observations skipped.
    pub skip: f64,
    /// Per trace.
    pub traces: Vec<TraceResult>,
    /// Chain measurements combined by chain length.
    pub groups: Vec<Group>,
    /// Exponents across chain lengths.
    pub scaling: Scaling,
    /// Why some numbers are not to be read as results ([`caveats`]): an exponent
    /// outside its physical range, seeds of one chain length that disagree.
    pub warnings: Vec<String>,
}

/// Read, check and measure the traces.
pub fn analyze(paths: &[PathBuf], skip: f64) -> Result<Report> {
    analyze_with(paths, skip, false)
}

/// [`analyze`]; `salvage`: use what is readable of damaged traces.
pub fn analyze_with(paths: &[PathBuf], skip: f64, salvage: bool) -> Result<Report> {
    if !(0.0..0.95).contains(&skip) {
        return Err(Failure::input(format!(
            "--skip {skip}: allowed 0 <= skip < 0.95"
        )));
    }
    let mut data = Vec::with_capacity(paths.len());
    for p in paths {
        data.push(data::read_with(p, salvage)?);
    }
    let data = data::join_segments(data);
    // Traces analysed together must be of one kind: same dimension, and all flows
    // or all at rest (chain lengths, seeds and sizes may differ).
    let kind = |d: &data::TraceData| {
        (
            d.spec.config.dim,
            matches!(
                d.spec.config.body,
                sdpd::BodyForce::ReversePoiseuille { .. }
            ),
        )
    };
    let k0 = kind(&data[0]);
    for d in &data[1..] {
        let k = kind(d);
        if k != k0 {
            let word = |k: (u8, bool)| {
                format!(
                    "{}D {}",
                    k.0,
                    if k.1 {
                        "reverse-Poiseuille flow"
                    } else {
                        "scene without flow"
                    }
                )
            };
            return Err(Failure::input(format!(
                "trace {} is a {} but trace {} is a {}: allowed traces of one kind (same dim, all flows or none) in one analyze",
                d.path,
                word(k),
                data[0].path,
                word(k0)
            )));
        }
    }
    let s = Settings { skip };
    let traces: Vec<TraceResult> = data.iter().map(|d| measure::measure(d, &s)).collect();
    let groups = measure::groups(&traces);
    let scaling = measure::scaling(&groups);
    let warnings = caveats::warnings(&traces, &groups, &scaling);
    Ok(Report {
        sdpd_version: crate::VERSION,
        skip,
        traces,
        groups,
        scaling,
        warnings,
    })
}

/// Print or write the report as asked.
pub fn emit(r: &Report, o: &ReportArgs) -> Result<()> {
    if let Some(dir) = &o.csv {
        output::write_csv(r, dir)?;
    }
    if let Some(dir) = &o.plots {
        output::write_plots(r, dir)?;
    }
    if o.json {
        println!("{}", output::json(r));
    } else {
        print!("{}", output::summary(r));
    }
    Ok(())
}

/// Run `sdpd analyze`.
pub fn cmd_analyze(a: &AnalyzeArgs) -> Result<()> {
    let r = analyze_with(&a.traces, a.out.skip, a.salvage)?;
    emit(&r, &a.out)
}

pub use sweep::{SweepArgs, cmd_sweep};
