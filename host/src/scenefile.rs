//! Scene files: TOML with every physics option explicit, parsed with unknown keys
//! rejected and errors that carry line and column, validated into a [`Spec`] that
//! maps one to one onto the core's `Config`, `scene::Lattice` and step count.

use crate::accuracy::{self, Accuracy};
use crate::error::{Failure, Result};
use crate::keys;
pub use crate::source::Source;
use sdpd::eos::Eos;
use sdpd::fene::Fene;
use sdpd::kernel::KernelKind;
use sdpd::noise::{NoiseVariant, NormalMethod};
use sdpd::preset::{Scene, Units};
use sdpd::scene::{Lattice, Placement};
use sdpd::{BodyForce, Config, MAX_KINDS, ParamError, Real, Vec3};
use serde::Deserialize;

/// Most Rouse modes per chain in a trace (`output.rouse_modes`).
pub const MAX_ROUSE_MODES: u32 = 1000;
/// Most wave numbers of `S(k)` in a trace (`output.structure_factor`).
pub const MAX_WAVE_NUMBERS: u32 = 1000;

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
    /// The spec of a built-in preset, with default output cadences.
    pub fn from_preset(s: &Scene) -> Self {
        Spec {
            name: s.name.to_string(),
            about: s.about.to_string(),
            units: s.units,
            config: s.config,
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
        let mut last = None;
        for (k, v) in sets {
            set_in(&mut table, k, v.clone());
            src.overridden.push(k.clone());
            // Check after each override, so that an error names the one at fault.
            match File::deserialize(toml::Value::Table(table.clone())) {
                Ok(f) => last = Some(f),
                Err(e) => {
                    let msg = e.message().trim().to_string();
                    let allowed = keys::allowed(k);
                    return Err(Failure::input(format!(
                        "{}: --set {k}={v}: {msg}; {allowed}",
                        src.origin
                    )));
                }
            }
        }
        last.unwrap_or(file)
    };
    let spec = validate(file, &src)?;
    Ok((spec, src))
}

fn finite(src: &Source, path: &str, v: f64) -> Result<Real> {
    if v.is_finite() {
        Ok(v as Real)
    } else {
        Err(src.bad(
            path,
            format!("{path} = {v} is not finite: {}", keys::allowed(path)),
        ))
    }
}

fn choose<T: Copy>(
    src: &Source,
    path: &str,
    name: &str,
    all: &[T],
    name_of: fn(T) -> &'static str,
) -> Result<T> {
    all.iter()
        .copied()
        .find(|&x| name_of(x) == name)
        .ok_or_else(|| {
            src.bad(
                path,
                format!("{path} = \"{name}\" is unknown: {}", keys::allowed(path)),
            )
        })
}

