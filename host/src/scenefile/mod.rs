//! Scene files: TOML with every physics option explicit, parsed with unknown keys
//! rejected and errors that carry line and column, validated into a [`Spec`] that
//! maps one to one onto the core's `Config`, `scene::Lattice` and step count.

use crate::accuracy::{self, Accuracy};
use crate::error::{Failure, Result};
use crate::keys;
pub use crate::source::Source;

mod boundary;
mod keymap;
mod validate;

pub use keymap::{file_key, param_failure};
use sdpd::eos::Eos;
use sdpd::fene::Fene;
use sdpd::kernel::KernelKind;
use sdpd::noise::{NoiseVariant, NormalMethod};
use sdpd::preset::{Scene, Units};
use sdpd::scene::{Lattice, Placement};
use sdpd::{BodyForce, Config, MAX_KINDS, Real, Vec3};
use serde::Deserialize;
pub use validate::MAX_CELLS;
use validate::validate;

pub use crate::keys::{MAX_ROUSE_MODES, MAX_WAVE_NUMBERS};

/// How the time step is given.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum DtRule {
    /// `time.dt`, used as given.
    Explicit,
    /// `time.dt_fraction` of the binding limit at the start (resolved by
    /// [`crate::setup::resolve`], which writes the result into `config.dt`).
    Fraction(Real),
}

/// Output cadences of a scene.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Output {
    /// Steps between `/particles` and `/chains` frames (0: none).
    pub frames_every: u64,
    /// Steps between `/observables` and `/profiles` (0: none).
    pub observe_every: u64,
    /// Steps between checkpoints (0: only at the end).
    pub checkpoint_every: u64,
    /// Slabs of the `/profiles` along y.
    pub profile_slabs: u32,
    /// Per chain unwrapped centre of mass in `/observables` (`com`).
    pub chains: bool,
    /// Rouse modes `X_p`, `p = 1..=rouse_modes`, per chain in `/observables` (0: none).
    pub rouse_modes: u32,
    /// Wave numbers of the single-chain `S(k)` per chain in `/observables` (0: none),
    /// log-spaced from `2 pi / min(L)` to `2 pi / dx` (see [`Output::wave_numbers`]).
    pub structure_factor: u32,
    /// Irving-Kirkwood `tau_xy`, `N1`, `N2` per slab in `/profiles`.
    pub stress: bool,
    /// Unwrapped positions of this many solvent particles in `/observables`
    /// (`tracers`; 0: none).
    pub tracers: u32,
}

impl Output {
    /// Default cadences for a run of `steps` on a lattice with `ny` rows: 100 frames,
    /// 400 observations, 4 checkpoints, a slab per two rows.
    pub fn for_steps(steps: u64, ny: u32) -> Self {
        Output {
            frames_every: (steps / 100).max(1),
            observe_every: (steps / 400).max(1),
            checkpoint_every: (steps / 4).max(1),
            profile_slabs: (ny / 2).max(1),
            chains: false,
            rouse_modes: 0,
            structure_factor: 0,
            stress: false,
            tracers: 0,
        }
    }

    /// The wave numbers of `S(k)`: `structure_factor` values log-spaced from
    /// `2 pi / min(L)` (the smallest box length over the `dim` axes) to `2 pi / dx`.
    pub fn wave_numbers(&self, c: &Config) -> Vec<f64> {
        let n = self.structure_factor as usize;
        let lmin = c.box_len[..c.dim as usize]
            .iter()
            .fold(
                f64::INFINITY,
                |a, &l| if (l as f64) < a { l as f64 } else { a },
            );
        let tau = 2.0 * std::f64::consts::PI;
        let (lo, hi) = (tau / lmin, tau / c.dx as f64);
        (0..n)
            .map(|i| {
                if n == 1 {
                    lo
                } else {
                    lo * (hi / lo).powf(i as f64 / (n - 1) as f64)
                }
            })
            .collect()
    }
}

