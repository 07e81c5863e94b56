//! Straight-line and power-law fits, and the Flory exponent from them.

use super::{Est, Method};
use serde::Serialize;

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
        a: Est::new(a, sa, Method::Fit(n)),
        b: Est::new(b, sb, Method::Fit(n)),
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

/// Weighted least squares `y = a + b x`, the points weighted by `1 / sy^2`,
/// with the errors of `a` and `b` propagated from the points' standard errors
/// `sy`: `var(b) = S / D`, `var(a) = Sxx / D`, `D = S Sxx - Sx^2` (sums of the
/// weights, `w x`, `w x^2`) ([`Method::Propagated`]), both scaled by
/// `sqrt(chi^2 / (n - 2))` when that is above 1 (points scattering about the line
/// by more than their errors: the model's misfit counts). When a point has no
/// error (`sy` not finite or not positive), the ordinary least-squares line
/// without errors ([`Method::None`]). `None` with fewer than two points or all
/// `x` equal.
pub fn weighted_fit(x: &[f64], y: &[f64], sy: &[f64]) -> Option<Line> {
    let pts: Vec<(f64, f64, f64)> = x
        .iter()
        .zip(y)
        .zip(sy)
        .filter(|((a, b), _)| a.is_finite() && b.is_finite())
        .map(|((&a, &b), &s)| (a, b, s))
        .collect();
    let n = pts.len();
    if !pts.iter().all(|p| p.2.is_finite() && p.2 > 0.0) {
        let (px, py): (Vec<f64>, Vec<f64>) = pts.iter().map(|p| (p.0, p.1)).unzip();
        return linear_fit(&px, &py).map(|l| Line {
            a: Est::bare(l.a.value),
            b: Est::bare(l.b.value),
            n: l.n,
        });
    }
    if n < 2 {
        return None;
    }
    let (mut s, mut sx, mut sxx, mut sy_, mut sxy) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for &(px, py, e) in &pts {
        let w = 1.0 / (e * e);
        s += w;
        sx += w * px;
        sxx += w * px * px;
        sy_ += w * py;
        sxy += w * px * py;
    }
    let d = s * sxx - sx * sx;
    if d <= 0.0 {
        return None;
    }
    let b = (s * sxy - sx * sy_) / d;
    let a = (sxx * sy_ - sx * sxy) / d;
    // Points that scatter about the line by more than their errors say (chi^2
    // per degree of freedom above 1): the errors scaled by sqrt(chi^2 / dof).
    let chi2: f64 = pts
        .iter()
        .map(|&(px, py, e)| {
            let r = (py - a - b * px) / e;
            r * r
        })
        .sum();
    let misfit = if n > 2 {
        (chi2 / (n - 2) as f64).sqrt()
    } else {
        1.0
    };
    let scale = if misfit > 1.0 { misfit } else { 1.0 };
    Some(Line {
        a: Est::new(a, scale * (sxx / d).sqrt(), Method::Propagated),
        b: Est::new(b, scale * (s / d).sqrt(), Method::Propagated),
        n,
    })
}

/// Power law `y = c x^e` through estimates with errors: [`weighted_fit`] of
/// `ln y` against `ln x`, `err(ln y) = err(y) / y`. An estimate whose error is
/// no statistical error (see [`Method::statistical`]) counts as one without an
/// error: the exponent then has none.
pub fn weighted_power_law(x: &[f64], y: &[Est]) -> Option<Line> {
    let mut lx = Vec::new();
    let mut ly = Vec::new();
    let mut sy = Vec::new();
    for (a, e) in x.iter().zip(y) {
        if *a > 0.0 && e.value > 0.0 {
            lx.push(a.ln());
            ly.push(e.value.ln());
            sy.push(if e.method.statistical() {
                e.err / e.value
            } else {
                f64::NAN
            });
        }
    }
    weighted_fit(&lx, &ly, &sy)
}

/// Flory exponent from the size of chains against their length: `R^2 ~ N^(2 nu)`,
/// so `nu = slope / 2` of `ln R^2` against `ln N` ([`weighted_power_law`]: the
/// error propagated from those of `R^2`).
pub fn nu_from_size(n: &[f64], r2: &[Est]) -> Option<Est> {
    weighted_power_law(n, r2).map(|l| l.b.scaled(0.5))
}

