//! Finitely extensible non-linear elastic bonds (paper Eq. 7-8, sign corrected).
//!
//! `U(r) = -(1/2) k R0^2 ln(1 - (r/R0)^2)`, force on `i`
//! `F_i = -k r_ij / (1 - (r/R0)^2)` (attractive). Bonded beads keep all their SDPD
//! pair forces. A bond at or beyond `R0` is a fatal, reported event: never clamped.

use crate::{Real, Vec3, math};

/// FENE parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fene {
    /// Spring constant `k` (force per length).
    pub k: Real,
    /// Maximum extension `R0`.
    pub r0: Real,
}

/// A bond between two particles, named by id while building and by storage index
/// once the simulation is built.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Bond {
    /// First end.
    pub a: u32,
    /// Second end.
    pub b: u32,
}

impl Fene {
    /// Potential energy at length `r < R0`; infinite at or beyond `R0`.
    ///
    /// ```
    /// let f = sdpd::fene::Fene { k: 2.0, r0: 1.0 };
    /// assert_eq!(f.energy(0.0), 0.0);
    /// ```
    pub fn energy(&self, r: Real) -> Real {
        let x2 = r * r / (self.r0 * self.r0);
        if x2 >= 1.0 {
            return Real::INFINITY;
        }
        -0.5 * self.k * self.r0 * self.r0 * math::ln(1.0 - x2)
    }

    /// Force on `i` for the separation `r_ij = r_i - r_j` with `|r_ij|^2 = r2`,
    /// or `None` at or beyond `R0`.
    ///
    /// ```
    /// use sdpd::{Vec3, fene::Fene};
    /// let f = Fene { k: 3.0, r0: 2.0 };
    /// let r = Vec3::new(1.0, 0.0, 0.0);
    /// // -k r / (1 - 1/4) = -4 along x
    /// assert_eq!(f.force(&r, 1.0).unwrap().x, -4.0);
    /// ```
    #[inline(always)]
    pub fn force(&self, rij: &Vec3, r2: Real) -> Option<Vec3> {
        let x2 = r2 / (self.r0 * self.r0);
        if x2 >= 1.0 {
            return None;
        }
        Some(rij * (-self.k / (1.0 - x2)))
    }

    /// Effective spring constant `k (1 + x^2)/(1 - x^2)^2`, `x = r/R0`: the curvature
    /// of `U` at `r`, which sets the FENE time-step limit.
    pub fn k_eff(&self, r: Real) -> Real {
        let x2 = r * r / (self.r0 * self.r0);
        let d = 1.0 - x2;
        self.k * (1.0 + x2) / (d * d)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    #[cfg_attr(
        feature = "micromath",
        ignore = "finite differences of micromath's approximate ln cannot resolve dU/dr; the force itself uses no ln"
    )]
    fn force_is_minus_gradient() {
        let f = Fene { k: 7.0, r0: 1.4 };
        for i in 1..13 {
            let r = i as Real * 0.1;
            let h: Real = if cfg!(feature = "f32") { 2e-3 } else { 1e-4 };
            let tol: Real = if cfg!(feature = "f32") {
                2e-2 + 2.0 * math::ACCURACY
            } else {
                1e-4
            };
            let du = (f.energy(r + h) - f.energy(r - h)) / (2.0 * h);
            let v = Vec3::new(r, 0.0, 0.0);
            let fx = f.force(&v, r * r).unwrap().x;
            assert!(
                math::abs(fx + du) < 1e-4 * math::abs(du) + 1e-6,
                "r={r}: {fx} vs {du}"
            );
            // k_eff is d2U/dr2
            let d2 = (f.energy(r + h) - 2.0 * f.energy(r) + f.energy(r - h)) / (h * h);
            assert!(math::abs(f.k_eff(r) - d2) < 10.0 * tol * d2, "r={r}");
        }
        assert!(f.force(&Vec3::new(1.4, 0.0, 0.0), 1.96).is_none());
    }
}
