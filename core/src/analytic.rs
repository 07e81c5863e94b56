//! Exact answers the simulations are checked and analysed against: the
//! reverse-Poiseuille flow (its Newtonian profile, the shear stress of momentum
//! balance, the consistency of a power-law fluid) and the finite-box correction of
//! diffusion. Each formula is stated once, here; the tests, the analyses and the
//! time-step limits call these.
//!
//! The ideal chain's structure factor is the reference of the `S(k)` exponent
//! (the `analyze` window fit of a chain without excluded volume).
//!
//! Walled channels ([`crate::Walls`]): plane Poiseuille flow driven by a constant
//! body force `g` along x between no-slip walls at `lo` and `hi`, plane Couette flow
//! between walls moving at `u_lo` and `u_hi`, and their start-up from rest.
//!
//! Reverse-Poiseuille flow: a body force `+g` along x on the lower half of a periodic
//! box of height `L` (`0 <= y < L/2`) and `-g` on the upper half drives two opposite
//! channel flows. Units are those of the simulation (lengths in `dx`, `rho` a mass
//! density, `eta` a dynamic viscosity, `g` an acceleration).

use crate::kernel::Kernel;
use crate::noise::NoiseVariant;
use crate::params::{BodyForce, Config, Params};
use crate::{Real, math};

/// The Newtonian reverse-Poiseuille profile at `y` (`0 <= y <= L`) for viscosity
/// `eta > 0` and mass density `rho`: `v_x = (rho g / 2 eta) y (L/2 - y)` on
/// `[0, L/2]`, mirrored with the opposite sign on `[L/2, L]`; its peak
/// `v_max = rho g L^2 / (32 eta)` is at `y = L/4`.
///
/// ```
/// let v = sdpd::analytic::rpf_vx(1.0, 2.0, 1.0, 8.0, 2.0);
/// assert_eq!(v, 4.0); // rho g / (2 eta) * y (L/2 - y) = 1 * 2 * 2
/// assert_eq!(sdpd::analytic::rpf_vx(1.0, 2.0, 1.0, 8.0, 6.0), -v);
/// ```
pub fn rpf_vx(rho: Real, g: Real, eta: Real, l: Real, y: Real) -> Real {
    let a = rho * g / (2.0 * eta);
    let h = 0.5 * l;
    if y <= h {
        a * y * (h - y)
    } else {
        -a * (y - h) * (l - y)
    }
}

/// [`rpf_vx`] for the parameters of a scene (`rho = rho0`, `L = Ly`); zero without
/// a reverse-Poiseuille body force or with zero viscosity.
pub fn rpf_newtonian_vx(params: &Params, y: Real) -> Real {
    let c = params.config();
    match c.body {
        BodyForce::ReversePoiseuille { g } if c.eta > 0.0 => {
            rpf_vx(c.eos.rho0, g, c.eta, c.box_len[1], y)
        }
        _ => 0.0,
    }
}

/// The steady plane Poiseuille profile between no-slip walls at `lo` and `hi`
/// (`lo <= y <= hi`, `H = hi - lo`): `v_x = (rho g / 2 eta) (y - lo) (hi - y)`, with
/// its peak `v_max = rho g H^2 / (8 eta)` at the centre.
///
/// ```
/// let v = sdpd::analytic::channel_vx(1.0, 2.0, 1.0, 1.0, 5.0, 3.0);
/// assert_eq!(v, 4.0); // rho g H^2 / (8 eta) with H = 4
/// ```
pub fn channel_vx(rho: Real, g: Real, eta: Real, lo: Real, hi: Real, y: Real) -> Real {
    rho * g / (2.0 * eta) * (y - lo) * (hi - y)
}

/// The steady plane Couette profile between walls at `lo` and `hi` moving along x
/// at `u_lo` and `u_hi`: `v_x = u_lo + (u_hi - u_lo) (y - lo) / (hi - lo)`.
///
/// ```
/// assert_eq!(sdpd::analytic::couette_vx(-1.0, 1.0, 2.0, 6.0, 5.0), 0.5);
/// ```
pub fn couette_vx(u_lo: Real, u_hi: Real, lo: Real, hi: Real, y: Real) -> Real {
    u_lo + (u_hi - u_lo) * (y - lo) / (hi - lo)
}

