//! From the parsed file to a [`Spec`]: every scalar key checked against its rule
//! in [`crate::keys`] (the messages name the key, its value and the allowed values
//! the rule puts in words), the rules across keys checked here, the accuracy
//! preset's defaults filled in, and the core's own parameter check.

use super::*;

/// A real checked against the rule of `path`.
fn real(src: &Source, path: &str, v: f64) -> Result<Real> {
    keys::check_real(path, v)
        .map(|v| v as Real)
        .map_err(|m| src.bad(path, m))
}

/// An integer checked against the rule of `path`.
fn int(src: &Source, path: &str, v: u64) -> Result<u64> {
    keys::check_int(path, v).map_err(|m| src.bad(path, m))
}

/// A string checked against the rule of `path`.
fn text<'s>(src: &Source, path: &str, v: &'s str) -> Result<&'s str> {
    keys::check_str(path, v).map_err(|m| src.bad(path, m))
}

fn choose<T: Copy>(
    src: &Source,
    path: &str,
    name: &str,
    all: &[T],
    name_of: fn(T) -> &'static str,
) -> Result<T> {
    let name = text(src, path, name)?;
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

pub(super) fn validate(f: File, src: &Source) -> Result<Spec> {
    text(src, "name", &f.name)?;
    text(src, "about", &f.about)?;
    let units = match text(src, "units", &f.units)? {
        "si" => Units::Si,
        _ => Units::Reduced,
    };
    int(src, "dim", f.dim as u64)?;
    int(src, "steps", f.steps)?;
    int(src, "seed", f.seed)?;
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
    let dx = real(src, "box.dx", f.lattice.dx)?;
    let jitter = real(src, "box.jitter", f.lattice.jitter)?;
    let kinds = f.particles.kinds;
    int(src, "particles.kinds", kinds as u64)?;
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
        masses[i] = real(src, &format!("particles.masses[{i}]"), m)?;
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
        Some(name) => Some(accuracy::find(text(src, "accuracy", name)?).ok_or_else(|| {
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
        (Some(h), _) => real(src, "kernel.support", h)?,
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
    let rho0 = real(src, "eos.rho0", f.eos.rho0)?;
    let gamma = real(src, "eos.gamma", f.eos.gamma)?;
    let (p0, eos_c) = match (f.eos.p0, f.eos.c) {
        (Some(p0), None) => (real(src, "eos.p0", p0)?, None),
        (None, Some(c)) => {
            let c = real(src, "eos.c", c)?;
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
    let b = real(src, "eos.b", f.eos.b)?;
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
        (Some(dt), None) => (real(src, "time.dt", dt)?, DtRule::Explicit),
        (None, Some(fr)) => {
            let fr = real(src, "time.dt_fraction", fr)?;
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
    let lambda = real(src, "time.lambda", f.time.lambda)?;
    let out = &f.output;
    for (v, p) in [
        (out.frames_every, "output.frames_every"),
        (out.observe_every, "output.observe_every"),
        (out.checkpoint_every, "output.checkpoint_every"),
        (out.profile_slabs as u64, "output.profile_slabs"),
        (out.rouse_modes as u64, "output.rouse_modes"),
        (out.structure_factor as u64, "output.structure_factor"),
    ] {
        int(src, p, v)?;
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
    let walls = super::boundary::walls(src, f.walls.as_ref(), kinds, &lattice)?;
    let shear = super::boundary::shear(
        src,
        f.shear.as_ref(),
        walls.is_some(),
        lattice.box_len()[0],
        support,
    )?;
    let config = Config {
        dim: f.dim,
        box_len: lattice.box_len(),
        dx,
        kernel,
        support,
        eos: Eos { p0, rho0, gamma, b },
        eta: real(src, "fluid.eta", f.fluid.eta)?,
        kt: real(src, "fluid.kt", f.fluid.kt)?,
        noise,
        normals,
        body,
        fene: Fene {
            k: real(src, "chains.k", f.chains.k)?,
            r0: real(src, "chains.r0", f.chains.r0)?,
        },
        kinds,
        masses,
        dt,
        lambda,
        seed: f.seed,
        walls,
        shear,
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
            tracers: out.tracers,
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
                g: real(src, p, x)?,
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
                        v[i] = real(src, &format!("body.g[{i}]"), xs[i])?;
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
    // Solvent tracers: at most every particle not in a chain.
    let chained = spec.lattice.chains as u64 * spec.lattice.beads as u64;
    let solvent = spec.lattice.sites().saturating_sub(chained);
    if spec.output.tracers as u64 > solvent {
        return Err(src.bad(
            "output.tracers",
            format!(
                "output.tracers = {}: allowed 0 to {solvent} (the solvent particles of this scene)",
                spec.output.tracers
            ),
        ));
    }
    Ok(())
}
