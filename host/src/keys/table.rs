//! The table itself: every key of a scene file, in file order.

use super::{Bound, Key, MAX_ROUSE_MODES, MAX_WAVE_NUMBERS, Rule, key};

const I64_MAX: u64 = i64::MAX as u64;
/// `x > 0`, finite.
const POSITIVE: Rule = Rule::Real {
    lo: Bound::Excl(0.0),
    hi: Bound::Open,
};
/// `x >= 0`, finite.
const NON_NEGATIVE: Rule = Rule::Real {
    lo: Bound::Incl(0.0),
    hi: Bound::Open,
};
/// Any finite real.
pub(super) const FINITE: Rule = Rule::Real {
    lo: Bound::Open,
    hi: Bound::Open,
};
/// Steps between outputs.
const CADENCE: Rule = Rule::Int {
    min: 0,
    max: I64_MAX,
};

fn kernel_names() -> Vec<&'static str> {
    sdpd::kernel::KernelKind::ALL
        .iter()
        .map(|k| k.name())
        .collect()
}

fn noise_names() -> Vec<&'static str> {
    sdpd::noise::NoiseVariant::ALL
        .iter()
        .map(|k| k.name())
        .collect()
}

fn normal_names() -> Vec<&'static str> {
    sdpd::noise::NormalMethod::ALL
        .iter()
        .map(|k| k.name())
        .collect()
}

fn accuracy_names() -> Vec<&'static str> {
    crate::accuracy::PRESETS.iter().map(|p| p.name).collect()
}

