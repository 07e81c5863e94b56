//! Walls and Lees-Edwards shear in the LAMMPS export (docs/lammps.md, "Walls" and
//! "Lees-Edwards shear"): the lines [`super::lammps::input_file`] and
//! [`super::lammps::data_file`] add for a scene with `[walls]` or `[shear]`, and
//! the wall option LAMMPS cannot express. Only parameters are translated here: the
//! wall law and the boundary are the core's (docs/model.md 6.5, 6.6).

use crate::error::Result;
use crate::scenefile::Source;
use sdpd::{Config, Real};

/// Group of the particles that move under forces: every particle, or the fluid
/// (all but the wall particles) in a walled scene.
pub const FLUID: &str = "sdpd_fluid";
/// Group of the wall particles.
pub const WALL: &str = "sdpd_wall";

fn num(x: Real) -> String {
    format!("{:?}", x as f64)
}

/// The group the body force and the repulsion act on: `all`, or [`FLUID`] with walls.
pub fn movers(c: &Config) -> &'static str {
    if c.walls.is_some() { FLUID } else { "all" }
}

/// Refuse the wall options LAMMPS cannot express: the velocity extrapolation
/// (`walls.extrapolate = true`). Everything else of `[walls]` and `[shear]` is
/// written exactly (the wall particles' density too: see [`walls`]).
pub fn check(c: &Config, src: &Source) -> Result<()> {
    if let Some(w) = c.walls
        && w.extrapolate
    {
        return Err(src.bad(
            "walls.extrapolate",
            "walls.extrapolate = true: cannot export to LAMMPS: sdpd/taitwater/isothermal has no velocity extrapolation into the wall (Morris, Fox & Zhu 1997, sdpd's friction scaled by beta = min(1.5, 1 + d_b/d_a) per fluid-wall pair); without it the no-slip plane lies about 0.6 dx inside each wall instead of 0.2 dx, which changes the effective gap and so every wall-driven flow rate and apparent viscosity: allowed walls.extrapolate = false (in both codes)",
        ));
    }
    Ok(())
}

/// The tilt line of a sheared box in `data.lmp` (LAMMPS's triclinic box, tilt 0 at
/// t = 0 as sdpd's image offset), or nothing.
pub fn tilt_line(c: &Config) -> Option<&'static str> {
    c.shear.map(|_| "0.0 0.0 0.0 xy xz yz")
}

/// Lines right after `read_data`: ghost velocities for a sheared box.
pub fn after_read(c: &Config, l: &mut impl FnMut(&str)) {
    if c.shear.is_some() {
        l(
            "comm_modify     vel yes   # ghosts carry velocities, with the Lees-Edwards jump (fix sph needs it)",
        );
    }
}

/// The wall groups, the frozen wall particles and the repulsion (before `fix sph`).
pub fn walls(c: &Config, l: &mut impl FnMut(&str)) {
    let Some(w) = c.walls else { return };
    let t = w.kind as u32 + 1;
    l(&format!(
        "# walls (docs/model.md 6.5): kind {} = type {t}, the lattice rows below y = {} and from",
        w.kind,
        num(w.lo)
    ));
    l(&format!(
        "# y = {} up, frozen at their wall's velocity ({}, {}) along x (data.lmp). They stay in",
        num(w.hi),
        num(w.u_lo),
        num(w.u_hi)
    ));
    l("# fix sph with their force zeroed: fix sph keeps their velocity estimate (what the pair");
    l(
        "# style's friction sees) at their velocity, moves them with it and integrates their density",
    );
    l(
        "# by the continuity equation, the time derivative of sdpd's summation over every neighbour.",
    );
    l("# LAMMPS has no counterpart of sdpd's safety net (the reflection of a fluid particle past");
    l("# the first wall row); a proper scene never uses it.");
    l(&format!("group           {WALL} type {t}"));
    l(&format!("group           {FLUID} subtract all {WALL}"));
    if w.repulsion > 0.0 {
        let r = 0.5 * c.dx;
        let (lo, hi, a) = (num(w.lo), num(w.hi), num(w.repulsion));
        l(&format!(
            "# repulsion A (1 - 2 d/dx) along the normal on fluid particles within dx/2 = {} of a",
            num(r)
        ));
        l(&format!(
            "# surface (d = y - {lo} or {hi} - y, the lower wall first), A = {a}: sdpd's law, for d < 0 too"
        ));
        let r = num(r);
        l(&format!(
            "variable        sdpd_wall_fy atom {a}*(1-(y-{lo})/{r})*((y-{lo})<{r})-{a}*(1-({hi}-y)/{r})*(({hi}-y)<{r})*((y-{lo})>={r})"
        ));
        l(&format!(
            "fix             sdpd_repulsion {FLUID} addforce 0.0 v_sdpd_wall_fy 0.0"
        ));
    }
    l("");
}

