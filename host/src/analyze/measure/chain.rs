//! The chain measurements of one trace: sizes, relaxation, diffusion of the
//! centres of mass, Rouse modes, the structure factor and the bond lengths.

use super::super::data::{Obs, TraceData};
use super::super::estimate::{self as est, BLOCKS, Est, Line, Method};
use super::transpose;
use serde::Serialize;

/// Chain measurements of one trace.
#[derive(Clone, Debug, Serialize)]
pub struct ChainResult {
    /// Beads per chain.
    pub beads: u32,
    /// Chains.
    pub chains: u32,
    /// `<Rg^2>` (block average over time of the chain mean).
    pub rg2: Est,
    /// `<Re^2>`.
    pub re2: Est,
    /// Time between the observations used.
    pub dt_obs: f64,
    /// `C_G(j dt_obs)` of `dRg = Rg - <Rg>`, pooled over chains.
    pub c_g: Vec<f64>,
    /// Relaxation time of `C_G` (exponential fit on `C in [0.1, 1]`), its error
    /// the scatter over chain groups or time blocks ([`est::split_error`]).
    pub tau_g: Option<Est>,
    /// Centre-of-mass MSD `g(j dt_obs)`, `j = 1..`, when the trace has `com`.
    pub msd: Vec<f64>,
    /// Fit of `g / (2 dim t)` against `1/t`; `a` is `D_L` with the fit's
    /// residual error (lags are correlated: not a statistical error).
    pub d_fit: Option<Line>,
    /// `D_L` (the intercept of `d_fit`), its error the scatter between
    /// independent groups of chains ([`est::diffusion_of`]); none with one chain.
    pub d_l: Option<Est>,
    /// Box-size corrected `D_inf = D_L + 2.837297 kT / (6 pi eta L)` (3D cubic box).
    pub d_inf: Option<Est>,
    /// Rouse modes, when the trace has them.
    pub rouse: Vec<RouseMode>,
    /// Wave numbers of `s_k`.
    pub k: Vec<f64>,
    /// Mean `S(k)` over time and chains.
    pub s_k: Vec<f64>,
    /// `nu` from the `S(k)` slope on `1/Rg < k < 1/b` (`b` = rms bond length),
    /// its error the scatter over chain groups or time blocks.
    pub nu_sk: Option<Est>,
    /// The same window fit of the ideal chain with this `N` and `<Rg^2>` at the
    /// same wave numbers ([`est::nu_sk_ideal`]): what `nu_sk` would be without
    /// any swelling (a reference, without an error).
    pub nu_sk_ideal: Option<Est>,
    /// Bond length `b` of the `S(k)` window `k < 1/b`: `sqrt(<Re^2> / (N - 1))`,
    /// the rms bond length of an ideal chain of this size (an overestimate for a
    /// swollen chain, so the window errs on the narrow side).
    pub b: f64,
    /// FENE spring constant `k` of the scene.
    pub fene_k: f64,
    /// FENE maximum extension `R0` of the scene.
    pub fene_r0: f64,
    /// Bond lengths from the `/chains` frames, when the trace has frames.
    pub bonds: Option<BondResult>,
    /// Swelling over the ideal chain with the measured bonds,
    /// `<Rg^2> / (<b^2> (N^2 - 1) / (6 N))` (1 for an ideal chain; `<b^2>` from
    /// the frames).
    pub swelling: Option<Est>,
}

/// Bin width of [`BondResult::histogram`], in units of `R0`.
pub const BOND_BIN: f64 = 0.025;

/// The bond-length distribution of one trace.
#[derive(Clone, Debug, Serialize)]
pub struct BondResult {
    /// FENE maximum extension `R0`.
    pub r0: f64,
    /// Frames used (after the skip).
    pub frames: usize,
    /// Bond lengths used (frames x bonds).
    pub samples: usize,
    /// Mean bond length (block average over frames of the frame mean).
    pub mean: Est,
    /// Root mean square bond length `<b^2>^(1/2)` (block average of `b^2`, error
    /// propagated).
    pub rms: Est,
    /// Largest bond length in the frames used.
    pub max_frames: f64,
    /// Largest bond length of the whole run, every observation included (the
    /// largest `max_bond_stretch` times `R0`).
    pub max_run: f64,
    /// Fraction of the frames' bond lengths above `0.9 R0`.
    pub beyond_0_9_r0: f64,
    /// Histogram of `r / R0` in bins of [`BOND_BIN`] from 0 to 1: the fraction
    /// of the samples in each bin.
    pub histogram: Vec<f64>,
}

/// One Rouse mode.
#[derive(Clone, Debug, Serialize)]
pub struct RouseMode {
    /// Mode index.
    pub p: usize,
    /// `<X_p^2>` (block average).
    pub x2: Est,
    /// `<X_p(t).X_p(0)>/<X_p^2>` at `j dt_obs`.
    pub c: Vec<f64>,
    /// Relaxation time, its error the scatter over chain groups or time blocks.
    pub tau: Option<Est>,
}