/// Every key, in file order.
pub const KEYS: &[Key] = &[
    key(
        "name",
        "string",
        "-",
        Rule::Name,
        "",
        "scene name; the default trace is out/<name>.mcap",
    ),
    key(
        "about",
        "string",
        "-",
        Rule::Line,
        " (optional)",
        "what the scene shows",
    ),
    key(
        "units",
        "string",
        "-",
        Rule::Choice(&["si", "reduced"]),
        "",
        "si: m, kg, s; reduced: dx = m = kT = rho0 = 1 (informational: the model is unit-free)",
    ),
    key(
        "dim",
        "integer",
        "-",
        Rule::Int { min: 2, max: 3 },
        "",
        "dimension",
    ),
    key(
        "steps",
        "integer",
        "-",
        CADENCE,
        "",
        "steps of a run (`sdpd run --steps` overrides)",
    ),
    key(
        "seed",
        "integer",
        "-",
        CADENCE,
        "",
        "seed of every random stream (jitter, velocities, noise)",
    ),
    key(
        "accuracy",
        "string",
        "-",
        Rule::Named(accuracy_names),
        "",
        "accuracy preset: sets noise.normals, time.dt_fraction, noise.variant, kernel.kind and kernel.support where the file leaves them out (keys given win); warns when the build lacks its precision or maths features",
    ),
    key(
        "box.n",
        "array of 3 integers",
        "-",
        Rule::Cross {
            words: "each >= 1, n[2] = 1 in 2D, product <= 4294967295 and within memory",
            bad: "[16, 0, 1]",
        },
        "",
        "lattice sites per axis; one particle per site; box lengths are n * dx",
    ),
    key("box.dx", "float", "L", POSITIVE, "", "lattice spacing"),
    key(
        "box.jitter",
        "float",
        "dx",
        Rule::Real {
            lo: Bound::Incl(0.0),
            hi: Bound::Excl(0.5),
        },
        "",
        "uniform random offset of each coordinate, as a fraction of dx",
    ),
    key(
        "particles.kinds",
        "integer",
        "-",
        Rule::Int {
            min: 1,
            max: sdpd::MAX_KINDS as u64,
        },
        "",
        "particle kinds in use",
    ),
    key(
        "particles.masses",
        "array of floats",
        "M",
        POSITIVE,
        ", one per kind",
        "mass of each kind",
    ),
    key(
        "particles.solvent_kind",
        "integer",
        "-",
        Rule::Cross {
            words: "0 to kinds - 1",
            bad: "4",
        },
        "",
        "kind of the solvent particles",
    ),
    key(
        "particles.bead_kind",
        "integer",
        "-",
        Rule::Cross {
            words: "0 to kinds - 1",
            bad: "4",
        },
        "",
        "kind of the chain beads",
    ),
    key(
        "kernel.kind",
        "string",
        "-",
        Rule::Named(kernel_names),
        "",
        "smoothing kernel (optional with accuracy)",
    ),
    key(
        "kernel.support",
        "float",
        "L",
        Rule::Cross {
            words: "> 0, and every box length n * dx >= 3 * support",
            bad: "1e9",
        },
        "",
        "kernel support radius h (quintic: 3 h_s); optional with accuracy and its kernel (2.7 dx)",
    ),
    key(
        "eos.p0",
        "float",
        "M L^-1 T^-2",
        POSITIVE,
        "; give p0 or c, not both",
        "pressure scale of p = p0 (rho/rho0)^gamma + b",
    ),
    key(
        "eos.c",
        "float",
        "L T^-1",
        POSITIVE,
        "; give p0 or c, not both",
        "sound speed at rho0; sets p0 = rho0 c^2 / gamma",
    ),
    key(
        "eos.rho0",
        "float",
        "M L^-dim",
        POSITIVE,
        "",
        "reference mass density",
    ),
    key(
        "eos.gamma",
        "float",
        "-",
        Rule::Real {
            lo: Bound::Incl(1.0),
            hi: Bound::Incl(16.0),
        },
        "",
        "EOS exponent",
    ),
    key(
        "eos.b",
        "float",
        "M L^-1 T^-2",
        FINITE,
        "",
        "background pressure",
    ),
    key(
        "fluid.eta",
        "float",
        "M L^-1 T^-1 (3D)",
        NON_NEGATIVE,
        "",
        "shear viscosity",
    ),
    key(
        "fluid.kt",
        "float",
        "M L^2 T^-2",
        NON_NEGATIVE,
        "",
        "thermal energy kT (0 switches the noise off)",
    ),
    key(
        "noise.variant",
        "string",
        "-",
        Rule::Named(noise_names),
        "",
        "thermal-noise scheme (docs/model.md section 3); optional with accuracy",
    ),
    key(
        "noise.normals",
        "string",
        "-",
        Rule::Named(normal_names),
        "",
        "how normal deviates are made; optional with accuracy",
    ),
    key(
        "body.kind",
        "string",
        "-",
        Rule::Choice(&["none", "constant", "reverse-poiseuille"]),
        "",
        "body force; each particle feels m g",
    ),
    key(
        "body.g",
        "float, or array of 3 floats",
        "L T^-2",
        Rule::Cross {
            words: "finite; a float for reverse-poiseuille (+g x below Ly/2, -g x above), [gx, gy, gz] for constant, absent for none",
            bad: "\"fast\"",
        },
        "",
        "acceleration",
    ),
    key(
        "walls.kind",
        "integer",
        "-",
        Rule::Cross {
            words: "0 to particles.kinds - 1, not particles.solvent_kind (nor bead_kind with chains); the [walls] section is optional",
            bad: "9",
        },
        "",
        "kind of the wall particles: the lattice rows below walls.lo and from walls.hi up, frozen, moving with their wall (docs/model.md 6.5)",
    ),
    key(
        "walls.lo",
        "float",
        "L",
        Rule::Cross {
            words: ">= kernel.support and a whole number of box.dx",
            bad: "0.5",
        },
        "",
        "the bottom wall's surface y: fluid from here up",
    ),
    key(
        "walls.hi",
        "float",
        "L",
        Rule::Cross {
            words: "> walls.lo, <= box.n[1] * box.dx - kernel.support and a whole number of box.dx",
            bad: "1e9",
        },
        "",
        "the top wall's surface y: fluid below it",
    ),
    key(
        "walls.u_lo",
        "float",
        "L T^-1",
        FINITE,
        " (optional, default 0)",
        "velocity of the bottom wall along x",
    ),
    key(
        "walls.u_hi",
        "float",
        "L T^-1",
        FINITE,
        " (optional, default 0)",
        "velocity of the top wall along x (Couette flow)",
    ),
    key(
        "walls.extrapolate",
        "boolean",
        "-",
        Rule::Bool,
        " (optional, default false)",
        "extrapolate the fluid velocity into the wall in the friction (Morris, Fox & Zhu 1997): the no-slip plane on the surface instead of about dx/2 inside",
    ),
    key(
        "walls.repulsion",
        "float",
        "M L T^-2",
        NON_NEGATIVE,
        " (optional, default 0 = none)",
        "strength A of the walls' repulsion: a fluid particle closer than dx/2 to a surface is pushed back by A (1 - 2 d/dx); 20 kT/dx keeps thermal particles from slipping through the wall (docs/model.md 6.5)",
    ),
    key(
        "shear.gamma_dot",
        "float",
        "T^-1",
        Rule::Cross {
            words: "finite; not with [walls]; box.n[0] * box.dx >= 4 * kernel.support; the [shear] section is optional",
            bad: "nan",
        },
        "",
        "Lees-Edwards shear rate: the images above and below slide at +-gamma_dot Ly; steady v_x = gamma_dot (y - Ly/2) (docs/model.md 6.6)",
    ),
    key(
        "chains.count",
        "integer",
        "-",
        Rule::Cross {
            words: "0 to 4294967295; count * beads <= sites (spread: beads <= sites / count)",
            bad: "4294967295",
        },
        "",
        "number of chains",
    ),
    key(
        "chains.beads",
        "integer",
        "-",
        Rule::Cross {
            words: ">= 1 when count > 0",
            bad: "0",
        },
        "",
        "beads per chain (lattice particles along the serpentine path)",
    ),
    key(
        "chains.k",
        "float",
        "M T^-2",
        NON_NEGATIVE,
        "",
        "FENE spring constant",
    ),
    key(
        "chains.r0",
        "float",
        "L",
        Rule::Cross {
            words: "> 0, and longer than every bond at the start",
            bad: "0.5",
        },
        "",
        "FENE maximum extension R0",
    ),
    key(
        "chains.placement",
        "string",
        "-",
        Rule::Choice(&["spread", "packed"]),
        "",
        "spread: evenly along the lattice; packed: back to back from site 0",
    ),
    key(
        "time.dt",
        "float",
        "T",
        Rule::Cross {
            words: "> 0, <= the binding time-step limit (unless --force); give dt or dt_fraction, not both",
            bad: "-1.0",
        },
        "",
        "time step",
    ),
    key(
        "time.dt_fraction",
        "float",
        "-",
        Rule::Real {
            lo: Bound::Excl(0.0),
            hi: Bound::Incl(1.0),
        },
        "; give dt or dt_fraction, not both",
        "time step as a fraction of the binding limit at the start; with accuracy and neither dt nor dt_fraction, the preset's",
    ),
    key(
        "time.lambda",
        "float",
        "-",
        Rule::Real {
            lo: Bound::Incl(0.0),
            hi: Bound::Incl(1.0),
        },
        "",
        "velocity-predictor lambda (0.5: velocity Verlet)",
    ),
    key(
        "output.frames_every",
        "integer",
        "steps",
        CADENCE,
        " (0: no frames)",
        "steps between /particles and /chains messages",
    ),
    key(
        "output.observe_every",
        "integer",
        "steps",
        CADENCE,
        " (0: none)",
        "steps between /observables and /profiles messages",
    ),
    key(
        "output.checkpoint_every",
        "integer",
        "steps",
        CADENCE,
        " (0: only at the end)",
        "steps between checkpoints (the trace is flushed at each)",
    ),
    key(
        "output.profile_slabs",
        "integer",
        "-",
        Rule::Int {
            min: 1,
            max: 100_000,
        },
        "",
        "slabs of equal width along y in /profiles",
    ),
    key(
        "output.chains",
        "boolean",
        "-",
        Rule::Bool,
        " (optional, default false)",
        "per chain unwrapped centre of mass `com` in /observables",
    ),
    key(
        "output.rouse_modes",
        "integer",
        "-",
        Rule::Int {
            min: 0,
            max: MAX_ROUSE_MODES as u64,
        },
        " (optional, default 0: none)",
        "Rouse modes X_p, p = 1..P, per chain in /observables (`rouse`)",
    ),
    key(
        "output.tracers",
        "integer",
        "-",
        Rule::Cross {
            words: "0 to the solvent particles (those in no chain)",
            bad: "4294967295",
        },
        " (optional, default 0: none)",
        "unwrapped positions of K evenly spaced solvent particles in /observables (`tracers`)",
    ),
    key(
        "output.structure_factor",
        "integer",
        "-",
        Rule::Int {
            min: 0,
            max: MAX_WAVE_NUMBERS as u64,
        },
        " (optional, default 0: none)",
        "wave numbers of the single-chain S(k) per chain in /observables (`k`, `sk`), log-spaced from 2 pi / min(L) to 2 pi / dx",
    ),
    key(
        "output.stress",
        "boolean",
        "-",
        Rule::Bool,
        " (optional, default false)",
        "Irving-Kirkwood tau_xy, N1, N2 per slab in /profiles (one extra force evaluation per observation)",
    ),
];
