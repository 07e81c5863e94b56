//! Time series of positions and of scalars: unwrapping, mean-square
//! displacement, the diffusion coefficient, autocorrelations and their
//! relaxation times.

use super::fit::{Line, linear_fit};
use super::{Est, Method, mean};
use serde::Serialize;

/// Undo periodic jumps of a trajectory: each step is taken as the minimum image
/// of the difference of consecutive samples (valid while the point moves less than
/// half a box length between samples). Axes with a zero or non-finite box length
/// are left alone.
pub fn unwrap(x: &[[f64; 3]], box_len: [f64; 3]) -> Vec<[f64; 3]> {
    let mut out = Vec::with_capacity(x.len());
    let Some(first) = x.first() else {
        return out;
    };
    let mut cur = *first;
    out.push(cur);
    for w in x.windows(2) {
        for a in 0..3 {
            let mut d = w[1][a] - w[0][a];
            let l = box_len[a];
            if l > 0.0 && l.is_finite() {
                d -= l * (d / l).round();
            }
            cur[a] += d;
        }
        out.push(cur);
    }
    out
}

/// Mean-square displacement with every time origin:
/// `g(j) = <|r(i + j) - r(i)|^2>_i` for lags `j = 1..=max_lag` (index `j - 1`),
/// over the first `dim` axes; several trajectories are averaged with equal weight
/// per origin.
pub fn msd(trajs: &[Vec<[f64; 3]>], dim: usize, max_lag: usize) -> Vec<f64> {
    let mut sum = vec![0.0; max_lag];
    let mut cnt = vec![0usize; max_lag];
    for r in trajs {
        for j in 1..=max_lag.min(r.len().saturating_sub(1)) {
            for i in 0..r.len() - j {
                let mut s = 0.0;
                for a in 0..dim {
                    let d = r[i + j][a] - r[i][a];
                    s += d * d;
                }
                sum[j - 1] += s;
                cnt[j - 1] += 1;
            }
        }
    }
    sum.iter()
        .zip(&cnt)
        .map(|(s, &c)| if c > 0 { s / c as f64 } else { f64::NAN })
        .collect()
}

/// Diffusion coefficient from the MSD `g` at times `t`: `D(t) = g / (2 dim t)`
/// fitted linearly against `1/t` and extrapolated to `1/t -> 0` (the intercept).
/// Points with `t <= 0` or non-finite `g` are skipped.
pub fn diffusion(t: &[f64], g: &[f64], dim: usize) -> Option<Line> {
    let (x, y): (Vec<f64>, Vec<f64>) = t
        .iter()
        .zip(g)
        .filter(|(t, g)| **t > 0.0 && g.is_finite())
        .map(|(t, g)| (1.0 / t, g / (2.0 * dim as f64 * t)))
        .unzip();
    // The lags of one MSD are correlated: the fit's errors are no statistical
    // errors of D ([`diffusion_of`] gives one).
    linear_fit(&x, &y).map(|l| Line {
        a: Est::new(l.a.value, l.a.err, Method::CorrelatedFit(l.n)),
        b: Est::new(l.b.value, l.b.err, Method::CorrelatedFit(l.n)),
        n: l.n,
    })
}

/// Normalised autocorrelation of the fluctuation: `C(j) = <dx(i + j) dx(i)> / <dx^2>`
/// with `dx = x - <x>`, for `j = 0..=max_lag`, every time origin; several series
/// (e.g. one per chain, each with its own mean) are pooled.
pub fn autocorr(series: &[Vec<f64>], max_lag: usize) -> Vec<f64> {
    let centred: Vec<Vec<[f64; 3]>> = series
        .iter()
        .map(|s| {
            let m = mean(s);
            s.iter().map(|v| [v - m, 0.0, 0.0]).collect()
        })
        .collect();
    autocorr_vec(&centred, max_lag)
}