/// The bond-length distribution of the frames on beat after the skip, and the
/// largest bond of every observation.
fn bonds(t: &TraceData, skip: f64) -> Option<BondResult> {
    let every = t.spec.output.frames_every;
    if every == 0 {
        return None;
    }
    let frames: Vec<&Vec<f64>> = t
        .bond_frames
        .iter()
        .filter(|f| f.0 % every == 0 && !f.1.is_empty())
        .map(|f| &f.1)
        .collect();
    let cut = ((frames.len() as f64) * skip).floor() as usize;
    let frames = &frames[cut.min(frames.len())..];
    if frames.is_empty() {
        return None;
    }
    let r0 = t.spec.config.fene.r0 as f64;
    let means: Vec<f64> = frames.iter().map(|f| est::mean(f)).collect();
    let squares: Vec<f64> = frames
        .iter()
        .map(|f| f.iter().map(|b| b * b).sum::<f64>() / f.len() as f64)
        .collect();
    let b2 = est::block_average(&squares, BLOCKS);
    let rms = b2.value.sqrt();
    let nbins = (1.0 / BOND_BIN).round() as usize;
    let mut histogram = vec![0.0; nbins];
    let (mut samples, mut beyond, mut max_frames) = (0usize, 0usize, 0.0f64);
    for f in frames {
        for &b in f.iter() {
            let bin = ((b / r0 / BOND_BIN) as usize).min(nbins - 1);
            histogram[bin] += 1.0;
            samples += 1;
            beyond += usize::from(b > 0.9 * r0);
            if b > max_frames {
                max_frames = b;
            }
        }
    }
    for h in &mut histogram {
        *h /= samples as f64;
    }
    let max_run = t
        .obs
        .iter()
        .map(|o| o.max_bond_stretch)
        .fold(0.0, |a, x| if x > a { x } else { a })
        * r0;
    Some(BondResult {
        r0,
        frames: frames.len(),
        samples,
        mean: est::block_average(&means, BLOCKS),
        rms: Est::new(rms, b2.err / (2.0 * rms), b2.method),
        max_frames,
        max_run,
        beyond_0_9_r0: beyond as f64 / samples as f64,
        histogram,
    })
}

