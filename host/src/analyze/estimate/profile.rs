//! Slab profiles of a reverse-Poiseuille flow: the power-law velocity profile
//! fit, shear rates, the rheology per slab, and density peaks.

use super::{Est, Method, mean, rpf_kappa};
use serde::Serialize;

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
/// propagation ([`Method::Fit`]: valid for independent slabs only; the
/// analysis of a trace replaces them by block errors, see
/// [`super::block_fit`]). `rho_g` is `rho g`.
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
        p: Est::new(p, cpp.sqrt(), Method::Fit(n)),
        vc: Est::new(vc, cvv.sqrt(), Method::Fit(n)),
        kappa: Est::new(
            k,
            if kvar >= 0.0 { kvar.sqrt() } else { f64::NAN },
            Method::Fit(n),
        ),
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
    use super::super::fit::linear_fit;
    use super::super::rng::Rng;
    use super::super::rpf_tau_xy;
    use super::super::series::scatter;
    use super::super::split::{block_fit, mean_profile};
    use super::*;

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

    /// The block errors of the profile fit are its statistical errors: profiles
    /// whose `p` and `Vc` fluctuate in time by 5% (AR(1), correlation 0.8 from
    /// one profile to the next), with 1% white noise per slab, 1000 profiles,
    /// repeated 150 times: the error from 10 time blocks is within a factor 1.6
    /// of the true scatter of the fitted `p` and `Vc`; the Jacobian error of the
    /// time-averaged profile (the old one) is far below it.
    #[test]
    fn block_errors_of_the_profile_fit_are_the_scatter_over_repeats() {
        let (l, rho_g, p0, a) = (40.0f64, 0.02f64, 0.6f64, 0.8f64);
        let q = l / 4.0;
        let vc0 = p0 / (1.0 + p0) * (rho_g / 3.0).powf(1.0 / p0) * q.powf(1.0 + 1.0 / p0);
        let ns = 40;
        let w = l / ns as f64;
        let y: Vec<f64> = (0..ns).map(|i| (i as f64 + 0.5) * w).collect();
        let mut r = Rng::new(31);
        let (mut ps, mut vcs) = (Vec::new(), Vec::new());
        let (mut ep, mut ev, mut jp) = (Vec::new(), Vec::new(), Vec::new());
        for _ in 0..150 {
            let (mut ua, mut ub) = (r.normal(), r.normal());
            let s = (1.0 - a * a).sqrt();
            let rows: Vec<Vec<f64>> = (0..1000)
                .map(|_| {
                    ua = a * ua + s * r.normal();
                    ub = a * ub + s * r.normal();
                    let (p, vc) = (p0 * (1.0 + 0.05 * ua), vc0 * (1.0 + 0.05 * ub));
                    y.iter()
                        .map(|&yy| {
                            let v = if yy < l / 2.0 {
                                rpf_shape(yy, q, q, p, vc)
                            } else {
                                -rpf_shape(yy - l / 2.0, q, q, p, vc)
                            };
                            v + 0.01 * vc0 * r.normal()
                        })
                        .collect()
                })
                .collect();
            let [p, vc] = block_fit(&rows, 10, |v| {
                rpf_fit(&y, v, l, rho_g).map(|f| [f.p.value, f.vc.value])
            })
            .unwrap();
            assert_eq!(p.method, Method::Blocks(10));
            let old = rpf_fit(&y, &mean_profile(&rows, 0..rows.len()), l, rho_g).unwrap();
            ps.push(p.value);
            vcs.push(vc.value);
            ep.push(p.err);
            ev.push(vc.err);
            jp.push(old.p.err);
        }
        let n = (ps.len() as f64).sqrt();
        let (sp, sv) = (scatter(&ps) * n, scatter(&vcs) * n);
        let (rp, rv, oj) = (mean(&ep) / sp, mean(&ev) / sv, mean(&jp) / sp);
        println!(
            "p: sd {sp:.3e}, block error {rp:.2}x, Jacobian {oj:.3}x; Vc: sd {sv:.3e}, block error {rv:.2}x"
        );
        assert!(
            (0.6..1.6).contains(&rp) && (0.6..1.6).contains(&rv),
            "{rp} {rv}"
        );
        assert!(oj < 0.5, "{oj}");
        assert!((mean(&ps) / p0 - 1.0).abs() < 0.01, "{}", mean(&ps));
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
