//! Smoothing kernels: Lucy, Morris' quintic spline and Wendland C2, in 2D and 3D.
//!
//! Each kernel is parametrised by its *support* `h` (the radius beyond which it is
//! zero) and normalised so that `∫ W dV = 1` in the chosen dimension. The pair
//! forces use `F(r) = -W'(r)/r >= 0`, so `grad W = -r_ij F`.
//!
//! | kernel | `W(q)`, `q = r/h_k` | `h_k` | 3D norm | 2D norm |
//! |---|---|---|---|---|
//! | Lucy | `(1+3q)(1-q)^3` | `h` | `105/(16 pi h^3)` | `5/(pi h^2)` |
//! | quintic | `(3-q)^5 - 6(2-q)^5 + 15(1-q)^5` (pieces) | `h/3` | `1/(120 pi h_k^3)` | `7/(478 pi h_k^2)` |
//! | Wendland C2 | `(1-q)^4 (1+4q)` | `h` | `21/(2 pi h^3)` | `7/(pi h^2)` |

use crate::{Real, math};

/// Which smoothing function.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum KernelKind {
    /// Lucy's quartic, support `h` (the paper's 3D runs: `h = 2.7 dx`).
    Lucy,
    /// Morris' quintic spline, support `3 h_s` (2D work of the same group: `h_s = dx`).
    Quintic,
    /// Wendland C2, support `h` (Mirheo's SDPD kernel).
    WendlandC2,
}

impl KernelKind {
    /// Every kernel, for sweeps and tests.
    pub const ALL: [KernelKind; 3] = [
        KernelKind::Lucy,
        KernelKind::Quintic,
        KernelKind::WendlandC2,
    ];

    /// Lower-case name used in scene files.
    pub const fn name(self) -> &'static str {
        match self {
            KernelKind::Lucy => "lucy",
            KernelKind::Quintic => "quintic",
            KernelKind::WendlandC2 => "wendland-c2",
        }
    }

    /// Parse a name written by [`KernelKind::name`].
    pub fn from_name(s: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|k| k.name() == s)
    }
}

/// A kernel with its support and dimension fixed, ready to evaluate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Kernel {
    kind: KernelKind,
    support: Real,
    /// `1/h_k` where `h_k` is the scale in `q = r / h_k`.
    inv_scale: Real,
    /// Normalisation `sigma / h_k^D`.
    norm: Real,
    /// `norm / h_k^2`, the scale of `F`.
    fnorm: Real,
    /// Lucy: `sqrt(12 norm / h_k^2)`, so that `sqrt(F) = root (1 - q)`.
    root: Real,
}

impl Kernel {
    /// A kernel of the given kind with support radius `support` in `dim` (2 or 3)
    /// dimensions. `support` must be positive and finite and `dim` 2 or 3; this is
    /// checked by [`crate::Params::new`], here it is the caller's promise.
    ///
    /// ```
    /// use sdpd::kernel::{Kernel, KernelKind};
    /// let k = Kernel::new(KernelKind::Lucy, 1.0, 3);
    /// // W(0) = 105 / (16 pi)
    /// let w0 = 105.0 / (16.0 * sdpd::math::PI);
    /// assert!((k.w(0.0) - w0).abs() < 1e-6 * w0);
    /// ```
    pub fn new(kind: KernelKind, support: Real, dim: u8) -> Self {
        let scale = match kind {
            KernelKind::Quintic => support / 3.0,
            _ => support,
        };
        let pi = math::PI;
        let sigma = match (kind, dim) {
            (KernelKind::Lucy, 2) => 5.0 / pi,
            (KernelKind::Lucy, _) => 105.0 / (16.0 * pi),
            (KernelKind::Quintic, 2) => 7.0 / (478.0 * pi),
            (KernelKind::Quintic, _) => 1.0 / (120.0 * pi),
            (KernelKind::WendlandC2, 2) => 7.0 / pi,
            (KernelKind::WendlandC2, _) => 21.0 / (2.0 * pi),
        };
        let mut norm = sigma / scale / scale;
        if dim != 2 {
            norm /= scale;
        }
        let inv_scale = 1.0 / scale;
        Kernel {
            kind,
            support,
            inv_scale,
            norm,
            fnorm: norm * inv_scale * inv_scale,
            root: math::sqrt(12.0 * norm * inv_scale * inv_scale),
        }
    }

    /// The kind of this kernel.
    pub fn kind(&self) -> KernelKind {
        self.kind
    }

    /// Support radius: `W(r) = 0` for `r >= support`.
    pub fn support(&self) -> Real {
        self.support
    }

