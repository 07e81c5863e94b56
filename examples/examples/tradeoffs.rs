//! Speed against accuracy: one row per configuration (normal deviates, noise
//! variant, kernel and support, time step as a fraction of the binding limit) in
//! the precision and maths backend this binary was built with. For every row:
//! cost on a 20^3 3D fluid (noise on; best of two timings) and errors against
//! exact answers (model reference, section 8).
//!
//! ```text
//! cargo run --release -p sdpd-examples --example tradeoffs -- [--long] [--csv FILE] [--header]
//! cargo run --release -p sdpd-examples --features f32 --example tradeoffs
//! cargo run --release -p sdpd-examples --features micromath --example tradeoffs
//! ```
//!
//! Columns (all errors are short runs: their trends matter, not their last digit;
//! `--long` runs every measurement 5x longer):
//! - `psps`: particle-steps per second; `ptus`: particle-time-units per second
//!   (`psps * dt`), the cost that counts when the step size changes.
//! - `rpf0`: relative L2 error of the kT = 0 reverse-Poiseuille profile (2D,
//!   10 x 24, started from the analytic profile, run 4 start-up times) against the
//!   analytic one with `eta`; `rpf0_eff` the same against the lattice effective
//!   viscosity (see tests/tests/flow.rs: at kT = 0 the lattice stays intact and the
//!   flow sees a lattice sum of the friction, not `eta`).
//! - `rpft`, `rpft_se`: the same at kT = 0.02 (16 x 24, time-averaged profile), and its
//!   statistical error (half the difference of the two half-run averages).
//! - `dT`: `<T_kin>/kT - 1` of a 3D 10^3 fluid at rest, kT = 1.
//! - `dens`: `var(d)/<d>^2 * N_eff * m c^2 / kT` of the same run, `N_eff = n / int W^2`:
//!   1 if the density field has the compressibility `S(0) = kT/(m c^2)` at every
//!   wave number the kernel resolves (see docs/tradeoffs.md).
//! - `drift`: `(E(t) - E(0)) / K(0)` after 4 time units of a 3D 10^3 fluid with
//!   `eta = 0, kT = 0` (Maxwell start at kT = 1), `E = K + sum m u(rho)`, `u` the
//!   Tait internal energy `int p/rho^2 drho`.

use sdpd::HeapStore;
use sdpd::kernel::{Kernel, KernelKind};
use sdpd::noise::{NoiseVariant, NormalMethod};
use sdpd::observe::{self, Slab};
use sdpd::scene::Lattice;
use sdpd::storage::BYTES_PER_PARTICLE;
use sdpd::{BodyForce, Builder, Config, Params, Real, Sim, Vec3};
use std::fmt::Write as _;
use std::time::Instant;

#[derive(Clone, Copy)]
struct Row {
    normals: NormalMethod,
    noise: NoiseVariant,
    kernel: KernelKind,
    support: Real,
    dt_frac: Real,
}

const BASE: Row = Row {
    normals: NormalMethod::Ziggurat,
    noise: NoiseVariant::EspanolRevenga,
    kernel: KernelKind::Lucy,
    support: 2.7,
    dt_frac: 0.5,
};

fn build_name() -> &'static str {
    if cfg!(feature = "micromath") {
        "f32+micromath"
    } else if std::mem::size_of::<Real>() == 4 {
        "f32"
    } else {
        "f64"
    }
}

/// The rows of this build: one axis at a time around the baseline, plus a few
/// combinations; the single-precision builds get the axes that interact with
/// precision (normals, dt, kernel).
fn rows() -> Vec<Row> {
    let b = BASE;
    let mut r = vec![b];
    let single = std::mem::size_of::<Real>() == 4;
    let normals = |n| Row { normals: n, ..b };
    let dt = |f| Row { dt_frac: f, ..b };
    let kern = |k, s| Row {
        kernel: k,
        support: s,
        ..b
    };
    r.push(normals(NormalMethod::Uniform));
    r.push(dt(0.25));
    r.push(dt(1.0));
    r.push(kern(KernelKind::WendlandC2, 2.7));
    r.push(kern(KernelKind::Lucy, 3.2));
    r.push(Row {
        normals: NormalMethod::Uniform,
        dt_frac: 1.0,
        ..b
    });
    if single {
        return r;
    }
    r.push(normals(NormalMethod::BoxMuller));
    for v in NoiseVariant::ALL {
        if v != b.noise {
            r.push(Row { noise: v, ..b });
        }
    }
    r.push(kern(KernelKind::Quintic, 3.0));
    r.push(Row {
        normals: NormalMethod::Uniform,
        kernel: KernelKind::WendlandC2,
        dt_frac: 1.0,
        ..b
    });
    r.push(Row {
        normals: NormalMethod::Uniform,
        noise: NoiseVariant::Central,
        dt_frac: 1.0,
        ..b
    });
    r.push(Row {
        kernel: KernelKind::Lucy,
        support: 3.2,
        dt_frac: 0.25,
        ..b
    });
    r
}

