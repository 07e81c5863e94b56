//! Estimators on time series (f64): block averages, mean-square displacement,
//! diffusion coefficient, autocorrelations, exponential, linear and power-law fits,
//! the reverse-Poiseuille power-law profile fit, and the rheology of slab profiles.
//! Every function is plain data in, plain data out; none knows about traces.

use serde::Serialize;

/// The exact answers the estimates are checked against live in the core, with
/// their formulas; the analyses reach them through this module too.
pub use sdpd::analytic::{finite_box, rpf_kappa, rpf_tau_xy};

/// A value with its standard error.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Est {
    /// Value.
    pub value: f64,
    /// Standard error (NaN when it cannot be estimated, e.g. from one sample).
    pub err: f64,
}

impl Est {
    /// `value ± err`.
    pub fn new(value: f64, err: f64) -> Self {
        Est { value, err }
    }
}

/// Mean of `x` (NaN for an empty slice).
pub fn mean(x: &[f64]) -> f64 {
    x.iter().sum::<f64>() / x.len() as f64
}

/// Block average: the mean of `x` and its standard error from `blocks` equal
/// consecutive blocks (the last `len % blocks` samples are dropped from the error
/// only): `err = sd(block means) / sqrt(blocks)`. With fewer samples than blocks,
/// each sample is a block. Correlated samples inside a block do not bias the
/// error as long as a block is longer than the correlation time.
pub fn block_average(x: &[f64], blocks: usize) -> Est {
    let m = mean(x);
    let nb = blocks.min(x.len());
    if nb < 2 {
        return Est::new(m, f64::NAN);
    }
    let len = x.len() / nb;
    let bm: Vec<f64> = (0..nb).map(|b| mean(&x[b * len..(b + 1) * len])).collect();
    let mb = mean(&bm);
    let var = bm.iter().map(|v| (v - mb) * (v - mb)).sum::<f64>() / (nb - 1) as f64;
    Est::new(m, (var / nb as f64).sqrt())
}

/// Default number of blocks of [`block_average`].
pub const BLOCKS: usize = 10;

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

/// A straight line `y = a + b x` with standard errors.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Line {
    /// Intercept.
    pub a: Est,
    /// Slope.
    pub b: Est,
    /// Points in the fit.
    pub n: usize,
}

/// Ordinary least squares `y = a + b x`; standard errors from the residual
/// variance `RSS / (n - 2)` (NaN with two points). `None` with fewer than two
/// finite points or all `x` equal.
pub fn linear_fit(x: &[f64], y: &[f64]) -> Option<Line> {
    let pts: Vec<(f64, f64)> = x
        .iter()
        .zip(y)
        .filter(|(a, b)| a.is_finite() && b.is_finite())
        .map(|(&a, &b)| (a, b))
        .collect();
    let n = pts.len();
    if n < 2 {
        return None;
    }
    let mx = pts.iter().map(|p| p.0).sum::<f64>() / n as f64;
    let my = pts.iter().map(|p| p.1).sum::<f64>() / n as f64;
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx) * (p.0 - mx)).sum();
    let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    if sxx <= 0.0 {
        return None;
    }
    let b = sxy / sxx;
    let a = my - b * mx;
    let (sa, sb) = if n > 2 {
        let rss: f64 = pts
            .iter()
            .map(|p| {
                let r = p.1 - a - b * p.0;
                r * r
            })
            .sum();
        let s2 = rss / (n - 2) as f64;
        let sumx2: f64 = pts.iter().map(|p| p.0 * p.0).sum();
        ((s2 * sumx2 / (n as f64 * sxx)).sqrt(), (s2 / sxx).sqrt())
    } else {
        (f64::NAN, f64::NAN)
    };
    Some(Line {
        a: Est::new(a, sa),
        b: Est::new(b, sb),
        n,
    })
}

/// Power law `y = c x^e`: a straight-line fit of `ln y` against `ln x` (points with
/// `x, y > 0`); returns the exponent `e` (the slope) and the line.
pub fn power_law(x: &[f64], y: &[f64]) -> Option<Line> {
    let (lx, ly): (Vec<f64>, Vec<f64>) = x
        .iter()
        .zip(y)
        .filter(|(a, b)| **a > 0.0 && **b > 0.0)
        .map(|(a, b)| (a.ln(), b.ln()))
        .unzip();
    linear_fit(&lx, &ly)
}

