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
