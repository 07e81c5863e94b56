//! Chain measurements of several traces combined by chain length, and the
//! exponents across chain lengths.

use super::super::estimate::{self as est, Est, Method};
use super::{ChainResult, TraceResult};
use serde::Serialize;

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
    /// The ideal chain's value of the `S(k)` window fit at the runs' `N` and
    /// `<Rg^2>` ([`ChainResult::nu_sk_ideal`]).
    pub nu_sk_ideal: Option<Est>,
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
        return Some(Est::new(m, prop, v[0].method));
    }
    let var = v.iter().map(|e| (e.value - m) * (e.value - m)).sum::<f64>() / (n - 1) as f64;
    let scatter = (var / n as f64).sqrt();
    let err = if prop.is_finite() && prop > scatter {
        prop
    } else {
        scatter
    };
    Some(Est::new(m, err, Method::Runs(n)))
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
                    let x2 = pick(&|c| Some(c.rouse[p].x2)).unwrap_or(Est::bare(f64::NAN));
                    (p + 1, x2, pick(&|c| c.rouse[p].tau))
                })
                .collect();
            Group {
                beads: n,
                traces: cs.len(),
                rg2: pick(&|c| Some(c.rg2)).unwrap_or(Est::bare(f64::NAN)),
                re2: pick(&|c| Some(c.re2)).unwrap_or(Est::bare(f64::NAN)),
                tau_g: pick(&|c| c.tau_g),
                d: pick(&|c| c.d_l),
                d_inf: pick(&|c| c.d_inf),
                nu_sk: pick(&|c| c.nu_sk),
                nu_sk_ideal: pick(&|c| c.nu_sk_ideal),
                rouse,
            }
        })
        .collect()
}

/// Exponents across chain lengths: weighted log-log straight-line fits with the
/// per-length statistical errors propagated into the slope's
/// ([`est::weighted_power_law`], [`Method::Propagated`]); no error
/// ([`Method::None`]) when an input has none. `None` with fewer than two
/// lengths.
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

/// The exponent of a power law `y ~ x^e` through the estimates.
fn slope(x: &[f64], y: &[Est]) -> Option<Est> {
    est::weighted_power_law(x, y).map(|l| l.b)
}

/// The exponents of [`Scaling`] from the groups.
pub fn scaling(g: &[Group]) -> Scaling {
    let n: Vec<f64> = g.iter().map(|g| g.beads as f64).collect();
    let pairs = |f: &dyn Fn(&Group) -> Option<Est>| -> (Vec<f64>, Vec<Est>) {
        g.iter()
            .filter_map(|gr| f(gr).map(|e| (gr.beads as f64, e)))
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
                tp.push(*t);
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
            est::nu_from_size(&n, &g.iter().map(|g| g.rg2).collect::<Vec<_>>())
        } else {
            None
        },
        nu_re: if distinct(&n) {
            est::nu_from_size(&n, &g.iter().map(|g| g.re2).collect::<Vec<_>>())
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