/// Flory exponent from the size of chains against their length: `R^2 ~ N^(2 nu)`,
/// so `nu = slope / 2` of `ln R^2` against `ln N`.
pub fn nu_from_size(n: &[f64], r2: &[f64]) -> Option<Est> {
    power_law(n, r2).map(|l| Est::new(l.b.value / 2.0, l.b.err / 2.0))
}

/// Flory exponent from the structure factor: `S(k) ~ k^(-1/nu)` on
/// `1/Rg < k < 1/b`, so `nu = -1/slope` (error `err_slope / slope^2`). `None`
/// with fewer than two wave numbers in the window.
pub fn nu_from_sk(k: &[f64], s: &[f64], rg: f64, b: f64) -> Option<(Est, Line)> {
    let (kx, sy): (Vec<f64>, Vec<f64>) = k
        .iter()
        .zip(s)
        .filter(|(q, _)| **q > 1.0 / rg && **q < 1.0 / b)
        .map(|(q, v)| (*q, *v))
        .unzip();
    let l = power_law(&kx, &sy)?;
    let sl = l.b.value;
    if sl >= 0.0 {
        return None;
    }
    Some((Est::new(-1.0 / sl, l.b.err / (sl * sl)), l))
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

/// The power-law reverse-Poiseuille profile of docs/model.md section 8 on one half:
/// `V(y) = Vc [1 - (|y - yc| / (L/4))^(1 + 1/p)]`, and its parameters.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct RpfFit {
    /// Power-law index `p` (1: Newtonian).
    pub p: Est,
    /// Centre velocity `Vc`.
    pub vc: Est,
    /// Consistency `kappa` from `Vc = p/(1+p) (rho g / kappa)^(1/p) (L/4)^(1+1/p)`
    /// (`n f = rho g`, the body force per volume); the viscosity when `p = 1`.
    pub kappa: Est,
    /// Root-mean-square residual of the fit.
    pub rms: f64,
}

/// `V(y)` of [`RpfFit`] with centre `yc` and quarter width `q = L/4`.
pub fn rpf_shape(y: f64, yc: f64, q: f64, p: f64, vc: f64) -> f64 {
    vc * (1.0 - ((y - yc).abs() / q).powf(1.0 + 1.0 / p))
}

fn rpf_rss(y: &[f64], v: &[f64], yc: f64, q: f64, p: f64) -> (f64, f64) {
    // Best Vc for this p is linear least squares.
    let (mut fv, mut ff) = (0.0, 0.0);
    for (&yy, &vv) in y.iter().zip(v) {
        let f = rpf_shape(yy, yc, q, p, 1.0);
        fv += f * vv;
        ff += f * f;
    }
    let vc = if ff > 0.0 { fv / ff } else { 0.0 };
    let rss = y
        .iter()
        .zip(v)
        .map(|(&yy, &vv)| {
            let r = vv - rpf_shape(yy, yc, q, p, vc);
            r * r
        })
        .sum();
    (rss, vc)
}

