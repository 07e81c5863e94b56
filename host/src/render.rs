//! Printing a [`Spec`] back as a complete, commented scene file, and the legacy
//! hash of its physics text. Numbers are written so they parse back to the same bits
//! ([`crate::number::real`]).

use crate::number::real;
use crate::scenefile::{DtRule, Spec};
use sdpd::BodyForce;
use std::fmt::Write as _;

fn choices(path: &str) -> String {
    crate::keys::choices(path).unwrap_or_default()
}

fn s(x: &str) -> String {
    toml::Value::String(x.to_string()).to_string()
}

struct Doc {
    out: String,
    comments: bool,
}

impl Doc {
    fn kv(&mut self, k: &str, v: impl AsRef<str>, comment: &str) {
        let line = format!("{k} = {}", v.as_ref());
        if self.comments && !comment.is_empty() {
            let _ = writeln!(self.out, "{line:<28} # {comment}");
        } else {
            let _ = writeln!(self.out, "{line}");
        }
    }

    fn table(&mut self, name: &str) {
        let _ = writeln!(self.out, "\n[{name}]");
    }

    fn comment(&mut self, c: &str) {
        if self.comments {
            let _ = writeln!(self.out, "# {c}");
        }
    }
}

fn render(spec: &Spec, physics_only: bool) -> String {
    let c = &spec.config;
    let l = &spec.lattice;
    let mut d = Doc {
        out: String::new(),
        comments: !physics_only,
    };
    d.comment(
        "sdpd scene file: every key is required unless marked optional; docs/cli.md lists each",
    );
    d.comment("key with its type, unit and allowed range. Units: L, M, T of the `units` below.");
    if !physics_only {
        d.kv("name", s(&spec.name), "names the outputs: out/<name>.mcap");
        d.kv("about", s(&spec.about), "optional");
    }
    d.kv(
        "units",
        s(spec.units.name()),
        "\"si\" (m, kg, s) or \"reduced\" (dx = m = kT = rho0 = 1)",
    );
    d.kv("dim", c.dim.to_string(), "2 or 3");
    if !physics_only {
        d.kv(
            "steps",
            spec.steps.to_string(),
            "steps of a run (sdpd run --steps overrides)",
        );
    }
    d.kv("seed", c.seed.to_string(), "seed of every random stream");
    if !physics_only {
        match spec.accuracy {
            Some(a) => d.kv(
                "accuracy",
                s(a.name),
                &format!(
                    "optional, {}: fills unset numerics, keys given win",
                    choices("accuracy")
                ),
            ),
            None => d.comment(&format!(
                "{:<26} # optional: {} (docs/tradeoffs.md)",
                "accuracy = \"balanced\"",
                choices("accuracy")
            )),
        }
    }

    d.table("box");
    d.kv(
        "n",
        format!("[{}, {}, {}]", l.n[0], l.n[1], l.n[2]),
        "lattice sites per axis, one particle each; box = n * dx",
    );
    d.kv("dx", real(l.dx), "lattice spacing [L]");
    d.kv(
        "jitter",
        real(l.jitter),
        "random offset per coordinate, fraction of dx, 0 to < 0.5",
    );

    d.table("particles");
    d.kv("kinds", c.kinds.to_string(), "1 to 4");
    let masses: Vec<String> = c.masses[..c.kinds as usize]
        .iter()
        .map(|&m| real(m))
        .collect();
    d.kv(
        "masses",
        format!("[{}]", masses.join(", ")),
        "mass of each kind [M]",
    );
    d.kv("solvent_kind", l.solvent_kind.to_string(), "");
    d.kv("bead_kind", l.bead_kind.to_string(), "");

    d.table("kernel");
    d.kv("kind", s(c.kernel.name()), &choices("kernel.kind"));
    d.kv(
        "support",
        real(c.support),
        "support radius [L]; box >= 3 * support per axis",
    );

    d.table("eos");
    d.comment("p = p0 (rho/rho0)^gamma + b; give p0, or c (sound speed) for p0 = rho0 c^2 / gamma");
    let c_note = match spec.eos_c {
        Some(cs) if !physics_only => format!("from c = {}", real(cs)),
        _ => format!("sound speed c = {:.6}", c.eos.sound_speed()),
    };
    d.kv("p0", real(c.eos.p0), &format!("[M L^-1 T^-2]; {c_note}"));
    d.kv("rho0", real(c.eos.rho0), "reference mass density");
    d.kv("gamma", real(c.eos.gamma), "1 to 16");
    d.kv("b", real(c.eos.b), "background pressure");

    d.table("fluid");
    d.kv("eta", real(c.eta), "shear viscosity, >= 0");
    d.kv(
        "kt",
        real(c.kt),
        "thermal energy kT, >= 0 (0: no noise) [M L^2 T^-2]",
    );

    d.table("noise");
    d.kv("variant", s(c.noise.name()), &choices("noise.variant"));
    d.kv("normals", s(c.normals.name()), &choices("noise.normals"));

    d.table("body");
    match c.body {
        BodyForce::None => d.kv(
            "kind",
            s("none"),
            "\"none\", \"constant\" (g = [gx, gy, gz]) or \"reverse-poiseuille\" (g = number)",
        ),
        BodyForce::Constant(g) => {
            d.kv(
                "kind",
                s("constant"),
                "\"none\", \"constant\" or \"reverse-poiseuille\"",
            );
            d.kv(
                "g",
                format!("[{}, {}, {}]", real(g[0]), real(g[1]), real(g[2])),
                "acceleration [L T^-2]",
            );
        }
        BodyForce::ReversePoiseuille { g } => {
            d.kv(
                "kind",
                s("reverse-poiseuille"),
                "\"none\", \"constant\" or \"reverse-poiseuille\"",
            );
            d.kv(
                "g",
                real(g),
                "acceleration [L T^-2]: +g x below Ly/2, -g x above",
            );
        }
    }

    d.table("chains");
    d.kv("count", l.chains.to_string(), "number of chains");
    d.kv("beads", l.beads.to_string(), "beads per chain");
    d.kv("k", real(c.fene.k), "FENE spring constant [M T^-2]");
    d.kv(
        "r0",
        real(c.fene.r0),
        "FENE maximum extension R0 [L], above every bond at the start",
    );
    d.kv(
        "placement",
        s(l.placement.name()),
        "\"spread\" or \"packed\"",
    );

    d.table("time");
    let dt_note = match spec.dt_rule {
        DtRule::Fraction(f) if !physics_only => {
            format!("[T]; resolved from dt_fraction = {}", real(f))
        }
        _ => "[T]; or dt_fraction = f (0 < f <= 1) of the binding limit".to_string(),
    };
    d.kv("dt", real(c.dt), &dt_note);
    d.kv(
        "lambda",
        real(c.lambda),
        "velocity predictor, 0 to 1 (0.5: velocity Verlet)",
    );

    if !physics_only {
        let o = &spec.output;
        d.table("output");
        d.kv(
            "frames_every",
            o.frames_every.to_string(),
            "steps between /particles and /chains (0: none)",
        );
        d.kv(
            "observe_every",
            o.observe_every.to_string(),
            "steps between /observables and /profiles (0: none)",
        );
        d.kv(
            "checkpoint_every",
            o.checkpoint_every.to_string(),
            "steps between checkpoints (0: only at the end)",
        );
        d.kv(
            "profile_slabs",
            o.profile_slabs.to_string(),
            "slabs along y in /profiles",
        );
        d.kv(
            "chains",
            o.chains.to_string(),
            "per chain centre of mass in /observables (optional)",
        );
        d.kv(
            "rouse_modes",
            o.rouse_modes.to_string(),
            "Rouse modes X_1..X_P per chain in /observables (optional, 0: none)",
        );
        d.kv(
            "structure_factor",
            o.structure_factor.to_string(),
            "wave numbers of S(k) per chain in /observables (optional, 0: none)",
        );
        d.kv(
            "stress",
            o.stress.to_string(),
            "tau_xy, N1, N2 per slab in /profiles (optional)",
        );
    }
    d.out.trim_start().to_string()
}

/// The complete scene file of `spec`, with comments. For a spec whose time step
/// was given as a fraction, call this after resolving it: `dt` is written out.
pub fn to_toml(spec: &Spec) -> String {
    render(spec, false)
}

/// The canonical text of the physics only (no name, steps or outputs).
pub fn physics_text(spec: &Spec) -> String {
    render(spec, true)
}

/// The legacy physics hash: FNV-1a of [`physics_text`], what checkpoints recorded
/// before [`crate::identity::physics_hash`]. `sdpd resume` accepts a checkpoint
/// holding either; traces keep this one as their `scene_hash`, the key that joins
/// the segments of one run ([`crate::analyze::data::join_segments`]), so segments
/// written before and after the change still join.
pub fn legacy_physics_hash(spec: &Spec) -> u64 {
    sdpd::hash::fnv1a(0xcbf2_9ce4_8422_2325, physics_text(spec).as_bytes())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Traces of every version carry this hash of the default scene: changing the
    /// physics text would stop segments written before the change from joining.
    #[test]
    fn legacy_hash_is_unchanged() {
        let spec = Spec::from_preset(sdpd::preset::find("default").unwrap());
        assert_eq!(legacy_physics_hash(&spec), 0x4df0_6f70_aa5c_571e);
    }
}
