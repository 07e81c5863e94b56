//! How the error of an estimate was found: every error `analyze` reports names
//! its method (`method` next to `err` in the JSON).

use serde::{Serialize, Serializer};

/// How the error of an [`super::Est`] was estimated.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// No error: too few samples or groups to estimate one.
    None,
    /// Block averaging over time: the scatter of the means (or of the same fit)
    /// of `n` consecutive blocks.
    Blocks(usize),
    /// The scatter of the estimates of `n` independent groups of tracers
    /// (chains or particles), each group estimated as the whole is.
    Groups(usize),
    /// Combined over `n` independent runs (seeds): the larger of their scatter
    /// and their propagated errors.
    Runs(usize),
    /// Propagated from the errors of the inputs.
    Propagated,
    /// The residuals of a least-squares fit over `n` points taken as
    /// independent. No reported estimate has it: the slabs of a time-averaged
    /// profile are correlated (their fits take block errors), and the exponents
    /// across chain lengths propagate the lengths' errors.
    Fit(usize),
    /// The residuals of a least-squares fit over `n` correlated points (the
    /// lags of one correlation function or one MSD, the wave numbers of one
    /// `S(k)`): not a statistical error of the estimate, so the summary shows no
    /// `±` for it.
    CorrelatedFit(usize),
}

impl Method {
    /// Whether the error is a statistical error of the estimate (the summary
    /// prints it after `±`).
    pub fn statistical(self) -> bool {
        !matches!(self, Method::None | Method::CorrelatedFit(_))
    }

    /// The method in words, as the JSON writes it.
    pub fn describe(self) -> String {
        match self {
            Method::None => "none".into(),
            Method::Blocks(n) => format!("block averaging, {n} blocks"),
            Method::Groups(n) => format!("scatter of {n} independent tracer groups"),
            Method::Runs(n) => format!("combined over {n} runs"),
            Method::Propagated => "propagated".into(),
            Method::Fit(n) => format!("fit residuals, {n} independent points"),
            Method::CorrelatedFit(n) => {
                format!("fit residuals, {n} correlated points (not a statistical error)")
            }
        }
    }
}

impl Serialize for Method {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(&self.describe())
    }
}
