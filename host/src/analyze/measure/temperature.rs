//! The temperature of one trace, from `/observables`: per axis, their mean and
//! per kind, over the scene's set `kT`; in a flow (reverse Poiseuille or
//! Lees-Edwards shear) also the peculiar temperature, the mean flow of
//! `/profiles` removed (its slab means of `v_x`, `v_y`, `v_z`; `v_x` only in
//! traces written before `/profiles` held the other two).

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
            Ok((p, all)) => {
                let axes: Vec<Est> = (0..dim)
                    .map(|a| ratio(&p.iter().map(|x| x[a]).collect::<Vec<_>>()))
                    .collect();
                let note = if all { PECULIAR } else { PECULIAR_X };
                (Some(axes), Some(note.to_string()))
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
const PECULIAR: &str = "peculiar T_a = [(N - 1) T_a - m sum_slabs n_s (v_a,s - u_a)^2] / (N - S) per axis a, the S slab means of /profiles at the same steps removed with their S - 1 degrees of freedom; the flow's variation within a slab stays in";

/// [`PECULIAR`] for a trace whose `/profiles` hold `v_x` slab means only.
const PECULIAR_X: &str = "peculiar T_x = [(N - 1) T_x - m sum_slabs n_s (v_x,s - u_x)^2] / (N - S), the S slab means of /profiles at the same steps removed with their S - 1 degrees of freedom; the flow's variation within a slab stays in, and this trace's /profiles hold no slab means of v_y, v_z (written before they were added), so T_y, T_z are as measured";

/// The per-axis temperatures of the observations that have a profile at the
/// same step, the mean flow's share of each `T_a` removed: `[(N - 1) T_a - m
/// sum_s n_s (v_a,s - u_a)^2] / (N - S)` over the `S` occupied slabs `s` (`n_s`
/// particles, mean velocity `v_s`, `u` their mean): `T_a` has `N - 1` degrees of
/// freedom and the slab means take `S - 1` of them (dividing by `N - 1` instead
/// left their thermal share out, `(S - 1) / (N - 1)` low). Every axis whose slab
/// means `/profiles` holds (`v_x` always; `v_y`, `v_z` in traces since they were
/// added: the flag says whether all three were there). Needs one mass for every
/// kind (`/profiles` holds one mean velocity per slab); the error message says
/// what is missing.
fn peculiar(t: &TraceData, obs: &[&Obs], prof: &[&Prof]) -> Result<(Vec<[f64; 3]>, bool), String> {
    let cfg = &t.spec.config;
    let masses = &cfg.masses[..(cfg.kinds as usize).max(1)];
    if masses.iter().any(|&m| m != masses[0]) {
        return Err("no peculiar temperature: the kinds have unequal masses and /profiles holds one mean velocity per slab, not per kind".into());
    }
    let m = masses[0] as f64;
    let by_step: HashMap<u64, &Prof> = prof.iter().map(|p| (p.step, *p)).collect();
    let mut all = true;
    let out: Vec<[f64; 3]> = obs
        .iter()
        .filter_map(|o| {
            let p = by_step.get(&o.step)?;
            let n: f64 = p.count.iter().map(|&c| c as f64).sum();
            if n < 2.0 || p.count.len() != p.vx.len() {
                return None;
            }
            let slabs = p.count.iter().filter(|&&c| c > 0).count() as f64;
            if n <= slabs {
                return None;
            }
            let mut x = o.temperature;
            for (a, v) in [&p.vx, &p.vy, &p.vz].into_iter().enumerate() {
                if v.len() != p.count.len() {
                    all = false;
                    continue;
                }
                x[a] = without_slab_flow(x[a], m, &p.count, v);
            }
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
    Ok((out, all))
}

/// One axis's temperature `t_a` (`m sum (v_a - <v_a>)^2 / (N - 1)` over the `N`
/// particles, the centre-of-mass velocity removed) without the mean flow of the
/// slabs: `[(N - 1) t_a - m sum_s n_s (v_s - u)^2] / (N - S)` over the `S`
/// occupied slabs (`n_s = count[s]` particles of mean `v_s = means[s]`, `u` their
/// mean). `T_a` has `N - 1` degrees of freedom and the slab means take `S - 1`
/// more, their thermal share included.
fn without_slab_flow(t_a: f64, m: f64, count: &[u32], means: &[f64]) -> f64 {
    let n: f64 = count.iter().map(|&c| c as f64).sum();
    let slabs = count.iter().filter(|&&c| c > 0).count() as f64;
    let u = count
        .iter()
        .zip(means)
        .map(|(&c, v)| c as f64 * v)
        .sum::<f64>()
        / n;
    let flow: f64 = count
        .iter()
        .zip(means)
        .map(|(&c, v)| c as f64 * (v - u) * (v - u))
        .sum();
    ((n - 1.0) * t_a - m * flow) / (n - slabs)
}

#[cfg(test)]
mod tests {
    use super::without_slab_flow;

    /// A deterministic stream of standard normals (Box-Muller on a 64-bit LCG).
    fn normals(seed: u64) -> impl FnMut() -> f64 {
        let mut s = seed;
        let mut u = move || {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((s >> 11) as f64 + 0.5) / (1u64 << 53) as f64
        };
        move || (-2.0 * u().ln()).sqrt() * (2.0 * core::f64::consts::PI * u()).cos()
    }

    /// Particles in 10 slabs with thermal velocities at `kt` plus a mean flow
    /// along the axis that differs from slab to slab (any axis: the formula does
    /// not know which): over 400 samples of 200 particles the corrected
    /// temperature is `kt` within 3 of its standard errors (and 1.5%), while the
    /// uncorrected one holds the flow, and leaving the slab means' own thermal
    /// share out (dividing by `N - 1`, `(S - 1)/(N - 1)` = 4.5% low) is resolved
    /// as too low.
    #[test]
    fn the_slab_flow_leaves_the_temperature_of_any_axis() {
        let (m, kt, slabs, per) = (2.0, 0.7, 10usize, 20usize);
        let sd = (kt / m as f64).sqrt();
        let mut g = normals(7);
        let (mut sum, mut sum2, mut raw, mut naive) = (0.0, 0.0, 0.0, 0.0);
        let samples = 400;
        for _ in 0..samples {
            let mut v = Vec::new();
            for s in 0..slabs {
                let flow = 0.3 * (s as f64 - 4.5) + if s % 3 == 0 { 0.2 } else { 0.0 };
                v.extend((0..per).map(|_| flow + sd * g()));
            }
            let n = v.len() as f64;
            let mean = v.iter().sum::<f64>() / n;
            let t = m * v.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / (n - 1.0);
            let count = vec![per as u32; slabs];
            let means: Vec<f64> = v
                .chunks(per)
                .map(|c| c.iter().sum::<f64>() / per as f64)
                .collect();
            let x = without_slab_flow(t, m, &count, &means);
            sum += x;
            sum2 += x * x;
            raw += t;
            let flow: f64 = means
                .iter()
                .map(|s| per as f64 * (s - mean) * (s - mean))
                .sum();
            naive += ((n - 1.0) * t - m * flow) / (n - 1.0);
        }
        let k = samples as f64;
        let mean = sum / k;
        let err = ((sum2 / k - mean * mean) / k).sqrt();
        assert!(
            (mean - kt).abs() < 3.0 * err && (mean / kt - 1.0).abs() < 0.015,
            "{mean} ± {err}"
        );
        assert!(
            raw / k > 1.5 * kt,
            "the uncorrected {} holds the flow",
            raw / k
        );
        assert!(
            kt - naive / k > 5.0 * err,
            "dividing by N - 1: {} against {kt}",
            naive / k
        );
    }
}
