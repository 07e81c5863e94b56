//! The steady Lees-Edwards shear of one trace: the shear viscosity
//! `eta(gamma_dot)` and the normal-stress differences `N1`, `N2` from the
//! Irving-Kirkwood slab stresses of `/profiles`.
//!
//! Sign conventions (those of the trace, docs/model.md section 9): the stress is
//! `sigma = -(K + W) / V`, minus the pressure tensor, so `tau_xy = sigma_yx` is
//! positive for a positive shear rate in a Newtonian fluid; `N1 = sigma_xx -
//! sigma_yy`, `N2 = sigma_yy - sigma_zz`.

use super::super::data::{Prof, TraceData};
use super::super::estimate::{self as est, BLOCKS, Est};
use serde::Serialize;

/// Shear viscosity and normal-stress differences of a Lees-Edwards trace.
#[derive(Clone, Debug, Serialize)]
pub struct ShearResult {
    /// The scene's `shear.gamma_dot`.
    pub gamma_dot_imposed: f64,
    /// The slope of a straight-line fit of `v_x` against `y` over the slabs: the
    /// block average over time of the slope of each profile (the slope of the
    /// time-averaged profile).
    pub gamma_dot_measured: Est,
    /// Root-mean-square deviation of the time-averaged `v_x(y)` from its fit,
    /// over `|gamma_dot_measured| Ly / 2` (0 for a linear profile).
    pub nonlinearity: f64,
    /// `tau_xy / gamma_dot_imposed`: under Lees-Edwards the box-averaged velocity
    /// gradient is the imposed rate at every instant, while a straight-line fit to
    /// a profile still curved by the start-up is not; the error is `tau_xy`'s.
    pub eta: Est,
    /// The mean of `tau_xy` over the slabs (the volume average), block-averaged
    /// over time.
    pub tau_xy: Est,
    /// The volume average of `N1 = sigma_xx - sigma_yy`, block-averaged.
    pub n1: Est,
    /// The volume average of `N2 = sigma_yy - sigma_zz`, block-averaged; `None`
    /// in 2D, where `sigma_zz = 0` and the column is `sigma_yy`.
    pub n2: Option<Est>,
    /// Slabs of the profiles.
    pub slabs: usize,
    /// Profiles used (after the skip).
    pub profiles: usize,
}

/// Why a Lees-Edwards trace has no [`ShearResult`].
pub const NO_STRESS: &str = "its profiles have no stress columns (output.stress = false): rerun with --set output.stress=true for shear_viscosity";

/// The volume average over the slabs of a column, one value per profile;
/// `None` when a profile lacks the column.
fn slab_means(
    prof: &[&Prof],
    col: fn(&crate::trace::StressColumns) -> &Vec<f64>,
) -> Option<Vec<f64>> {
    prof.iter()
        .map(|p| {
            let c = col(p.stress.as_ref()?);
            (!c.is_empty()).then(|| est::mean(c))
        })
        .collect()
}

/// The slope of `v_x` against `y` of each profile; `None` when one has fewer
/// than two slabs.
fn slopes(prof: &[&Prof]) -> Option<Vec<f64>> {
    prof.iter()
        .map(|p| est::linear_fit(&p.y, &p.vx).map(|l| l.b.value))
        .collect()
}

/// The rms deviation of the time-averaged profile from its straight-line fit,
/// over `|slope| Ly / 2`.
fn nonlinearity(prof: &[&Prof], ly: f64) -> f64 {
    let y = &prof[0].y;
    let vx: Vec<f64> = (0..y.len())
        .map(|k| {
            est::mean(
                &prof
                    .iter()
                    .filter_map(|p| p.vx.get(k).copied())
                    .collect::<Vec<_>>(),
            )
        })
        .collect();
    let Some(fit) = est::linear_fit(y, &vx) else {
        return f64::NAN;
    };
    let (a, b) = (fit.a.value, fit.b.value);
    let ss: f64 = y
        .iter()
        .zip(&vx)
        .map(|(yy, v)| {
            let r = v - a - b * yy;
            r * r
        })
        .sum();
    (ss / y.len() as f64).sqrt() / (b.abs() * ly / 2.0)
}

/// The shear measurements of the profiles `prof` (the skip already dropped)
/// under the imposed `gamma_dot`: `Err` with the reason when the profiles
/// cannot give them (no stress columns, too few profiles or slabs).
pub(super) fn shear(t: &TraceData, prof: &[&Prof], gamma_dot: f64) -> Result<ShearResult, String> {
    if prof.len() < 2 {
        return Err(format!(
            "{} profiles after the skip: allowed at least 2",
            prof.len()
        ));
    }
    let slabs = prof[0].y.len();
    if slabs < 2
        || prof
            .iter()
            .any(|p| p.y.len() != slabs || p.vx.len() != slabs)
    {
        return Err("profiles of fewer than 2 slabs or of varying slabs".into());
    }
    let (Some(tau), Some(n1), Some(n2)) = (
        slab_means(prof, |s| &s.tau_xy),
        slab_means(prof, |s| &s.n1),
        slab_means(prof, |s| &s.n2),
    ) else {
        return Err(NO_STRESS.into());
    };
    let Some(gd) = slopes(prof) else {
        return Err("a profile without a v_x slope".into());
    };
    let gamma_dot_measured = est::block_average(&gd, BLOCKS);
    let tau_xy = est::block_average(&tau, BLOCKS);
    let ly = t.spec.config.box_len[1] as f64;
    Ok(ShearResult {
        gamma_dot_imposed: gamma_dot,
        gamma_dot_measured,
        nonlinearity: nonlinearity(prof, ly),
        eta: Est::new(
            tau_xy.value / gamma_dot,
            tau_xy.err / gamma_dot.abs(),
            tau_xy.method,
        ),
        tau_xy,
        n1: est::block_average(&n1, BLOCKS),
        n2: (t.spec.config.dim == 3).then(|| est::block_average(&n2, BLOCKS)),
        slabs,
        profiles: prof.len(),
    })
}
