//! The safe part of the browser demo: which presets it offers, how a control
//! changes the scene or the running parameters, and the errors it reports. No
//! physics here: every number goes through the core's `Config`, `Params`,
//! `Scene` and `Sim`.

use core::fmt::{self, Write};
use sdpd::kernel::KernelKind;
use sdpd::noise::{NoiseVariant, NormalMethod};
use sdpd::preset::{self, Scene, SetupError};
use sdpd::scene::Placement;
use sdpd::{BodyForce, BuildError, Config, ParamError, Params, Real, Sim, Sizes, StepError};

/// The presets the page offers, in the order of `sdpd_init`'s index.
pub const BROWSER_PRESETS: [&str; 4] = ["rpf-2d", "chain-3d", "melt-2d", "couette-walls"];

/// The page's own lattice for a preset, where it differs from the core's: chain-3d
/// in a 10^3 box (1000 particles) rather than 14^3 (2744), so that the 3D scene
/// steps at the display's rate. The same scene on the command line is
/// `sdpd run chain-3d --set box.n=[10,10,10]` ([`cli_args`]).
pub const DEMO_BOX: [(&str, [u32; 3], &str); 1] = [(
    "chain-3d",
    [10, 10, 10],
    "one 3D chain of 16 beads tumbling in solvent, 10^3 box (the CLI preset: 14^3), reduced units",
)];

/// The arguments that turn the core preset `name` into the page's scene, as the
/// CLI takes them (` --set box.n=[10,10,10]`, or nothing).
pub fn cli_args(name: &str, out: &mut impl Write) -> fmt::Result {
    match DEMO_BOX.iter().find(|d| d.0 == name) {
        Some((_, n, _)) => write!(out, " --set box.n=[{},{},{}]", n[0], n[1], n[2]),
        None => Ok(()),
    }
}

/// Control: thermal energy `kT`.
pub const P_KT: u32 = 0;
/// Control: reverse-Poiseuille body-force amplitude `g` (0 with no body force).
pub const P_G: u32 = 1;
/// Control: shear viscosity `eta`.
pub const P_ETA: u32 = 2;
/// Control: time step as a fraction of the binding stability limit.
pub const P_DT_FRACTION: u32 = 3;
/// Control: noise variant, an index into `NoiseVariant::ALL`.
pub const P_NOISE: u32 = 4;
/// Control: kernel, an index into `KernelKind::ALL`.
pub const P_KERNEL: u32 = 5;
/// Control: speed-accuracy preset, an index into `NormalMethod::ALL` (how the
/// normal deviates of the noise are made: exact ziggurat or Box-Muller, or cheap
/// uniform deviates of unit variance).
pub const P_NORMALS: u32 = 6;
/// Control: beads per chain (rebuilds the scene).
pub const P_BEADS: u32 = 7;
/// Control: seed of every random stream (rebuilds the scene).
pub const P_SEED: u32 = 8;
/// Read-only: the time step.
pub const P_DT: u32 = 9;
/// Read-only: number of chains.
pub const P_CHAINS: u32 = 10;

/// Largest seed the page accepts (integers above 2^53 are not exact in JavaScript).
pub const MAX_SEED: f64 = 9_007_199_254_740_992.0;

/// Why a call failed. Each prints one line naming the field, value and allowed range.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Fail {
    /// An argument of the page outside its range.
    Range {
        /// The control.
        field: &'static str,
        /// The rejected value.
        value: f64,
        /// The allowed range, in words.
        allowed: &'static str,
    },
    /// A choice index outside the core's list.
    Choice {
        /// The control.
        field: &'static str,
        /// The rejected value.
        value: f64,
        /// The names of the choices, by index.
        names: &'static [&'static str],
    },
    /// The core refused a parameter.
    Param(ParamError),
    /// The core could not set the scene up.
    Setup(SetupError),
    /// The scene does not fit the page's fixed storage.
    Capacity {
        /// "particles", "cells", "bonds" or "chains".
        what: &'static str,
        /// What the scene needs.
        needed: usize,
        /// What the page holds.
        capacity: usize,
    },
    /// A time step failed; the last good state is kept.
    Step(StepError),
    /// No simulation yet (call `sdpd_init`).
    NoSim,
}