/// Fit the power-law profile to velocities `v` at `y` over a whole
/// reverse-Poiseuille box of height `l`: the upper half (where the force is `-g`)
/// is folded onto the lower one (`y - L/2`, `-v`), the centre is `yc = L/4`, and
/// `p` is found by a scan in `ln p` over `[0.02, 50]` refined by golden section,
/// with `Vc` linear at each `p`. Errors are from the Jacobian of the two
/// parameters: `cov = s^2 (J^T J)^-1`, `s^2 = RSS / (n - 2)`; `kappa`'s by
/// propagation. `rho_g` is `rho g`.
pub fn rpf_fit(y: &[f64], v: &[f64], l: f64, rho_g: f64) -> Option<RpfFit> {
    let half = l / 2.0;
    let (fy, fv): (Vec<f64>, Vec<f64>) = y
        .iter()
        .zip(v)
        .filter(|(a, b)| a.is_finite() && b.is_finite())
        .map(|(&yy, &vv)| {
            if yy < half {
                (yy, vv)
            } else {
                (yy - half, -vv)
            }
        })
        .unzip();
    let n = fy.len();
    if n < 3 {
        return None;
    }
    let (yc, q) = (l / 4.0, l / 4.0);
    let cost = |lp: f64| rpf_rss(&fy, &fv, yc, q, lp.exp()).0;
    let (lo, hi) = (0.02f64.ln(), 50f64.ln());
    let steps = 200;
    let mut best = (f64::INFINITY, lo);
    for i in 0..=steps {
        let lp = lo + (hi - lo) * i as f64 / steps as f64;
        let c = cost(lp);
        if c < best.0 {
            best = (c, lp);
        }
    }
    let h = (hi - lo) / steps as f64;
    let (mut a, mut b) = (best.1 - h, best.1 + h);
    let g = (5f64.sqrt() - 1.0) / 2.0;
    for _ in 0..80 {
        let c = b - g * (b - a);
        let d = a + g * (b - a);
        if cost(c) < cost(d) {
            b = d;
        } else {
            a = c;
        }
    }
    let p = ((a + b) / 2.0).exp();
    let (rss, vc) = rpf_rss(&fy, &fv, yc, q, p);
    // Jacobian in (p, vc).
    let dp = 1e-6 * p;
    let mut jtj = [[0.0f64; 2]; 2];
    for &yy in &fy {
        let jp = (rpf_shape(yy, yc, q, p + dp, vc) - rpf_shape(yy, yc, q, p - dp, vc)) / (2.0 * dp);
        let jv = rpf_shape(yy, yc, q, p, 1.0);
        jtj[0][0] += jp * jp;
        jtj[0][1] += jp * jv;
        jtj[1][1] += jv * jv;
    }
    jtj[1][0] = jtj[0][1];
    let det = jtj[0][0] * jtj[1][1] - jtj[0][1] * jtj[1][0];
    let s2 = if n > 2 {
        rss / (n - 2) as f64
    } else {
        f64::NAN
    };
    let (cpp, cvv, cpv) = if det > 0.0 {
        (
            s2 * jtj[1][1] / det,
            s2 * jtj[0][0] / det,
            -s2 * jtj[0][1] / det,
        )
    } else {
        (f64::NAN, f64::NAN, f64::NAN)
    };
    let k = rpf_kappa(p, vc, rho_g, q);
    let kp = (rpf_kappa(p + dp, vc, rho_g, q) - rpf_kappa(p - dp, vc, rho_g, q)) / (2.0 * dp);
    let dv = 1e-6 * vc.abs();
    let kv = if dv > 0.0 {
        (rpf_kappa(p, vc + dv, rho_g, q) - rpf_kappa(p, vc - dv, rho_g, q)) / (2.0 * dv)
    } else {
        f64::NAN
    };
    let kvar = kp * kp * cpp + kv * kv * cvv + 2.0 * kp * kv * cpv;
    Some(RpfFit {
        p: Est::new(p, cpp.sqrt()),
        vc: Est::new(vc, cvv.sqrt()),
        kappa: Est::new(k, if kvar >= 0.0 { kvar.sqrt() } else { f64::NAN }),
        rms: (rss / n as f64).sqrt(),
    })
}

/// Shear rate `dv/dy` of a periodic profile with equal slabs of width `w`:
/// central differences, wrapping around the box.
pub fn shear_rate(v: &[f64], w: f64) -> Vec<f64> {
    let n = v.len();
    (0..n)
        .map(|i| {
            if n < 3 {
                return f64::NAN;
            }
            let a = v[(i + n - 1) % n];
            let b = v[(i + 1) % n];
            (b - a) / (2.0 * w)
        })
        .collect()
}

/// One point of a rheology curve: a slab's shear rate and the material functions
/// there.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Rheo {
    /// Slab centre.
    pub y: f64,
    /// Shear rate `dv_x/dy`.
    pub shear_rate: f64,
    /// Viscosity `tau_xy / (dv_x/dy)`.
    pub viscosity: f64,
    /// First normal-stress coefficient `N1 / shear_rate^2`.
    pub psi1: f64,
    /// Second normal-stress coefficient `N2 / shear_rate^2`.
    pub psi2: f64,
}