/// The start-up from rest at `t = 0` of the walled flow that a constant body force
/// `g` along x and the wall velocities `u_lo`, `u_hi` drive (kinematic viscosity
/// `nu = eta / rho`, `H = hi - lo`, `s = y - lo`): the steady [`channel_vx`] plus
/// [`couette_vx`] minus their sine series, each mode decaying as
/// `exp(-n^2 pi^2 nu t / H^2)`,
///
/// ```text
/// v_x(y, t) = channel + couette
///   - sum_{n odd}  4 rho g H^2 / (eta pi^3 n^3)  sin(n pi s/H) e^(-n^2 pi^2 nu t/H^2)
///   - u_lo sum_n 2/(n pi) sin(n pi s/H) e^(...)                (1 - s/H of u_lo)
///   + (u_hi - u_lo) sum_n 2 (-1)^n/(n pi) sin(n pi s/H) e^(...) (s/H of the jump)
/// ```
///
/// summed over `terms` modes (`f64`: for tests and analyses). At `t = 0` the
/// series cancel the steady profile inside the channel, up to the truncation.
///
/// ```
/// use sdpd::analytic::channel_startup_vx as v;
/// // At rest at t = 0, steady (rho g H^2 / 8 eta = 1/2) after many decay times.
/// assert!(v(1.0, 1.0, 1.0, 0.0, 0.0, 0.0, 2.0, 1.0, 0.0, 2000).abs() < 1e-3);
/// assert!((v(1.0, 1.0, 1.0, 0.0, 0.0, 0.0, 2.0, 1.0, 50.0, 50) - 0.5).abs() < 1e-12);
/// ```
#[allow(clippy::too_many_arguments)]
pub fn channel_startup_vx(
    rho: f64,
    g: f64,
    eta: f64,
    u_lo: f64,
    u_hi: f64,
    lo: f64,
    hi: f64,
    y: f64,
    t: f64,
    terms: u32,
) -> f64 {
    let pi = core::f64::consts::PI;
    let h = hi - lo;
    let s = y - lo;
    let nu = eta / rho;
    let steady = rho * g / (2.0 * eta) * s * (hi - y) + u_lo + (u_hi - u_lo) * s / h;
    let mut v = steady;
    for n in 1..=terms {
        let nf = n as f64;
        let k = nf * pi / h;
        let decay = math::exp_f64(-k * k * nu * t);
        let sin = math::sin_f64(k * s);
        let mut a = -2.0 * u_lo / (nf * pi);
        let sign = if n % 2 == 0 { 1.0 } else { -1.0 };
        a += (u_hi - u_lo) * 2.0 * sign / (nf * pi);
        if n % 2 == 1 {
            a -= 4.0 * rho * g * h * h / (eta * pi * pi * pi * nf * nf * nf);
        }
        v += a * sin * decay;
    }
    v
}

/// The steady profile of a walled scene at `y`: [`channel_vx`] for a constant
/// body force's x component (`rho = rho0`) plus [`couette_vx`] of the wall
/// velocities; zero without walls or with zero viscosity and a body force.
pub fn walls_vx(params: &Params, y: Real) -> Real {
    let c = params.config();
    let Some(w) = c.walls else { return 0.0 };
    let couette = couette_vx(w.u_lo, w.u_hi, w.lo, w.hi, y);
    match c.body {
        BodyForce::Constant(g) if c.eta > 0.0 => {
            couette + channel_vx(c.eos.rho0, g.x, c.eta, w.lo, w.hi, y)
        }
        BodyForce::Constant(_) => 0.0,
        _ => couette,
    }
}

/// The steady Lees-Edwards profile from rest, `v_x = gamma_dot (y - Ly/2)` (the
/// shear carries no net momentum).
///
/// ```
/// assert_eq!(sdpd::analytic::shear_vx(0.5, 8.0, 6.0), 1.0);
/// ```
pub fn shear_vx(gamma_dot: Real, ly: Real, y: Real) -> Real {
    gamma_dot * (y - 0.5 * ly)
}

/// The steady Newtonian profile `v_x(y)` of whatever drives a scene's flow:
/// [`walls_vx`] between walls, [`shear_vx`] under Lees-Edwards shear,
/// [`rpf_newtonian_vx`] otherwise (zero without a reverse-Poiseuille force).
pub fn steady_vx(params: &Params, y: Real) -> Real {
    let c = params.config();
    if c.walls.is_some() {
        walls_vx(params, y)
    } else if let Some(le) = c.shear {
        shear_vx(le.gamma_dot, c.box_len[1], y) + rpf_newtonian_vx(params, y)
    } else {
        rpf_newtonian_vx(params, y)
    }
}

