//! The measurements of one trace ([`measure`]): its chains in [`chain`], its
//! flow in [`flow`], its temperatures here; and of several traces grouped by
//! chain length in [`group`].

pub mod chain;
pub mod flow;
pub mod group;
pub mod shear;
pub mod solvent;
pub mod temperature;

pub use chain::{BOND_BIN, BondResult, ChainResult, RouseMode};
pub use flow::{Balance, FlowResult};
pub use group::{Group, Scaling, combine, groups, scaling};
pub use shear::ShearResult;
pub use solvent::SolventResult;
pub use temperature::TemperatureResult;

use super::data::TraceData;
use super::estimate::{self as est, BLOCKS, Est};
use sdpd::BodyForce;
use serde::Serialize;

/// How the series are cut.
#[derive(Clone, Copy, Debug)]
pub struct Settings {
    /// Fraction of the observations at the start discarded as equilibration.
    pub skip: f64,
}

/// Everything measured in one trace.
#[derive(Clone, Debug, Serialize)]
pub struct TraceResult {
    /// Path as given.
    pub path: String,
    /// Scene name.
    pub scene: String,
    /// Seed.
    pub seed: u64,
    /// How the run ended.
    pub status: String,
    /// First and last step of the observations used.
    pub steps: (u64, u64),
    /// Observations used (after the skip).
    pub observations: usize,
    /// Chains, when the scene has any.
    pub chain: Option<ChainResult>,
    /// Flow, for a reverse-Poiseuille scene.
    pub flow: Option<FlowResult>,
    /// Kinetic temperature of each particle kind (block averages over the
    /// observations used; `kind_temperature[0]` the solvent's in the presets),
    /// when the trace has it.
    pub kind_temperature: Option<Vec<Est>>,
    /// `kind_temperature` over the scene's set `kT` (the same in every unit
    /// system), when both are there and `kT > 0`.
    pub temperature_ratio: Option<Vec<Est>>,
    /// The mean over the particles of the SPH summation density
    /// `d_i = sum_j W(r_ij)` (a number density; block average over the
    /// observations used), when the trace has it.
    pub summation_density: Option<Est>,
    /// Temperatures over the set `kT`: per axis, mean, per kind, and in a flow
    /// the peculiar ones.
    pub temperature: Option<TemperatureResult>,
    /// Diffusion of the solvent tracers, when the trace has them.
    pub solvent: Option<SolventResult>,
    /// Shear viscosity and normal-stress differences, for a Lees-Edwards scene
    /// whose profiles have stresses (the key is absent otherwise).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub shear_viscosity: Option<ShearResult>,
    /// Why a Lees-Edwards trace has no `shear_viscosity` (a warning of the report).
    #[serde(skip)]
    pub shear_missing: Option<String>,
}

/// Column `c` of each row, for `c < n` (rows too short for a column are
/// left out of it).
pub(super) fn transpose<T: Copy>(rows: &[&Vec<T>], n: usize) -> Vec<Vec<T>> {
    (0..n)
        .map(|c| rows.iter().filter_map(|r| r.get(c).copied()).collect())
        .collect()
}

/// Measure one trace.
pub fn measure(t: &TraceData, s: &Settings) -> TraceResult {
    let spec = &t.spec;
    let cfg = &spec.config;
    let every = spec.output.observe_every.max(1);
    // Evenly spaced observations only (the final record of a run may be off-beat).
    let obs: Vec<_> = t.obs.iter().filter(|o| o.step % every == 0).collect();
    let skip = ((obs.len() as f64) * s.skip).floor() as usize;
    let obs = &obs[skip.min(obs.len())..];
    let prof: Vec<_> = t.prof.iter().filter(|p| p.step % every == 0).collect();
    let pskip = ((prof.len() as f64) * s.skip).floor() as usize;
    let prof = &prof[pskip.min(prof.len())..];
    let dt_obs = every as f64 * cfg.dt as f64;
    let steps = (
        obs.first().map_or(0, |o| o.step),
        obs.last().map_or(0, |o| o.step),
    );
    let chain = if spec.lattice.chains > 0 && !obs.is_empty() {
        Some(chain::chains(t, obs, dt_obs, s.skip))
    } else {
        None
    };
    let flow = match cfg.body {
        BodyForce::ReversePoiseuille { g } if !prof.is_empty() => {
            Some(flow::flow(t, prof, g as f64))
        }
        _ => None,
    };
    let (shear_viscosity, shear_missing) = match cfg.shear {
        Some(le) => match shear::shear(t, prof, le.gamma_dot as f64) {
            Ok(r) => (Some(r), None),
            Err(why) => (None, Some(why)),
        },
        None => (None, None),
    };
    let temps: Vec<&Vec<f64>> = obs
        .iter()
        .map(|o| &o.kind_temperature)
        .filter(|k| !k.is_empty())
        .collect();
    let kind_temperature: Option<Vec<Est>> = if !obs.is_empty() && temps.len() == obs.len() {
        let nk = temps[0].len();
        Some(
            transpose(&temps, nk)
                .iter()
                .map(|x| est::block_average(x, BLOCKS))
                .collect(),
        )
    } else {
        None
    };
    let sums: Vec<f64> = obs.iter().map(|o| o.summation_density.mean).collect();
    let summation_density = (!sums.is_empty() && sums.iter().all(|&d| d > 0.0))
        .then(|| est::block_average(&sums, BLOCKS));
    // A mean flow v_x(y): driven by the body force, or by Lees-Edwards images.
    let is_flow = matches!(cfg.body, BodyForce::ReversePoiseuille { .. }) || cfg.shear.is_some();
    let temperature = temperature::temperature(t, obs, skip, prof, is_flow);
    let kt = cfg.kt as f64;
    let temperature_ratio = kind_temperature
        .as_ref()
        .filter(|_| kt > 0.0)
        .map(|k| k.iter().map(|e| e.scaled(1.0 / kt)).collect());
    TraceResult {
        path: t.path.clone(),
        scene: spec.name.clone(),
        seed: cfg.seed,
        status: t.status.clone(),
        steps,
        observations: obs.len(),
        chain,
        flow,
        kind_temperature,
        temperature_ratio,
        summation_density,
        temperature,
        solvent: solvent::solvent(t, obs, dt_obs),
        shear_viscosity,
        shear_missing,
    }
}