/// The chain measurements of the observations `obs` (the skip already
/// dropped), `dt_obs` apart; `skip` is the fraction of the frames to drop for the
/// bond lengths.
pub(super) fn chains(t: &TraceData, obs: &[&Obs], dt_obs: f64, skip: f64) -> ChainResult {
    let spec = &t.spec;
    let cfg = &spec.config;
    let nc = spec.lattice.chains as usize;
    let dim = cfg.dim as usize;
    let max_lag = obs.len() / 2;
    let rg2_t: Vec<f64> = obs.iter().map(|o| est::mean(&o.rg2)).collect();
    let re2_t: Vec<f64> = obs.iter().map(|o| est::mean(&o.re2)).collect();
    let rg2 = est::block_average(&rg2_t, BLOCKS);
    let re2 = est::block_average(&re2_t, BLOCKS);
    let rows: Vec<&Vec<f64>> = obs.iter().map(|o| &o.rg2).collect();
    let rg_series: Vec<Vec<f64>> = transpose(&rows, nc)
        .into_iter()
        .map(|s| s.into_iter().map(f64::sqrt).collect())
        .collect();
    let c_g = est::autocorr(&rg_series, max_lag);
    // The error: the scatter of tau_G over chain groups or time blocks.
    let tau_g = est::relaxation_time(&c_g, dt_obs).map(|t| {
        est::split_error(t.value, nc, obs.len(), |chains, r| {
            let part: Option<Vec<Vec<f64>>> = chains
                .iter()
                .map(|&c| rg_series.get(c)?.get(r.clone()).map(<[f64]>::to_vec))
                .collect();
            est::relaxation_time(&est::autocorr(&part?, r.len() / 2), dt_obs).map(|t| t.value)
        })
    });

    let mut msd = Vec::new();
    let mut d_fit = None;
    let mut d_l = None;
    let mut d_inf = None;
    let coms: Vec<&Vec<[f64; 3]>> = obs.iter().filter_map(|o| o.com.as_ref()).collect();
    if coms.len() == obs.len() && obs.len() > 2 {
        let bl = cfg.box_len.map(|x| x as f64);
        let trajs: Vec<Vec<[f64; 3]>> = transpose(&coms, nc)
            .iter()
            .map(|tr| est::unwrap(tr, bl))
            .collect();
        match est::diffusion_of(&trajs, dim, dt_obs, max_lag) {
            Some(d) => {
                msd = d.msd;
                d_fit = Some(d.fit);
                d_l = Some(d.d);
            }
            None => msd = est::msd(&trajs, dim, max_lag),
        }
        if let Some(d) = d_l
            && dim == 3
            && cfg.eta > 0.0
        {
            let l = bl[0];
            let corr = est::finite_box(0.0, cfg.kt as f64, cfg.eta as f64, l);
            d_inf = Some(Est::new(d.value + corr, d.err, d.method));
        }
    }

    let mut rouse = Vec::new();
    let modes: Vec<&Vec<Vec<[f64; 3]>>> = obs.iter().filter_map(|o| o.rouse.as_ref()).collect();
    if modes.len() == obs.len() {
        let np = modes.first().and_then(|m| m.first()).map_or(0, |m| m.len());
        for p in 0..np {
            // series[chain][time]
            let series: Vec<Vec<[f64; 3]>> = (0..nc)
                .map(|c| {
                    modes
                        .iter()
                        .filter_map(|m| m.get(c).and_then(|x| x.get(p)).copied())
                        .collect()
                })
                .collect();
            let x2_t: Vec<f64> = (0..modes.len())
                .map(|i| {
                    let s: f64 = series
                        .iter()
                        .filter_map(|s| s.get(i))
                        .map(|x| x[0] * x[0] + x[1] * x[1] + x[2] * x[2])
                        .sum();
                    s / nc as f64
                })
                .collect();
            let c = est::autocorr_vec(&series, max_lag);
            let tau = est::relaxation_time(&c, dt_obs).map(|t| {
                est::split_error(t.value, nc, modes.len(), |chains, r| {
                    let part: Option<Vec<Vec<[f64; 3]>>> = chains
                        .iter()
                        .map(|&c| series.get(c)?.get(r.clone()).map(<[[f64; 3]]>::to_vec))
                        .collect();
                    est::relaxation_time(&est::autocorr_vec(&part?, r.len() / 2), dt_obs)
                        .map(|t| t.value)
                })
            });
            rouse.push(RouseMode {
                p: p + 1,
                x2: est::block_average(&x2_t, BLOCKS),
                c,
                tau,
            });
        }
    }

    let mut k = Vec::new();
    let mut s_k = Vec::new();
    let mut nu_sk = None;
    let mut nu_sk_ideal = None;
    // Bond length of the S(k) window: the rms bond length of an ideal chain with
    // this <Re^2>; for a swollen chain it is an overestimate (a narrower window).
    let nb = spec.lattice.beads.saturating_sub(1).max(1) as f64;
    let b = (re2.value / nb).sqrt();
    let sks: Vec<&Vec<Vec<f64>>> = obs.iter().filter_map(|o| o.sk.as_ref()).collect();
    if sks.len() == obs.len()
        && let Some(ks) = obs.first().and_then(|o| o.k.clone())
    {
        let mut sum = vec![0.0; ks.len()];
        let mut cnt = 0usize;
        for frame in &sks {
            for chain in frame.iter() {
                for (a, v) in sum.iter_mut().zip(chain) {
                    *a += v;
                }
                cnt += 1;
            }
        }
        s_k = sum.iter().map(|v| v / cnt.max(1) as f64).collect();
        let rg = rg2.value.sqrt();
        // The mean S(k) of some chains over some frames.
        let part = |chains: &[usize], r: std::ops::Range<usize>| -> Vec<f64> {
            let mut sum = vec![0.0; ks.len()];
            let mut cnt = 0usize;
            for frame in &sks[r] {
                for chain in chains.iter().filter_map(|&c| frame.get(c)) {
                    for (a, v) in sum.iter_mut().zip(chain) {
                        *a += v;
                    }
                    cnt += 1;
                }
            }
            sum.iter().map(|v| v / cnt.max(1) as f64).collect()
        };
        nu_sk = est::nu_from_sk(&ks, &s_k, rg, b).map(|(nu, _)| {
            est::split_error(nu.value, nc, sks.len(), |chains, r| {
                est::nu_from_sk(&ks, &part(chains, r), rg, b).map(|x| x.0.value)
            })
        });
        if nu_sk.is_some() {
            nu_sk_ideal = est::nu_sk_ideal(&ks, spec.lattice.beads, rg, b).map(Est::bare);
        }
        k = ks;
    }
    let bonds = bonds(t, skip);
    let swelling = bonds.as_ref().and_then(|b| {
        let n = spec.lattice.beads as usize;
        let ideal = sdpd::analytic::ideal_chain_rg2(n, b.rms.value * b.rms.value);
        (n > 1).then(|| {
            let rel = (rg2.err / rg2.value).hypot(2.0 * b.rms.err / b.rms.value);
            let v = rg2.value / ideal;
            Est::new(v, v * rel, Method::Propagated)
        })
    });
    ChainResult {
        beads: spec.lattice.beads,
        chains: spec.lattice.chains,
        rg2,
        re2,
        dt_obs,
        c_g,
        tau_g,
        msd,
        d_fit,
        d_l,
        d_inf,
        rouse,
        k,
        s_k,
        nu_sk,
        nu_sk_ideal,
        b,
        fene_k: cfg.fene.k as f64,
        fene_r0: cfg.fene.r0 as f64,
        bonds,
        swelling,
    }
}