/// Normalised vector autocorrelation `C(j) = <X(i + j) . X(i)> / <X . X>` (no mean
/// removed: Rouse modes have zero mean), `j = 0..=max_lag`, pooled over series.
pub fn autocorr_vec(series: &[Vec<[f64; 3]>], max_lag: usize) -> Vec<f64> {
    let mut sum = vec![0.0; max_lag + 1];
    let mut cnt = vec![0usize; max_lag + 1];
    for s in series {
        for j in 0..=max_lag.min(s.len().saturating_sub(1)) {
            for i in 0..s.len() - j {
                sum[j] += s[i + j][0] * s[i][0] + s[i + j][1] * s[i][1] + s[i + j][2] * s[i][2];
                cnt[j] += 1;
            }
        }
    }
    let c0 = if cnt[0] > 0 {
        sum[0] / cnt[0] as f64
    } else {
        f64::NAN
    };
    sum.iter()
        .zip(&cnt)
        .map(|(s, &c)| {
            if c > 0 && c0 > 0.0 {
                s / c as f64 / c0
            } else {
                f64::NAN
            }
        })
        .collect()
}

/// Relaxation time of an autocorrelation `c` sampled every `dt`: a straight-line
/// fit of `ln C = a - t / tau` over the leading points with `C >= 0.1` (up to the
/// first below 0.1). `tau = -1/slope`, error `err_slope / slope^2`. `None` when
/// `C` never falls below 0.1 within the lags (the run is too short for this
/// time), when fewer than two points are in the window (the sampling is too
/// coarse), or when the slope is not negative. The error returned is the fit's
/// residual ([`Method::CorrelatedFit`]); the analysis of a trace reports the
/// scatter over chain groups or time blocks instead ([`super::split_error`]).
pub fn relaxation_time(c: &[f64], dt: f64) -> Option<Est> {
    let mut t = Vec::new();
    let mut y = Vec::new();
    let mut crossed = false;
    for (j, &v) in c.iter().enumerate() {
        if !(0.1..=1.0 + 1e-12).contains(&v) {
            if v > 1.0 {
                continue;
            }
            crossed = true;
            break;
        }
        t.push(j as f64 * dt);
        y.push(v.ln());
    }
    if !crossed {
        return None;
    }
    let l = linear_fit(&t, &y)?;
    let b = l.b.value;
    if b >= 0.0 {
        return None;
    }
    // The lags of one autocorrelation are correlated: the fit's error is no
    // statistical error of tau.
    let err = l.b.err / (b * b);
    Some(Est::new(-1.0 / b, err, Method::CorrelatedFit(l.n)))
}

/// Most groups [`diffusion_of`] splits the tracers into for the error of `D`.
pub const GROUPS: usize = 8;

/// A diffusion coefficient from tracer trajectories: the MSD of them all, the
/// fit of [`diffusion`] on it (its intercept `fit.a` has the fit's residual
/// error, which ignores the correlation between lags) and `d`, the same
/// intercept with the statistical error of [`diffusion_of`].
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Diffusion {
    /// `g(j dt)`, `j = 1..`, over every tracer and time origin.
    pub msd: Vec<f64>,
    /// Fit of `g / (2 dim t)` against `1/t`.
    pub fit: Line,
    /// `D`: `fit.a.value` with the scatter between tracer groups as its error.
    pub d: Est,
}

/// The lags `lo..=hi` of the diffusion fit on an MSD of `len` lags out of a
/// longest `max_lag`: the second quarter of the lags (from 1/8 to 1/2 of
/// `max_lag`), past the short-time regime, before the statistics thin out.
/// `None` with too few lags.
pub fn fit_lags(max_lag: usize, len: usize) -> Option<(usize, usize)> {
    let lo = (max_lag / 8).max(1);
    let hi = (max_lag / 2).max(lo + 2).min(len);
    (hi > lo).then_some((lo, hi))
}

/// The fit of [`diffusion`] on the lags of [`fit_lags`] of the MSD `g`
/// (`g[j - 1]` at lag `j`, `dt` apart).
pub fn fit_msd(g: &[f64], max_lag: usize, dt: f64, dim: usize) -> Option<Line> {
    let (lo, hi) = fit_lags(max_lag, g.len())?;
    let t: Vec<f64> = (lo..=hi).map(|j| j as f64 * dt).collect();
    diffusion(&t, &g[lo - 1..hi], dim)
}

