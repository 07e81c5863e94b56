//! Equation of state (paper Eq. 3): `p(rho) = p0 (rho/rho0)^gamma + b`.
//!
//! `rho = m d` is the mass density of a particle (mass times its summed number
//! density). `p0 = rho0 c^2 / gamma`, so `c` is the sound speed at `rho0`; the paper's
//! authors use `b = -p0`, here `b` is free. Integer exponents up to 16 are evaluated
//! as explicit products (identical on every target, and fast for the usual `gamma = 7`).

use crate::{Real, math};

/// Tait-type equation of state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Eos {
    /// Pressure scale `p0`.
    pub p0: Real,
    /// Reference mass density `rho0`.
    pub rho0: Real,
    /// Exponent `gamma >= 1`.
    pub gamma: Real,
    /// Background pressure `b`.
    pub b: Real,
}

impl Eos {
    /// `p0` for a sound speed `c` at `rho0`: `rho0 c^2 / gamma`.
    ///
    /// ```
    /// assert_eq!(sdpd::eos::Eos::p0_for_sound_speed(1000.0, 0.3, 7.0), 1000.0 * 0.09 / 7.0);
    /// ```
    pub fn p0_for_sound_speed(rho0: Real, c: Real, gamma: Real) -> Real {
        rho0 * c * c / gamma
    }

    /// Sound speed at `rho0`: `sqrt(gamma p0 / rho0)`.
    pub fn sound_speed(&self) -> Real {
        math::sqrt(self.gamma * self.p0 / self.rho0)
    }

    /// Pressure at mass density `rho`.
    ///
    /// ```
    /// use sdpd::eos::Eos;
    /// let e = Eos { p0: 2.0, rho0: 1.0, gamma: 7.0, b: -2.0 };
    /// assert_eq!(e.pressure(1.0), 0.0);
    /// assert_eq!(e.pressure(2.0), 2.0 * 128.0 - 2.0);
    /// ```
    #[inline(always)]
    pub fn pressure(&self, rho: Real) -> Real {
        self.p0 * ratio_pow(rho / self.rho0, self.gamma) + self.b
    }
}

impl Eos {
    /// Internal energy per unit mass, `u(rho) = int p / rho^2 drho` (up to a
    /// constant): `p0 (rho/rho0)^(gamma-1) / ((gamma-1) rho0) - b/rho`, and
    /// `(p0/rho0) ln(rho) - b/rho` for `gamma = 1`. `m u(m d)` summed over particles
    /// plus the kinetic energy is conserved by the inviscid, noiseless dynamics.
    ///
    /// ```
    /// use sdpd::eos::Eos;
    /// let e = Eos { p0: 2.0, rho0: 1.0, gamma: 7.0, b: -2.0 };
    /// // du/drho = p / rho^2
    /// let (r, h) = (1.1, 1e-3);
    /// let du = (e.internal_energy(r + h) - e.internal_energy(r - h)) / (2.0 * h);
    /// let want = e.pressure(r) / (r * r);
    /// assert!((du - want).abs() < 1e-3 * want.abs());
    /// ```
    pub fn internal_energy(&self, rho: Real) -> Real {
        let base = if self.gamma == 1.0 {
            self.p0 / self.rho0 * math::ln(rho)
        } else {
            self.p0 * ratio_pow(rho / self.rho0, self.gamma - 1.0)
                / ((self.gamma - 1.0) * self.rho0)
        };
        base - self.b / rho
    }
}

/// `x^gamma`: explicit products for integer `gamma` in `1..=16`, `math::pow` otherwise.
#[inline(always)]
fn ratio_pow(x: Real, gamma: Real) -> Real {
    if gamma == 7.0 {
        let x2 = x * x;
        let x4 = x2 * x2;
        return x4 * x2 * x;
    }
    if gamma == 1.0 {
        return x;
    }
    let g = gamma as u32;
    if g as Real == gamma && g <= 16 {
        // Square-and-multiply, a fixed order for each exponent.
        let mut acc = 1.0;
        let mut base = x;
        let mut e = g;
        while e > 0 {
            if e & 1 == 1 {
                acc *= base;
            }
            base *= base;
            e >>= 1;
        }
        return acc;
    }
    math::pow(x, gamma)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn integer_powers_match_pow() {
        for g in 1..=16 {
            let x: Real = 1.03;
            let a = ratio_pow(x, g as Real);
            let b = math::pow(x, g as Real);
            assert!(
                math::abs(a - b) < 20.0 * math::max(math::ACCURACY, 1e-6) * b,
                "gamma {g}"
            );
        }
        assert!(math::abs(ratio_pow(1.1, 2.5) - math::pow(1.1, 2.5)) < 1e-9 + math::ACCURACY);
    }

    #[test]
    fn sound_speed_round_trip() {
        let p0 = Eos::p0_for_sound_speed(1000.0, 0.3, 7.0);
        let e = Eos {
            p0,
            rho0: 1000.0,
            gamma: 7.0,
            b: -p0,
        };
        assert!(math::abs(e.sound_speed() - 0.3) < 1e-6);
        // dp/drho at rho0 = c^2
        let d: Real = if cfg!(feature = "f32") { 0.5 } else { 1e-3 };
        let dp = (e.pressure(1000.0 + d) - e.pressure(1000.0 - d)) / (2.0 * d);
        assert!(math::abs(dp - 0.09) < 1e-2 * 0.09, "{dp}");
    }
}
