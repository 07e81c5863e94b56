//! The CSV tables of a report.

use super::super::Report;
use super::super::estimate::{Est, rpf_shape, rpf_tau_xy};
use super::{num, stem, write};
use crate::error::{InputContext, Result};
use std::fmt::Write as _;
use std::path::Path;

/// Write the CSV tables into `dir` (created): `groups.csv`, and per trace
/// `<stem>-cg.csv`, `-msd.csv`, `-rouse.csv`, `-sk.csv`, `-profile.csv`.
pub fn write_csv(r: &Report, dir: &Path) -> Result<()> {
    std::fs::create_dir_all(dir).input(format!("--csv {}: cannot create", dir.display()))?;
    let mut g = String::from(
        "beads,traces,rg2,rg2_err,re2,re2_err,tau_g,tau_g_err,d,d_err,d_inf,d_inf_err,nu_sk,nu_sk_err,nu_sk_ideal\n",
    );
    let o = |x: &Option<Est>| match x {
        Some(x) => format!("{},{}", num(x.value), num(x.err)),
        None => ",".into(),
    };
    for gr in &r.groups {
        let _ = writeln!(
            g,
            "{},{},{},{},{},{},{},{},{}",
            gr.beads,
            gr.traces,
            o(&Some(gr.rg2)),
            o(&Some(gr.re2)),
            o(&gr.tau_g),
            o(&gr.d),
            o(&gr.d_inf),
            o(&gr.nu_sk),
            gr.nu_sk_ideal.map(|x| num(x.value)).unwrap_or_default()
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
            for k in 0..f.number_density.len() {
                let _ = write!(s, ",number_density_{k},number_density_{k}_err");
            }
            s.push('\n');
            let rho_g = f.number_mass_density * f.g;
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
                for d in &f.number_density {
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
