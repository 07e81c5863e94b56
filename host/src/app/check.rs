//! `sdpd check`: a scene validated without running it: counts, time-step limits,
//! stability, memory and a run-time estimate from a short timed trial.

use super::{SceneArgs, load};
use crate::error::{Failure, Result};
use crate::scenefile::DtRule;
use crate::setup::{self, accelerates, bytes, memory_needed};
use clap::Args;
use sdpd::{HeapStore, Limits, Real};
use std::time::Instant;

/// Options of `sdpd check`.
#[derive(Args, Debug)]
pub struct CheckArgs {
    /// Scene file or preset name.
    scene: String,
    #[command(flatten)]
    scene_args: SceneArgs,
    /// Steps of the timed trial run behind the run-time estimate (0: no trial).
    #[arg(long, value_name = "N")]
    trial_steps: Option<u64>,
}

fn fmt_limit(x: Real) -> String {
    if x.is_finite() {
        format!("{x:.4e}")
    } else {
        "none".into()
    }
}

/// What `time.lambda` means for the kinetic temperature at `ratio = dt / viscous
/// limit`, from the measurements of docs/model.md section 6.3: `lambda = 1` runs
/// cold, about `T/T_set = 1 - 1.3 nu dt/dx^2 = 1 - 0.1625 ratio` (0.850 measured at
/// the viscous limit); `lambda = 0.5` has no resolved bias up to twice the viscous
/// limit and runs 2.5% hot at four times it.
pub fn lambda_note(lambda: f64, ratio: f64) -> String {
    const SOURCE: &str = "docs/model.md 6.3";
    if lambda == 0.5 {
        return if ratio <= 2.0 {
            format!(
                "lambda = 0.5: no resolved temperature bias up to twice the viscous limit ({SOURCE})"
            )
        } else {
            format!(
                "lambda = 0.5: dt is {ratio:.2} times the viscous limit; expect T/kT_set above 1 (1.025 measured at 4 times it, {SOURCE})"
            )
        };
    }
    let expect = crate::error::fmax(1.0 - 0.1625 * ratio, 0.0);
    let measured = "0.850 measured at the viscous limit";
    if lambda == 1.0 {
        format!(
            "lambda = 1: expect T/kT_set ~{expect:.2} at this dt ({measured}, {SOURCE}); lambda = 0.5 removes the bias"
        )
    } else {
        format!(
            "lambda = {}: the temperature bias is measured only for lambda = 1 (T/kT_set ~{expect:.2} at this dt, {measured}) and 0.5 (none), {SOURCE}; lambda = 0.5 removes it",
            crate::number::num(lambda)
        )
    }
}

/// The faster wall's speed over the sound speed.
fn wall_mach(w: &sdpd::Walls, c: &sdpd::Config) -> f64 {
    let u = crate::error::fmax(w.u_lo.abs() as f64, w.u_hi.abs() as f64);
    u / c.eos.sound_speed() as f64
}

/// The walls in one line: their particles, the fluid's span and the wall speeds
/// against the sound speed (the sound limit already counts them: `|v|max`).
fn walls_line(w: &sdpd::Walls, sim: &sdpd::Sim<'_>) -> String {
    let c = sim.params().config();
    let n = sim.kinds().iter().filter(|&&k| k == w.kind).count();
    format!(
        "kind {}: {n} wall particles of {} ({:.1}%), fluid {} <= y < {}; u_lo = {}, u_hi = {} (Mach {:.4} of c = {:.4e}; in |v|max of the sound limit); extrapolation {}",
        w.kind,
        sim.len(),
        100.0 * n as f64 / sim.len().max(1) as f64,
        crate::number::real(w.lo),
        crate::number::real(w.hi),
        crate::number::real(w.u_lo),
        crate::number::real(w.u_hi),
        wall_mach(w, c),
        c.eos.sound_speed(),
        if w.extrapolate { "on" } else { "off" }
    )
}

/// Lees-Edwards shear in one line, and the sound limit with the largest shear
/// speed `gamma_dot Ly / 2` added to `|v|max` (the core's start limits count
/// only the initial velocities and a body-force flow).
fn shear_line(gamma_dot: Real, sim: &sdpd::Sim<'_>, dt: Real) -> (String, Real) {
    let c = sim.params().config();
    let v = gamma_dot.abs() * c.box_len[1] / 2.0;
    let cs = c.eos.sound_speed();
    let lim = 0.25 * c.dx / (cs + sim.start_speed() + v);
    let line = format!(
        "gamma_dot = {}: strain per step gamma_dot dt = {:.4e}; largest shear speed gamma_dot Ly / 2 = {:.4e} (Mach {:.4}); sound limit with it {}: dt is {:.3} of it",
        crate::number::real(gamma_dot),
        (gamma_dot * dt).abs(),
        v,
        v / cs,
        fmt_limit(lim),
        dt / lim
    );
    (line, lim)
}

