//! The report as a human summary ([`summary`]), JSON, CSV tables ([`csv`]) and
//! SVG plots ([`plots`]), and the pieces they share: how a value with its error is
//! written, and the names of a trace's files.

pub mod csv;
pub mod plots;
pub mod summary;

pub use csv::write_csv;
pub use plots::write_plots;
pub use summary::summary;

use super::Report;
use super::estimate::Est;
use super::measure::TraceResult;
use crate::error::{InputContext, Result};
use crate::number::{ErrorStyle, with_error};
use std::path::Path;

/// A value of any magnitude: 4 decimals in scientific notation.
const SCIENTIFIC: ErrorStyle = ErrorStyle {
    digits: 4,
    err_digits: 2,
    scientific: true,
    sep: " ± ",
};

/// A ratio near 1 (a temperature over the set one): 4 decimals.
const RATIO: ErrorStyle = ErrorStyle {
    digits: 4,
    err_digits: 4,
    scientific: false,
    sep: " ± ",
};

/// `x` in the style `s`: `value ± err` when the error is statistical, else the
/// value with the fit's residual error apart (it is no error bar).
fn shown(x: &Est, s: ErrorStyle) -> String {
    if x.method.statistical() {
        return with_error(x.value, x.err, s);
    }
    let v = with_error(x.value, f64::NAN, s);
    if x.err.is_finite() {
        format!("{v} (fit residual {:.1e})", x.err)
    } else {
        v
    }
}

/// `value ± err` in scientific notation (the value alone without a statistical
/// error).
fn e(x: &Est) -> String {
    shown(x, SCIENTIFIC)
}

/// A ratio near 1 with its error.
fn ratio(x: &Est) -> String {
    shown(x, RATIO)
}

/// [`e`], or `n/a`.
fn oe(x: &Option<Est>) -> String {
    x.as_ref().map_or("n/a".to_string(), e)
}

/// The JSON of the report (non-finite numbers are `null`).
pub fn json(r: &Report) -> String {
    serde_json::to_string_pretty(r).expect("the report serialises")
}

/// The name a trace's files start with: its file stem; for segments joined into
/// one run (`a + b + ...`), the first segment's, after its folder's name (the
/// segments of several runs often share file names, e.g. `run/seg-0.mcap`).
fn stem(t: &TraceResult) -> String {
    let first = t.path.split(" + ").next().unwrap_or(&t.path);
    let first = first.split(".mcap").next().unwrap_or(first);
    let p = Path::new(first);
    let name = p
        .file_name()
        .map_or("trace".to_string(), |s| s.to_string_lossy().to_string());
    let folder = p.parent().and_then(|d| d.file_name());
    match folder {
        Some(d) if t.path.contains(" + ") => format!("{}-{name}", d.to_string_lossy()),
        _ => name,
    }
}

/// Write `text` to the file `name` in `dir`.
fn write(dir: &Path, name: &str, text: &str) -> Result<()> {
    let p = dir.join(name);
    std::fs::write(&p, text).input(format!("{}: cannot write", p.display()))
}

/// A number for the CSV tables: scientific, empty when not finite.
fn num(x: f64) -> String {
    if x.is_finite() {
        format!("{x:e}")
    } else {
        String::new()
    }
}