impl Fail {
    /// The error code returned to JavaScript (0 is success).
    pub fn code(&self) -> i32 {
        match self {
            Fail::Range { .. } | Fail::Choice { .. } => 1,
            Fail::Param(_) => 2,
            Fail::Setup(_) => 3,
            Fail::Capacity { .. } => 4,
            Fail::Step(_) => 5,
            Fail::NoSim => 6,
        }
    }
}

impl fmt::Display for Fail {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Fail::Range {
                field,
                value,
                allowed,
            } => write!(f, "{field} = {value} is out of range: allowed {allowed}"),
            Fail::Choice {
                field,
                value,
                names,
            } => {
                write!(f, "{field} = {value} is out of range: allowed")?;
                for (i, n) in names.iter().enumerate() {
                    let sep = if i == 0 { "" } else { "," };
                    write!(f, "{sep} {i} ({n})")?;
                }
                Ok(())
            }
            Fail::Param(e) => e.fmt(f),
            Fail::Setup(e) => e.fmt(f),
            Fail::Capacity {
                what,
                needed,
                capacity,
            } => write!(
                f,
                "the scene needs {needed} {what} but the page holds {capacity}: \
                 allowed {what} <= {capacity}"
            ),
            Fail::Step(e) => write!(f, "{e} (paused; the last good state is kept)"),
            Fail::NoSim => write!(f, "no simulation: choose a preset first"),
        }
    }
}

impl From<ParamError> for Fail {
    fn from(e: ParamError) -> Self {
        Fail::Param(e)
    }
}

impl From<SetupError> for Fail {
    fn from(e: SetupError) -> Self {
        Fail::Setup(e)
    }
}

impl From<StepError> for Fail {
    fn from(e: StepError) -> Self {
        Fail::Step(e)
    }
}

impl From<BuildError> for Fail {
    fn from(e: BuildError) -> Self {
        match e {
            BuildError::Param(p) => Fail::Param(p),
            BuildError::Step(s) => Fail::Step(s),
            other => Fail::Setup(SetupError::Build(other)),
        }
    }
}

/// A fixed text buffer; writes past the end are cut at a character boundary.
#[derive(Debug)]
pub struct Buf<const N: usize> {
    bytes: [u8; N],
    len: usize,
}

impl<const N: usize> Buf<N> {
    /// An empty buffer.
    pub const fn new() -> Self {
        Buf {
            bytes: [0; N],
            len: 0,
        }
    }

    /// Empty it.
    pub fn clear(&mut self) {
        self.len = 0;
    }

    /// The text.
    pub fn as_str(&self) -> &str {
        core::str::from_utf8(&self.bytes[..self.len]).unwrap_or("")
    }

    /// The bytes written.
    pub fn bytes(&self) -> &[u8] {
        &self.bytes[..self.len]
    }

    /// Replace the content with `args`.
    pub fn set(&mut self, args: fmt::Arguments<'_>) -> usize {
        self.clear();
        let _ = self.write_fmt(args);
        self.len
    }
}

impl<const N: usize> Default for Buf<N> {
    fn default() -> Self {
        Self::new()
    }
}

impl<const N: usize> Write for Buf<N> {
    fn write_str(&mut self, s: &str) -> fmt::Result {
        let room = N - self.len;
        let mut take = s.len().min(room);
        while !s.is_char_boundary(take) {
            take -= 1;
        }
        self.bytes[self.len..self.len + take].copy_from_slice(&s.as_bytes()[..take]);
        self.len += take;
        if take < s.len() {
            Err(fmt::Error)
        } else {
            Ok(())
        }
    }
}

