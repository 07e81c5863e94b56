//! Time series of positions and of scalars: unwrapping, mean-square
//! displacement, the diffusion coefficient, autocorrelations and their
//! relaxation times.

use super::fit::{Line, linear_fit};
use super::{Est, mean};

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
    linear_fit(&x, &y)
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
/// coarse), or when the slope is not negative.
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
    Some(Est::new(-1.0 / b, l.b.err / (b * b)))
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
}
