//! Estimators on time series (f64): the value-with-error type and block averages
//! here; mean-square displacement, diffusion coefficient, autocorrelations and
//! relaxation times in [`series`]; straight-line and power-law fits in [`fit`];
//! the reverse-Poiseuille power-law profile fit and the rheology of slab profiles
//! in [`profile`]; the errors of fitted estimates from chain groups or time
//! blocks in [`split`]. Every function is plain data in, plain data out; none knows
//! about traces.

pub mod fit;
pub mod method;
pub mod profile;
#[cfg(test)]
pub mod rng;
pub mod series;
pub mod split;

pub use fit::{
    Line, linear_fit, nu_from_size, nu_from_sk, nu_sk_ideal, power_law, weighted_fit,
    weighted_power_law,
};
pub use method::Method;
pub use profile::{Rheo, RpfFit, peaks, rheology, rpf_fit, rpf_shape, shear_rate};
pub use series::{
    Diffusion, GROUPS, autocorr, autocorr_vec, diffusion, diffusion_of, fit_lags, fit_msd, msd,
    relaxation_time, scatter, unwrap,
};
pub use split::{MIN_GROUPS, TIME_BLOCKS, block_fit, mean_profile, split_error};

use serde::Serialize;

/// The exact answers the estimates are checked against live in the core, with
/// their formulas; the analyses reach them through this module too.
pub use sdpd::analytic::{finite_box, rpf_kappa, rpf_tau_xy};

/// A value with its standard error and how that error was found.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Est {
    /// Value.
    pub value: f64,
    /// Standard error (NaN when it cannot be estimated, e.g. from one sample).
    pub err: f64,
    /// How `err` was estimated.
    pub method: Method,
}

impl Est {
    /// `value ± err`, the error found by `method`.
    pub fn new(value: f64, err: f64, method: Method) -> Self {
        Est { value, err, method }
    }

    /// A value without an error.
    pub fn bare(value: f64) -> Self {
        Est::new(value, f64::NAN, Method::None)
    }

    /// The same estimate scaled by `k` (value and error).
    pub fn scaled(self, k: f64) -> Self {
        Est::new(self.value * k, self.err * k, self.method)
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
        return Est::bare(m);
    }
    let len = x.len() / nb;
    let bm: Vec<f64> = (0..nb).map(|b| mean(&x[b * len..(b + 1) * len])).collect();
    let mb = mean(&bm);
    let var = bm.iter().map(|v| (v - mb) * (v - mb)).sum::<f64>() / (nb - 1) as f64;
    Est::new(m, (var / nb as f64).sqrt(), Method::Blocks(nb))
}

/// Default number of blocks of [`block_average`].
pub const BLOCKS: usize = 10;

#[cfg(test)]
mod tests {
    use super::rng::Rng;
    use super::*;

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
}