/// Flory exponent from the structure factor: `S(k) ~ k^(-1/nu)` on
/// `1/Rg < k < 1/b`, so `nu = -1/slope` (error `err_slope / slope^2`, the
/// fit's residual over correlated wave numbers: the analysis of a trace
/// reports the scatter over chain groups or time blocks instead,
/// [`super::split_error`]). `None` with fewer than two wave numbers in the
/// window.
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
    // The wave numbers of one S(k) are correlated: the fit's error is no
    // statistical error of nu.
    let err = l.b.err / (sl * sl);
    Some((Est::new(-1.0 / sl, err, Method::CorrelatedFit(l.n)), l))
}

/// What [`nu_from_sk`] gives for the ideal chain of `n` beads with the radius of
/// gyration `rg` (the bond that gives it that `Rg^2`), at the same wave numbers `k`
/// and on the same window (`1/rg < k < 1/b`): the window's value for a chain whose
/// `nu` is 1/2. On a window near `k rg ~ 1` the fit measures the Guinier crossover
/// rather than a power law (an ideal chain gives about 1.46 at `n = 10`, 1.11 at
/// 20, 0.90 at 40, 0.60 at 1000), so a measured value is read against this one.
pub fn nu_sk_ideal(k: &[f64], n: u32, rg: f64, b: f64) -> Option<f64> {
    if n < 2 {
        return None;
    }
    let bond = (rg * rg / sdpd::analytic::ideal_chain_rg2(n as usize, 1.0)).sqrt();
    let s: Vec<f64> = k
        .iter()
        .map(|&q| sdpd::analytic::ideal_chain_sk(q, n as usize, bond))
        .collect();
    nu_from_sk(k, &s, rg, b).map(|(e, _)| e.value)
}

#[cfg(test)]
mod tests {
    use super::super::rng::Rng;
    use super::*;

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
        let r2: Vec<Est> = n
            .iter()
            .map(|n: &f64| Est::new(0.4 * n.powf(2.0 * 0.588), 0.01, Method::Blocks(10)))
            .collect();
        let nu = nu_from_size(&n, &r2).unwrap();
        assert!((nu.value - 0.588).abs() < 1e-12);
        assert_eq!(nu.method, Method::Propagated);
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

    /// The ideal chain's `S(k)` follows Guinier's law at small `k` with the ideal
    /// `Rg`; its window fit, the reference of a measured `nu` from `S(k)`, is the
    /// fit of the chain with the same `Rg` (whatever bond that takes), falls
    /// towards 1/2 as the chain grows and lies far above it at the campaign's
    /// lengths (the bounds hold the values of an independent calculation on 12
    /// log-spaced wave numbers of the window: 1.46, 1.11, 0.90, 0.60).
    #[test]
    fn the_ideal_chain_reference_of_the_sk_window() {
        let sk = sdpd::analytic::ideal_chain_sk;
        let rg_of = |n: u32, b: f64| sdpd::analytic::ideal_chain_rg2(n as usize, b * b).sqrt();
        for n in [10u32, 20, 40] {
            let (b, q) = (1.3, 1e-3);
            let g = (1.0 - sk(q, n as usize, b) / n as f64) / (q * q);
            let rg = rg_of(n, b);
            assert!((g / (rg * rg / 3.0) - 1.0).abs() < 1e-4, "n {n}: {g}");
        }
        let k: Vec<f64> = (0..400).map(|i| 0.01 * 1.02f64.powi_free(i)).collect();
        let nu = |n: u32| nu_sk_ideal(&k, n, rg_of(n, 1.0), 1.0).unwrap();
        let (n10, n20, n40, n1000) = (nu(10), nu(20), nu(40), nu(1000));
        assert!(n10 > 1.35 && n10 < 1.6, "{n10}");
        assert!(n20 > 1.0 && n20 < 1.25, "{n20}");
        assert!(n40 > 0.8 && n40 < 1.0, "{n40}");
        assert!(n1000 > 0.55 && n1000 < 0.65, "{n1000}");
        // The reference of a chain of bond 1.2 (its Rg) is that chain's own fit.
        let s: Vec<f64> = k.iter().map(|&q| sk(q, 20, 1.2)).collect();
        let own = nu_from_sk(&k, &s, rg_of(20, 1.2), 1.0).unwrap().0.value;
        let reference = nu_sk_ideal(&k, 20, rg_of(20, 1.2), 1.0).unwrap();
        assert!((own - reference).abs() < 1e-12, "{own} {reference}");
        assert!(nu_sk_ideal(&k, 1, 1.0, 1.0).is_none());
    }

