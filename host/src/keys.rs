//! Every key of a scene file: its type, unit and allowed range. Error messages and
//! `docs/cli.md` both read this table, so they cannot drift apart.

/// One key of a scene file.
#[derive(Clone, Copy, Debug)]
pub struct Key {
    /// Dotted path (`fluid.eta`).
    pub path: &'static str,
    /// TOML type.
    pub ty: &'static str,
    /// Unit (`-` for none; `L`, `M`, `T` for length, mass, time in the scene's units).
    pub unit: &'static str,
    /// Allowed values, in words.
    pub allowed: &'static str,
    /// What it means.
    pub about: &'static str,
}

const fn key(
    path: &'static str,
    ty: &'static str,
    unit: &'static str,
    allowed: &'static str,
    about: &'static str,
) -> Key {
    Key {
        path,
        ty,
        unit,
        allowed,
        about,
    }
}

/// Every key, in file order.
pub const KEYS: &[Key] = &[
    key(
        "name",
        "string",
        "-",
        "1 to 64 of a-z A-Z 0-9 . _ -",
        "scene name; the default trace is out/<name>.mcap",
    ),
    key(
        "about",
        "string",
        "-",
        "any one line (optional)",
        "what the scene shows",
    ),
    key(
        "units",
        "string",
        "-",
        "\"si\" or \"reduced\"",
        "si: m, kg, s; reduced: dx = m = kT = rho0 = 1 (informational: the model is unit-free)",
    ),
    key("dim", "integer", "-", "2 or 3", "dimension"),
    key(
        "steps",
        "integer",
        "-",
        "0 to 2^63 - 1",
        "steps of a run (`sdpd run --steps` overrides)",
    ),
    key(
        "seed",
        "integer",
        "-",
        "0 to 2^63 - 1",
        "seed of every random stream (jitter, velocities, noise)",
    ),
    key(
        "accuracy",
        "string",
        "-",
        "(the presets of docs/tradeoffs.md, see `allowed_values`; optional)",
        "accuracy preset: sets noise.normals, time.dt_fraction, noise.variant, kernel.kind and kernel.support where the file leaves them out (keys given win); warns when the build lacks its precision or maths features",
    ),
    key(
        "box.n",
        "array of 3 integers",
        "-",
        "each >= 1, n[2] = 1 in 2D, product <= 4294967295 and within memory",
        "lattice sites per axis; one particle per site; box lengths are n * dx",
    ),
    key("box.dx", "float", "L", "> 0 and finite", "lattice spacing"),
    key(
        "box.jitter",
        "float",
        "dx",
        "0 <= jitter < 0.5",
        "uniform random offset of each coordinate, as a fraction of dx",
    ),
    key(
        "particles.kinds",
        "integer",
        "-",
        "1 to 4",
        "particle kinds in use",
    ),
    key(
        "particles.masses",
        "array of floats",
        "M",
        "one per kind, each > 0 and finite",
        "mass of each kind",
    ),
    key(
        "particles.solvent_kind",
        "integer",
        "-",
        "0 to kinds - 1",
        "kind of the solvent particles",
    ),
    key(
        "particles.bead_kind",
        "integer",
        "-",
        "0 to kinds - 1",
        "kind of the chain beads",
    ),
    key(
        "kernel.kind",
        "string",
        "-",
        "(the core's names, see `allowed_values`)",
        "smoothing kernel (optional with accuracy)",
    ),
    key(
        "kernel.support",
        "float",
        "L",
        "> 0, and every box length n * dx >= 3 * support",
        "kernel support radius h (quintic: 3 h_s); optional with accuracy and its kernel (2.7 dx)",
    ),
    key(
        "eos.p0",
        "float",
        "M L^-1 T^-2",
        "> 0 and finite; give p0 or c, not both",
        "pressure scale of p = p0 (rho/rho0)^gamma + b",
    ),
    key(
        "eos.c",
        "float",
        "L T^-1",
        "> 0 and finite; give p0 or c, not both",
        "sound speed at rho0; sets p0 = rho0 c^2 / gamma",
    ),
    key(
        "eos.rho0",
        "float",
        "M L^-dim",
        "> 0 and finite",
        "reference mass density",
    ),
    key("eos.gamma", "float", "-", "1 to 16", "EOS exponent"),
    key(
        "eos.b",
        "float",
        "M L^-1 T^-2",
        "finite",
        "background pressure",
    ),
    key(
        "fluid.eta",
        "float",
        "M L^-1 T^-1 (3D)",
        ">= 0 and finite",
        "shear viscosity",
    ),
    key(
        "fluid.kt",
        "float",
        "M L^2 T^-2",
        ">= 0 and finite",
        "thermal energy kT (0 switches the noise off)",
    ),
    key(
        "noise.variant",
        "string",
        "-",
        "(the core's names, see `allowed_values`)",
        "thermal-noise scheme (docs/model.md section 3); optional with accuracy",
    ),
    key(
        "noise.normals",
        "string",
        "-",
        "(the core's names, see `allowed_values`)",
        "how normal deviates are made; optional with accuracy",
    ),
    key(
        "body.kind",
        "string",
        "-",
        "\"none\", \"constant\" or \"reverse-poiseuille\"",
        "body force; each particle feels m g",
    ),
    key(
        "body.g",
        "float, or array of 3 floats",
        "L T^-2",
        "finite; a float for reverse-poiseuille (+g x below Ly/2, -g x above), [gx, gy, gz] for constant, absent for none",
        "acceleration",
    ),
    key(
        "chains.count",
        "integer",
        "-",
        "0 to 4294967295; count * beads <= sites (spread: beads <= sites / count)",
        "number of chains",
    ),
    key(
        "chains.beads",
        "integer",
        "-",
        ">= 1 when count > 0",
        "beads per chain (lattice particles along the serpentine path)",
    ),
    key(
        "chains.k",
        "float",
        "M T^-2",
        ">= 0 and finite",
        "FENE spring constant",
    ),
    key(
        "chains.r0",
        "float",
        "L",
        "> 0, and longer than every bond at the start",
        "FENE maximum extension R0",
    ),
    key(
        "chains.placement",
        "string",
        "-",
        "\"spread\" or \"packed\"",
        "spread: evenly along the lattice; packed: back to back from site 0",
    ),
    key(
        "time.dt",
        "float",
        "T",
        "> 0, <= the binding time-step limit (unless --force); give dt or dt_fraction, not both",
        "time step",
    ),
    key(
        "time.dt_fraction",
        "float",
        "-",
        "0 < dt_fraction <= 1; give dt or dt_fraction, not both",
        "time step as a fraction of the binding limit at the start; with accuracy and neither dt nor dt_fraction, the preset's",
    ),
    key(
        "time.lambda",
        "float",
        "-",
        "0 to 1",
        "velocity-predictor lambda (0.5: velocity Verlet)",
    ),
    key(
        "output.frames_every",
        "integer",
        "steps",
        "0 to 2^63 - 1 (0: no frames)",
        "steps between /particles and /chains messages",
    ),
    key(
        "output.observe_every",
        "integer",
        "steps",
        "0 to 2^63 - 1 (0: none)",
        "steps between /observables and /profiles messages",
    ),
    key(
        "output.checkpoint_every",
        "integer",
        "steps",
        "0 to 2^63 - 1 (0: only at the end)",
        "steps between checkpoints (the trace is flushed at each)",
    ),
    key(
        "output.profile_slabs",
        "integer",
        "-",
        "1 to 100000",
        "slabs of equal width along y in /profiles",
    ),
    key(
        "output.chains",
        "boolean",
        "-",
        "true or false (optional, default false)",
        "per chain unwrapped centre of mass `com` in /observables",
    ),
    key(
        "output.rouse_modes",
        "integer",
        "-",
        "0 to 1000 (optional, default 0: none)",
        "Rouse modes X_p, p = 1..P, per chain in /observables (`rouse`)",
    ),
    key(
        "output.tracers",
        "integer",
        "-",
        "0 to the solvent particles (optional, default 0: none)",
        "unwrapped positions of K evenly spaced solvent particles in /observables (`tracers`)",
    ),
    key(
        "output.structure_factor",
        "integer",
        "-",
        "0 to 1000 (optional, default 0: none)",
        "wave numbers of the single-chain S(k) per chain in /observables (`k`, `sk`), log-spaced from 2 pi / min(L) to 2 pi / dx",
    ),
    key(
        "output.stress",
        "boolean",
        "-",
        "true or false (optional, default false)",
        "Irving-Kirkwood tau_xy, N1, N2 per slab in /profiles (one extra force evaluation per observation)",
    ),
];

