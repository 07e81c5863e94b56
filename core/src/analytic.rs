//! Exact answers the simulations are checked and analysed against: the
//! reverse-Poiseuille flow (its Newtonian profile, the shear stress of momentum
//! balance, the consistency of a power-law fluid) and the finite-box correction of
//! diffusion. Each formula is stated once, here; the tests, the analyses and the
//! time-step limits call these.
//!
//! Reverse-Poiseuille flow: a body force `+g` along x on the lower half of a periodic
//! box of height `L` (`0 <= y < L/2`) and `-g` on the upper half drives two opposite
//! channel flows. Units are those of the simulation (lengths in `dx`, `rho` a mass
//! density, `eta` a dynamic viscosity, `g` an acceleration).

use crate::params::{BodyForce, Params};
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

/// The peak speed of the flow a scene is driven to: `|v_x|` of the Newtonian
/// reverse-Poiseuille profile at `y = Ly/4` ([`rpf_newtonian_vx`]), `rho0 |g| Ly^2 /
/// (32 eta)`; zero without that body force. The time-step limits at the start add
/// it to the thermal speeds ([`crate::Sim::start_limits`]).
///
/// ```
/// use sdpd::{BodyForce, Config, Params};
/// let mut cfg = Config::reduced(12); // rho0 = 1, Ly = 12
/// cfg.eta = 4.0;
/// cfg.body = BodyForce::ReversePoiseuille { g: 0.5 };
/// let p = Params::new(&cfg).unwrap();
/// assert_eq!(sdpd::analytic::flow_speed(&p), 0.5 * 144.0 / (32.0 * 4.0));
/// ```
pub fn flow_speed(params: &Params) -> Real {
    let ly = params.config().box_len[1];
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
