//! Warnings on a report whose numbers should not be read as results: a fitted
//! Flory exponent outside its physical range, an `S(k)` window that gives an
//! ideal chain far from its 1/2, or seeds of one chain length that disagree
//! beyond their errors.

use super::estimate::Est;
use super::measure::{ChainResult, Group, Scaling, TraceResult};
use crate::number::{ErrorStyle, with_error};

/// The range a fitted Flory exponent `nu` may take: above 1 a chain is longer
/// than stretched, well below 1/3 (a collapsed globule in 3D) it is no coil.
pub const NU_RANGE: (f64, f64) = (0.25, 1.0);

/// Seeds disagree when their spread is above this many combined standard errors.
pub const SIGMAS: f64 = 3.0;

/// Seeds of a quantity without errors disagree above this ratio of max to min.
pub const RATIO: f64 = 2.0;

/// What an unphysical exponent or a seed disagreement usually means.
const MEANING: &str =
    "the runs are too short, have too few samples, or the box is too small for the chains";

/// An exponent with its error, fixed point.
const FIXED: ErrorStyle = ErrorStyle {
    digits: 3,
    err_digits: 2,
    scientific: false,
    sep: " +- ",
};

/// A value of any magnitude with its error, scientific.
const SCIENTIFIC: ErrorStyle = ErrorStyle {
    digits: 3,
    err_digits: 1,
    scientific: true,
    sep: " +- ",
};

/// `x` with its error, fixed point.
fn show(x: &Est) -> String {
    with_error(x.value, x.err, FIXED)
}

/// `x` with its error, scientific.
fn show_e(x: &Est) -> String {
    with_error(x.value, x.err, SCIENTIFIC)
}

/// A warning when the exponent `nu` called `name` is outside [`NU_RANGE`].
pub fn exponent(name: &str, nu: Option<Est>) -> Option<String> {
    let nu = nu?;
    let (lo, hi) = NU_RANGE;
    if !nu.value.is_finite() || (lo..=hi).contains(&nu.value) {
        return None;
    }
    Some(format!(
        "{name} = {} is outside the physical range [{lo}, {hi}] of a Flory exponent: {MEANING}; it is no measurement of nu",
        show(&nu)
    ))
}

/// A warning when the per-seed values `(seed, estimate)` of the quantity `name`
/// at `beads` per chain disagree: the extremes farther apart than [`SIGMAS`]
/// combined standard errors, or, without finite errors, a ratio above [`RATIO`].
pub fn seeds(name: &str, beads: u32, runs: &[(u64, Est)]) -> Option<String> {
    let runs: Vec<&(u64, Est)> = runs.iter().filter(|r| r.1.value.is_finite()).collect();
    let lo = runs.iter().min_by(|a, b| a.1.value.total_cmp(&b.1.value))?;
    let hi = runs.iter().max_by(|a, b| a.1.value.total_cmp(&b.1.value))?;
    if runs.len() < 2 {
        return None;
    }
    let (a, b) = (lo.1, hi.1);
    let combined = (a.err * a.err + b.err * b.err).sqrt();
    let beyond = if combined.is_finite() && combined > 0.0 {
        b.value - a.value > SIGMAS * combined
    } else if a.value > 0.0 {
        b.value / a.value > RATIO
    } else {
        false
    };
    if !beyond {
        return None;
    }
    let how = if combined.is_finite() && combined > 0.0 {
        format!(
            "{:.1} times their combined standard error",
            (b.value - a.value) / combined
        )
    } else {
        format!("a factor {:.2}", b.value / a.value)
    };
    Some(format!(
        "N = {beads}: {name} differs between seeds by {how} (seed {}: {}, seed {}: {}): {MEANING}; the combined value and its error understate the uncertainty",
        lo.0,
        show_e(&a),
        hi.0,
        show_e(&b)
    ))
}

/// Measured and imposed shear rates disagree above this fraction.
pub const SHEAR_RATE_TOLERANCE: f64 = 0.05;