/// The entry for `path`, ignoring an array index (`particles.masses[1]`).
pub fn find(path: &str) -> Option<&'static Key> {
    let base = path.split('[').next().unwrap_or(path);
    KEYS.iter().find(|k| k.path == base)
}

fn quoted(names: impl Iterator<Item = &'static str>) -> String {
    let v: Vec<String> = names.map(|n| format!("\"{n}\"")).collect();
    match v.len() {
        0 => String::new(),
        1 => v[0].clone(),
        n => format!("{} or {}", v[..n - 1].join(", "), v[n - 1]),
    }
}

/// The names a key of the core's enums takes, from the core's own lists (so a
/// variant added to the core shows up here): `"a", "b" or "c"`.
pub fn choices(path: &str) -> Option<String> {
    use sdpd::kernel::KernelKind;
    use sdpd::noise::{NoiseVariant, NormalMethod};
    match path {
        "kernel.kind" => Some(quoted(KernelKind::ALL.iter().map(|k| k.name()))),
        "noise.variant" => Some(quoted(NoiseVariant::ALL.iter().map(|k| k.name()))),
        "noise.normals" => Some(quoted(NormalMethod::ALL.iter().map(|k| k.name()))),
        "accuracy" => Some(quoted(crate::accuracy::PRESETS.iter().map(|p| p.name))),
        _ => None,
    }
}

/// The allowed values of `path` in words.
pub fn allowed_values(path: &str) -> Option<String> {
    let base = path.split('[').next().unwrap_or(path);
    choices(base).or_else(|| find(base).map(|k| k.allowed.to_string()))
}

/// `allowed <range>` for `path`, or an empty string for an unknown path.
pub fn allowed(path: &str) -> String {
    match allowed_values(path) {
        Some(a) => format!("allowed {a}"),
        None => String::new(),
    }
}

/// The documentation table (Markdown) of every key.
pub fn markdown_table() -> String {
    let mut s = String::from("| key | type | unit | allowed | meaning |\n|---|---|---|---|---|\n");
    for k in KEYS {
        s += &format!(
            "| `{}` | {} | {} | {} | {} |\n",
            k.path,
            k.ty,
            k.unit,
            allowed_values(k.path)
                .unwrap_or_default()
                .replace('|', "\\|"),
            k.about
        );
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn accuracy_choices_are_the_presets() {
        assert_eq!(
            choices("accuracy").unwrap(),
            "\"fast\", \"balanced\" or \"accurate\""
        );
    }
}