/// A validated scene: what a run needs, and what is printed back as TOML.
#[derive(Clone, Debug, PartialEq)]
pub struct Spec {
    /// Scene name (file names derive from it).
    pub name: String,
    /// One line about the scene.
    pub about: String,
    /// Units of every number.
    pub units: Units,
    /// Model parameters; `config.dt` is final once [`DtRule`] is resolved.
    pub config: Config,
    /// Particles and chains.
    pub lattice: Lattice,
    /// Steps of a run.
    pub steps: u64,
    /// Output cadences.
    pub output: Output,
    /// How the time step was given.
    pub dt_rule: DtRule,
    /// The sound speed, when the file gave `eos.c` instead of `eos.p0`.
    pub eos_c: Option<Real>,
    /// The accuracy preset the file names (`accuracy = "..."`), if any.
    pub accuracy: Option<&'static Accuracy>,
}

impl Spec {
    /// The spec of a built-in preset, with default output cadences. The masses of
    /// kinds not in use are 1, as in a scene file (which lists only those in use).
    pub fn from_preset(s: &Scene) -> Self {
        let mut config = s.config;
        for m in config.masses.iter_mut().skip(s.config.kinds as usize) {
            *m = 1.0;
        }
        Spec {
            name: s.name.to_string(),
            about: s.about.to_string(),
            units: s.units,
            config,
            lattice: s.lattice,
            steps: s.steps,
            output: Output::for_steps(s.steps, s.lattice.n[1]),
            dt_rule: DtRule::Explicit,
            eos_c: None,
            accuracy: None,
        }
    }

    /// The core scene (name and about are not needed by the core).
    pub fn core_scene(&self) -> Scene {
        Scene {
            name: "",
            about: "",
            units: self.units,
            config: self.config,
            lattice: self.lattice,
            steps: self.steps,
        }
    }
}