/// `D` of the unwrapped trajectories `trajs` (sampled every `dt`, lags up to
/// `max_lag`), its error the scatter between independent groups of tracers:
/// tracer `i` goes to group `i % G`, `G = min(GROUPS, tracers)`, each group's
/// `D` is fitted as the whole's, and `err = sd(group D) / sqrt(G)` (the whole's
/// `D` is the mean of the groups' when they are of equal size, since the fit is
/// linear in the MSD). With one tracer there is no error (NaN): combine seeds.
pub fn diffusion_of(
    trajs: &[Vec<[f64; 3]>],
    dim: usize,
    dt: f64,
    max_lag: usize,
) -> Option<Diffusion> {
    let g_all = msd(trajs, dim, max_lag);
    let fit = fit_msd(&g_all, max_lag, dt, dim)?;
    let g = GROUPS.min(trajs.len());
    let d = if g >= 2 {
        let ds: Vec<f64> = (0..g)
            .filter_map(|k| {
                let group: Vec<Vec<[f64; 3]>> = trajs.iter().skip(k).step_by(g).cloned().collect();
                fit_msd(&msd(&group, dim, max_lag), max_lag, dt, dim).map(|l| l.a.value)
            })
            .collect();
        Est::new(fit.a.value, scatter(&ds), Method::Groups(ds.len()))
    } else {
        Est::new(fit.a.value, f64::NAN, Method::None)
    };
    Some(Diffusion { msd: g_all, fit, d })
}

/// The standard error of the mean of independent estimates `x`:
/// `sd(x) / sqrt(n)` (NaN with fewer than two).
pub fn scatter(x: &[f64]) -> f64 {
    let n = x.len();
    if n < 2 {
        return f64::NAN;
    }
    let m = mean(x);
    let var = x.iter().map(|v| (v - m) * (v - m)).sum::<f64>() / (n - 1) as f64;
    (var / n as f64).sqrt()
}

#[cfg(test)]
mod tests {
    use super::super::finite_box;
    use super::super::rng::Rng;
    use super::*;

    #[test]
    fn brownian_msd_gives_its_diffusion_coefficient() {
        // 3D Brownian motion sampled every dt: steps N(0, 2 D dt) per axis.
        let (d, dt) = (0.37f64, 0.5f64);
        let mut r = Rng::new(3);
        let l = 10.0;
        let mut trajs = Vec::new();
        for _ in 0..100 {
            let mut x = [0.0; 3];
            let mut t = Vec::new();
            for _ in 0..2000 {
                for v in x.iter_mut() {
                    *v += (2.0 * d * dt).sqrt() * r.normal();
                }
                // Store wrapped into the box: unwrap must undo it.
                t.push(x.map(|v: f64| v - l * (v / l).floor()));
            }
            trajs.push(unwrap(&t, [l; 3]));
        }
        let g = msd(&trajs, 3, 200);
        let t: Vec<f64> = (1..=200).map(|j| j as f64 * dt).collect();
        let fit = diffusion(&t, &g, 3).unwrap();
        // Pure diffusion: no 1/t term; the statistical error of D from lags up to
        // 100 over 100 x 1000 time units is ~2%.
        assert!((fit.a.value / d - 1.0).abs() < 0.06, "{fit:?}");
        assert!(fit.b.value.abs() < 0.1 * d * 200.0 * dt);
    }

    #[test]
    fn finite_box_correction_matches_the_formula() {
        let d = finite_box(0.01, 1.0, 5.0, 44.0);
        let want = 0.01 + 2.837297 / (6.0 * std::f64::consts::PI * 5.0 * 44.0);
        assert!((d - want).abs() < 1e-15);
    }

