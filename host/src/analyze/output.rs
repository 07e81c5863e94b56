//! The report as a human summary, JSON, CSV tables and SVG plots.

use super::Report;
use super::estimate::{Est, rpf_shape, rpf_tau_xy};
use super::measure::{FlowResult, TraceResult};
use super::svg::{Plot, Series};
use crate::error::{InputContext, Result};
use std::fmt::Write as _;
use std::path::Path;

fn e(x: &Est) -> String {
    if x.err.is_finite() {
        format!("{:.4e} ± {:.2e}", x.value, x.err)
    } else {
        format!("{:.4e}", x.value)
    }
}

/// A ratio near 1 (a temperature over the set one): 4 decimals.
fn ratio(x: &Est) -> String {
    if x.err.is_finite() {
        format!("{:.4} ± {:.4}", x.value, x.err)
    } else {
        format!("{:.4}", x.value)
    }
}

fn oe(x: &Option<Est>) -> String {
    x.as_ref().map_or("n/a".to_string(), e)
}

/// The JSON of the report (non-finite numbers are `null`).
pub fn json(r: &Report) -> String {
    serde_json::to_string_pretty(r).expect("the report serialises")
}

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
            if let Some(f) = &c.d_fit {
                let _ = writeln!(
                    s,
                    "  D_L = {} (g/(2 dim t) vs 1/t, {} lags), D_inf = {}",
                    e(&f.a),
                    f.n,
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
                    "  S(k) at {} wave numbers: nu (1/Rg < k < 1/b) = {}",
                    c.k.len(),
                    oe(&c.nu_sk)
                );
            }
        }
        if let Some(k) = &t.kind_temperature {
            let list: Vec<String> = k.iter().map(e).collect();
            match &t.temperature_ratio {
                Some(r) => {
                    let ratios: Vec<String> = r.iter().map(ratio).collect();
                    let _ = writeln!(
                        s,
                        "  kinetic temperature by kind: T/kT = {} (T = {})",
                        ratios.join(", "),
                        list.join(", ")
                    );
                }
                None => {
                    let _ = writeln!(s, "  kinetic temperature by kind: {}", list.join(", "));
                }
            }
        }
        if let Some(f) = &t.flow {
            flow_summary(&mut s, f);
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

fn flow_summary(s: &mut String, f: &FlowResult) {
    let _ = writeln!(
        s,
        "  flow: rho = {:.4e}, g = {:.4e}, L = {:.4e}, {} slabs; Newtonian v_max (scene eta) = {:.4e}",
        f.rho,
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
        let mean = |g: fn(&super::estimate::Rheo) -> f64| f.rheology.iter().map(g).sum::<f64>() / n;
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

/// The name a trace's files start with: its file stem; for segments joined into
/// one run (`a + b + ...`), the first segment's, after its folder's name (the
/// segments of several runs often share file names, e.g. `run/seg-0.mcap`).
fn stem(t: &TraceResult) -> String {
    let first = t.path.split(" + ").next().unwrap_or(&t.path);
    let first = first.split(".mcap").next().unwrap_or(first);
    let p = Path::new(first);
    let name = p
        .file_name()
        .map_or("trace".to_string(), |s| s.to_string_lossy().to_string());
    let folder = p.parent().and_then(|d| d.file_name());
    match folder {
        Some(d) if t.path.contains(" + ") => format!("{}-{name}", d.to_string_lossy()),
        _ => name,
    }
}

fn write(dir: &Path, name: &str, text: &str) -> Result<()> {
    let p = dir.join(name);
    std::fs::write(&p, text).input(format!("{}: cannot write", p.display()))
}

fn num(x: f64) -> String {
    if x.is_finite() {
        format!("{x:e}")
    } else {
        String::new()
    }
}

/// Write the CSV tables into `dir` (created): `groups.csv`, and per trace
/// `<stem>-cg.csv`, `-msd.csv`, `-rouse.csv`, `-sk.csv`, `-profile.csv`.
pub fn write_csv(r: &Report, dir: &Path) -> Result<()> {
    std::fs::create_dir_all(dir).input(format!("--csv {}: cannot create", dir.display()))?;
    let mut g = String::from(
        "beads,traces,rg2,rg2_err,re2,re2_err,tau_g,tau_g_err,d,d_err,d_inf,d_inf_err,nu_sk,nu_sk_err\n",
    );
    let o = |x: &Option<Est>| match x {
        Some(x) => format!("{},{}", num(x.value), num(x.err)),
        None => ",".into(),
    };
    for gr in &r.groups {
        let _ = writeln!(
            g,
            "{},{},{},{},{},{},{},{}",
            gr.beads,
            gr.traces,
            o(&Some(gr.rg2)),
            o(&Some(gr.re2)),
            o(&gr.tau_g),
            o(&gr.d),
            o(&gr.d_inf),
            o(&gr.nu_sk)
        );
    }
    write(dir, "groups.csv", &g)?;
    let mut rouse_all = String::from("beads,p,n_over_p,x2,x2_err,tau_p,tau_p_err\n");
    for gr in &r.groups {
        for (p, x2, tau) in &gr.rouse {
            let _ = writeln!(
                rouse_all,
                "{},{p},{},{},{}",
                gr.beads,
                num(gr.beads as f64 / *p as f64),
                o(&Some(*x2)),
                o(tau)
            );
        }
    }
    write(dir, "rouse.csv", &rouse_all)?;
    for t in &r.traces {
        let st = stem(t);
        if let Some(c) = &t.chain {
            let mut s = String::from("t,c_g\n");
            for (j, v) in c.c_g.iter().enumerate() {
                let _ = writeln!(s, "{},{}", num(j as f64 * c.dt_obs), num(*v));
            }
            write(dir, &format!("{st}-cg.csv"), &s)?;
            if !c.msd.is_empty() {
                let mut s = String::from("t,msd\n");
                for (j, v) in c.msd.iter().enumerate() {
                    let _ = writeln!(s, "{},{}", num((j + 1) as f64 * c.dt_obs), num(*v));
                }
                write(dir, &format!("{st}-msd.csv"), &s)?;
            }
            if !c.rouse.is_empty() {
                let mut s = String::from("t");
                for m in &c.rouse {
                    let _ = write!(s, ",c_{}", m.p);
                }
                s.push('\n');
                let n = c.rouse[0].c.len();
                for j in 0..n {
                    let _ = write!(s, "{}", num(j as f64 * c.dt_obs));
                    for m in &c.rouse {
                        let _ = write!(s, ",{}", num(m.c.get(j).copied().unwrap_or(f64::NAN)));
                    }
                    s.push('\n');
                }
                write(dir, &format!("{st}-rouse.csv"), &s)?;
            }
            if !c.k.is_empty() {
                let mut s = String::from("k,s_k\n");
                for (k, v) in c.k.iter().zip(&c.s_k) {
                    let _ = writeln!(s, "{},{}", num(*k), num(*v));
                }
                write(dir, &format!("{st}-sk.csv"), &s)?;
            }
        }
        if let Some(f) = &t.flow {
            let mut s = String::from(
                "y,vx,vx_err,vx_fit,tau_xy,tau_xy_err,tau_xy_imposed,n1,n1_err,n2,n2_err",
            );
            for k in 0..f.density.len() {
                let _ = write!(s, ",density_{k},density_{k}_err");
            }
            s.push('\n');
            let rho_g = f.rho * f.g;
            for (i, y) in f.y.iter().enumerate() {
                let fitv = f.fit.map_or(f64::NAN, |fit| {
                    let q = f.l / 4.0;
                    if *y < f.l / 2.0 {
                        rpf_shape(*y, q, q, fit.p.value, fit.vc.value)
                    } else {
                        -rpf_shape(*y - f.l / 2.0, q, q, fit.p.value, fit.vc.value)
                    }
                });
                let get = |v: &Vec<Est>| {
                    v.get(i).map_or(",".to_string(), |x| {
                        format!("{},{}", num(x.value), num(x.err))
                    })
                };
                let _ = write!(
                    s,
                    "{},{},{},{},{},{},{}",
                    num(*y),
                    get(&f.vx),
                    num(fitv),
                    get(&f.tau_xy),
                    num(rpf_tau_xy(rho_g, f.l, *y)),
                    get(&f.n1),
                    get(&f.n2)
                );
                for d in &f.sigma_diag {
                    let _ = write!(s, ",{}", get(d));
                }
                for d in &f.density {
                    let _ = write!(s, ",{}", get(d));
                }
                s.push('\n');
            }
            write(dir, &format!("{st}-profile.csv"), &s)?;
            let mut s = String::from("y,shear_rate,viscosity,psi1,psi2\n");
            for h in &f.rheology {
                let _ = writeln!(
                    s,
                    "{},{},{},{},{}",
                    num(h.y),
                    num(h.shear_rate),
                    num(h.viscosity),
                    num(h.psi1),
                    num(h.psi2)
                );
            }
            write(dir, &format!("{st}-rheology.csv"), &s)?;
        }
    }
    Ok(())
}

fn plot(title: &str, xl: &str, yl: &str, logx: bool, logy: bool, series: Vec<Series>) -> Plot {
    Plot {
        title: title.into(),
        xlabel: xl.into(),
        ylabel: yl.into(),
        logx,
        logy,
        series,
    }
}

fn fit_line(x: &[f64], c: f64, expo: f64) -> Vec<(f64, f64)> {
    x.iter().map(|&v| (v, c * v.powf(expo))).collect()
}

fn power_series(name: &str, pts: &[(f64, f64, f64)]) -> Vec<Series> {
    let mut v = vec![Series::points(name, pts.to_vec())];
    let (x, y): (Vec<f64>, Vec<f64>) = pts.iter().map(|p| (p.0, p.1)).unzip();
    if let Some(l) = super::estimate::power_law(&x, &y) {
        let lo = x
            .iter()
            .copied()
            .fold(f64::INFINITY, |a, b| if b < a { b } else { a });
        let hi = x
            .iter()
            .copied()
            .fold(0.0, |a, b| if b > a { b } else { a });
        v.push(Series::line(
            format!("fit: exponent {:.3}", l.b.value),
            fit_line(&[lo, hi], l.a.value.exp(), l.b.value),
        ));
    }
    v
}

/// Write the SVG plots of the figures the traces hold data for into `dir`.
/// Across chain lengths (paper figures 1, 3-6): `fig1-rg2-vs-n.svg`,
/// `fig3-d-vs-n.svg`, `fig4-tau-g-vs-n.svg`, `fig5-tau-p-vs-n-over-p.svg`,
/// `fig6-tau-p-vs-mode-size.svg`; per trace: `<stem>-fig2-sk.svg`, `<stem>-cg.svg`,
/// `<stem>-msd.svg`, and for flows `<stem>-fig8-velocity.svg`,
/// `<stem>-fig9-density.svg`, `<stem>-fig10-tau-xy.svg`,
/// `<stem>-fig11-normal-stresses.svg`, `<stem>-fig12-normal-stress.svg`,
/// `<stem>-viscosity.svg`.
pub fn write_plots(r: &Report, dir: &Path) -> Result<()> {
    std::fs::create_dir_all(dir).input(format!("--plots {}: cannot create", dir.display()))?;
    let g = &r.groups;
    if !g.is_empty() {
        let rg: Vec<_> = g
            .iter()
            .map(|g| (g.beads as f64, g.rg2.value, g.rg2.err))
            .collect();
        let re: Vec<_> = g
            .iter()
            .map(|g| (g.beads as f64, g.re2.value, g.re2.err))
            .collect();
        let mut s = power_series("<Rg^2>", &rg);
        s.extend(power_series("<Re^2>", &re));
        write(
            dir,
            "fig1-rg2-vs-n.svg",
            &plot("Chain size vs N", "N", "<Rg^2>, <Re^2>", true, true, s).svg(),
        )?;
        let d: Vec<_> = g
            .iter()
            .filter_map(|g| g.d_inf.or(g.d).map(|d| (g.beads as f64, d.value, d.err)))
            .collect();
        if !d.is_empty() {
            write(
                dir,
                "fig3-d-vs-n.svg",
                &plot(
                    "Diffusion coefficient vs N",
                    "N",
                    "D",
                    true,
                    true,
                    power_series("D", &d),
                )
                .svg(),
            )?;
        }
        let t: Vec<_> = g
            .iter()
            .filter_map(|g| g.tau_g.map(|d| (g.beads as f64, d.value, d.err)))
            .collect();
        if !t.is_empty() {
            write(
                dir,
                "fig4-tau-g-vs-n.svg",
                &plot(
                    "Longest relaxation time vs N",
                    "N",
                    "tau_G",
                    true,
                    true,
                    power_series("tau_G", &t),
                )
                .svg(),
            )?;
        }
        let mut np = Vec::new();
        let mut sz = Vec::new();
        for gr in g {
            for (p, x2, tau) in &gr.rouse {
                if let Some(t) = tau {
                    np.push((gr.beads as f64 / *p as f64, t.value, t.err));
                    sz.push(((*p as f64 * x2.value).sqrt(), t.value, t.err));
                }
            }
        }
        if !np.is_empty() {
            write(
                dir,
                "fig5-tau-p-vs-n-over-p.svg",
                &plot(
                    "Rouse relaxation times vs N/p",
                    "N/p",
                    "tau_p",
                    true,
                    true,
                    power_series("tau_p", &np),
                )
                .svg(),
            )?;
            write(
                dir,
                "fig6-tau-p-vs-mode-size.svg",
                &plot(
                    "Rouse relaxation times vs (p <X_p^2>)^(1/2)",
                    "(p <X_p^2>)^(1/2)",
                    "tau_p",
                    true,
                    true,
                    power_series("tau_p", &sz),
                )
                .svg(),
            )?;
        }
    }
    for t in &r.traces {
        let st = stem(t);
        if let Some(c) = &t.chain {
            if !c.k.is_empty() {
                let pts =
                    c.k.iter()
                        .zip(&c.s_k)
                        .map(|(k, s)| (*k, *s, f64::NAN))
                        .collect();
                let mut s = vec![Series::points(format!("N = {}", c.beads), pts)];
                if let Some(nu) = c.nu_sk {
                    // Reference slope -1/nu through the window's middle.
                    let k0 = (1.0 / c.rg2.value.sqrt() / c.b).sqrt();
                    let i = c.k.iter().enumerate().fold(0, |b, (i, k)| {
                        if (k - k0).abs() < (c.k[b] - k0).abs() {
                            i
                        } else {
                            b
                        }
                    });
                    let amp = c.s_k[i] * c.k[i].powf(1.0 / nu.value);
                    s.push(Series::line(
                        format!("k^(-1/nu), nu = {:.3}", nu.value),
                        fit_line(&[1.0 / c.rg2.value.sqrt(), 1.0 / c.b], amp, -1.0 / nu.value),
                    ));
                }
                write(
                    dir,
                    &format!("{st}-fig2-sk.svg"),
                    &plot("Single-chain structure factor", "k", "S(k)", true, true, s).svg(),
                )?;
            }
            let cg = c
                .c_g
                .iter()
                .enumerate()
                .map(|(j, v)| (j as f64 * c.dt_obs, *v, f64::NAN))
                .collect();
            let mut s = vec![Series::points("C_G", cg)];
            if let Some(tau) = c.tau_g {
                let tmax = c.c_g.len() as f64 * c.dt_obs;
                s.push(Series::line(
                    format!("exp(-t/{:.3e})", tau.value),
                    (0..50)
                        .map(|i| {
                            let t = tmax * i as f64 / 49.0;
                            (t, (-t / tau.value).exp())
                        })
                        .collect(),
                ));
            }
            write(
                dir,
                &format!("{st}-cg.svg"),
                &plot("Autocorrelation of Rg", "t", "C_G", false, true, s).svg(),
            )?;
            if !c.msd.is_empty() {
                let m = c
                    .msd
                    .iter()
                    .enumerate()
                    .map(|(j, v)| ((j + 1) as f64 * c.dt_obs, *v, f64::NAN))
                    .collect();
                write(
                    dir,
                    &format!("{st}-msd.svg"),
                    &plot(
                        "Centre-of-mass MSD",
                        "t",
                        "g(t)",
                        true,
                        true,
                        vec![Series::points("g", m)],
                    )
                    .svg(),
                )?;
            }
        }
        if let Some(f) = &t.flow {
            flow_plots(dir, &st, f)?;
        }
    }
    Ok(())
}

fn flow_plots(dir: &Path, st: &str, f: &FlowResult) -> Result<()> {
    let pts = |v: &Vec<Est>| -> Vec<(f64, f64, f64)> {
        f.y.iter()
            .zip(v)
            .map(|(y, e)| (*y / f.l, e.value, e.err))
            .collect()
    };
    let mut s = vec![Series::points("v_x", pts(&f.vx))];
    if let Some(fit) = f.fit {
        let q = f.l / 4.0;
        s.push(Series::line(
            format!("power law p = {:.3}", fit.p.value),
            (0..=200)
                .map(|i| {
                    let y = f.l * i as f64 / 200.0;
                    let v = if y < f.l / 2.0 {
                        rpf_shape(y, q, q, fit.p.value, fit.vc.value)
                    } else {
                        -rpf_shape(y - f.l / 2.0, q, q, fit.p.value, fit.vc.value)
                    };
                    (y / f.l, v)
                })
                .collect(),
        ));
    }
    write(
        dir,
        &format!("{st}-fig8-velocity.svg"),
        &plot("Velocity profile", "y / L", "v_x", false, false, s).svg(),
    )?;
    let s: Vec<Series> = f
        .density
        .iter()
        .enumerate()
        .map(|(k, d)| {
            let m = super::estimate::mean(&d.iter().map(|e| e.value).collect::<Vec<_>>());
            Series::points(
                format!("kind {k}"),
                f.y.iter()
                    .zip(d)
                    .map(|(y, e)| (*y / f.l, e.value / m, e.err / m))
                    .collect(),
            )
        })
        .collect();
    write(
        dir,
        &format!("{st}-fig9-density.svg"),
        &plot(
            "Normalised number density",
            "y / L",
            "density / mean",
            false,
            false,
            s,
        )
        .svg(),
    )?;
    if !f.tau_xy.is_empty() {
        let scale = f.rho * f.g * f.l / 4.0;
        let norm = |v: &Vec<Est>| -> Vec<(f64, f64, f64)> {
            f.y.iter()
                .zip(v)
                .map(|(y, e)| (*y / f.l, e.value / scale, e.err / scale))
                .collect()
        };
        let imposed = (0..=200)
            .map(|i| {
                let y = f.l * i as f64 / 200.0;
                (y / f.l, rpf_tau_xy(f.rho * f.g, f.l, y) / scale)
            })
            .collect();
        write(
            dir,
            &format!("{st}-fig10-tau-xy.svg"),
            &plot(
                "Shear stress / (rho g L/4)",
                "y / L",
                "tau_xy / (rho g L/4)",
                false,
                false,
                vec![
                    Series::points("measured", norm(&f.tau_xy)),
                    Series::line("imposed rho g (L/4 - y)", imposed),
                ],
            )
            .svg(),
        )?;
        write(
            dir,
            &format!("{st}-fig12-normal-stress.svg"),
            &plot(
                "Normal-stress differences / (rho g L/4)",
                "y / L",
                "N / (rho g L/4)",
                false,
                false,
                vec![
                    Series::points("N1", norm(&f.n1)),
                    Series::points("N2", norm(&f.n2)),
                ],
            )
            .svg(),
        )?;
        if !f.sigma_diag[0].is_empty() {
            let names = ["sigma_xx", "sigma_yy", "sigma_zz"];
            let s: Vec<Series> = f
                .sigma_diag
                .iter()
                .zip(names)
                .filter(|(v, _)| !v.is_empty())
                .map(|(v, n)| Series::points(n, norm(v)))
                .collect();
            write(
                dir,
                &format!("{st}-fig11-normal-stresses.svg"),
                &plot(
                    "Normal stresses minus the mean pressure, / (rho g L/4)",
                    "y / L",
                    "(sigma_aa - <tr sigma>/dim) / (rho g L/4)",
                    false,
                    false,
                    s,
                )
                .svg(),
            )?;
        }
        let rh = |g: fn(&super::estimate::Rheo) -> f64| -> Vec<(f64, f64, f64)> {
            f.rheology
                .iter()
                .map(|r| (r.shear_rate.abs(), g(r), f64::NAN))
                .collect()
        };
        write(
            dir,
            &format!("{st}-viscosity.svg"),
            &plot(
                "Viscosity vs shear rate",
                "|shear rate|",
                "tau_xy / shear rate",
                true,
                false,
                vec![Series::points("viscosity", rh(|r| r.viscosity))],
            )
            .svg(),
        )?;
    }
    Ok(())
}
