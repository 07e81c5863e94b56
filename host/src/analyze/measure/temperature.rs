//! The temperature of one trace, from `/observables`: per axis, their mean and
//! per kind, over the scene's set `kT`; in a flow (reverse Poiseuille or
//! Lees-Edwards shear) also the peculiar temperature, the mean flow of
//! `/profiles` removed (its `v_x` slab means: the only component `/profiles`
//! holds).

use super::super::data::{Obs, Prof, TraceData};
use super::super::estimate::{self as est, BLOCKS, Est};
use super::transpose;
use serde::Serialize;
use std::collections::HashMap;

/// Kinetic temperatures over the set `kT` (block averages over the observations
/// after the skip).
#[derive(Clone, Debug, Serialize)]
pub struct TemperatureResult {
    /// The scene's set `kT`.
    pub kt_set: f64,
    /// Observations used.
    pub observations: usize,
    /// Observations skipped at the start (equilibration).
    pub skipped: usize,
    /// `T_a / kT_set` per axis `a < dim` (`temperature` of `/observables`).
    pub axes: Vec<Est>,
    /// `mean_temperature / kT_set`.
    pub mean: Est,
    /// `kind_temperature / kT_set` per kind.
    pub kinds: Vec<Est>,
    /// Whether the temperatures above include a mean flow (a reverse-Poiseuille
    /// or Lees-Edwards scene):
    /// `/observables` removes the centre-of-mass velocity only.
    pub includes_mean_flow: bool,
    /// The peculiar `T_a / kT_set` per axis, the mean flow removed slab by slab
    /// (flows whose kinds share one mass).
    pub peculiar_axes: Option<Vec<Est>>,
    /// Their mean over the axes.
    pub peculiar_mean: Option<Est>,
    /// How the peculiar temperature was found, or why there is none.
    pub note: Option<String>,
}

/// The temperatures of the observations `obs` (`skipped` before them) over the
/// set `kT`; `prof` are the profiles after the skip (empty without a flow).
/// `None` when the set `kT` is not positive or no observation has temperatures.
pub fn temperature(
    t: &TraceData,
    obs: &[&Obs],
    skipped: usize,
    prof: &[&Prof],
    flow: bool,
) -> Option<TemperatureResult> {
    let cfg = &t.spec.config;
    let kt = cfg.kt as f64;
    let dim = cfg.dim as usize;
    if kt <= 0.0 || obs.is_empty() {
        return None;
    }
    let ratio = |x: &[f64]| est::block_average(x, BLOCKS).scaled(1.0 / kt);
    let axes: Vec<Est> = (0..dim)
        .map(|a| ratio(&obs.iter().map(|o| o.temperature[a]).collect::<Vec<_>>()))
        .collect();
    let mean = ratio(&obs.iter().map(|o| o.mean_temperature).collect::<Vec<_>>());
    let rows: Vec<&Vec<f64>> = obs.iter().map(|o| &o.kind_temperature).collect();
    let nk = rows.iter().map(|r| r.len()).min().unwrap_or(0);
    let kinds = transpose(&rows, nk).iter().map(|x| ratio(x)).collect();
    let (peculiar_axes, note) = if flow {
        match peculiar(t, obs, prof) {
            Ok(p) => {
                let axes: Vec<Est> = (0..dim)
                    .map(|a| ratio(&p.iter().map(|x| x[a]).collect::<Vec<_>>()))
                    .collect();
                (Some(axes), Some(PECULIAR.to_string()))
            }
            Err(why) => (None, Some(why)),
        }
    } else {
        (None, None)
    };
    let peculiar_mean = peculiar_axes.as_ref().map(|a: &Vec<Est>| {
        let n = a.len() as f64;
        let v = a.iter().map(|e| e.value).sum::<f64>() / n;
        let err = a.iter().map(|e| e.err * e.err).sum::<f64>().sqrt() / n;
        Est::new(v, err, est::Method::Propagated)
    });
    Some(TemperatureResult {
        kt_set: kt,
        observations: obs.len(),
        skipped,
        axes,
        mean,
        kinds,
        includes_mean_flow: flow,
        peculiar_axes,
        peculiar_mean,
        note,
    })
}

/// How [`peculiar`] removes the mean flow.
const PECULIAR: &str = "peculiar T_x = [(N - 1) T_x - m sum_slabs n_s (v_x,s - u_x)^2] / (N - S), the S slab means of /profiles at the same steps removed with their S - 1 degrees of freedom; the flow's variation within a slab stays in, and /profiles holds no slab means of v_y, v_z, so T_y, T_z are as measured";

/// The per-axis temperatures of the observations that have a profile at the
/// same step, the mean flow's share of `T_x` removed: `[(N - 1) T_x - m sum_s
/// n_s (v_s - u)^2] / (N - S)` over the `S` occupied slabs `s` (`n_s`
/// particles, mean `v_x` `v_s`, `u` their mean): `T_x` has `N - 1` degrees of
/// freedom and the slab means take `S - 1` of them (dividing by `N - 1`
/// instead left their thermal share out, `(S - 1) / (N - 1)` low). Needs one mass for every kind (`/profiles` holds one `v_x` per slab);
/// the error message says what is missing.
fn peculiar(t: &TraceData, obs: &[&Obs], prof: &[&Prof]) -> Result<Vec<[f64; 3]>, String> {
    let cfg = &t.spec.config;
    let masses = &cfg.masses[..(cfg.kinds as usize).max(1)];
    if masses.iter().any(|&m| m != masses[0]) {
        return Err("no peculiar temperature: the kinds have unequal masses and /profiles holds one mean v_x per slab, not per kind".into());
    }
    let m = masses[0] as f64;
    let by_step: HashMap<u64, &Prof> = prof.iter().map(|p| (p.step, *p)).collect();
    let out: Vec<[f64; 3]> = obs
        .iter()
        .filter_map(|o| {
            let p = by_step.get(&o.step)?;
            let n: f64 = p.count.iter().map(|&c| c as f64).sum();
            if n < 2.0 || p.count.len() != p.vx.len() {
                return None;
            }
            let u = p
                .count
                .iter()
                .zip(&p.vx)
                .map(|(&c, v)| c as f64 * v)
                .sum::<f64>()
                / n;
            let flow: f64 = p
                .count
                .iter()
                .zip(&p.vx)
                .map(|(&c, v)| c as f64 * (v - u) * (v - u))
                .sum();
            let mut x = o.temperature;
            // T_x has N - 1 degrees of freedom (the centre of mass removed);
            // the slab means take S - 1 more, their thermal share included.
            let slabs = p.count.iter().filter(|&&c| c > 0).count() as f64;
            if n <= slabs {
                return None;
            }
            x[0] = ((n - 1.0) * x[0] - m * flow) / (n - slabs);
            Some(x)
        })
        .collect();
    if out.len() * 2 < obs.len() || out.is_empty() {
        return Err(format!(
            "no peculiar temperature: only {} of {} observations have a /profiles message with slab counts at the same step",
            out.len(),
            obs.len()
        ));
    }
    Ok(out)
}
