//! The human summary of a report.

use super::super::Report;
use super::super::estimate::Est;
use super::super::estimate::Rheo;
use super::super::measure::{FlowResult, ShearResult, TemperatureResult, TraceResult};
use super::{e, oe, ratio};
use std::fmt::Write as _;

/// The human summary.
pub fn summary(r: &Report) -> String {
    let mut s = String::new();
    for t in &r.traces {
        let _ = writeln!(
            s,
            "trace {}: scene {} seed {} ({}), steps {} to {}, {} observations used (first {:.0}% skipped)",
            t.path,
            t.scene,
            t.seed,
            t.status,
            t.steps.0,
            t.steps.1,
            t.observations,
            100.0 * r.skip
        );
        if let Some(c) = &t.chain {
            let _ = writeln!(
                s,
                "  chains {} x {} beads: <Rg^2> = {}, <Re^2> = {}",
                c.chains,
                c.beads,
                e(&c.rg2),
                e(&c.re2)
            );
            if let Some(b) = &c.bonds {
                let _ = writeln!(
                    s,
                    "  bonds ({} frames, {} lengths): mean {}, rms {}, largest {:.4} in the frames, {:.4} in the run ({:.3} R0), {:.3}% above 0.9 R0; swelling <Rg^2> / ideal = {}",
                    b.frames,
                    b.samples,
                    e(&b.mean),
                    e(&b.rms),
                    b.max_frames,
                    b.max_run,
                    b.max_run / b.r0,
                    100.0 * b.beyond_0_9_r0,
                    oe(&c.swelling)
                );
            }
            let _ = writeln!(s, "  tau_G (C_G on [0.1, 1]) = {}", oe(&c.tau_g));
            if let (Some(f), Some(d)) = (&c.d_fit, &c.d_l) {
                let _ = writeln!(
                    s,
                    "  D_L = {} (g/(2 dim t) vs 1/t, {} lags; error: {}), D_inf = {}",
                    e(d),
                    f.n,
                    if d.err.is_finite() {
                        d.method.describe()
                    } else {
                        "none with one chain, combine seeds".into()
                    },
                    oe(&c.d_inf)
                );
            }
            for m in &c.rouse {
                let _ = writeln!(
                    s,
                    "  Rouse p = {}: <X_p^2> = {}, tau_p = {}",
                    m.p,
                    e(&m.x2),
                    oe(&m.tau)
                );
            }
            if !c.k.is_empty() {
                let _ = writeln!(
                    s,
                    "  S(k) at {} wave numbers: nu (1/Rg < k < 1/b) = {}{}",
                    c.k.len(),
                    oe(&c.nu_sk),
                    match &c.nu_sk_ideal {
                        Some(i) => format!(
                            " (an ideal chain of this N and Rg, nu = 1/2, gives {:.4e} on the same window)",
                            i.value
                        ),
                        None => String::new(),
                    }
                );
            }
        }
        match &t.temperature {
            Some(tr) => temperature_summary(&mut s, tr),
            None => kind_summary(&mut s, t),
        }
        if let Some(f) = &t.flow {
            flow_summary(&mut s, f);
        }
        if let Some(v) = &t.shear_viscosity {
            shear_summary(&mut s, v);
        }
        if let Some(v) = &t.solvent {
            let _ = writeln!(
                s,
                "  solvent tracers {}: D = {} (g/(2 dim t) vs 1/t, {} lags; error: {})",
                v.tracers,
                e(&v.d),
                v.d_fit.n,
                v.d.method.describe()
            );
        }
        if let Some(d) = &t.summation_density {
            density_summary(&mut s, d, t.flow.as_ref());
        }
    }
    if !r.groups.is_empty() {
        let _ = writeln!(s, "by chain length:");
        let _ = writeln!(
            s,
            "  {:>5} {:>3} {:>24} {:>24} {:>24} {:>24}",
            "N", "n", "<Rg^2>", "<Re^2>", "tau_G", "D"
        );
        for g in &r.groups {
            let _ = writeln!(
                s,
                "  {:>5} {:>3} {:>24} {:>24} {:>24} {:>24}",
                g.beads,
                g.traces,
                e(&g.rg2),
                e(&g.re2),
                oe(&g.tau_g),
                oe(&g.d_inf.or(g.d))
            );
        }
        let sc = &r.scaling;
        let _ = writeln!(
            s,
            "scaling: nu(Rg) = {}, nu(Re) = {}, D ~ N^({}), tau_G ~ N^({}), tau_p ~ (N/p)^({}), tau_p ~ [(p <X_p^2>)^(1/2)]^({})",
            oe(&sc.nu_rg),
            oe(&sc.nu_re),
            oe(&sc.d_exponent),
            oe(&sc.tau_g_exponent),
            oe(&sc.tau_p_exponent),
            oe(&sc.tau_p_size_exponent)
        );
    }
    for w in &r.warnings {
        let _ = writeln!(s, "warning: {w}");
    }
    s
}

