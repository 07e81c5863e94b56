//! The measurements of one trace, and of several traces grouped by chain length.

use super::data::TraceData;
use super::estimate::{self as est, BLOCKS, Est, Line, Rheo, RpfFit};
use crate::trace::StressColumns;
use sdpd::BodyForce;
use serde::Serialize;

/// How the series are cut.
#[derive(Clone, Copy, Debug)]
pub struct Settings {
    /// Fraction of the observations at the start discarded as equilibration.
    pub skip: f64,
}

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
    /// Relaxation time of `C_G` (exponential fit on `C in [0.1, 1]`).
    pub tau_g: Option<Est>,
    /// Centre-of-mass MSD `g(j dt_obs)`, `j = 1..`, when the trace has `com`.
    pub msd: Vec<f64>,
    /// Fit of `g / (2 dim t)` against `1/t`; `a` is `D_L`.
    pub d_fit: Option<Line>,
    /// Box-size corrected `D_inf = D_L + 2.837297 kT / (6 pi eta L)` (3D cubic box).
    pub d_inf: Option<Est>,
    /// Rouse modes, when the trace has them.
    pub rouse: Vec<RouseMode>,
    /// Wave numbers of `s_k`.
    pub k: Vec<f64>,
    /// Mean `S(k)` over time and chains.
    pub s_k: Vec<f64>,
    /// `nu` from the `S(k)` slope on `1/Rg < k < 1/b` (`b` = rms bond length).
    pub nu_sk: Option<Est>,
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
    /// Relaxation time.
    pub tau: Option<Est>,
}

/// Reverse-Poiseuille measurements of one trace.
#[derive(Clone, Debug, Serialize)]
pub struct FlowResult {
    /// Slab centres.
    pub y: Vec<f64>,
    /// Slab width.
    pub w: f64,
    /// Box height `L`.
    pub l: f64,
    /// Body acceleration `g`.
    pub g: f64,
    /// Mean mass density `rho`.
    pub rho: f64,
    /// Time-averaged `v_x` per slab (block errors).
    pub vx: Vec<Est>,
    /// Newtonian `v_max = rho g L^2 / (32 eta)` with the scene's `eta`.
    pub newtonian_vmax: f64,
    /// Power-law fit (docs/model.md section 8).
    pub fit: Option<RpfFit>,
    /// Time-averaged number density per kind per slab.
    pub density: Vec<Vec<Est>>,
    /// Bead-density peaks `(y, density / mean)`: local maxima above the mean by 5%
    /// and by two block errors.
    pub bead_peaks: Vec<(f64, f64)>,
    /// Time-averaged `tau_xy` per slab, when the trace has stresses.
    pub tau_xy: Vec<Est>,
    /// `N1` per slab.
    pub n1: Vec<Est>,
    /// `N2` per slab (3D; in 2D `sigma_zz = 0` and `N2` is just `sigma_yy`).
    pub n2: Vec<Est>,
    /// Diagonal stresses `sigma_aa` per slab relative to the mean isotropic stress
    /// over the box (`sigma_aa - <tr sigma>/3`: the pressure removed), `[xx, yy, zz]`.
    pub sigma_diag: [Vec<Est>; 3],
    /// The momentum balance, when the trace has stresses.
    pub balance: Option<Balance>,
    /// Viscosity and normal-stress coefficients against shear rate.
    pub rheology: Vec<Rheo>,
}

/// Measured `tau_xy` against the imposed `rho g (L/4 - y)`.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct Balance {
    /// `rho g L / 4`, the largest imposed stress.
    pub scale: f64,
    /// Root-mean-square of measured minus imposed over the slabs.
    pub rms_deviation: f64,
    /// `rms_deviation / scale`.
    pub relative: f64,
    /// Slope of `tau_xy` against `y` on the lower half (imposed: `-rho g`).
    pub slope_lower: Est,
    /// `-rho g`.
    pub slope_imposed: f64,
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
}