/// The peak speed of the flow a scene is driven to: `|v_x|` of the Newtonian
/// reverse-Poiseuille profile at `y = Ly/4` ([`rpf_newtonian_vx`]), `rho0 |g| Ly^2 /
/// (32 eta)`, or in a walled scene a bound on the steady [`walls_vx`], the largest
/// wall speed plus the Poiseuille peak `rho0 |g_x| H^2 / (8 eta)`; under
/// Lees-Edwards shear the speed at the box's top and bottom, `|gamma_dot| Ly / 2`,
/// relative to its middle; zero without any. The time-step limits at the start add it to the thermal speeds
/// ([`crate::Sim::start_limits`]).
///
/// ```
/// use sdpd::{BodyForce, Config, Params};
/// let mut cfg = Config::reduced(12); // rho0 = 1, Ly = 12
/// cfg.eta = 4.0;
/// cfg.body = BodyForce::ReversePoiseuille { g: 0.5 };
/// let p = Params::new(&cfg).unwrap();
/// assert_eq!(sdpd::analytic::flow_speed(&p), 0.5 * 144.0 / (32.0 * 4.0));
/// cfg.body = BodyForce::None;
/// cfg.shear = Some(sdpd::LeesEdwards { gamma_dot: -0.25 });
/// let p = Params::new(&cfg).unwrap();
/// assert_eq!(sdpd::analytic::flow_speed(&p), 1.5);
/// ```
pub fn flow_speed(params: &Params) -> Real {
    let c = params.config();
    if let Some(w) = c.walls {
        let walls = math::max(math::abs(w.u_lo), math::abs(w.u_hi));
        let poiseuille = match c.body {
            BodyForce::Constant(g) if c.eta > 0.0 => math::abs(channel_vx(
                c.eos.rho0,
                g.x,
                c.eta,
                w.lo,
                w.hi,
                0.5 * (w.lo + w.hi),
            )),
            _ => 0.0,
        };
        return walls + poiseuille;
    }
    let ly = c.box_len[1];
    if let Some(le) = c.shear {
        return 0.5 * math::abs(le.gamma_dot) * ly + math::abs(rpf_newtonian_vx(params, 0.25 * ly));
    }
    math::abs(rpf_newtonian_vx(params, 0.25 * ly))
}

/// The shear stress a reverse-Poiseuille flow must carry by momentum balance,
/// whatever the fluid: `tau_xy = rho g (L/4 - y)` on `[0, L/2)`, `rho g (y - 3L/4)`
/// on `[L/2, L)`, with `rho_g = rho g` the body force per volume (`f64`: for
/// analyses).
///
/// ```
/// use sdpd::analytic::rpf_tau_xy;
/// assert_eq!(rpf_tau_xy(2.0, 8.0, 0.0), 4.0);
/// assert_eq!(rpf_tau_xy(2.0, 8.0, 2.0), 0.0);
/// assert_eq!(rpf_tau_xy(2.0, 8.0, 7.0), 2.0);
/// ```
pub fn rpf_tau_xy(rho_g: f64, l: f64, y: f64) -> f64 {
    if y < l / 2.0 {
        rho_g * (l / 4.0 - y)
    } else {
        rho_g * (y - 3.0 * l / 4.0)
    }
}

/// The consistency `kappa` of a power-law fluid (`tau = kappa |dv/dy|^p`) whose
/// reverse-Poiseuille profile, `V(y) = Vc [1 - (|y - yc| / q)^(1 + 1/p)]` on each
/// half with `q = L/4`, has centre velocity `vc`:
/// `Vc = p/(1+p) (rho g / kappa)^(1/p) q^(1+1/p)` solved for `kappa`,
/// `kappa = rho g / (Vc (1 + p) / (p q^(1 + 1/p)))^p` (`p > 0`; the viscosity `eta`
/// when `p = 1`, where `Vc = rho g q^2 / (2 eta)` is [`rpf_vx`]'s peak).
///
/// ```
/// // Newtonian: rho g = 2, L = 8 (q = 2), eta = 1: Vc = 2 * 4 / 2 = 4.
/// assert_eq!(sdpd::analytic::rpf_kappa(1.0, 4.0, 2.0, 2.0), 1.0);
/// ```
pub fn rpf_kappa(p: f64, vc: f64, rho_g: f64, q: f64) -> f64 {
    rho_g / math::pow_f64(vc * (1.0 + p) / (p * math::pow_f64(q, 1.0 + 1.0 / p)), p)
}

/// The mean-square radius of gyration of the ideal chain of `n >= 1` beads whose
/// bonds have the mean square `b2`: `Rg^2 = b2 (n^2 - 1) / (6 n)`, from
/// `Rg^2 = (1/n^2) sum_{i<j} <r_ij^2>` with `<r_ij^2> = b2 |i - j|` (0 for one bead).
///
/// ```
/// let n = 7;
/// let pairs: usize = (1..n).map(|d| (n - d) * d).sum(); // sum over i < j of |i - j|
/// let direct = 1.7 * pairs as f64 / (n * n) as f64;
/// assert!((sdpd::analytic::ideal_chain_rg2(n, 1.7) / direct - 1.0).abs() < 1e-15);
/// assert_eq!(sdpd::analytic::ideal_chain_rg2(1, 1.7), 0.0);
/// ```
pub fn ideal_chain_rg2(n: usize, b2: f64) -> f64 {
    let n = n as f64;
    b2 * (n * n - 1.0) / (6.0 * n)
}

