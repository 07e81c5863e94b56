//! The optional `[walls]` and `[shear]` sections: from the file to the core's
//! `Walls` and `LeesEdwards`, with the rules across keys that the core would
//! otherwise refuse later (a wall kind in use by the fluid, a surface off the
//! lattice, shear with walls or in too short a box) named by key, value and range.

use super::{ShearT, Source, WallsT};
use crate::error::Result;
use crate::keys;
use sdpd::scene::Lattice;
use sdpd::{LeesEdwards, Real, Walls};

/// A real checked against the rule of `path`.
fn real(src: &Source, path: &str, v: f64) -> Result<Real> {
    keys::check_real(path, v)
        .map(|v| v as Real)
        .map_err(|m| src.bad(path, m))
}

/// The wall kind: in use, and neither the solvent's nor (with chains) the beads'.
fn wall_kind(src: &Source, w: &WallsT, kinds: u8, lattice: &Lattice) -> Result<u8> {
    let k = w.kind;
    let clash = k == lattice.solvent_kind || (lattice.chains > 0 && k == lattice.bead_kind);
    if k >= kinds || clash {
        return Err(src.bad(
            "walls.kind",
            format!(
                "walls.kind = {k} is out of range: allowed 0 to particles.kinds - 1 = {} other than particles.solvent_kind = {}{}",
                kinds.saturating_sub(1),
                lattice.solvent_kind,
                if lattice.chains > 0 {
                    format!(" and particles.bead_kind = {}", lattice.bead_kind)
                } else {
                    String::new()
                }
            ),
        ));
    }
    Ok(k)
}

/// A wall surface `y` on a lattice plane (a whole number of `dx`), the core's test.
fn on_lattice(src: &Source, path: &str, y: Real, dx: Real) -> Result<Real> {
    let planes = y / dx;
    if (planes - planes.round()).abs() > 1e-6 * planes.abs() {
        return Err(src.bad(
            path,
            format!(
                "{path} = {} is not on a lattice plane: allowed a whole number of box.dx = {} ({})",
                crate::number::real(y),
                crate::number::real(dx),
                keys::allowed(path)
            ),
        ));
    }
    Ok(y)
}

/// The core's walls of a `[walls]` section (its other ranges: `Params::new`).
pub(super) fn walls(
    src: &Source,
    w: Option<&WallsT>,
    kinds: u8,
    lattice: &Lattice,
) -> Result<Option<Walls>> {
    let Some(w) = w else {
        return Ok(None);
    };
    let lo = real(src, "walls.lo", w.lo)?;
    let hi = real(src, "walls.hi", w.hi)?;
    Ok(Some(Walls {
        kind: wall_kind(src, w, kinds, lattice)?,
        lo: on_lattice(src, "walls.lo", lo, lattice.dx)?,
        hi: on_lattice(src, "walls.hi", hi, lattice.dx)?,
        u_lo: real(src, "walls.u_lo", w.u_lo)?,
        u_hi: real(src, "walls.u_hi", w.u_hi)?,
        extrapolate: w.extrapolate,
        repulsion: real(src, "walls.repulsion", w.repulsion)?,
    }))
}

/// The core's Lees-Edwards shear of a `[shear]` section: not with walls, and with
/// at least 4 supports along x.
pub(super) fn shear(
    src: &Source,
    s: Option<&ShearT>,
    walls: bool,
    box_x: Real,
    support: Real,
) -> Result<Option<LeesEdwards>> {
    let Some(s) = s else {
        return Ok(None);
    };
    let p = "shear.gamma_dot";
    let gamma_dot = real(src, p, s.gamma_dot)?;
    if walls {
        return Err(src.bad(
            p,
            format!(
                "{p} = {} with a [walls] section: allowed [shear] only without walls (drive a walled flow by walls.u_lo and walls.u_hi)",
                crate::number::real(gamma_dot)
            ),
        ));
    }
    if (box_x / support).floor() < 4.0 {
        let need = (4.0 * support as f64).ceil();
        return Err(src.bad(
            "box.n[0]",
            format!(
                "box.n[0] * box.dx = {} is too short for {p}: allowed box.n[0] * box.dx >= 4 * kernel.support = {} under Lees-Edwards shear (about {need} or more)",
                crate::number::real(box_x),
                crate::number::num(4.0 * support as f64)
            ),
        ));
    }
    Ok(Some(LeesEdwards { gamma_dot }))
}