/// Viscosity and normal-stress coefficients per slab from time-averaged profiles,
/// keeping the slabs whose `|shear rate|` is at least `min_fraction` of the
/// largest (near the velocity extrema the ratio is noise over nearly zero).
pub fn rheology(
    y: &[f64],
    v: &[f64],
    tau: &[f64],
    n1: &[f64],
    n2: &[f64],
    w: f64,
    min_fraction: f64,
) -> Vec<Rheo> {
    let g = shear_rate(v, w);
    let gmax = g
        .iter()
        .filter(|x| x.is_finite())
        .fold(0.0f64, |a, x| if x.abs() > a { x.abs() } else { a });
    (0..y.len())
        .filter(|&i| g[i].is_finite() && g[i].abs() >= min_fraction * gmax && g[i] != 0.0)
        .map(|i| Rheo {
            y: y[i],
            shear_rate: g[i],
            viscosity: tau[i] / g[i],
            psi1: n1[i] / (g[i] * g[i]),
            psi2: n2[i] / (g[i] * g[i]),
        })
        .collect()
}

/// Local maxima of a periodic profile that stand above the mean by more than
/// `threshold` times the mean (`d[i] > d[i-1]`, `d[i] >= d[i+1]`): `(index, value)`.
pub fn peaks(d: &[f64], threshold: f64) -> Vec<(usize, f64)> {
    let n = d.len();
    let m = mean(d);
    (0..n)
        .filter(|&i| {
            n >= 3
                && d[i] > d[(i + n - 1) % n]
                && d[i] >= d[(i + 1) % n]
                && d[i] > m * (1.0 + threshold)
        })
        .map(|i| (i, d[i]))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// SplitMix64 with Box-Muller normals: a small seeded generator for the tests.
    pub struct Rng(u64);
    impl Rng {
        pub fn new(seed: u64) -> Self {
            Rng(seed)
        }
        pub fn u01(&mut self) -> f64 {
            self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
            let mut z = self.0;
            z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
            z ^= z >> 31;
            ((z >> 11) as f64 + 0.5) / (1u64 << 53) as f64
        }
        pub fn normal(&mut self) -> f64 {
            let (a, b) = (self.u01(), self.u01());
            (-2.0 * a.ln()).sqrt() * (2.0 * std::f64::consts::PI * b).cos()
        }
    }

    #[test]
    fn block_average_of_iid_normals_has_the_textbook_error() {
        let mut r = Rng::new(1);
        let x: Vec<f64> = (0..100_000).map(|_| 3.0 + 2.0 * r.normal()).collect();
        let e = block_average(&x, 20);
        let want = 2.0 / (x.len() as f64).sqrt();
        assert!((e.value - 3.0).abs() < 4.0 * want, "{e:?}");
        // The error of an error from 20 blocks is ~16%.
        assert!((e.err / want - 1.0).abs() < 0.5, "{e:?} vs {want}");
    }

    #[test]
    fn linear_fit_recovers_a_noisy_line_within_its_errors() {
        let mut r = Rng::new(2);
        let x: Vec<f64> = (0..200).map(|i| i as f64 * 0.1).collect();
        let y: Vec<f64> = x.iter().map(|x| 1.5 - 0.7 * x + 0.3 * r.normal()).collect();
        let l = linear_fit(&x, &y).unwrap();
        assert!((l.a.value - 1.5).abs() < 4.0 * l.a.err, "{l:?}");
        assert!((l.b.value + 0.7).abs() < 4.0 * l.b.err, "{l:?}");
        // Exact data: exact fit.
        let y: Vec<f64> = x.iter().map(|x| 2.0 + 3.0 * x).collect();
        let l = linear_fit(&x, &y).unwrap();
        assert!((l.a.value - 2.0).abs() < 1e-12 && (l.b.value - 3.0).abs() < 1e-12);
        assert!(linear_fit(&[1.0, 1.0], &[2.0, 3.0]).is_none());
    }

    #[test]
    fn power_law_and_nu_from_exact_scaling() {
        let n = [5.0, 10.0, 20.0, 40.0];
        let r2: Vec<f64> = n.iter().map(|n: &f64| 0.4 * n.powf(2.0 * 0.588)).collect();
        let nu = nu_from_size(&n, &r2).unwrap();
        assert!((nu.value - 0.588).abs() < 1e-12);
        // S(k) = c k^(-1/nu) inside the window, flat outside it.
        let k: Vec<f64> = (0..40).map(|i| 0.05 * 1.12f64.powi_free(i)).collect();
        let s: Vec<f64> = k
            .iter()
            .map(|&q| {
                if q > 0.2 && q < 1.0 {
                    3.0 * q.powf(-1.0 / 0.6)
                } else {
                    7.0
                }
            })
            .collect();
        let (nu, line) = nu_from_sk(&k, &s, 5.0, 1.0).unwrap();
        assert!((nu.value - 0.6).abs() < 1e-9, "{nu:?}");
        assert!(line.n >= 10);
    }

    trait PowiFree {
        fn powi_free(self, n: i32) -> f64;
    }
    impl PowiFree for f64 {
        fn powi_free(self, n: i32) -> f64 {
            (0..n).fold(1.0, |a, _| a * self)
        }
    }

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

    #[test]
    fn power_law_profile_fit_recovers_p_vc_kappa_from_noisy_data() {
        let (l, rho_g) = (40.0f64, 0.02f64);
        for &p in &[1.0, 0.6, 0.35] {
            let kappa = 3.0f64;
            let q = l / 4.0;
            let vc = p / (1.0 + p) * (rho_g / kappa).powf(1.0 / p) * q.powf(1.0 + 1.0 / p);
            let mut r = Rng::new(6);
            let ns = 40;
            let w = l / ns as f64;
            let y: Vec<f64> = (0..ns).map(|i| (i as f64 + 0.5) * w).collect();
            let v: Vec<f64> = y
                .iter()
                .map(|&yy| {
                    let exact = if yy < l / 2.0 {
                        rpf_shape(yy, q, q, p, vc)
                    } else {
                        -rpf_shape(yy - l / 2.0, q, q, p, vc)
                    };
                    exact + 0.01 * vc * r.normal()
                })
                .collect();
            let f = rpf_fit(&y, &v, l, rho_g).unwrap();
            assert!((f.p.value - p).abs() < 4.0 * f.p.err + 1e-9, "p={p}: {f:?}");
            assert!(f.p.err < 0.05 * p, "{f:?}");
            assert!((f.vc.value - vc).abs() < 4.0 * f.vc.err, "{f:?}");
            assert!((f.kappa.value - kappa).abs() < 4.0 * f.kappa.err, "{f:?}");
            // The Newtonian case gives the viscosity back as kappa: V_max = rho g L^2 / (32 eta).
            if p == 1.0 {
                assert!((vc - rho_g * l * l / (32.0 * kappa)).abs() < 1e-12);
            }
        }
    }

    #[test]
    fn linear_shear_stress_profile_gives_the_viscosity_and_the_balance() {
        // Newtonian RPF: v from docs/model.md section 8, tau = eta dv/dy = rho g (L/4 - y).
        let (l, rho_g, eta) = (32.0, 0.01, 2.0);
        let ns = 64;
        let w = l / ns as f64;
        let y: Vec<f64> = (0..ns).map(|i| (i as f64 + 0.5) * w).collect();
        let v: Vec<f64> = y
            .iter()
            .map(|&yy| {
                if yy < l / 2.0 {
                    rho_g / (2.0 * eta) * yy * (l / 2.0 - yy)
                } else {
                    -rho_g / (2.0 * eta) * (yy - l / 2.0) * (l - yy)
                }
            })
            .collect();
        let tau: Vec<f64> = y.iter().map(|&yy| rpf_tau_xy(rho_g, l, yy)).collect();
        // Momentum balance: tau' = -rho g on the lower half, +rho g on the upper.
        let lower = linear_fit(&y[..ns / 2], &tau[..ns / 2]).unwrap();
        assert!((lower.b.value + rho_g).abs() < 1e-12);
        let zeros = vec![0.0; ns];
        let rh = rheology(&y, &v, &tau, &zeros, &zeros, w, 0.3);
        assert!(rh.len() > ns / 2);
        // Central differences are exact on each parabola; the slabs next to the
        // curvature flips at y = 0 and L/2 are off by O(w / L).
        for r in &rh {
            let edge = [0.0, l / 2.0, l].iter().any(|k| (r.y - k).abs() < w);
            let tol = if edge { 0.02 } else { 1e-9 };
            assert!((r.viscosity / eta - 1.0).abs() < tol, "{r:?}");
        }
    }

    #[test]
    fn density_peaks_are_found() {
        let d = [1.0, 1.0, 1.5, 1.0, 1.0, 1.0, 2.0, 1.0];
        let p = peaks(&d, 0.2);
        assert_eq!(p.iter().map(|x| x.0).collect::<Vec<_>>(), vec![2, 6]);
    }
}