/// The scene of browser preset `index` with `seed` (negative or NaN: the preset's own).
pub fn browser_scene(index: u32, seed: f64) -> Result<Scene, Fail> {
    let name = BROWSER_PRESETS.get(index as usize).ok_or(Fail::Range {
        field: "preset",
        value: index as f64,
        allowed: "0 (rpf-2d), 1 (chain-3d), 2 (melt-2d) or 3 (couette-walls)",
    })?;
    let mut scene = *preset::find(name).ok_or(Fail::Range {
        field: "preset",
        value: index as f64,
        allowed: "a preset of the core",
    })?;
    if let Some((_, n, about)) = DEMO_BOX.iter().find(|d| d.0 == *name) {
        scene.lattice.n = *n;
        scene.config.box_len = scene.lattice.box_len();
        scene.about = about;
    }
    if seed >= 0.0 {
        scene.config.seed = seed_value(seed)?;
    }
    Ok(scene)
}

fn seed_value(v: f64) -> Result<u64, Fail> {
    if (0.0..=MAX_SEED).contains(&v) && v == (v as u64) as f64 {
        Ok(v as u64)
    } else {
        Err(Fail::Range {
            field: "seed",
            value: v,
            allowed: "an integer 0 to 2^53",
        })
    }
}

/// Whether the scene's chains fill the lattice back to back (a melt): its chain
/// count then follows the chain length.
pub fn is_melt(scene: &Scene) -> bool {
    let l = &scene.lattice;
    l.placement == Placement::Packed
        && l.chains > 0
        && l.chains as u64 * l.beads as u64 == l.sites()
}

/// Check that `scene` is valid and fits `cap`; its storage sizes.
pub fn check_scene(scene: &Scene, cap: Sizes) -> Result<Sizes, Fail> {
    let need = scene.sizes()?;
    let rows = [
        ("particles", need.particles, cap.particles),
        ("cells", need.cells, cap.cells),
        ("bonds", need.bonds, cap.bonds),
        ("chains", need.chains, cap.chains),
    ];
    for (what, needed, capacity) in rows {
        if needed > capacity {
            return Err(Fail::Capacity {
                what,
                needed,
                capacity,
            });
        }
    }
    Ok(need)
}

fn is_index(value: f64, len: usize) -> bool {
    value >= 0.0 && value < len as f64 && value == (value as usize) as f64
}

