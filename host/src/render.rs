//! Printing a [`Spec`] back as a complete, commented scene file, and the legacy
//! hash of its physics text. The keys, their order and their comments come from
//! the table of [`crate::keys`]; this module only knows each key's value. Numbers
//! are written so they parse back to the same bits ([`crate::number::real`]).

use crate::keys::{KEYS, Key};
use crate::number::real;
use crate::scenefile::{DtRule, Spec};
use sdpd::BodyForce;
use std::fmt::Write as _;

fn s(x: &str) -> String {
    toml::Value::String(x.to_string()).to_string()
}

fn reals(xs: &[sdpd::Real]) -> String {
    let v: Vec<String> = xs.iter().map(|&x| real(x)).collect();
    format!("[{}]", v.join(", "))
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

/// Whether a key describes the physics (the keys of [`physics_text`]): not the
/// name, the about line, the steps, the accuracy preset or the outputs.
fn is_physics(k: &Key) -> bool {
    !matches!(k.path, "name" | "about" | "steps" | "accuracy") && k.section() != "output"
}

/// The value of key `k` in `spec` as TOML, or `None` when the file leaves it out
/// (`eos.c` and `time.dt_fraction` are printed as the `eos.p0` and `time.dt` they
/// set; `body.g` is absent for no body force; `accuracy` without a preset).
fn value(spec: &Spec, k: &Key) -> Option<String> {
    let c = &spec.config;
    let l = &spec.lattice;
    let o = &spec.output;
    Some(match k.path {
        "name" => s(&spec.name),
        "about" => s(&spec.about),
        "units" => s(spec.units.name()),
        "dim" => c.dim.to_string(),
        "steps" => spec.steps.to_string(),
        "seed" => c.seed.to_string(),
        "accuracy" => s(spec.accuracy?.name),
        "box.n" => format!("[{}, {}, {}]", l.n[0], l.n[1], l.n[2]),
        "box.dx" => real(l.dx),
        "box.jitter" => real(l.jitter),
        "particles.kinds" => c.kinds.to_string(),
        "particles.masses" => reals(&c.masses[..c.kinds as usize]),
        "particles.solvent_kind" => l.solvent_kind.to_string(),
        "particles.bead_kind" => l.bead_kind.to_string(),
        "kernel.kind" => s(c.kernel.name()),
        "kernel.support" => real(c.support),
        "eos.p0" => real(c.eos.p0),
        "eos.rho0" => real(c.eos.rho0),
        "eos.gamma" => real(c.eos.gamma),
        "eos.b" => real(c.eos.b),
        "fluid.eta" => real(c.eta),
        "fluid.kt" => real(c.kt),
        "noise.variant" => s(c.noise.name()),
        "noise.normals" => s(c.normals.name()),
        "body.kind" => s(match c.body {
            BodyForce::None => "none",
            BodyForce::Constant(_) => "constant",
            BodyForce::ReversePoiseuille { .. } => "reverse-poiseuille",
        }),
        "body.g" => match c.body {
            BodyForce::None => return None,
            BodyForce::Constant(g) => reals(&[g[0], g[1], g[2]]),
            BodyForce::ReversePoiseuille { g } => real(g),
        },
        "walls.kind" => c.walls?.kind.to_string(),
        "walls.lo" => real(c.walls?.lo),
        "walls.hi" => real(c.walls?.hi),
        "walls.u_lo" => real(c.walls?.u_lo),
        "walls.u_hi" => real(c.walls?.u_hi),
        "walls.extrapolate" => c.walls?.extrapolate.to_string(),
        "walls.repulsion" => real(c.walls?.repulsion),
        "shear.gamma_dot" => real(c.shear?.gamma_dot),
        "chains.count" => l.chains.to_string(),
        "chains.beads" => l.beads.to_string(),
        "chains.k" => real(c.fene.k),
        "chains.r0" => real(c.fene.r0),
        "chains.placement" => s(l.placement.name()),
        "time.dt" => real(c.dt),
        "time.lambda" => real(c.lambda),
        "output.frames_every" => o.frames_every.to_string(),
        "output.observe_every" => o.observe_every.to_string(),
        "output.checkpoint_every" => o.checkpoint_every.to_string(),
        "output.profile_slabs" => o.profile_slabs.to_string(),
        "output.chains" => o.chains.to_string(),
        "output.rouse_modes" => o.rouse_modes.to_string(),
        "output.tracers" => o.tracers.to_string(),
        "output.structure_factor" => o.structure_factor.to_string(),
        "output.stress" => o.stress.to_string(),
        // `eos.c`, `time.dt_fraction`: printed as what they set.
        _ => return None,
    })
}

/// The comment of key `k`: what it means, its unit and allowed values, with what
/// the spec adds (where `eos.p0` and `time.dt` came from).
fn comment(spec: &Spec, k: &Key) -> String {
    let unit = if k.unit == "-" {
        String::new()
    } else {
        format!(" [{}]", k.unit)
    };
    let base = format!("{}{unit}: {}", k.about, k.allowed());
    match k.path {
        "eos.p0" => match spec.eos_c {
            Some(cs) => format!("{base}; from c = {}", real(cs)),
            None => format!(
                "{base}; sound speed c = {:.6}",
                spec.config.eos.sound_speed()
            ),
        },
        "time.dt" => match spec.dt_rule {
            DtRule::Fraction(f) => {
                format!("time step [T]; resolved from dt_fraction = {}", real(f))
            }
            DtRule::Explicit => {
                "time step [T]; or dt_fraction = f (0 < f <= 1) of the binding limit".to_string()
            }
        },
        _ => base,
    }
}

/// A comment line at the head of a section.
fn section_note(section: &str) -> Option<&'static str> {
    match section {
        "eos" => Some(
            "p = p0 (rho/rho0)^gamma + b; give p0, or c (sound speed) for p0 = rho0 c^2 / gamma",
        ),
        _ => None,
    }
}

fn render(spec: &Spec, physics_only: bool) -> String {
    let mut d = Doc {
        out: String::new(),
        comments: !physics_only,
    };
    d.comment(
        "sdpd scene file: every key is required unless marked optional; docs/cli.md lists each",
    );
    d.comment("key with its type, unit and allowed range. Units: L, M, T of the `units` below.");
    let mut section = "";
    for k in KEYS.iter().filter(|k| !physics_only || is_physics(k)) {
        let Some(v) = value(spec, k) else {
            if k.path == "accuracy" {
                d.comment(&format!(
                    "{:<26} # optional: {} (docs/tradeoffs.md)",
                    "accuracy = \"balanced\"",
                    k.rule.words(k.name())
                ));
            }
            continue;
        };
        if k.section() != section {
            section = k.section();
            d.table(section);
            if let Some(n) = section_note(section) {
                d.comment(n);
            }
        }
        d.kv(k.name(), v, &comment(spec, k));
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