/// The static structure factor of the ideal (Gaussian) chain of `n >= 1` beads with
/// rms bond `b`, at wave number `k`: `S(k) = (1/n) sum_ij exp(-k^2 b^2 |i - j| / 6)`
/// (the discrete Debye function; `i = j` included), from `n` at `k = 0` to 1 as
/// `k -> inf`, and `n (1 - k^2 Rg^2 / 3)` at small `k` with the ideal `Rg^2`
/// ([`ideal_chain_rg2`]).
///
/// ```
/// let s = |k| sdpd::analytic::ideal_chain_sk(k, 3, 1.0);
/// let x = (-1.0f64 / 6.0).exp(); // k b = 1: one bond apart, x; two apart, x^2
/// assert!((s(1.0) - (3.0 + 4.0 * x + 2.0 * x * x) / 3.0).abs() < 1e-15);
/// assert_eq!(s(0.0), 3.0);
/// ```
pub fn ideal_chain_sk(k: f64, n: usize, b: f64) -> f64 {
    if n == 0 {
        return 0.0;
    }
    let x = math::exp_f64(-(k * b) * (k * b) / 6.0);
    let (mut sum, mut p) = (n as f64, 1.0);
    for d in 1..n {
        p *= x;
        sum += 2.0 * (n - d) as f64 * p;
    }
    sum / n as f64
}

/// The hydrodynamic finite-box correction of a diffusion coefficient `d_l`
/// measured in a 3D periodic cubic box of side `l` (Duenweg & Kremer 1993; Yeh &
/// Hummer 2004): `D_inf = D_L + 2.837297 kT / (6 pi eta l)`, for temperature `kt`
/// (energy) and viscosity `eta > 0`.
///
/// ```
/// let d = sdpd::analytic::finite_box(0.0, 6.0, 1.0, 2.837297);
/// assert!((d - 1.0 / core::f64::consts::PI).abs() < 1e-15);
/// ```
pub fn finite_box(d_l: f64, kt: f64, eta: f64, l: f64) -> f64 {
    d_l + 2.837297 * kt / (6.0 * core::f64::consts::PI * eta * l)
}

/// The viscosity a slow shear flow `v_x(y)` sees on a square (2D) or cubic (3D)
/// lattice of spacing `dx` at rest (kT = 0, where the lattice stays intact): the
/// lattice sum of the scene's friction form in place of its continuum value `eta`.
/// The force on a particle is `eta_eff v''/d` with, over the lattice neighbours
/// (`x, y` the offset, `F` the kernel's `-W'/r`, `d` the lattice's summation
/// density),
///
/// ```text
/// Morris (paper, full)  eta_eff = eta sum F y^2 / d
/// espanol-revenga       eta_eff = (a/2) sum F (1 + x^2/r^2) y^2 / d,  a = 2 eta (D+2)/(D+3)
/// central               eta_eff = (D+2) eta sum F x^2 y^2 / r^2 / d
/// ```
///
/// which all tend to `eta` in the continuum; on the lattice they differ from it by
/// +1.5% to -8% (central is the most anisotropic).
///
/// ```
/// let cfg = sdpd::Config::reduced(9); // espanol-revenga, Lucy h = 2.7, dx = 1
/// let e = sdpd::analytic::lattice_viscosity(&cfg) / cfg.eta;
/// assert!((e - 1.0).abs() < 0.02, "{e}");
/// ```
pub fn lattice_viscosity(cfg: &Config) -> Real {
    let k = Kernel::new(cfg.kernel, cfg.support, cfg.dim);
    let (dim, eta) = (cfg.dim as Real, cfg.eta);
    let reach = (cfg.support / cfg.dx) as i32 + 1;
    let zr = if cfg.dim == 3 { -reach..=reach } else { 0..=0 };
    let (mut d, mut s_y, mut s_xy) = (0.0, 0.0, 0.0);
    for x in -reach..=reach {
        for y in -reach..=reach {
            for z in zr.clone() {
                let r2 = (x * x + y * y + z * z) as Real * cfg.dx * cfg.dx;
                let r = math::sqrt(r2);
                d += k.w(r);
                if r2 > 0.0 {
                    let (x2, y2) = ((x * x) as Real, (y * y) as Real);
                    let dx2 = cfg.dx * cfg.dx;
                    s_y += k.f(r) * y2 * dx2;
                    s_xy += k.f(r) * x2 * y2 * dx2 * dx2 / r2;
                }
            }
        }
    }
    // d is the lattice's number density; the sums are per unit volume with it.
    match cfg.noise {
        NoiseVariant::Paper | NoiseVariant::Full => eta * s_y / d,
        NoiseVariant::EspanolRevenga => eta * (dim + 2.0) / (dim + 3.0) * (s_y + s_xy) / d,
        NoiseVariant::Central => (dim + 2.0) * eta * s_xy / d,
    }
}