fn choice(field: &'static str, value: f64, names: &'static [&'static str]) -> Result<usize, Fail> {
    if is_index(value, names.len()) {
        Ok(value as usize)
    } else {
        Err(Fail::Choice {
            field,
            value,
            names,
        })
    }
}

/// Names of the noise variants, by index.
pub const NOISE_NAMES: [&str; NoiseVariant::ALL.len()] = {
    let mut out = [""; NoiseVariant::ALL.len()];
    let mut i = 0;
    while i < out.len() {
        out[i] = NoiseVariant::ALL[i].name();
        i += 1;
    }
    out
};

/// Names of the kernels, by index.
pub const KERNEL_NAMES: [&str; KernelKind::ALL.len()] = {
    let mut out = [""; KernelKind::ALL.len()];
    let mut i = 0;
    while i < out.len() {
        out[i] = KernelKind::ALL[i].name();
        i += 1;
    }
    out
};

/// Names of the normal-deviate methods, by index.
pub const NORMALS_NAMES: [&str; NormalMethod::ALL.len()] = {
    let mut out = [""; NormalMethod::ALL.len()];
    let mut i = 0;
    while i < out.len() {
        out[i] = NormalMethod::ALL[i].name();
        i += 1;
    }
    out
};

/// The stability limits of a running simulation at its current speeds and bonds
/// plus the peak of the driven flow ([`Sim::start_limits`], as `sdpd check`): the
/// name and value of the binding one.
pub fn binding(sim: &Sim<'_>) -> (&'static str, Real) {
    sim.start_limits().binding()
}

/// What a control does.
pub enum Change {
    /// New parameters for the running simulation (and the scene, for resets).
    Params(Config),
    /// A new scene to build.
    Rebuild(Scene),
}

/// The change that sets control `param` to `value`, from the current `scene` and
/// the running simulation (for the time-step limits).
pub fn change(
    scene: &Scene,
    sim: Option<&Sim<'_>>,
    param: u32,
    value: f64,
) -> Result<Change, Fail> {
    let mut cfg = match sim {
        Some(s) => *s.params().config(),
        None => scene.config,
    };
    match param {
        P_KT => cfg.kt = value as Real,
        P_G => {
            // Between walls a constant force drives a plane Poiseuille flow; in a
            // periodic box the reverse-Poiseuille pair of forces.
            cfg.body = match cfg.body {
                BodyForce::None if value == 0.0 => BodyForce::None,
                _ if cfg.walls.is_some() => {
                    BodyForce::Constant(sdpd::Vec3::new(value as Real, 0.0, 0.0))
                }
                _ => BodyForce::ReversePoiseuille { g: value as Real },
            }
        }
        P_ETA => cfg.eta = value as Real,
        P_DT_FRACTION => {
            if !(value > 0.0 && value <= 1.0) {
                return Err(Fail::Range {
                    field: "dt fraction",
                    value,
                    allowed: "0 < fraction <= 1 of the binding stability limit",
                });
            }
            let (_, limit) = match sim {
                Some(s) => binding(s),
                None => {
                    let p = Params::new(&cfg)?;
                    p.limits(sdpd::analytic::flow_speed(&p), 0.0).binding()
                }
            };
            cfg.dt = value as Real * limit;
        }
        P_NOISE => cfg.noise = NoiseVariant::ALL[choice("noise", value, &NOISE_NAMES)?],
        P_KERNEL => cfg.kernel = KernelKind::ALL[choice("kernel", value, &KERNEL_NAMES)?],
        P_NORMALS => {
            cfg.normals = NormalMethod::ALL[choice("speed-accuracy", value, &NORMALS_NAMES)?]
        }
        P_BEADS => {
            let beads = value as usize;
            if !is_index(value, 1 << 20) || beads == 0 {
                return Err(Fail::Range {
                    field: "chain length",
                    value,
                    allowed: "an integer 1 to 2^20",
                });
            }
            let mut next = *scene;
            if is_melt(scene) {
                next.lattice.chains = (next.lattice.sites() / beads as u64) as u32;
            }
            next.lattice.beads = beads as u32;
            return Ok(Change::Rebuild(next));
        }
        P_SEED => {
            let mut next = *scene;
            next.config.seed = seed_value(value)?;
            return Ok(Change::Rebuild(next));
        }
        _ => {
            return Err(Fail::Range {
                field: "control",
                value: param as f64,
                allowed: "0 to 8",
            });
        }
    }
    Params::new(&cfg)?;
    Ok(Change::Params(cfg))
}

/// The current value of control `param` (NaN for an unknown one).
pub fn get(scene: &Scene, sim: Option<&Sim<'_>>, param: u32) -> f64 {
    let cfg = match sim {
        Some(s) => s.params().config(),
        None => &scene.config,
    };
    let pos = |found: Option<usize>| found.map_or(f64::NAN, |i| i as f64);
    match param {
        P_KT => cfg.kt as f64,
        P_G => match cfg.body {
            BodyForce::ReversePoiseuille { g } => g as f64,
            BodyForce::Constant(g) => g.x as f64,
            BodyForce::None => 0.0,
        },
        P_ETA => cfg.eta as f64,
        P_DT_FRACTION => match sim {
            Some(s) => (cfg.dt / binding(s).1) as f64,
            None => f64::NAN,
        },
        P_NOISE => pos(NoiseVariant::ALL.iter().position(|&n| n == cfg.noise)),
        P_KERNEL => pos(KernelKind::ALL.iter().position(|&k| k == cfg.kernel)),
        P_NORMALS => pos(NormalMethod::ALL.iter().position(|&m| m == cfg.normals)),
        P_BEADS => scene.lattice.beads as f64,
        P_SEED => cfg.seed as f64,
        P_DT => cfg.dt as f64,
        P_CHAINS => scene.lattice.chains as f64,
        _ => f64::NAN,
    }
}

/// Name of choice `i` of a choice control (noise, kernel, speed-accuracy).
pub fn choice_name(param: u32, i: u32) -> Option<&'static str> {
    let i = i as usize;
    match param {
        P_NOISE => NOISE_NAMES.get(i).copied(),
        P_KERNEL => KERNEL_NAMES.get(i).copied(),
        P_NORMALS => NORMALS_NAMES.get(i).copied(),
        _ => None,
    }
}