/// The kinetic temperatures over the set `kT`, the skip stated; in a flow, what
/// they include and the peculiar ones.
fn temperature_summary(s: &mut String, t: &TemperatureResult) {
    let list = |x: &[Est]| x.iter().map(ratio).collect::<Vec<_>>().join(", ");
    let _ = writeln!(
        s,
        "  temperature T/kT (kT = {:.4e}; {} observations after skipping the first {}): mean {}, per axis {}, per kind {}",
        t.kt_set,
        t.observations,
        t.skipped,
        ratio(&t.mean),
        list(&t.axes),
        list(&t.kinds)
    );
    if t.includes_mean_flow {
        let _ = writeln!(
            s,
            "  these temperatures include the mean flow (only the centre-of-mass velocity is removed)"
        );
        match (&t.peculiar_mean, &t.peculiar_axes) {
            (Some(m), Some(a)) => {
                let _ = writeln!(
                    s,
                    "  peculiar temperature T/kT: mean {}, per axis {} ({})",
                    ratio(m),
                    list(a),
                    t.note.as_deref().unwrap_or("")
                );
            }
            _ => {
                let _ = writeln!(
                    s,
                    "  {}",
                    t.note.as_deref().unwrap_or("no peculiar temperature")
                );
            }
        }
    }
}

/// The kinetic temperature by kind, for a trace without the set `kT`.
fn kind_summary(s: &mut String, t: &TraceResult) {
    if let Some(k) = &t.kind_temperature {
        let list: Vec<String> = k.iter().map(e).collect();
        let _ = writeln!(s, "  kinetic temperature by kind: {}", list.join(", "));
    }
}

/// The summation density, and in a flow its ratio to the count density.
fn density_summary(s: &mut String, d: &Est, f: Option<&FlowResult>) {
    let ratio = f
        .filter(|f| f.number_density_total > 0.0)
        .map_or(String::new(), |f| {
            format!(" = {:.4} N/V", d.value / f.number_density_total)
        });
    let _ = writeln!(
        s,
        "  summation density <d_i> = {}{ratio} (the SPH sum d_i = sum_j W(r_ij); m d_i enters the pressure)",
        e(d)
    );
}

/// The flow measurements.
fn flow_summary(s: &mut String, f: &FlowResult) {
    let _ = writeln!(
        s,
        "  flow: number density N/V = {:.4e}, rho = N m / V = {:.4e} (the rho of rho g in kappa, v_max and tau_xy), g = {:.4e}, L = {:.4e}, {} slabs; Newtonian v_max (scene eta) = {:.4e}",
        f.number_density_total,
        f.number_mass_density,
        f.g,
        f.l,
        f.y.len(),
        f.newtonian_vmax
    );
    if let Some(fit) = &f.fit {
        let _ = writeln!(
            s,
            "  power-law fit: p = {}, Vc = {}, kappa = {} (rms residual {:.3e})",
            e(&fit.p),
            e(&fit.vc),
            e(&fit.kappa),
            fit.rms
        );
    }
    if let Some(b) = &f.balance {
        let _ = writeln!(
            s,
            "  momentum balance: rms(tau_xy - rho g (L/4 - y)) = {:.3e} = {:.3} of rho g L/4; lower-half slope {} (imposed {:.4e})",
            b.rms_deviation,
            b.relative,
            e(&b.slope_lower),
            b.slope_imposed
        );
    }
    if !f.rheology.is_empty() {
        let n = f.rheology.len() as f64;
        let mean = |g: fn(&Rheo) -> f64| f.rheology.iter().map(g).sum::<f64>() / n;
        let _ = writeln!(
            s,
            "  rheology over {} slabs: mean viscosity {:.4e}, Psi1 {:.4e}, Psi2 {:.4e}",
            f.rheology.len(),
            mean(|r| r.viscosity),
            mean(|r| r.psi1),
            mean(|r| r.psi2)
        );
    }
    if !f.bead_peaks.is_empty() {
        let p: Vec<String> = f
            .bead_peaks
            .iter()
            .map(|(y, v)| format!("y/L = {:.3}: {:.3}", y / f.l, v))
            .collect();
        let _ = writeln!(s, "  bead-density peaks (density / mean): {}", p.join(", "));
    }
}

/// The Lees-Edwards shear: rates, viscosity and normal-stress differences.
fn shear_summary(s: &mut String, v: &ShearResult) {
    let _ = writeln!(
        s,
        "  shear: gamma_dot imposed {:.4e}, measured {} (v_x(y) fit over {} slabs, {} profiles; off a line by {:.2}% of gamma_dot Ly/2)",
        v.gamma_dot_imposed,
        e(&v.gamma_dot_measured),
        v.slabs,
        v.profiles,
        100.0 * v.nonlinearity
    );
    let _ = writeln!(
        s,
        "  shear viscosity eta = <tau_xy> / measured gamma_dot = {}; <tau_xy> = {}, N1 = {}, N2 = {}",
        e(&v.eta),
        e(&v.tau_xy),
        e(&v.n1),
        v.n2.as_ref().map_or("n/a in 2D".to_string(), e)
    );
}