fn transpose<T: Copy>(rows: &[&Vec<T>], n: usize) -> Vec<Vec<T>> {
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
        Some(chains(t, obs, dt_obs, s.skip))
    } else {
        None
    };
    let flow = match cfg.body {
        BodyForce::ReversePoiseuille { g } if !prof.is_empty() => Some(flow(t, prof, g as f64)),
        _ => None,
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
    let kt = cfg.kt as f64;
    let temperature_ratio = kind_temperature.as_ref().filter(|_| kt > 0.0).map(|k| {
        k.iter()
            .map(|e| Est::new(e.value / kt, e.err / kt))
            .collect()
    });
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
    }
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
        rms: Est::new(rms, b2.err / (2.0 * rms)),
        max_frames,
        max_run,
        beyond_0_9_r0: beyond as f64 / samples as f64,
        histogram,
    })
}

fn chains(t: &TraceData, obs: &[&super::data::Obs], dt_obs: f64, skip: f64) -> ChainResult {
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
    let tau_g = est::relaxation_time(&c_g, dt_obs);

    let mut msd = Vec::new();
    let mut d_fit = None;
    let mut d_inf = None;
    let coms: Vec<&Vec<[f64; 3]>> = obs.iter().filter_map(|o| o.com.as_ref()).collect();
    if coms.len() == obs.len() && obs.len() > 2 {
        let bl = cfg.box_len.map(|x| x as f64);
        let trajs: Vec<Vec<[f64; 3]>> = transpose(&coms, nc)
            .iter()
            .map(|tr| est::unwrap(tr, bl))
            .collect();
        msd = est::msd(&trajs, dim, max_lag);
        // Fit D(t) on the second quarter of the lags: past the short-time regime,
        // before the statistics thin out.
        let lo = (max_lag / 8).max(1);
        let hi = (max_lag / 2).max(lo + 2).min(msd.len());
        if hi > lo {
            let tt: Vec<f64> = (lo..=hi).map(|j| j as f64 * dt_obs).collect();
            d_fit = est::diffusion(&tt, &msd[lo - 1..hi], dim);
        }
        if let Some(f) = d_fit
            && dim == 3
            && cfg.eta > 0.0
        {
            let l = bl[0];
            let corr = est::finite_box(0.0, cfg.kt as f64, cfg.eta as f64, l);
            d_inf = Some(Est::new(f.a.value + corr, f.a.err));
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
            let tau = est::relaxation_time(&c, dt_obs);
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
        nu_sk = est::nu_from_sk(&ks, &s_k, rg2.value.sqrt(), b).map(|x| x.0);
        k = ks;
    }
    let bonds = bonds(t, skip);
    let swelling = bonds.as_ref().and_then(|b| {
        let n = spec.lattice.beads as f64;
        let ideal = b.rms.value * b.rms.value * (n * n - 1.0) / (6.0 * n);
        (n > 1.0).then(|| {
            let rel = (rg2.err / rg2.value).hypot(2.0 * b.rms.err / b.rms.value);
            let v = rg2.value / ideal;
            Est::new(v, v * rel)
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
        d_inf,
        rouse,
        k,
        s_k,
        nu_sk,
        b,
        fene_k: cfg.fene.k as f64,
        fene_r0: cfg.fene.r0 as f64,
        bonds,
        swelling,
    }
}

fn columns(rows: &[Option<&Vec<f64>>]) -> Option<Vec<Est>> {
    let rows: Option<Vec<&Vec<f64>>> = rows.iter().copied().collect();
    let rows = rows?;
    let n = rows.first()?.len();
    Some(
        transpose(&rows, n)
            .iter()
            .map(|c| est::block_average(c, BLOCKS))
            .collect(),
    )
}

fn values(x: &[Est]) -> Vec<f64> {
    x.iter().map(|e| e.value).collect()
}

fn flow(t: &TraceData, prof: &[&super::data::Prof], g: f64) -> FlowResult {
    let cfg = &t.spec.config;
    let y = prof[0].y.clone();
    let ns = y.len();
    let l = cfg.box_len[1] as f64;
    let w = l / ns as f64;
    let vx = columns(&prof.iter().map(|p| Some(&p.vx)).collect::<Vec<_>>()).unwrap_or_default();
    let kinds = cfg.kinds as usize;
    let density: Vec<Vec<Est>> = (0..kinds)
        .map(|k| {
            columns(&prof.iter().map(|p| p.density.get(k)).collect::<Vec<_>>()).unwrap_or_default()
        })
        .collect();
    let rho: f64 = density
        .iter()
        .enumerate()
        .map(|(k, d)| cfg.masses[k] as f64 * est::mean(&values(d)))
        .sum();
    let rho_g = rho * g;
    let fit = est::rpf_fit(&y, &values(&vx), l, rho_g);
    let newtonian_vmax = if cfg.eta > 0.0 {
        rho_g * l * l / (32.0 * cfg.eta as f64)
    } else {
        f64::NAN
    };
    let bead = t.spec.lattice.bead_kind as usize;
    let bead_peaks = if t.spec.lattice.chains > 0 && bead < density.len() {
        let d = values(&density[bead]);
        let m = est::mean(&d);
        est::peaks(&d, 0.05)
            .into_iter()
            .filter(|&(i, v)| {
                let err = density[bead][i].err;
                err.is_nan() || err <= 0.0 || v - m > 2.0 * err
            })
            .map(|(i, v)| (y[i], v / m))
            .collect()
    } else {
        Vec::new()
    };
    let col = |f: fn(&StressColumns) -> &Vec<f64>| {
        columns(
            &prof
                .iter()
                .map(|p| p.stress.as_ref().map(f))
                .collect::<Vec<_>>(),
        )
        .unwrap_or_default()
    };
    let tau_xy = col(|s| &s.tau_xy);
    let n1 = col(|s| &s.n1);
    let n2 = col(|s| &s.n2);
    // Traces written before sigma_diag was added hold the other columns only.
    let diag: Option<Vec<&Vec<[f64; 3]>>> = prof
        .iter()
        .map(|p| {
            p.stress
                .as_ref()
                .map(|s| &s.sigma_diag)
                .filter(|d| !d.is_empty())
        })
        .collect();
    let mut sigma_diag: [Vec<Est>; 3] = Default::default();
    if let Some(d) = diag {
        let dims = cfg.dim as usize;
        // The isotropic part: the mean of tr(sigma)/dim over slabs and time.
        let mut iso = 0.0;
        let mut cnt = 0usize;
        for frame in &d {
            for s in frame.iter() {
                iso += s[..dims].iter().sum::<f64>() / dims as f64;
                cnt += 1;
            }
        }
        let iso = iso / cnt.max(1) as f64;
        for (a, out) in sigma_diag.iter_mut().enumerate().take(dims) {
            let rows: Vec<Vec<f64>> = d
                .iter()
                .map(|frame| frame.iter().map(|s| s[a] - iso).collect())
                .collect();
            let refs: Vec<Option<&Vec<f64>>> = rows.iter().map(Some).collect();
            *out = columns(&refs).unwrap_or_default();
        }
    }
    let mut balance = None;
    let mut rheology = Vec::new();
    if tau_xy.len() == ns && ns >= 4 {
        let tv = values(&tau_xy);
        let mut ss = 0.0;
        for (yy, tt) in y.iter().zip(&tv) {
            let d = tt - est::rpf_tau_xy(rho_g, l, *yy);
            ss += d * d;
        }
        let rms = (ss / ns as f64).sqrt();
        let scale = rho_g * l / 4.0;
        let lower: Vec<usize> = (0..ns).filter(|&i| y[i] < l / 2.0).collect();
        let ly: Vec<f64> = lower.iter().map(|&i| y[i]).collect();
        let lt: Vec<f64> = lower.iter().map(|&i| tv[i]).collect();
        if let Some(fit) = est::linear_fit(&ly, &lt) {
            balance = Some(Balance {
                scale,
                rms_deviation: rms,
                relative: rms / scale,
                slope_lower: fit.b,
                slope_imposed: -rho_g,
            });
        }
        // In 2D sigma_zz is zero: N2 and Psi2 mean nothing there.
        let n2v = if cfg.dim == 3 {
            values(&n2)
        } else {
            vec![f64::NAN; ns]
        };
        rheology = est::rheology(&y, &values(&vx), &tv, &values(&n1), &n2v, w, 0.3);
    }
    FlowResult {
        y,
        w,
        l,
        g,
        rho,
        vx,
        newtonian_vmax,
        fit,
        density,
        bead_peaks,
        tau_xy,
        n1,
        n2,
        sigma_diag,
        balance,
        rheology,
    }
}

/// The chain measurements of every trace of one chain length, combined.
#[derive(Clone, Debug, Serialize)]
pub struct Group {
    /// Beads per chain.
    pub beads: u32,
    /// Traces combined.
    pub traces: usize,
    /// `<Rg^2>`.
    pub rg2: Est,
    /// `<Re^2>`.
    pub re2: Est,
    /// `tau_G`.
    pub tau_g: Option<Est>,
    /// `D_L`.
    pub d: Option<Est>,
    /// `D_inf`.
    pub d_inf: Option<Est>,
    /// `nu` from `S(k)`.
    pub nu_sk: Option<Est>,
    /// `(p, <X_p^2>, tau_p)` per mode.
    pub rouse: Vec<(usize, Est, Option<Est>)>,
}

/// Combine estimates of one quantity from several runs: the mean, with the
/// larger of the standard error of the scatter (`sd / sqrt(n)`, `n >= 2`) and the
/// propagated run errors (`sqrt(sum err^2) / n`). `None` when no run has it.
pub fn combine(x: &[Option<Est>]) -> Option<Est> {
    let v: Vec<Est> = x.iter().flatten().copied().collect();
    let n = v.len();
    if n == 0 {
        return None;
    }
    let m = v.iter().map(|e| e.value).sum::<f64>() / n as f64;
    let prop = v.iter().map(|e| e.err * e.err).sum::<f64>().sqrt() / n as f64;
    if n == 1 {
        return Some(Est::new(m, prop));
    }
    let var = v.iter().map(|e| (e.value - m) * (e.value - m)).sum::<f64>() / (n - 1) as f64;
    let scatter = (var / n as f64).sqrt();
    let err = if prop.is_finite() && prop > scatter {
        prop
    } else {
        scatter
    };
    Some(Est::new(m, err))
}

/// Group traces by chain length (ascending).
pub fn groups(results: &[TraceResult]) -> Vec<Group> {
    let mut lengths: Vec<u32> = results
        .iter()
        .filter_map(|r| r.chain.as_ref().map(|c| c.beads))
        .collect();
    lengths.sort_unstable();
    lengths.dedup();
    lengths
        .into_iter()
        .map(|n| {
            let cs: Vec<&ChainResult> = results
                .iter()
                .filter_map(|r| r.chain.as_ref())
                .filter(|c| c.beads == n)
                .collect();
            let pick = |f: &dyn Fn(&ChainResult) -> Option<Est>| {
                combine(&cs.iter().map(|c| f(c)).collect::<Vec<_>>())
            };
            let np = cs.iter().map(|c| c.rouse.len()).min().unwrap_or(0);
            let rouse = (0..np)
                .map(|p| {
                    let x2 = pick(&|c| Some(c.rouse[p].x2)).unwrap_or(Est::new(f64::NAN, f64::NAN));
                    (p + 1, x2, pick(&|c| c.rouse[p].tau))
                })
                .collect();
            Group {
                beads: n,
                traces: cs.len(),
                rg2: pick(&|c| Some(c.rg2)).unwrap_or(Est::new(f64::NAN, f64::NAN)),
                re2: pick(&|c| Some(c.re2)).unwrap_or(Est::new(f64::NAN, f64::NAN)),
                tau_g: pick(&|c| c.tau_g),
                d: pick(&|c| c.d_fit.map(|f| f.a)),
                d_inf: pick(&|c| c.d_inf),
                nu_sk: pick(&|c| c.nu_sk),
                rouse,
            }
        })
        .collect()
}

/// Exponents across chain lengths (log-log straight-line fits, slope errors from
/// the residuals: NaN with two lengths; `None` with fewer than two).
#[derive(Clone, Debug, Default, Serialize)]
pub struct Scaling {
    /// `nu` from `Rg^2 ~ N^(2 nu)`.
    pub nu_rg: Option<Est>,
    /// `nu` from `Re^2 ~ N^(2 nu)`.
    pub nu_re: Option<Est>,
    /// Exponent of `D_inf` (or `D_L` in 2D) against `N` (Zimm: `-nu`).
    pub d_exponent: Option<Est>,
    /// Exponent of `tau_G` against `N` (Zimm: `3 nu`, Rouse: `1 + 2 nu`).
    pub tau_g_exponent: Option<Est>,
    /// Exponent of `tau_p` against `N/p`, every mode of every length pooled.
    pub tau_p_exponent: Option<Est>,
    /// Exponent of `tau_p` against `(p <X_p^2>)^(1/2)`, pooled (paper figure 6;
    /// Zimm: 3, Rouse: 2 + 1/nu).
    pub tau_p_size_exponent: Option<Est>,
}

fn slope(x: &[f64], y: &[f64]) -> Option<Est> {
    est::power_law(x, y).map(|l| l.b)
}

/// The exponents of [`Scaling`] from the groups.
pub fn scaling(g: &[Group]) -> Scaling {
    let n: Vec<f64> = g.iter().map(|g| g.beads as f64).collect();
    let pairs = |f: &dyn Fn(&Group) -> Option<Est>| -> (Vec<f64>, Vec<f64>) {
        g.iter()
            .filter_map(|gr| f(gr).map(|e| (gr.beads as f64, e.value)))
            .unzip()
    };
    let (dn, dv) = pairs(&|gr| gr.d_inf.or(gr.d));
    let (tn, tv) = pairs(&|gr| gr.tau_g);
    let mut np = Vec::new();
    let mut size = Vec::new();
    let mut tp = Vec::new();
    for gr in g {
        for (p, x2, tau) in &gr.rouse {
            if let Some(t) = tau {
                np.push(gr.beads as f64 / *p as f64);
                size.push((*p as f64 * x2.value).sqrt());
                tp.push(t.value);
            }
        }
    }
    let distinct = |x: &[f64]| {
        let mut v = x.to_vec();
        v.sort_by(f64::total_cmp);
        v.dedup();
        v.len() >= 2
    };
    Scaling {
        nu_rg: if distinct(&n) {
            est::nu_from_size(&n, &g.iter().map(|g| g.rg2.value).collect::<Vec<_>>())
        } else {
            None
        },
        nu_re: if distinct(&n) {
            est::nu_from_size(&n, &g.iter().map(|g| g.re2.value).collect::<Vec<_>>())
        } else {
            None
        },
        d_exponent: if distinct(&dn) { slope(&dn, &dv) } else { None },
        tau_g_exponent: if distinct(&tn) { slope(&tn, &tv) } else { None },
        tau_p_exponent: if distinct(&np) { slope(&np, &tp) } else { None },
        tau_p_size_exponent: if distinct(&size) {
            slope(&size, &tp)
        } else {
            None
        },
    }
}