    #[test]
    fn ar1_autocorrelation_is_exponential_with_its_time() {
        // x_{i+1} = a x_i + noise: C(j) = a^j, tau = -dt / ln a.
        let (a, dt) = (0.95f64, 0.2);
        let mut r = Rng::new(4);
        let mut series = Vec::new();
        for _ in 0..8 {
            let mut x = 0.0;
            let s: Vec<f64> = (0..20_000)
                .map(|_| {
                    x = a * x + r.normal();
                    x + 5.0 // a mean, removed by autocorr
                })
                .collect();
            series.push(s);
        }
        let c = autocorr(&series, 100);
        assert!((c[0] - 1.0).abs() < 1e-12);
        for j in [1usize, 5, 20] {
            assert!((c[j] - a.powf(j as f64)).abs() < 0.03, "C({j}) = {}", c[j]);
        }
        let tau = relaxation_time(&c, dt).unwrap();
        let want = -dt / a.ln();
        assert!((tau.value / want - 1.0).abs() < 0.06, "{tau:?} vs {want}");
        // Too coarse a sampling: no points in the window.
        assert!(relaxation_time(&[1.0, 0.01, 0.0], 1.0).is_none());
        // Too short a run: C never falls below 0.1.
        assert!(relaxation_time(&[1.0, 0.8, 0.6, 0.4, 0.2], 1.0).is_none());
        assert!(relaxation_time(&[1.0, 0.8, 0.6, 0.4, 0.2, 0.05], 1.0).is_some());
    }

    #[test]
    fn vector_autocorrelation_of_independent_ar1_axes() {
        let a = 0.9f64;
        let mut r = Rng::new(5);
        let mut x = [0.0; 3];
        let s: Vec<[f64; 3]> = (0..50_000)
            .map(|_| {
                for v in x.iter_mut() {
                    *v = a * *v + r.normal();
                }
                x
            })
            .collect();
        let c = autocorr_vec(&[s], 30);
        for j in [1usize, 3, 10] {
            assert!((c[j] - a.powf(j as f64)).abs() < 0.03, "C({j}) = {}", c[j]);
        }
    }
    /// The printed error of `D` is its statistical error: over repeats of 16
    /// independent random walks with a known `D`, the error from the scatter of
    /// tracer groups is within a factor 2 of the actual standard deviation of
    /// the estimate; the fit's residual error (the old one) is far below it.
    #[test]
    fn the_error_of_d_is_the_scatter_of_the_estimate_over_repeats() {
        let (d, dt, l) = (0.37f64, 0.5f64, 10.0);
        let (walkers, samples, repeats) = (16, 200, 120);
        let mut r = Rng::new(7);
        let (mut values, mut errs, mut fit_errs) = (Vec::new(), Vec::new(), Vec::new());
        for _ in 0..repeats {
            let trajs: Vec<Vec<[f64; 3]>> = (0..walkers)
                .map(|_| {
                    let mut x = [0.0; 3];
                    let t: Vec<[f64; 3]> = (0..samples)
                        .map(|_| {
                            for v in x.iter_mut() {
                                *v += (2.0 * d * dt).sqrt() * r.normal();
                            }
                            x.map(|v: f64| v - l * (v / l).floor())
                        })
                        .collect();
                    unwrap(&t, [l; 3])
                })
                .collect();
            let e = diffusion_of(&trajs, 3, dt, samples / 2).unwrap();
            assert_eq!(e.d.method, Method::Groups(GROUPS));
            values.push(e.d.value);
            errs.push(e.d.err);
            fit_errs.push(e.fit.a.err);
        }
        let sd = scatter(&values) * (repeats as f64).sqrt();
        let err = mean(&errs);
        let fit_err = mean(&fit_errs);
        assert!((mean(&values) / d - 1.0).abs() < 4.0 * sd / d / (repeats as f64).sqrt());
        let ratio = err / sd;
        assert!(
            (0.5..2.0).contains(&ratio),
            "group error {err:.3e} vs sd {sd:.3e}"
        );
        // The fit's residual error ignores the correlation between lags.
        let old = fit_err / sd;
        assert!(
            !(0.5..2.0).contains(&old),
            "fit error {fit_err:.3e} vs sd {sd:.3e}"
        );
        println!(
            "sd {sd:.3e}: group error {err:.3e} ({ratio:.2}x), fit error {fit_err:.3e} ({old:.3}x)"
        );
    }
}
