//! The solvent tracers of one trace (`output.tracers`): their mean-square
//! displacement and diffusion coefficient.

use super::super::data::{Obs, TraceData};
use super::super::estimate::{self as est, Est, Line};
use super::transpose;
use serde::Serialize;

/// Diffusion of the solvent tracers.
#[derive(Clone, Debug, Serialize)]
pub struct SolventResult {
    /// Tracers.
    pub tracers: usize,
    /// Time between the observations used.
    pub dt_obs: f64,
    /// MSD `g(j dt_obs)`, `j = 1..`, over every tracer and time origin.
    pub msd: Vec<f64>,
    /// Fit of `g / (2 dim t)` against `1/t` (its errors are the fit's).
    pub d_fit: Line,
    /// `D`, the intercept of `d_fit`, its error the scatter between groups of
    /// tracers ([`est::diffusion_of`]).
    pub d: Est,
}

/// The tracers' diffusion over the observations `obs` (the skip already
/// dropped), `dt_obs` apart; `None` when not every observation has tracers.
pub(super) fn solvent(t: &TraceData, obs: &[&Obs], dt_obs: f64) -> Option<SolventResult> {
    let rows: Vec<&Vec<[f64; 3]>> = obs.iter().filter_map(|o| o.tracers.as_ref()).collect();
    if rows.len() != obs.len() || obs.len() < 3 {
        return None;
    }
    let k = rows.iter().map(|r| r.len()).min().filter(|&k| k > 0)?;
    let cfg = &t.spec.config;
    let bl = cfg.box_len.map(|x| x as f64);
    // The positions are unwrapped already; unwrapping again joins segments of a
    // resumed run, each of which starts from the stored positions.
    let trajs: Vec<Vec<[f64; 3]>> = transpose(&rows, k)
        .iter()
        .map(|tr| est::unwrap(tr, bl))
        .collect();
    let d = est::diffusion_of(&trajs, cfg.dim as usize, dt_obs, obs.len() / 2)?;
    Some(SolventResult {
        tracers: k,
        dt_obs,
        msd: d.msd,
        d_fit: d.fit,
        d: d.d,
    })
}
