//! From a validated [`Spec`] to a built simulation: storage sizes checked against
//! memory before anything is allocated, the build with its errors mapped onto scene
//! keys, and `dt_fraction` resolved against the time-step limits at the start
//! (`Sim::start_limits` of the core).

use crate::error::{Failure, Result};
use crate::scenefile::{DtRule, Source, Spec, file_key};
use sdpd::HeapStore;
use sdpd::preset::SetupError;
use sdpd::scene::SceneError;
use sdpd::{BodyForce, BuildError, Limits, Params, Sim, Sizes};

/// Bytes of host-side buffers per particle on top of the core's storage (trace
/// frames, checkpoint encoding).
pub const HOST_BYTES_PER_PARTICLE: usize = 160;

/// Memory a run may use: `SDPD_MAX_MEMORY` (bytes) if set, else 80% of the
/// available memory (Linux `MemAvailable`), else 16 GiB.
pub fn memory_limit() -> u64 {
    if let Some(v) = std::env::var("SDPD_MAX_MEMORY")
        .ok()
        .and_then(|s| s.trim().parse::<u64>().ok())
    {
        return v;
    }
    if let Ok(s) = std::fs::read_to_string("/proc/meminfo") {
        for line in s.lines() {
            if let Some(rest) = line.strip_prefix("MemAvailable:") {
                let kb: Option<u64> = rest.split_whitespace().next().and_then(|x| x.parse().ok());
                if let Some(kb) = kb {
                    return kb * 1024 / 10 * 8;
                }
            }
        }
    }
    16 << 30
}

/// Refuse (exit 2) an `SDPD_MAX_MEMORY` that is not a whole number of bytes
/// (which [`memory_limit`] would otherwise ignore).
pub fn check_memory_env() -> Result<()> {
    match std::env::var("SDPD_MAX_MEMORY") {
        Ok(v) if v.trim().parse::<u64>().is_err() => Err(Failure::input(format!(
            "SDPD_MAX_MEMORY = {v:?}: allowed a whole number of bytes, 0 to {} (e.g. SDPD_MAX_MEMORY=8589934592 for 8 GiB), or unset for 80% of the available memory",
            u64::MAX
        ))),
        Err(std::env::VarError::NotUnicode(v)) => Err(Failure::input(format!(
            "SDPD_MAX_MEMORY = {v:?}: allowed a whole number of bytes"
        ))),
        _ => Ok(()),
    }
}

/// Bytes in words: `1.5 MiB`.
pub fn bytes(n: u128) -> String {
    let units = ["B", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"];
    let mut x = n as f64;
    let mut u = 0;
    while x >= 1024.0 && u < units.len() - 1 {
        x /= 1024.0;
        u += 1;
    }
    if u == 0 {
        format!("{n} B")
    } else {
        format!("{x:.1} {}", units[u])
    }
}

/// Memory needed by a run of these sizes: the core's storage plus host buffers.
pub fn memory_needed(s: &Sizes) -> u128 {
    s.bytes() as u128 + s.particles as u128 * HOST_BYTES_PER_PARTICLE as u128
}

/// The storage sizes of the scene, refused when they exceed [`memory_limit`].
pub fn sizes(spec: &Spec, src: &Source) -> Result<Sizes> {
    sizes_within(spec, src, memory_limit())
}

/// The storage sizes of the scene, refused when they exceed `limit` bytes.
pub fn sizes_within(spec: &Spec, src: &Source, limit: u64) -> Result<Sizes> {
    let sizes = spec
        .core_scene()
        .sizes()
        .map_err(|e| setup_failure(&e, spec, src))?;
    let need = memory_needed(&sizes);
    let limit = limit as u128;
    if need > limit {
        let n = spec.lattice.n;
        let per =
            (sizes.bytes() / sizes.particles.max(1)) as u128 + HOST_BYTES_PER_PARTICLE as u128;
        return Err(src.bad(
            "box.n",
            format!(
                "box.n = [{}, {}, {}] needs {} for {} particles but {} are available: allowed box.n[0] * box.n[1] * box.n[2] <= {} (set SDPD_MAX_MEMORY to change the limit)",
                n[0],
                n[1],
                n[2],
                bytes(need),
                sizes.particles,
                bytes(limit),
                limit / per.max(1)
            ),
        ));
    }
    Ok(sizes)
}

/// Map a setup error onto the scene file.
pub fn setup_failure(e: &SetupError, spec: &Spec, src: &Source) -> Failure {
    match e {
        SetupError::Param(p) => crate::scenefile::param_failure(p, spec, src),
        SetupError::Scene(s) => scene_failure(s, spec, src),
        SetupError::Build(b) => build_failure(b, spec, src),
    }
}

/// Map a lattice error onto the scene file: a wall surface off the lattice names
/// its key, a chain on wall sites the chains.
fn scene_failure(e: &SceneError, spec: &Spec, src: &Source) -> Failure {
    match (*e, spec.config.walls) {
        (SceneError::WallOffLattice { y }, Some(w)) => {
            let key = if y == w.lo as f64 { "walls.lo" } else { "walls.hi" };
            src.bad(
                key,
                format!(
                    "{key} = {} is not on a lattice plane: allowed a whole number of box.dx = {}",
                    crate::number::num(y),
                    crate::number::real(spec.lattice.dx)
                ),
            )
        }
        (SceneError::ChainInWall { chain }, Some(w)) => src.bad(
            "chains.count",
            format!(
                "chains.count = {}: chain {chain} has beads on wall sites: allowed chains within the fluid, walls.lo = {} <= y < walls.hi = {} (fewer or shorter chains, or chains.placement = \"packed\")",
                spec.lattice.chains,
                crate::number::real(w.lo),
                crate::number::real(w.hi)
            ),
        ),
        _ => src.bad("chains.count", e),
    }
}

/// Map a build error onto the scene file.
pub fn build_failure(e: &BuildError, spec: &Spec, src: &Source) -> Failure {
    match *e {
        BuildError::Param(p) => crate::scenefile::param_failure(&p, spec, src),
        BuildError::BondTooLong { bond, length, r0 } => src.bad(
            "chains.r0",
            format!(
                "chains.r0 = {r0}: bond {bond} starts at length {length:.6}, at or beyond R0: allowed chains.r0 > every bond length at the start (about box.dx * (1 + 2 * box.jitter * sqrt(dim)))"
            ),
        ),
        BuildError::UnknownKind { id, kind } => src.bad(
            "particles.kinds",
            format!(
                "particle {id} has kind {kind}: allowed kinds below particles.kinds = {}",
                spec.config.kinds
            ),
        ),
        BuildError::Step(s) => src.bad(
            "time.dt",
            format!("the initial forces failed: {s}; check the parameters and the time step"),
        ),
        BuildError::Wall { id, rule } => src.bad(
            "walls.kind",
            format!(
                "walls.kind = {}: particle {id}: {rule}",
                spec.config.walls.map_or(0, |w| w.kind)
            ),
        ),
        other => Failure::input(format!("{}: cannot build the scene: {other}", src.origin)),
    }
}

/// Build the scene into `store`.
pub fn build<'a>(spec: &Spec, src: &Source, store: &'a mut HeapStore) -> Result<Sim<'a>> {
    spec.core_scene()
        .build(store.view())
        .map_err(|e| setup_failure(&e, spec, src))
}