    /// The error of a weighted power-law exponent is its statistical error: the
    /// points `y = 2 N^0.6 exp(s_N x)`, `x` standard normal, with known errors
    /// `s_N` of `ln y` (reported as `err = s_N y`), repeated 4000 times: the
    /// median reported slope error is within 5% of the scatter of the slope;
    /// one point without a statistical error leaves the exponent without one.
    #[test]
    fn the_weighted_exponent_error_is_the_scatter_over_repeats() {
        let n = [5.0f64, 10.0, 20.0, 40.0];
        let (m, sd, mut errs) = repeated_exponents(&n, &[0.02, 0.05, 0.03, 0.1], 1.0, 21);
        // The median: the error is the propagated one unless chi^2 / dof > 1,
        // which with 2 degrees of freedom happens in 25% of the repeats.
        errs.sort_by(f64::total_cmp);
        let err = errs[errs.len() / 2];
        println!(
            "exponent: sd {sd:.4e}, reported {err:.4e} ({:.3}x)",
            err / sd
        );
        assert!((m - 0.6).abs() < 4.0 * sd / 4000f64.sqrt(), "{m}");
        assert!((err / sd - 1.0).abs() < 0.05, "{err} vs {sd}");
        // A point without a statistical error: no error for the exponent.
        let mut y: Vec<Est> = n
            .iter()
            .map(|n| Est::new(n.powf(0.6), 0.01, Method::Runs(3)))
            .collect();
        y[2].method = Method::CorrelatedFit(12);
        let l = weighted_power_law(&n, &y).unwrap();
        assert_eq!(l.b.method, Method::None);
        assert!((l.b.value - 0.6).abs() < 1e-12 && l.b.err.is_nan());
    }

    /// The weighted power-law exponent of `y = 2 N^0.6 exp(spread s_N x)`, `x`
    /// standard normal, the points reported with the errors `s_N y`, over 4000
    /// repeats: the mean and scatter of the exponent, and its reported errors.
    fn repeated_exponents(n: &[f64], s: &[f64], spread: f64, seed: u64) -> (f64, f64, Vec<f64>) {
        let mut r = Rng::new(seed);
        let (mut slopes, mut errs) = (Vec::new(), Vec::new());
        for _ in 0..4000 {
            let y: Vec<Est> = n
                .iter()
                .zip(s)
                .map(|(n, s)| {
                    let v = 2.0 * n.powf(0.6) * (spread * s * r.normal()).exp();
                    Est::new(v, s * v, Method::Groups(8))
                })
                .collect();
            let l = weighted_power_law(n, &y).unwrap();
            assert_eq!(l.b.method, Method::Propagated);
            slopes.push(l.b.value);
            errs.push(l.b.err);
        }
        let m = slopes.iter().sum::<f64>() / slopes.len() as f64;
        let sd = (slopes.iter().map(|v| (v - m) * (v - m)).sum::<f64>()
            / (slopes.len() - 1) as f64)
            .sqrt();
        (m, sd, errs)
    }

    /// Points that scatter 3x more than their stated errors (8 lengths, 4000
    /// repeats): the propagated error alone would be 3x too small; scaled by
    /// `sqrt(chi^2 / dof)` the mean reported error is within 15% of the slope's
    /// scatter (`E sqrt(chi^2_6 / 6)` = 0.96).
    #[test]
    fn a_weighted_exponent_that_misfits_takes_the_scatter_as_its_error() {
        let n = [5.0f64, 7.0, 10.0, 14.0, 20.0, 28.0, 40.0, 56.0];
        let (_, sd, errs) = repeated_exponents(&n, &[0.03; 8], 3.0, 5);
        let err = errs.iter().sum::<f64>() / errs.len() as f64;
        println!("misfit: sd {sd:.4e}, reported {err:.4e} ({:.3}x)", err / sd);
        assert!((err / sd - 1.0).abs() < 0.15, "{err} vs {sd}");
    }

    trait PowiFree {
        fn powi_free(self, n: i32) -> f64;
    }
    impl PowiFree for f64 {
        fn powi_free(self, n: i32) -> f64 {
            (0..n).fold(1.0, |a, _| a * self)
        }
    }
}