fn validate(f: File, src: &Source) -> Result<Spec> {
    let name_ok = !f.name.is_empty()
        && f.name.len() <= 64
        && f.name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || matches!(c, '.' | '_' | '-'))
        && !f.name.starts_with('.');
    if !name_ok {
        return Err(src.bad(
            "name",
            format!("name = {:?} is invalid: {}", f.name, keys::allowed("name")),
        ));
    }
    if f.about.contains('\n') {
        return Err(src.bad("about", "about has a line break: allowed any one line"));
    }
    let units = match f.units.as_str() {
        "si" => Units::Si,
        "reduced" => Units::Reduced,
        other => {
            return Err(src.bad(
                "units",
                format!("units = \"{other}\" is unknown: {}", keys::allowed("units")),
            ));
        }
    };
    if f.dim != 2 && f.dim != 3 {
        return Err(src.bad(
            "dim",
            format!("dim = {} is out of range: allowed 2 or 3", f.dim),
        ));
    }
    for (v, p) in [(f.steps, "steps"), (f.seed, "seed")] {
        if v > i64::MAX as u64 {
            return Err(src.bad(p, format!("{p} = {v}: {}", keys::allowed(p))));
        }
    }
    let n = f.lattice.n;
    for a in 0..3 {
        if n[a] == 0 {
            return Err(src.bad(
                &format!("box.n[{a}]"),
                format!("box.n[{a}] = 0: allowed each >= 1"),
            ));
        }
    }
    if f.dim == 2 && n[2] != 1 {
        return Err(src.bad(
            "box.n[2]",
            format!(
                "box.n[2] = {} in 2D: allowed 1 (the lattice is one layer)",
                n[2]
            ),
        ));
    }
    let sites = n[0] as u128 * n[1] as u128 * n[2] as u128;
    if sites > u32::MAX as u128 {
        return Err(src.bad(
            "box.n",
            format!(
                "box.n = [{}, {}, {}] gives {sites} particles: allowed at most {} (particle ids are 32-bit)",
                n[0],
                n[1],
                n[2],
                u32::MAX
            ),
        ));
    }
    let dx = finite(src, "box.dx", f.lattice.dx)?;
    let jitter = finite(src, "box.jitter", f.lattice.jitter)?;
    let kinds = f.particles.kinds;
    if !(1..=MAX_KINDS as u8).contains(&kinds) {
        return Err(src.bad(
            "particles.kinds",
            format!("particles.kinds = {kinds} is out of range: allowed 1 to {MAX_KINDS}"),
        ));
    }
    if f.particles.masses.len() != kinds as usize {
        return Err(src.bad(
            "particles.masses",
            format!(
                "particles.masses has {} entries: allowed exactly particles.kinds = {kinds}",
                f.particles.masses.len()
            ),
        ));
    }
    let mut masses = [1.0 as Real; MAX_KINDS];
    for (i, &m) in f.particles.masses.iter().enumerate() {
        masses[i] = finite(src, &format!("particles.masses[{i}]"), m)?;
    }
    for (k, p) in [
        (f.particles.solvent_kind, "particles.solvent_kind"),
        (f.particles.bead_kind, "particles.bead_kind"),
    ] {
        if k >= kinds {
            return Err(src.bad(
                p,
                format!("{p} = {k} is out of range: allowed 0 to {}", kinds - 1),
            ));
        }
    }
    let acc = match &f.accuracy {
        None => None,
        Some(name) => Some(accuracy::find(name).ok_or_else(|| {
            src.bad(
                "accuracy",
                format!(
                    "accuracy = \"{name}\" is unknown: {}",
                    keys::allowed("accuracy")
                ),
            )
        })?),
    };
    let kernel = match (&f.kernel.kind, acc) {
        (Some(k), _) => choose(src, "kernel.kind", k, &KernelKind::ALL, KernelKind::name)?,
        (None, Some(a)) => a.kernel,
        (None, None) => return Err(missing(src, "kernel.kind")),
    };
    let support = match (f.kernel.support, acc) {
        (Some(h), _) => finite(src, "kernel.support", h)?,
        (None, Some(a)) if a.kernel == kernel => a.support_dx * dx,
        (None, Some(a)) => {
            return Err(src.bad(
                "kernel.support",
                format!(
                    "kernel.support is missing: accuracy = \"{}\" sets it only for its own kernel ({}), not for kernel.kind = \"{}\": {}",
                    a.name,
                    a.kernel.name(),
                    kernel.name(),
                    keys::allowed("kernel.support")
                ),
            ));
        }
        (None, None) => return Err(missing(src, "kernel.support")),
    };
    let rho0 = finite(src, "eos.rho0", f.eos.rho0)?;
    let gamma = finite(src, "eos.gamma", f.eos.gamma)?;
    let (p0, eos_c) = match (f.eos.p0, f.eos.c) {
        (Some(p0), None) => (finite(src, "eos.p0", p0)?, None),
        (None, Some(c)) => {
            let c = finite(src, "eos.c", c)?;
            if c <= 0.0 {
                return Err(src.bad(
                    "eos.c",
                    format!(
                        "eos.c = {} is out of range: allowed > 0 and finite",
                        crate::number::num(c as f64)
                    ),
                ));
            }
            (Eos::p0_for_sound_speed(rho0, c, gamma), Some(c))
        }
        (Some(_), Some(_)) => {
            return Err(src.bad(
                "eos.c",
                "eos.p0 and eos.c are both given: allowed exactly one of them",
            ));
        }
        (None, None) => {
            return Err(src.bad(
                "eos",
                "eos.p0 and eos.c are both missing: allowed exactly one",
            ));
        }
    };
    let b = finite(src, "eos.b", f.eos.b)?;
    let noise = match (&f.noise.variant, acc) {
        (Some(v), _) => choose(
            src,
            "noise.variant",
            v,
            &NoiseVariant::ALL,
            NoiseVariant::name,
        )?,
        (None, Some(a)) => a.noise,
        (None, None) => return Err(missing(src, "noise.variant")),
    };
    let normals = match (&f.noise.normals, acc) {
        (Some(v), _) => choose(
            src,
            "noise.normals",
            v,
            &NormalMethod::ALL,
            NormalMethod::name,
        )?,
        (None, Some(a)) => a.normals,
        (None, None) => return Err(missing(src, "noise.normals")),
    };
    let body = body_force(src, &f.body)?;
    let placement = choose(
        src,
        "chains.placement",
        &f.chains.placement,
        &[Placement::Spread, Placement::Packed],
        Placement::name,
    )?;
    let time_dt = match (f.time.dt, f.time.dt_fraction, acc) {
        (None, None, Some(a)) => (None, Some(a.dt_fraction as f64)),
        (dt, fr, _) => (dt, fr),
    };
    let (dt, dt_rule) = match time_dt {
        (Some(dt), None) => (finite(src, "time.dt", dt)?, DtRule::Explicit),
        (None, Some(fr)) => {
            let fr = finite(src, "time.dt_fraction", fr)?;
            if !(fr > 0.0 && fr <= 1.0) {
                return Err(src.bad(
                    "time.dt_fraction",
                    format!(
                        "time.dt_fraction = {} is out of range: allowed 0 < dt_fraction <= 1",
                        crate::number::num(fr as f64)
                    ),
                ));
            }
            // Provisional: any valid step; the run resolves it from the limits.
            (1.0, DtRule::Fraction(fr))
        }
        (Some(_), Some(_)) => {
            return Err(src.bad(
                "time.dt_fraction",
                "time.dt and time.dt_fraction are both given: allowed exactly one",
            ));
        }
        (None, None) => {
            return Err(src.bad(
                "time",
                "time.dt and time.dt_fraction are both missing: allowed exactly one (or an accuracy preset, which sets dt_fraction)",
            ));
        }
    };
    let lambda = finite(src, "time.lambda", f.time.lambda)?;
    let out = &f.output;
    for (v, p) in [
        (out.frames_every, "output.frames_every"),
        (out.observe_every, "output.observe_every"),
        (out.checkpoint_every, "output.checkpoint_every"),
    ] {
        if v > i64::MAX as u64 {
            return Err(src.bad(p, format!("{p} = {v}: {}", keys::allowed(p))));
        }
    }
    if !(1..=100_000).contains(&out.profile_slabs) {
        return Err(src.bad(
            "output.profile_slabs",
            format!(
                "output.profile_slabs = {}: allowed 1 to 100000",
                out.profile_slabs
            ),
        ));
    }
    for (v, p, max) in [
        (out.rouse_modes, "output.rouse_modes", MAX_ROUSE_MODES),
        (
            out.structure_factor,
            "output.structure_factor",
            MAX_WAVE_NUMBERS,
        ),
    ] {
        if v > max {
            return Err(src.bad(p, format!("{p} = {v}: {}", keys::allowed(p))));
        }
    }
    let lattice = Lattice {
        n,
        dx,
        jitter,
        solvent_kind: f.particles.solvent_kind,
        bead_kind: f.particles.bead_kind,
        chains: f.chains.count,
        beads: f.chains.beads,
        placement,
    };
    let config = Config {
        dim: f.dim,
        box_len: lattice.box_len(),
        dx,
        kernel,
        support,
        eos: Eos { p0, rho0, gamma, b },
        eta: finite(src, "fluid.eta", f.fluid.eta)?,
        kt: finite(src, "fluid.kt", f.fluid.kt)?,
        noise,
        normals,
        body,
        fene: Fene {
            k: finite(src, "chains.k", f.chains.k)?,
            r0: finite(src, "chains.r0", f.chains.r0)?,
        },
        kinds,
        masses,
        dt,
        lambda,
        seed: f.seed,
    };
    let spec = Spec {
        name: f.name,
        about: f.about,
        units,
        config,
        lattice,
        steps: f.steps,
        output: Output {
            frames_every: out.frames_every,
            observe_every: out.observe_every,
            checkpoint_every: out.checkpoint_every,
            profile_slabs: out.profile_slabs,
            chains: out.chains,
            rouse_modes: out.rouse_modes,
            structure_factor: out.structure_factor,
            stress: out.stress,
        },
        dt_rule,
        eos_c,
        accuracy: acc,
    };
    check_params(&spec, src)?;
    Ok(spec)
}