/// Resolve `dt_fraction` into `config.dt` with a probe build of the initial state,
/// and return the storage sizes (for callers that need the final step without
/// running; a run resolves on its own build with [`build_resolved`]).
pub fn resolve(spec: &mut Spec, src: &Source) -> Result<Sizes> {
    resolve_within(spec, src, memory_limit())
}

/// [`resolve`] with a memory limit of `limit` bytes instead of [`memory_limit`].
pub fn resolve_within(spec: &mut Spec, src: &Source, limit: u64) -> Result<Sizes> {
    let sizes = sizes_within(spec, src, limit)?;
    if matches!(spec.dt_rule, DtRule::Fraction(_)) {
        let mut probe = HeapStore::new(sizes);
        build_resolved(spec, src, &mut probe)?;
    }
    Ok(sizes)
}

/// Build the scene into `store` and, for a `dt_fraction`, resolve `config.dt`
/// from the time-step limits of the built state: one build either way. The state
/// is built with the provisional step, then given the final one with
/// `Sim::set_params`, which recomputes the forces of step 0; the initial state
/// (lattice, velocities) does not depend on the step, so the result is bit for
/// bit the state built with the final step.
pub fn build_resolved<'a>(
    spec: &mut Spec,
    src: &Source,
    store: &'a mut HeapStore,
) -> Result<Sim<'a>> {
    let mut sim = build(spec, src, store)?;
    let DtRule::Fraction(f) = spec.dt_rule else {
        return Ok(sim);
    };
    let binding = sim.start_limits().binding();
    let dt = f * binding.1;
    if !(dt > 0.0 && dt.is_finite()) {
        return Err(src.bad(
            "time.dt_fraction",
            format!(
                "time.dt_fraction = {f} of the binding {} limit {} gives dt = {}: allowed a finite dt > 0 (give time.dt instead)",
                binding.0,
                binding.1,
                crate::number::real(dt)
            ),
        ));
    }
    spec.config.dt = dt;
    let params =
        Params::new(&spec.config).map_err(|e| crate::scenefile::param_failure(&e, spec, src))?;
    sim.set_params(params)
        .map_err(|e| build_failure(&e, spec, src))?;
    Ok(sim)
}

/// Refuse a time step above the binding limit at the start unless `force`.
pub fn check_dt(spec: &Spec, src: &Source, limits: &Limits, force: bool) -> Result<()> {
    let (name, lim) = limits.binding();
    let dt = spec.config.dt;
    if dt > lim && !force {
        let key = if matches!(spec.dt_rule, DtRule::Fraction(_)) {
            "time.dt_fraction"
        } else {
            "time.dt"
        };
        return Err(src.bad(
            key,
            format!(
                "{} = {} is above the binding {name} time-step limit {lim:.6e}: allowed time.dt <= {lim:.6e} (or run with --force)",
                file_key("dt", spec),
                crate::number::real(dt)
            ),
        ));
    }
    Ok(())
}

/// Whether the body force is a constant acceleration of a box without walls (the
/// whole box speeds up, so the sound limit shrinks as the run goes on; walls hold
/// the flow to a steady channel profile instead).
pub fn accelerates(spec: &Spec) -> bool {
    matches!(spec.config.body, BodyForce::Constant(_)) && spec.config.walls.is_none()
}
