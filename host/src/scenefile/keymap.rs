//! The core's parameter names and errors in terms of scene-file keys: `eta` is
//! `fluid.eta`, and a core range error becomes a message about the key at its
//! line in the file.

use super::{Source, Spec};
use crate::error::Failure;
use sdpd::ParamError;

/// The scene-file key a core parameter name refers to.
pub fn file_key(core_field: &str, spec: &Spec) -> String {
    match core_field {
        "dim" => "dim".into(),
        "dx" => "box.dx".into(),
        "support" => "kernel.support".into(),
        "box.x" => "box.n[0]".into(),
        "box.y" => "box.n[1]".into(),
        "box.z" => "box.n[2]".into(),
        "eos.p0" if spec.eos_c.is_some() => "eos.c".into(),
        "eta" => "fluid.eta".into(),
        "kt" => "fluid.kt".into(),
        "fene.k" => "chains.k".into(),
        "fene.r0" => "chains.r0".into(),
        "kinds" => "particles.kinds".into(),
        "dt" => "time.dt".into(),
        "normals" => "noise.normals".into(),
        "lambda" => "time.lambda".into(),
        "body.gx" => "body.g[0]".into(),
        "body.gy" => "body.g[1]".into(),
        "body.gz" => "body.g[2]".into(),
        f if f.starts_with("mass[") => format!("particles.masses{}", &f[4..]),
        f => f.into(),
    }
}

/// Map a core parameter error onto the scene file's keys.
pub fn param_failure(e: &ParamError, spec: &Spec, src: &Source) -> Failure {
    match *e {
        ParamError::OutOfRange {
            field,
            value,
            allowed,
        } => {
            let key = file_key(field, spec);
            // The core reports the value as f64; show it at the working precision.
            let value = crate::number::real(value as sdpd::Real);
            let shown = if key == "eos.c" {
                format!(
                    "eos.c = {} (eos.p0 = {value})",
                    crate::number::num(spec.eos_c.unwrap_or(0.0) as f64)
                )
            } else {
                format!("{key} = {value}")
            };
            src.bad(&key, format!("{shown} is out of range: allowed {allowed}"))
        }
        ParamError::Unsupported {
            field,
            value,
            allowed,
        } => {
            let key = file_key(field, spec);
            src.bad(
                &key,
                format!("{key} = \"{value}\" is not supported by this build: allowed {allowed}"),
            )
        }
        ParamError::BoxTooSmall {
            axis,
            length,
            support,
        } => {
            let a = axis as usize % 3;
            let need = (3.0 * support / spec.config.dx as f64).ceil();
            let min_len = crate::number::short(3.0 * support);
            src.bad(
                &format!("box.n[{a}]"),
                format!(
                    "box.n[{a}] = {} (length {}) is smaller than the kernel needs: \
                     allowed box.n[{a}] * box.dx >= 3 * kernel.support = {min_len}, i.e. box.n[{a}] >= {}",
                    spec.lattice.n[a],
                    crate::number::num(length),
                    crate::number::num(need),
                ),
            )
        }
    }
}