fn missing(src: &Source, path: &str) -> Failure {
    src.bad(
        path,
        format!(
            "{path} is missing: {} (or name an accuracy preset, which sets it)",
            keys::allowed(path)
        ),
    )
}

fn number(v: &toml::Value) -> Option<f64> {
    match v {
        toml::Value::Float(x) => Some(*x),
        toml::Value::Integer(i) => Some(*i as f64),
        _ => None,
    }
}

fn body_force(src: &Source, b: &Body) -> Result<BodyForce> {
    let p = "body.g";
    match (b.kind.as_str(), &b.g) {
        ("none", None) => Ok(BodyForce::None),
        ("none", Some(g)) => Err(src.bad(
            p,
            format!("body.g = {g} with body.kind = \"none\": allowed no body.g"),
        )),
        ("reverse-poiseuille", Some(g)) => match number(g) {
            Some(x) => Ok(BodyForce::ReversePoiseuille {
                g: finite(src, p, x)?,
            }),
            None => Err(src.bad(
                p,
                format!("body.g = {g}: allowed a number for body.kind = \"reverse-poiseuille\""),
            )),
        },
        ("constant", Some(g)) => {
            let arr = g.as_array().filter(|a| a.len() == 3);
            let xs: Option<Vec<f64>> = arr.map(|a| a.iter().filter_map(number).collect());
            match xs {
                Some(xs) if xs.len() == 3 => {
                    let mut v = Vec3::zeros();
                    for i in 0..3 {
                        v[i] = finite(src, &format!("body.g[{i}]"), xs[i])?;
                    }
                    Ok(BodyForce::Constant(v))
                }
                _ => Err(src.bad(
                    p,
                    format!(
                        "body.g = {g}: allowed an array of 3 numbers [gx, gy, gz] for body.kind = \"constant\""
                    ),
                )),
            }
        }
        (k @ ("reverse-poiseuille" | "constant"), None) => Err(src.bad(
            "body.kind",
            format!("body.kind = \"{k}\" needs body.g: {}", keys::allowed(p)),
        )),
        (other, _) => Err(src.bad(
            "body.kind",
            format!(
                "body.kind = \"{other}\" is unknown: {}",
                keys::allowed("body.kind")
            ),
        )),
    }
}