/// A warning for a Lees-Edwards trace: why it has no `shear_viscosity`, or that
/// its measured shear rate is off the imposed one (the flow is not yet steady,
/// or not linear).
pub fn shear(t: &TraceResult) -> Option<String> {
    if let Some(why) = &t.shear_missing {
        return Some(format!(
            "trace {}: a Lees-Edwards scene but no shear_viscosity: {why}",
            t.path
        ));
    }
    let s = t.shear_viscosity.as_ref()?;
    let off = s.gamma_dot_measured.value / s.gamma_dot_imposed - 1.0;
    if off.abs() <= SHEAR_RATE_TOLERANCE && s.nonlinearity <= SHEAR_RATE_TOLERANCE {
        return None;
    }
    Some(format!(
        "trace {}: the measured shear rate {} is {:+.1}% off the imposed {:.4e} and the profile deviates from a line by {:.1}% of gamma_dot Ly/2: the flow is not steady and linear (skip more of the start-up); eta is tau_xy over the measured rate",
        t.path,
        show_e(&s.gamma_dot_measured),
        100.0 * off,
        s.gamma_dot_imposed,
        100.0 * s.nonlinearity
    ))
}

/// The ideal chain's value of the `S(k)` window fit farther than this from 1/2
/// means the window of that chain length measures the crossover, not the law.
pub const SK_WINDOW_BIAS: f64 = 0.05;

/// A warning when the `S(k)` window of `beads` per chain is biased: the ideal
/// chain of the same `N` and `Rg` gives `ideal`, farther than [`SK_WINDOW_BIAS`]
/// from its `nu` of 1/2, so the measured `nu` is read against `ideal`.
pub fn sk_window(beads: u32, nu: Option<Est>, ideal: Option<Est>) -> Option<String> {
    let (nu, ideal) = (nu?, ideal?.value);
    if !nu.value.is_finite() || !ideal.is_finite() || (ideal - 0.5).abs() <= SK_WINDOW_BIAS {
        return None;
    }
    let side = if nu.value < ideal {
        "below it: swollen"
    } else {
        "above it: more compact than ideal"
    };
    Some(format!(
        "N = {beads}: nu(S(k)) = {} on a window where the ideal chain of the same N and Rg (nu = 1/2) gives {ideal:.3}: at this length 1/Rg < k < 1/b lies in the Guinier crossover rather than in the power law, so the fit is no measurement of nu; read it against the ideal chain's value ({side})",
        show(&nu)
    ))
}

/// Every warning of a report.
pub fn warnings(traces: &[TraceResult], groups: &[Group], scaling: &Scaling) -> Vec<String> {
    let mut w: Vec<String> = traces.iter().filter_map(shear).collect();
    w.extend(exponent("nu(Rg)", scaling.nu_rg));
    w.extend(exponent("nu(Re)", scaling.nu_re));
    for g in groups {
        w.extend(
            sk_window(g.beads, g.nu_sk, g.nu_sk_ideal)
                .or_else(|| exponent(&format!("N = {}: nu(S(k))", g.beads), g.nu_sk)),
        );
    }
    type Pick = fn(&ChainResult) -> Option<Est>;
    let quantities: [(&str, Pick); 5] = [
        ("<Rg^2>", |c| Some(c.rg2)),
        ("<Re^2>", |c| Some(c.re2)),
        ("tau_G", |c| c.tau_g),
        ("D_L", |c| c.d_l),
        ("D_inf", |c| c.d_inf),
    ];
    for g in groups {
        for (name, pick) in quantities {
            let runs: Vec<(u64, Est)> = traces
                .iter()
                .filter_map(|t| t.chain.as_ref().map(|c| (t.seed, c)))
                .filter(|(_, c)| c.beads == g.beads)
                .filter_map(|(s, c)| pick(c).map(|e| (s, e)))
                .collect();
            w.extend(seeds(name, g.beads, &runs));
        }
    }
    w
}

