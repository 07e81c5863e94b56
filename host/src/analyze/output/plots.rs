//! The SVG plots of a report: across chain lengths, per trace's chains, and per
//! flow.

use super::super::Report;
use super::super::estimate::{self as est, Est, Rheo, rpf_shape, rpf_tau_xy};
use super::super::measure::{ChainResult, FlowResult, Group};
use super::super::svg::{Plot, Series};
use super::{stem, write};
use crate::error::{InputContext, Result};
use std::path::Path;

/// A plot with its labels and axes.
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

/// The points of `c x^expo` at `x`.
fn fit_line(x: &[f64], c: f64, expo: f64) -> Vec<(f64, f64)> {
    x.iter().map(|&v| (v, c * v.powf(expo))).collect()
}

/// The points `(x, y, err)` and their fitted power law.
fn power_series(name: &str, pts: &[(f64, f64, f64)]) -> Vec<Series> {
    let mut v = vec![Series::points(name, pts.to_vec())];
    let (x, y): (Vec<f64>, Vec<f64>) = pts.iter().map(|p| (p.0, p.1)).unzip();
    if let Some(l) = est::power_law(&x, &y) {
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
    if !r.groups.is_empty() {
        group_plots(dir, &r.groups)?;
    }
    for t in &r.traces {
        let st = stem(t);
        if let Some(c) = &t.chain {
            chain_plots(dir, &st, c)?;
        }
        if let Some(f) = &t.flow {
            flow_plots(dir, &st, f)?;
        }
    }
    Ok(())
}

/// The plots across chain lengths (paper figures 1, 3-6).
fn group_plots(dir: &Path, g: &[Group]) -> Result<()> {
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
    Ok(())
}

/// The plots of one trace's chains: `S(k)`, `C_G` and the MSD.
fn chain_plots(dir: &Path, st: &str, c: &ChainResult) -> Result<()> {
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
    Ok(())
}

/// The plots of one trace's flow (paper figures 8-12) and its viscosity.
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
        .number_density
        .iter()
        .enumerate()
        .map(|(k, d)| {
            let m = est::mean(&d.iter().map(|e| e.value).collect::<Vec<_>>());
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
        let scale = f.number_mass_density * f.g * f.l / 4.0;
        let norm = |v: &Vec<Est>| -> Vec<(f64, f64, f64)> {
            f.y.iter()
                .zip(v)
                .map(|(y, e)| (*y / f.l, e.value / scale, e.err / scale))
                .collect()
        };
        let imposed = (0..=200)
            .map(|i| {
                let y = f.l * i as f64 / 200.0;
                (
                    y / f.l,
                    rpf_tau_xy(f.number_mass_density * f.g, f.l, y) / scale,
                )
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
        let rh = |g: fn(&Rheo) -> f64| -> Vec<(f64, f64, f64)> {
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