/// Cells a grid would need, computed in floating point so that a tiny support
/// cannot overflow: `prod floor(L / support)`.
fn cells_estimate(c: &Config) -> f64 {
    let mut cells = 1.0f64;
    for a in 0..c.dim as usize {
        cells *= crate::error::fmax((c.box_len[a] as f64 / c.support as f64).floor(), 1.0);
    }
    cells
}

/// Most cells a grid may have (the core stores one `u32` per cell).
pub const MAX_CELLS: f64 = 4.0e9;

fn check_params(spec: &Spec, src: &Source) -> Result<()> {
    let p = sdpd::Params::new(&spec.config).map_err(|e| param_failure(&e, spec, src))?;
    let cells = cells_estimate(p.config());
    if cells > MAX_CELLS {
        return Err(src.bad(
            "kernel.support",
            format!(
                "kernel.support = {} needs {cells:.3e} cells for the box: allowed at most {MAX_CELLS:.0e} (raise kernel.support or shrink box.n)",
                spec.config.support
            ),
        ));
    }
    spec.lattice.validate().map_err(|e| match e {
        sdpd::scene::SceneError::Jitter(j) => src.bad(
            "box.jitter",
            format!(
                "box.jitter = {} is out of range: allowed 0 <= jitter < 0.5",
                crate::number::num(j as f64)
            ),
        ),
        sdpd::scene::SceneError::ChainsDoNotFit { needed, available } => {
            let placement = spec.lattice.placement.name();
            if spec.lattice.chains > 0 && spec.lattice.beads == 0 {
                src.bad(
                    "chains.beads",
                    "chains.beads = 0 with chains.count > 0: allowed >= 1",
                )
            } else {
                src.bad(
                    "chains.count",
                    format!(
                        "chains do not fit: chains.count = {} of chains.beads = {} need {needed} sites but {available} are available ({placement}): allowed count * beads <= sites (spread: beads <= sites / count)",
                        spec.lattice.chains, spec.lattice.beads
                    ),
                )
            }
        }
        other => src.bad("box", other),
    })?;
    Ok(())
}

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