#[cfg(test)]
mod tests {
    use super::super::estimate::Method;
    use super::*;

    #[test]
    fn an_exponent_above_one_warns() {
        let w = exponent("nu(Rg)", Some(Est::new(1.12, 0.10, Method::Runs(2)))).expect("warns");
        assert!(w.starts_with("nu(Rg) = 1.120 +- 0.10 is outside"), "{w}");
        assert!(w.contains("too short"), "{w}");
        assert!(exponent("nu(Re)", Some(Est::new(0.2, f64::NAN, Method::Runs(2)))).is_some());
        assert!(exponent("nu(Rg)", Some(Est::new(0.59, 0.02, Method::Runs(2)))).is_none());
        assert!(
            exponent(
                "nu(Rg)",
                Some(Est::new(f64::NAN, f64::NAN, Method::Runs(2)))
            )
            .is_none()
        );
        assert!(exponent("nu(Rg)", None).is_none());
    }

    #[test]
    fn a_biased_sk_window_warns_against_the_ideal_chain() {
        let nu = Some(Est::new(1.09, 0.03, Method::Runs(4)));
        let ideal = Some(Est::bare(1.15));
        let w = sk_window(20, nu, ideal).expect("warns");
        assert!(w.starts_with("N = 20: nu(S(k)) = 1.090 +- 0.03 on a window where the ideal chain of the same N and Rg (nu = 1/2) gives 1.150"), "{w}");
        assert!(w.contains("(below it: swollen)"), "{w}");
        let above = sk_window(20, Some(Est::new(1.2, 0.03, Method::Runs(4))), ideal).unwrap();
        assert!(above.contains("(above it: more compact"), "{above}");
        // A window that gives an ideal chain its 1/2 within the bias: no warning,
        // nor without the reference or the value.
        assert!(
            sk_window(
                400,
                Some(Est::new(0.6, 0.02, Method::Runs(4))),
                Some(Est::bare(0.54))
            )
            .is_none()
        );
        assert!(sk_window(20, nu, None).is_none());
        assert!(sk_window(20, None, ideal).is_none());
    }

    #[test]
    fn seeds_apart_beyond_their_errors_warn() {
        // D of N = 16 about 3x apart with small errors.
        let apart = [
            (1, Est::new(1.0e-3, 1.0e-4, Method::Runs(2))),
            (2, Est::new(3.1e-3, 2.0e-4, Method::Runs(2))),
        ];
        let w = seeds("D_inf", 16, &apart).expect("warns");
        assert!(
            w.starts_with("N = 16: D_inf differs between seeds by 9.4 times"),
            "{w}"
        );
        assert!(
            w.contains("seed 1: 1.000e-3 +- 1.0e-4, seed 2: 3.100e-3"),
            "{w}"
        );
        // Within three combined errors: no warning.
        let close = [
            (1, Est::new(1.0, 0.1, Method::Runs(2))),
            (2, Est::new(1.3, 0.1, Method::Runs(2))),
            (3, Est::new(1.1, 0.1, Method::Runs(2))),
        ];
        assert!(seeds("<Rg^2>", 8, &close).is_none());
        // Without errors: a factor above 2 warns, below does not.
        let nan = f64::NAN;
        let far = [
            (1, Est::new(1.0, nan, Method::Runs(2))),
            (2, Est::new(2.5, nan, Method::Runs(2))),
        ];
        assert!(
            seeds("tau_G", 8, &far)
                .expect("warns")
                .contains("a factor 2.50")
        );
        let near = [
            (1, Est::new(1.0, nan, Method::Runs(2))),
            (2, Est::new(1.5, nan, Method::Runs(2))),
        ];
        assert!(seeds("tau_G", 8, &near).is_none());
        // One seed: nothing to compare.
        assert!(seeds("D_L", 8, &apart[..1]).is_none());
    }
}