// ---------------------------------------------------------------- file structs

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct File {
    name: String,
    #[serde(default)]
    about: String,
    units: String,
    dim: u8,
    steps: u64,
    seed: u64,
    accuracy: Option<String>,
    #[serde(rename = "box")]
    lattice: BoxT,
    particles: Particles,
    #[serde(default)]
    kernel: KernelT,
    eos: EosT,
    fluid: Fluid,
    #[serde(default)]
    noise: NoiseT,
    body: Body,
    walls: Option<WallsT>,
    shear: Option<ShearT>,
    chains: Chains,
    time: Time,
    output: OutputT,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct BoxT {
    n: [u32; 3],
    dx: f64,
    jitter: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Particles {
    kinds: u8,
    masses: Vec<f64>,
    solvent_kind: u8,
    bead_kind: u8,
}

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct KernelT {
    kind: Option<String>,
    support: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct EosT {
    p0: Option<f64>,
    c: Option<f64>,
    rho0: f64,
    gamma: f64,
    b: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Fluid {
    eta: f64,
    kt: f64,
}

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct NoiseT {
    variant: Option<String>,
    normals: Option<String>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Body {
    kind: String,
    g: Option<toml::Value>,
}

/// The optional `[walls]` section.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct WallsT {
    kind: u8,
    lo: f64,
    hi: f64,
    #[serde(default)]
    u_lo: f64,
    #[serde(default)]
    u_hi: f64,
    #[serde(default)]
    extrapolate: bool,
    #[serde(default)]
    repulsion: f64,
}

/// The optional `[shear]` section.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ShearT {
    gamma_dot: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Chains {
    count: u32,
    beads: u32,
    k: f64,
    r0: f64,
    placement: String,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Time {
    dt: Option<f64>,
    dt_fraction: Option<f64>,
    lambda: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct OutputT {
    frames_every: u64,
    observe_every: u64,
    checkpoint_every: u64,
    profile_slabs: u32,
    #[serde(default)]
    chains: bool,
    #[serde(default)]
    rouse_modes: u32,
    #[serde(default)]
    structure_factor: u32,
    #[serde(default)]
    stress: bool,
    #[serde(default)]
    tracers: u32,
}

// ---------------------------------------------------------------- parsing

/// One `--set key=value`: a dotted key and a TOML value (a bare word is a string).
pub fn parse_set(kv: &str) -> Result<(String, toml::Value)> {
    let Some((k, v)) = kv.split_once('=') else {
        return Err(Failure::input(format!(
            "--set {kv}: expected key=value with a dotted key, e.g. --set fluid.kt=0.5"
        )));
    };
    let k = k.trim().to_string();
    let v = v.trim();
    if keys::find(&k).is_none() || k.contains('[') {
        let known: Vec<&str> = keys::KEYS.iter().map(|k| k.path).collect();
        return Err(Failure::input(format!(
            "--set {kv}: unknown key `{k}`: allowed one of {}",
            known.join(", ")
        )));
    }
    let value = match v.parse::<toml::Value>() {
        Ok(val) => val,
        Err(_) => toml::Value::String(v.to_string()),
    };
    Ok((k, value))
}

fn set_in(table: &mut toml::Table, key: &str, value: toml::Value) {
    if key == "accuracy" {
        // Naming a preset on the command line lets it set the run-time choices:
        // the file's normal method and time step give way (noise variant and kernel
        // stay as the file gives them).
        for (t, k) in [
            ("noise", "normals"),
            ("time", "dt"),
            ("time", "dt_fraction"),
        ] {
            if let Some(toml::Value::Table(sub)) = table.get_mut(t) {
                sub.remove(k);
            }
        }
    }
    let mut parts: Vec<&str> = key.split('.').collect();
    let last = parts.pop().unwrap_or(key);
    let mut t = table;
    for p in parts {
        let entry = t
            .entry(p.to_string())
            .or_insert_with(|| toml::Value::Table(toml::Table::new()));
        if !entry.is_table() {
            *entry = toml::Value::Table(toml::Table::new());
        }
        t = match entry {
            toml::Value::Table(t) => t,
            _ => unreachable!("just made a table"),
        };
    }
    // Giving one of a pair of alternatives replaces the other.
    let other = match key {
        "eos.p0" => Some("c"),
        "eos.c" => Some("p0"),
        "time.dt" => Some("dt_fraction"),
        "time.dt_fraction" => Some("dt"),
        _ => None,
    };
    if let Some(o) = other {
        t.remove(o);
    }
    t.insert(last.to_string(), value);
}

/// Parse and validate scene text, applying `sets` (from `--set`, `--seed`, `--steps`)
/// on top. The result has `config.dt` final for an explicit time step; a
/// `dt_fraction` is resolved later, once the initial state is known.
pub fn parse(origin: &str, text: &str, sets: &[(String, toml::Value)]) -> Result<(Spec, Source)> {
    let mut src = Source {
        origin: origin.to_string(),
        text: text.to_string(),
        overridden: Vec::new(),
    };
    let file: File = toml::from_str(text).map_err(|e| src.serde_error(&e))?;
    let file = if sets.is_empty() {
        file
    } else {
        let mut table: toml::Table = text.parse().map_err(|e| src.serde_error(&e))?;
        // The file after each override: a failure is blamed on the override after
        // the last state that read, so that an error names the one at fault while
        // a section can be built up over several overrides (`--set walls.kind=2
        // --set walls.lo=3 ...`).
        let mut blame = None;
        let mut last = None;
        for (k, v) in sets {
            set_in(&mut table, k, v.clone());
            src.overridden.push(k.clone());
            match File::deserialize(toml::Value::Table(table.clone())) {
                Ok(f) => {
                    blame = None;
                    last = Some(f);
                }
                Err(e) if blame.is_none() => blame = Some((k, v, e)),
                Err(_) => {}
            }
        }
        if let Some((k, v, e)) = blame {
            let msg = e.message().trim().to_string();
            let allowed = keys::allowed(k);
            return Err(Failure::input(format!(
                "{}: --set {k}={v}: {msg}; {allowed}",
                src.origin
            )));
        }
        last.unwrap_or(file)
    };
    let spec = validate(file, &src)?;
    Ok((spec, src))
}