    /// `W(r)`, zero outside the support.
    #[inline(always)]
    pub fn w(&self, r: Real) -> Real {
        let q = r * self.inv_scale;
        self.norm
            * match self.kind {
                KernelKind::Lucy => {
                    if q >= 1.0 {
                        return 0.0;
                    }
                    let a = 1.0 - q;
                    (1.0 + 3.0 * q) * a * a * a
                }
                KernelKind::Quintic => quintic_w(q),
                KernelKind::WendlandC2 => {
                    if q >= 1.0 {
                        return 0.0;
                    }
                    let a = 1.0 - q;
                    let a2 = a * a;
                    a2 * a2 * (1.0 + 4.0 * q)
                }
            }
    }

    /// `dW/dr` at `r`, zero outside the support.
    #[inline(always)]
    pub fn dw(&self, r: Real) -> Real {
        -r * self.f(r)
    }

    /// `F(r) = -W'(r)/r >= 0`, finite at `r = 0`, zero outside the support.
    #[inline(always)]
    pub fn f(&self, r: Real) -> Real {
        let q = r * self.inv_scale;
        let k = self.fnorm;
        k * match self.kind {
            KernelKind::Lucy => {
                if q >= 1.0 {
                    return 0.0;
                }
                let a = 1.0 - q;
                12.0 * a * a
            }
            KernelKind::Quintic => quintic_f(q),
            KernelKind::WendlandC2 => {
                if q >= 1.0 {
                    return 0.0;
                }
                let a = 1.0 - q;
                20.0 * a * a * a
            }
        }
    }

    /// `(F(r), sqrt(F(r)))`, the same numbers as [`Kernel::f`] and [`Kernel::sqrt_f`]
    /// with one test of the support (what a pair with noise needs).
    #[inline(always)]
    pub fn f_and_sqrt_f(&self, r: Real) -> (Real, Real) {
        match self.kind {
            KernelKind::Lucy => {
                let q = r * self.inv_scale;
                if q >= 1.0 {
                    return (0.0, 0.0);
                }
                let a = 1.0 - q;
                (self.fnorm * (12.0 * a * a), self.root * a)
            }
            _ => {
                let f = self.f(r);
                (f, math::sqrt(f))
            }
        }
    }

    /// `sqrt(F(r))`, zero outside the support (the pair noise's amplitude goes with
    /// it): for Lucy in closed form, `sqrt(12 sigma / h^(D+2)) (1 - q)`, with no
    /// square root of its own; a square root of [`Kernel::f`] for the others.
    #[inline(always)]
    pub fn sqrt_f(&self, r: Real) -> Real {
        match self.kind {
            KernelKind::Lucy => {
                let q = r * self.inv_scale;
                if q >= 1.0 {
                    return 0.0;
                }
                self.root * (1.0 - q)
            }
            _ => math::sqrt(self.f(r)),
        }
    }
}

#[inline(always)]
fn p5(x: Real) -> Real {
    let x2 = x * x;
    x2 * x2 * x
}

#[inline(always)]
fn p4(x: Real) -> Real {
    let x2 = x * x;
    x2 * x2
}

#[inline(always)]
fn quintic_w(q: Real) -> Real {
    if q >= 3.0 {
        0.0
    } else if q >= 2.0 {
        p5(3.0 - q)
    } else if q >= 1.0 {
        p5(3.0 - q) - 6.0 * p5(2.0 - q)
    } else {
        p5(3.0 - q) - 6.0 * p5(2.0 - q) + 15.0 * p5(1.0 - q)
    }
}

/// `-(dw/dq)/q` of the unnormalised quintic, finite at `q = 0`.
#[inline(always)]
fn quintic_f(q: Real) -> Real {
    if q >= 3.0 {
        0.0
    } else if q >= 2.0 {
        5.0 * p4(3.0 - q) / q
    } else if q >= 1.0 {
        (5.0 * p4(3.0 - q) - 30.0 * p4(2.0 - q)) / q
    } else {
        // Inner piece: 5(3-q)^4 - 30(2-q)^4 + 75(1-q)^4 = 120 q - 120 q^3 + 50 q^4,
        // divided by q without the 0/0 at the origin.
        120.0 - 120.0 * q * q + 50.0 * q * q * q
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quintic_inner_polynomial_matches_pieces() {
        for i in 1..100 {
            let q = i as Real / 100.0;
            let d = 5.0 * p4(3.0 - q) - 30.0 * p4(2.0 - q) + 75.0 * p4(1.0 - q);
            let f = quintic_f(q);
            assert!(math::abs(d / q - f) < 1e-3 * f, "q={q}");
        }
    }

    #[test]
    fn zero_outside_support() {
        for kind in KernelKind::ALL {
            for dim in [2, 3] {
                let k = Kernel::new(kind, 2.0, dim);
                assert_eq!(k.w(2.0), 0.0);
                assert_eq!(k.f(2.5), 0.0);
                assert!(k.w(1.99) > 0.0);
                assert!(k.f(1.99) > 0.0);
            }
        }
    }
}