fn lattice(n: [u32; 3], jitter: Real) -> Lattice {
    Lattice::solvent(n, 1.0, jitter)
}

/// The configuration of a row on a box of `n` sites (2D when `n[2] == 1`).
fn config(row: &Row, n: [u32; 3]) -> Config {
    let mut c = Config::reduced(n[0]);
    c.box_len = [n[0] as Real, n[1] as Real, n[2] as Real];
    if n[2] == 1 {
        c.dim = 2;
    }
    c.kinds = 1;
    c.kernel = row.kernel;
    c.support = row.support;
    c.noise = row.noise;
    c.normals = row.normals;
    c
}

/// A simulation of `lat` under `cfg`, Maxwell velocities at `v_kt` (which may differ
/// from `cfg.kt`) plus `shift(site)`, with `dt` set to `frac` times the binding
/// limit at the initial largest speed.
fn make<'a>(
    store: &'a mut HeapStore,
    cfg: &mut Config,
    lat: &Lattice,
    v_kt: Real,
    frac: Real,
    shift: impl Fn([u32; 3]) -> Vec3,
) -> Sim<'a> {
    let p = Params::new(cfg).expect("parameters");
    let mut b = Builder::new(p, store.view()).expect("storage");
    lat.populate(&mut b, v_kt).expect("scene");
    for (k, v) in b.velocities_mut().iter_mut().enumerate() {
        *v += shift(lat.site(k as u64));
    }
    let mut sim = b.build().expect("build");
    let (_, lim) = sim.params().limits(sim.max_speed(), 0.0).binding();
    cfg.dt = frac * lim;
    sim.set_params(Params::new(cfg).expect("dt"))
        .expect("set dt");
    sim
}

fn store_for(cfg: &Config, lat: &Lattice) -> HeapStore {
    let p = Params::new(cfg).expect("parameters");
    HeapStore::new(lat.sizes(p.cells()))
}

struct Cost {
    psps: f64,
    dt: f64,
    bytes: usize,
}

fn cost(row: &Row, long: bool) -> Cost {
    let n = [20, 20, 20];
    let mut cfg = config(row, n);
    let lat = lattice(n, 0.05);
    let mut store = store_for(&cfg, &lat);
    let bytes = lat.sizes(Params::new(&cfg).expect("p").cells()).bytes();
    let mut sim = make(&mut store, &mut cfg, &lat, 1.0, row.dt_frac, |_| {
        Vec3::zeros()
    });
    sim.run(2).expect("warm-up");
    let steps = if long { 40 } else { 8 };
    let mut best = 0.0f64;
    for _ in 0..if long { 3 } else { 2 } {
        let t = Instant::now();
        sim.run(steps).expect("run");
        let rate = sim.len() as f64 * steps as f64 / t.elapsed().as_secs_f64();
        if rate > best {
            best = rate;
        }
    }
    Cost {
        psps: best,
        dt: cfg.dt as f64,
        bytes: bytes / sim.len(),
    }
}

fn rel_l2(got: &[f64], want: &[f64]) -> f64 {
    let (mut num, mut den) = (0.0, 0.0);
    for (g, w) in got.iter().zip(want) {
        num += (g - w) * (g - w);
        den += w * w;
    }
    (num / den).sqrt()
}

const LY: u32 = 24;
/// Temperature of the kT > 0 flow: low enough that a short run resolves the profile.
const RPF_KT: Real = 0.02;