/// What walls and shear cost: the wall particles are in every pair pass but not
/// integrated; shear adds the pass of the pairs across the sliding boundary.
fn boundary_cost(sim: &sdpd::Sim<'_>, c: &sdpd::Config) -> String {
    let walls = c
        .walls
        .map_or(0, |w| sim.kinds().iter().filter(|&&k| k == w.kind).count());
    let what = match (c.walls.is_some(), c.shear.is_some()) {
        (true, _) => format!(
            "{walls} wall particles take part in every pair pass (their share of the particles is their share of the pair work); they are not integrated"
        ),
        _ => "one extra pass over the pairs across the sliding boundary each step".to_string(),
    };
    format!(
        "{what}; scenes without walls or shear ran at 1.00x (noise on) and 1.04x (kT = 0) the speed of the build before walls and shear existed, within the 5-10% scatter (docs/performance.md, Cost of walls and shear)"
    )
}

/// Run `sdpd check`.
pub fn cmd_check(a: &CheckArgs) -> Result<()> {
    let sets = a.scene_args.sets(None)?;
    let (mut spec, src, sizes) = load(&a.scene, &sets)?;
    let mut store = HeapStore::new(sizes);
    let mut sim = setup::build_resolved(&mut spec, &src, &mut store)?;
    let limits: Limits = sim.start_limits();
    let (bname, blim) = limits.binding();
    crate::trace::log_time_scale(spec.config.dt, spec.steps)
        .map_err(|e| Failure::input(format!("{}: {e}", src.origin)))?;
    let c = &spec.config;
    let l = &spec.lattice;
    let dt = c.dt;
    let beads = l.chains as u64 * if l.chains > 0 { l.beads as u64 } else { 0 };
    println!(
        "scene      {} ({}, units {})",
        spec.name,
        src.origin,
        spec.units.name()
    );
    if !spec.about.is_empty() {
        println!("about      {}", spec.about);
    }
    println!(
        "particles  {} ({} solvent, {beads} beads in {} chains of {})",
        sim.len(),
        sim.len() as u64 - beads,
        l.chains,
        l.beads
    );
    println!("bonds      {}", sim.bonds().len());
    let nz = if c.dim == 3 {
        format!(" x {}", l.n[2])
    } else {
        String::new()
    };
    println!(
        "box        {} x {}{nz} sites, dx = {}, {}D, {} cells",
        l.n[0],
        l.n[1],
        crate::number::real(l.dx),
        c.dim,
        sizes.cells
    );
    let rule = match spec.dt_rule {
        DtRule::Explicit => "given".to_string(),
        DtRule::Fraction(f) => format!("dt_fraction {f} of the binding limit"),
    };
    println!(
        "time step  {} ({rule}), {} steps, simulated time {:.6e}",
        crate::number::real(dt),
        spec.steps,
        spec.steps as f64 * dt as f64
    );
    let vflow = sdpd::analytic::flow_speed(sim.params());
    println!(
        "limits     sound {} (|v|max = {:.4e}: fastest initial particle {:.4e} + flow peak {:.4e}), viscous {}, body-force {}, fene {} (longest bond {:.4e})",
        fmt_limit(limits.sound),
        sim.start_speed(),
        sim.max_speed(),
        vflow,
        fmt_limit(limits.viscous),
        fmt_limit(limits.body),
        fmt_limit(limits.fene),
        sim.max_bond_length()
    );
    if let Some(w) = c.walls {
        println!("walls      {}", walls_line(&w, &sim));
    }
    let shear_limit = c.shear.map(|le| {
        let (line, lim) = shear_line(le.gamma_dot, &sim, dt);
        println!("shear      {line}");
        lim
    });
    if c.walls.is_some() || c.shear.is_some() {
        println!("cost       {}", boundary_cost(&sim, c));
    }
    println!(
        "binding    {bname} {}: dt is {:.3} of it",
        fmt_limit(blim),
        dt / blim,
    );
    let (map_line, map_warnings) = crate::stability::report(c.dim, c.noise, c.kernel, &limits, dt);
    println!("stability  {map_line}");
    if let Some(acc) = spec.accuracy {
        let dep = crate::accuracy::departures(acc, c, dt as f64 / blim as f64);
        let follows = if dep.is_empty() {
            "the scene follows it".to_string()
        } else {
            format!("keys given in the scene win: {}", dep.join(", "))
        };
        println!("accuracy   {} ({}); {follows}", acc.name, acc.describe());
    }
    println!(
        "memory     {} ({} of core storage, Sizes::bytes)",
        bytes(memory_needed(&sizes)),
        bytes(sizes.bytes() as u128)
    );
    let mut warnings = Vec::new();
    // What the predictor weight means for the temperature at this step (only
    // when there is a temperature to bias).
    let bias = if c.kt > 0.0 && limits.viscous.is_finite() && limits.viscous > 0.0 {
        format!(
            "; {}",
            lambda_note(c.lambda as f64, dt as f64 / limits.viscous as f64)
        )
    } else {
        String::new()
    };
    if dt > blim {
        if !a.scene_args.force {
            setup::check_dt(&spec, &src, &limits, false)?;
        }
        warnings.push(format!(
            "time.dt is above the binding {bname} limit (--force){bias}"
        ));
    } else if dt > 0.8 * blim {
        warnings.push(format!(
            "time.dt = {} is within 20% of the binding {bname} limit {}{bias}",
            crate::number::real(dt),
            fmt_limit(blim)
        ));
    }
    if let Some(lim) = shear_limit
        && dt > lim
    {
        warnings.push(format!(
            "time.dt = {} is above the sound limit {} with the shear speed gamma_dot Ly / 2 counted: lower time.dt or shear.gamma_dot",
            crate::number::real(dt),
            fmt_limit(lim)
        ));
    }
    if let Some(w) = c.walls {
        let mach = wall_mach(&w, c);
        if mach > 0.1 {
            warnings.push(format!(
                "the wall speed is Mach {mach:.3} of the sound speed: above 0.1 the fluid is visibly compressible (density varies as Mach^2)"
            ));
        }
    }
    warnings.extend(map_warnings);
    warnings.extend(spec.accuracy.and_then(|a| a.build_warning()));
    if accelerates(&spec) {
        warnings.push(
            "a constant body force accelerates the whole box: the sound limit shrinks as |v| grows"
                .to_string(),
        );
    }
    if !c.noise.fdt_exact(c.dim) {
        warnings.push(format!(
            "noise.variant = \"{}\" breaks the fluctuation-dissipation theorem in {}D",
            c.noise.name(),
            c.dim
        ));
    }
    // Run time from a short timed trial (on a copy of the state: the check leaves
    // nothing behind).
    let trial = a.trial_steps.unwrap_or(u64::MAX).min(spec.steps.max(1));
    if trial > 0 {
        let start = Instant::now();
        let mut done = 0u64;
        while done < trial {
            sim.step().map_err(|e| {
                Failure::sim(format!(
                    "the trial run failed: {e}; the binding limit is {bname} {}",
                    fmt_limit(blim)
                ))
            })?;
            done += 1;
            let t = start.elapsed().as_secs_f64();
            if a.trial_steps.is_none() && (t > 0.5 || done >= 50) && done >= 2 {
                break;
            }
        }
        let secs = crate::error::fmax(start.elapsed().as_secs_f64(), 1e-9);
        let rate = done as f64 / secs;
        println!(
            "estimate   {:.1} s for {} steps ({rate:.1} steps/s over {done} timed steps; outputs not counted)",
            spec.steps as f64 / rate,
            spec.steps
        );
    } else {
        println!("estimate   skipped (--trial-steps 0)");
    }
    for w in &warnings {
        println!("warning    {w}");
    }
    println!("ok");
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::lambda_note;

    #[test]
    fn lambda_note_quotes_the_measured_bias() {
        let one = lambda_note(1.0, 1.0);
        assert!(
            one.starts_with("lambda = 1: expect T/kT_set ~0.84 at this dt"),
            "{one}"
        );
        assert!(
            one.contains("0.850") && one.contains("lambda = 0.5 removes"),
            "{one}"
        );
        assert!(lambda_note(1.0, 0.25).contains("~0.96"));
        let half = lambda_note(0.5, 1.0);
        assert!(half.contains("no resolved temperature bias"), "{half}");
        assert!(lambda_note(0.5, 4.0).contains("1.025"));
        assert!(lambda_note(0.8, 1.0).contains("lambda = 0.8: the temperature bias"));
    }
}