/// The line after `fix sph` that freezes the wall particles (after every other
/// force fix, so that their total force is zero).
pub fn freeze(c: &Config, l: &mut impl FnMut(&str)) {
    if c.walls.is_some() {
        l(&format!(
            "fix             sdpd_frozen {WALL} setforce 0.0 0.0 0.0   # 1/m = 0: no force moves them"
        ));
    }
}

/// Lees-Edwards shear after `fix sph`, and the stress file of a sheared scene.
pub fn shear(c: &Config, l: &mut impl FnMut(&str)) {
    let Some(le) = c.shear else { return };
    let gd = num(le.gamma_dot);
    l("");
    l(&format!(
        "# Lees-Edwards shear (docs/model.md 6.6), gamma_dot = {gd}: the image above the box sits at"
    ));
    l(&format!(
        "# +xy = gamma_dot Ly t along x and moves at +gamma_dot Ly = {}, as sdpd's offset; a particle",
        num(le.gamma_dot * c.box_len[1])
    ));
    l(
        "# crossing y changes v_x by -+gamma_dot Ly (remap v), ghosts carry it (comm_modify vel yes),",
    );
    l("# and fix sph adds it to the velocity estimate the pair style uses. flip yes: when |xy|");
    l("# passes Lx/2 LAMMPS flips it by Lx, the same images (sdpd takes the offset modulo Lx).");
    l(&format!(
        "fix             sdpd_shear all deform 1 xy erate {gd} remap v flip yes"
    ));
    l("");
    l(
        "# every ${every} steps: the virial part of the pressure tensor (all pair forces, friction and",
    );
    l("# noise included; no kinetic part), pxx pyy pzz pxy pxz pyz, into stress.txt. pxy is");
    l("# sum x f_y / V: with this style's non-central friction it is not the shear stress");
    l("# (sdpd's tau_xy, sum y f_x / V); -pxy = eta gamma_dot / 6 (docs/lammps.md)");
    l("compute         sdpd_pw all pressure NULL virial");
    l(
        "fix             sdpd_stress all ave/time ${every} 1 ${every} c_sdpd_pw[1] c_sdpd_pw[2] c_sdpd_pw[3] c_sdpd_pw[4] c_sdpd_pw[5] c_sdpd_pw[6] file stress.txt format \" %.17g\"",
    );
}

/// The profile chunks: box units along y, or reduced (`y/Ly`) in a sheared
/// (triclinic) box, where LAMMPS bins only in reduced units.
pub fn slabs(c: &Config, slabs: u32) -> String {
    if c.shear.is_some() {
        format!(
            "compute         sdpd_slab all chunk/atom bin/1d y 0.0 {} units reduced   # Coord1 = y/Ly",
            num(1.0 / slabs as Real)
        )
    } else {
        format!(
            "compute         sdpd_slab all chunk/atom bin/1d y 0.0 {} units box",
            num(c.box_len[1] / slabs as Real)
        )
    }
}
