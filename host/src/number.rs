//! Numbers as text: floats written so they parse back to the same bits (scene
//! files, metadata) and short or full forms for messages. It imports nothing from
//! the crate, so every module may use it.

use sdpd::Real;

/// A float as TOML that parses back to exactly `x`. Rust's `Debug` always writes
/// a fraction or an exponent, so TOML reads it as a float.
pub fn real(x: Real) -> String {
    let short = format!("{x:?}");
    if short.parse::<f64>().map(|v| v as Real) == Ok(x) {
        return short;
    }
    format!("{:?}", x as f64)
}

/// A number for messages: at most 6 significant digits ([`num`]).
pub fn short(x: f64) -> String {
    let s = format!("{x:.6e}");
    let v: f64 = s.parse().unwrap_or(x);
    num(v)
}

/// A number for messages, in full (it parses back to `x`): plain when its
/// magnitude is in [1e-4, 1e6) or zero, else in scientific notation (`1e-300`,
/// not three hundred digits).
///
/// ```
/// assert_eq!(sdpd_cli::number::num(0.25), "0.25");
/// assert_eq!(sdpd_cli::number::num(1e-300), "1e-300");
/// assert_eq!(sdpd_cli::number::num(f64::NEG_INFINITY), "-inf");
/// assert_eq!(sdpd_cli::number::num(1e308), "1e308");
/// ```
pub fn num(x: f64) -> String {
    let a = if x < 0.0 { -x } else { x };
    if a == 0.0 || !x.is_finite() || (1e-4..1e6).contains(&a) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

/// How [`with_error`] writes a value and its standard error.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ErrorStyle {
    /// Digits after the point of the value (of its mantissa when scientific).
    pub digits: usize,
    /// Digits after the point of the error.
    pub err_digits: usize,
    /// Scientific notation (`1.2340e3`) rather than fixed (`1234.0000`).
    pub scientific: bool,
    /// What stands between the value and its error, e.g. `" ± "` or `" +- "`.
    pub sep: &'static str,
}

/// `value`, its separator and `err` in the style `s`; the value alone when the
/// error is not finite (it could not be estimated).
///
/// ```
/// use sdpd_cli::number::{ErrorStyle, with_error};
/// let s = ErrorStyle { digits: 3, err_digits: 1, scientific: true, sep: " +- " };
/// assert_eq!(with_error(1.0e-3, 1.0e-4, s), "1.000e-3 +- 1.0e-4");
/// assert_eq!(with_error(1.0e-3, f64::NAN, s), "1.000e-3");
/// let fixed = ErrorStyle { digits: 4, err_digits: 4, scientific: false, sep: " ± " };
/// assert_eq!(with_error(0.99876, 0.0012, fixed), "0.9988 ± 0.0012");
/// ```
pub fn with_error(value: f64, err: f64, s: ErrorStyle) -> String {
    let show = |x: f64, d: usize| {
        if s.scientific {
            format!("{x:.d$e}")
        } else {
            format!("{x:.d$}")
        }
    };
    if err.is_finite() {
        format!(
            "{}{}{}",
            show(value, s.digits),
            s.sep,
            show(err, s.err_digits)
        )
    } else {
        show(value, s.digits)
    }
}