/// Reverse-Poiseuille at `kt`: (error vs eta, error vs lattice eta, statistical error).
fn rpf(row: &Row, kt: Real, long: bool) -> (f64, f64, f64) {
    let nx = if kt > 0.0 { 16 } else { 10 };
    let n = [nx, LY, 1];
    let l = LY as Real;
    let mut cfg = config(row, n);
    cfg.kt = kt;
    let vmax = if kt > 0.0 { 0.5 } else { 0.2 };
    let g = vmax * 32.0 * cfg.eta / (cfg.eos.rho0 * l * l);
    cfg.body = BodyForce::ReversePoiseuille { g };
    let lat = lattice(n, 0.0);
    let mut store = store_for(&cfg, &lat);
    let rho = cfg.eos.rho0;
    let eta = cfg.eta;
    let start = |s: [u32; 3]| {
        let y = s[1] as Real + 0.5;
        Vec3::new(sdpd::analytic::rpf_vx(rho, g, eta, l, y), 0.0, 0.0)
    };
    let mut sim = make(&mut store, &mut cfg, &lat, kt, row.dt_frac, start);
    let nu = eta as f64 / rho as f64;
    let tau1 = (l * l) as f64 / (4.0 * std::f64::consts::PI * std::f64::consts::PI * nu);
    let dt = cfg.dt as f64;
    let scale = if long { 5.0 } else { 1.0 };
    let mut slabs = vec![Slab::default(); LY as usize];
    let eta_eff = sdpd::analytic::lattice_viscosity(&cfg) as f64;
    let want = |e: f64| -> Vec<f64> {
        (0..LY)
            .map(|k| sdpd::analytic::rpf_vx(rho, g, e as Real, l, k as Real + 0.5) as f64)
            .collect()
    };
    if kt == 0.0 {
        sim.run((4.0 * scale * tau1 / dt) as u64).expect("stable");
        observe::profile(&sim, &mut slabs);
        let got: Vec<f64> = slabs.iter().map(|s| s.vx as f64).collect();
        return (
            rel_l2(&got, &want(eta as f64)),
            rel_l2(&got, &want(eta_eff)),
            0.0,
        );
    }
    sim.run((1.0 * tau1 / dt) as u64).expect("stable");
    let frames = (200.0 * scale) as usize;
    let every = ((12.0 * scale * tau1 / dt) as usize / frames).max(1);
    let mut halves = [vec![0.0; LY as usize], vec![0.0; LY as usize]];
    for f in 0..frames {
        sim.run(every as u64).expect("stable");
        observe::profile(&sim, &mut slabs);
        let h = &mut halves[2 * f / frames];
        for (a, s) in h.iter_mut().zip(&slabs) {
            *a += s.vx as f64 / (frames / 2) as f64;
        }
    }
    let mean: Vec<f64> = (0..LY as usize)
        .map(|k| 0.5 * (halves[0][k] + halves[1][k]))
        .collect();
    let w = want(eta as f64);
    let norm = |a: &[f64]| a.iter().map(|x| x * x).sum::<f64>().sqrt();
    let diff: Vec<f64> = halves[0]
        .iter()
        .zip(&halves[1])
        .map(|(a, b)| a - b)
        .collect();
    let se = 0.5 * norm(&diff) / norm(&w);
    (rel_l2(&mean, &w), rel_l2(&mean, &want(eta_eff)), se)
}

/// `int W^2 dV` of the row's 3D kernel (midpoint quadrature).
fn w2_integral(cfg: &Config) -> f64 {
    let k = Kernel::new(cfg.kernel, cfg.support, 3);
    let h = cfg.support as f64;
    let m = 4000;
    let dr = h / m as f64;
    let mut s = 0.0;
    for i in 0..m {
        let r = (i as f64 + 0.5) * dr;
        let w = k.w(r as Real) as f64;
        s += 4.0 * std::f64::consts::PI * r * r * w * w * dr;
    }
    s
}

/// Fluid at rest, kT = 1: (`<T>/kT - 1`, its standard error, density-fluctuation ratio).
fn thermal(row: &Row, long: bool) -> (f64, f64, f64) {
    let n = [10, 10, 10];
    let mut cfg = config(row, n);
    let lat = lattice(n, 0.05);
    let mut store = store_for(&cfg, &lat);
    let kt0 = cfg.kt;
    let mut sim = make(&mut store, &mut cfg, &lat, kt0, row.dt_frac, |_| {
        Vec3::zeros()
    });
    let dt = cfg.dt as f64;
    let scale = if long { 5.0 } else { 1.0 };
    sim.run((1.0 / dt) as u64).expect("stable");
    let frames = (100.0 * scale) as usize;
    let every = ((3.0 * scale / dt) as usize / frames).max(1);
    let (mut t, mut rel) = (0.0, 0.0);
    let mut series = Vec::with_capacity(frames);
    for _ in 0..frames {
        sim.run(every as u64).expect("stable");
        let tk = observe::kinetic(&sim).mean_temperature(3) as f64;
        series.push(tk);
        t += tk;
        let d = sim.densities();
        let mean = d.iter().map(|&x| x as f64).sum::<f64>() / d.len() as f64;
        let var = d
            .iter()
            .map(|&x| (x as f64 - mean) * (x as f64 - mean))
            .sum::<f64>()
            / d.len() as f64;
        rel += var / (mean * mean);
    }
    t /= frames as f64;
    rel /= frames as f64;
    let kt = cfg.kt as f64;
    let c = cfg.eos.sound_speed() as f64;
    let m = cfg.masses[0] as f64;
    let n_eff = 1.0 / w2_integral(&cfg);
    let blocks = 10;
    let bl = frames / blocks;
    let means: Vec<f64> = (0..blocks)
        .map(|b| series[b * bl..(b + 1) * bl].iter().sum::<f64>() / bl as f64)
        .collect();
    let mb = means.iter().sum::<f64>() / blocks as f64;
    let var = means.iter().map(|x| (x - mb) * (x - mb)).sum::<f64>() / (blocks - 1) as f64;
    let se = (var / blocks as f64).sqrt() / kt;
    (t / kt - 1.0, se, rel * n_eff * m * c * c / kt)
}

