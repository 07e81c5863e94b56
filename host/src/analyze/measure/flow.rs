//! The reverse-Poiseuille measurements of one trace: velocity, density and
//! stress profiles, the power-law fit, the momentum balance and the rheology.

use super::super::data::{Prof, TraceData};
use super::super::estimate::{self as est, BLOCKS, Est, Rheo, RpfFit};
use super::transpose;
use crate::trace::StressColumns;
use serde::Serialize;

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
    /// The count density of mass `N m / V`: the mean over the slabs of each
    /// kind's number density times its mass, summed over kinds (`rho0` by
    /// construction of a lattice scene). It is the `rho` of `rho g`, the body
    /// force per volume, so it enters `kappa`, the Newtonian `v_max` and the
    /// imposed `tau_xy`.
    pub number_mass_density: f64,
    /// The particles per volume `N / V` (the mean over the slabs of the number
    /// densities, summed over kinds).
    pub number_density_total: f64,
    /// Time-averaged `v_x` per slab (block errors).
    pub vx: Vec<Est>,
    /// Newtonian `v_max = rho g L^2 / (32 eta)` with the scene's `eta` and `rho`
    /// the [`FlowResult::number_mass_density`].
    pub newtonian_vmax: f64,
    /// Power-law fit (docs/model.md section 8) of the time-averaged profile,
    /// errors from block averaging in time of the fits.
    pub fit: Option<RpfFit>,
    /// Time-averaged number density (count over slab volume) per kind per slab,
    /// `number_density[kind][slab]`.
    pub number_density: Vec<Vec<Est>>,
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
    /// Slope of `tau_xy` against `y` on the lower half (imposed: `-rho g`), its
    /// error from block averaging in time of the slope.
    pub slope_lower: Est,
    /// `-rho g`.
    pub slope_imposed: f64,
}

/// The block average over time of each column of the rows; `None` when a row
/// is missing.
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

/// The values of the estimates.
fn values(x: &[Est]) -> Vec<f64> {
    x.iter().map(|e| e.value).collect()
}

/// The power-law fit of the time-averaged `v_x` profile of `rows[t][slab]`,
/// the errors of `p`, `Vc` and `kappa` from block averaging in time: the
/// scatter of the fits of [`BLOCKS`] consecutive blocks' profiles over
/// `sqrt(nb)` ([`est::block_fit`]; none with too few profiles or a failed
/// block fit). The slabs of a time-averaged profile are correlated, so the
/// fit's residuals are no error.
fn rpf_blocks(y: &[f64], rows: &[Vec<f64>], l: f64, rho_g: f64) -> Option<RpfFit> {
    // The rms residual rides along: its value is the whole profile's fit's.
    let [p, vc, kappa, rms] = est::block_fit(rows, BLOCKS, |v| {
        est::rpf_fit(y, v, l, rho_g).map(|f| [f.p.value, f.vc.value, f.kappa.value, f.rms])
    })?;
    Some(RpfFit {
        p,
        vc,
        kappa,
        rms: rms.value,
    })
}

/// The flow measurements of the profiles `prof` (the skip already dropped)
/// under the body acceleration `g`.
pub(super) fn flow(t: &TraceData, prof: &[&Prof], g: f64) -> FlowResult {
    let cfg = &t.spec.config;
    let y = prof[0].y.clone();
    let ns = y.len();
    let l = cfg.box_len[1] as f64;
    let w = l / ns as f64;
    let vx = columns(&prof.iter().map(|p| Some(&p.vx)).collect::<Vec<_>>()).unwrap_or_default();
    let kinds = cfg.kinds as usize;
    let number_density: Vec<Vec<Est>> = (0..kinds)
        .map(|k| {
            columns(
                &prof
                    .iter()
                    .map(|p| p.number_density.get(k))
                    .collect::<Vec<_>>(),
            )
            .unwrap_or_default()
        })
        .collect();
    let number_density_total: f64 = number_density.iter().map(|d| est::mean(&values(d))).sum();
    let rho: f64 = number_density
        .iter()
        .enumerate()
        .map(|(k, d)| cfg.masses[k] as f64 * est::mean(&values(d)))
        .sum();
    let rho_g = rho * g;
    let vx_rows: Vec<Vec<f64>> = prof.iter().map(|p| p.vx.clone()).collect();
    let fit = rpf_blocks(&y, &vx_rows, l, rho_g);
    let newtonian_vmax = if cfg.eta > 0.0 {
        rho_g * l * l / (32.0 * cfg.eta as f64)
    } else {
        f64::NAN
    };
    let bead = t.spec.lattice.bead_kind as usize;
    let bead_peaks = if t.spec.lattice.chains > 0 && bead < number_density.len() {
        let d = values(&number_density[bead]);
        let m = est::mean(&d);
        est::peaks(&d, 0.05)
            .into_iter()
            .filter(|&(i, v)| {
                let err = number_density[bead][i].err;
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
        let tau_rows: Vec<Vec<f64>> = prof
            .iter()
            .filter_map(|p| p.stress.as_ref())
            .map(|s| {
                lower
                    .iter()
                    .filter_map(|&i| s.tau_xy.get(i).copied())
                    .collect()
            })
            .collect();
        // The slope over the slabs of each time block: its scatter is the error.
        if let Some([slope]) = est::block_fit(&tau_rows, BLOCKS, |t| {
            est::linear_fit(&ly, t).map(|f| [f.b.value])
        }) {
            balance = Some(Balance {
                scale,
                rms_deviation: rms,
                relative: rms / scale,
                slope_lower: slope,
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
        number_mass_density: rho,
        number_density_total,
        vx,
        newtonian_vmax,
        fit,
        number_density,
        bead_peaks,
        tau_xy,
        n1,
        n2,
        sigma_diag,
        balance,
        rheology,
    }
}