/// `(K, K + sum m u(m d))` from the core (`sdpd::observe::energy`).
fn energy(sim: &Sim<'_>) -> (f64, f64) {
    let (k, e) = sdpd::observe::energy(sim);
    (k as f64, e as f64)
}

/// Energy drift of an inviscid, noiseless fluid: `(E(t) - E(0)) / K(0)`.
fn drift(row: &Row, long: bool) -> f64 {
    let n = [10, 10, 10];
    let mut cfg = config(row, n);
    cfg.kt = 0.0;
    cfg.eta = 0.0;
    let lat = lattice(n, 0.05);
    let mut store = store_for(&cfg, &lat);
    let mut sim = make(&mut store, &mut cfg, &lat, 1.0, row.dt_frac, |_| {
        Vec3::zeros()
    });
    let (k0, e0) = energy(&sim);
    let t = if long { 20.0 } else { 4.0 };
    sim.run((t / cfg.dt as f64) as u64).expect("stable");
    let (_, e1) = energy(&sim);
    (e1 - e0) / k0
}

fn main() {
    let mut long = false;
    let mut csv: Option<String> = None;
    let mut header = false;
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut i = 0;
    while i < args.len() {
        match args[i].as_str() {
            "--long" => long = true,
            "--header" => header = true,
            "--csv" if i + 1 < args.len() => {
                csv = Some(args[i + 1].clone());
                i += 1;
            }
            other => {
                eprintln!("unknown argument {other}: allowed --long, --header, --csv FILE");
                std::process::exit(2);
            }
        }
        i += 1;
    }
    let build = build_name();
    eprintln!(
        "sdpd {} trade study, build {build}, {BYTES_PER_PARTICLE} bytes per particle{}",
        sdpd::VERSION,
        if long { ", long runs" } else { "" }
    );
    let cols = "build,normals,noise,kernel,support,dt_frac,dt,psps,ptus,bytes,rpf0,rpf0_eff,rpft,rpft_eff,rpft_se,dT,dT_se,dens,drift";
    let mut out = String::new();
    if header {
        println!(
            "| build | normals | noise | kernel | h | dt/limit | dt | particle-steps/s | particle-time/s | B/part | rpf kT=0 | (vs eta_eff) | rpf kT>0 | (vs eta_eff) | +- | T/T0-1 | +- | density ratio | energy drift |"
        );
        println!("|{}", "---|".repeat(19));
        out.push_str(cols);
        out.push('\n');
    }
    for row in rows() {
        let t = Instant::now();
        let c = cost(&row, long);
        let (r0, r0e, _) = rpf(&row, 0.0, long);
        let (rt, rte, rse) = rpf(&row, RPF_KT, long);
        let (dtemp, dtse, dens) = thermal(&row, long);
        let dr = drift(&row, long);
        let ptus = c.psps * c.dt;
        println!(
            "| {build} | {} | {} | {} | {} | {} | {:.4} | {:.0} | {:.0} | {} | {:.4} | {:.4} | {:.4} | {:.4} | {:.4} | {:+.4} | {:.4} | {:.3} | {:+.2e} |",
            row.normals.name(),
            row.noise.name(),
            row.kernel.name(),
            row.support,
            row.dt_frac,
            c.dt,
            c.psps,
            ptus,
            c.bytes,
            r0,
            r0e,
            rt,
            rte,
            rse,
            dtemp,
            dtse,
            dens,
            dr
        );
        let _ = writeln!(
            out,
            "{build},{},{},{},{},{},{:.6},{:.0},{:.1},{},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6e}",
            row.normals.name(),
            row.noise.name(),
            row.kernel.name(),
            row.support,
            row.dt_frac,
            c.dt,
            c.psps,
            ptus,
            c.bytes,
            r0,
            r0e,
            rt,
            rte,
            rse,
            dtemp,
            dtse,
            dens,
            dr
        );
        eprintln!("  row done in {:.1} s", t.elapsed().as_secs_f64());
    }
    if let Some(path) = csv {
        let mut old = if header {
            String::new()
        } else {
            std::fs::read_to_string(&path).unwrap_or_default()
        };
        old.push_str(&out);
        if let Err(e) = std::fs::write(&path, old) {
            eprintln!("cannot write {path}: {e}");
            std::process::exit(1);
        }
    }
}
