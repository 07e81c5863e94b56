//! The maths shim: the only place in the crate that calls `libm` or `micromath`.
//!
//! Every other module calls `math::sqrt(x)` and friends by path. Square roots are
//! correctly rounded, hence identical on every target: `libm`'s, or with the `std`
//! feature the standard library's (the same IEEE operation, emitted in the build's own
//! instruction encoding; libm's x86 version is legacy-SSE inline assembly, which stalls
//! in code built for AVX-512); the transcendental
//! functions come from `libm` by default and from `micromath` with the `micromath`
//! feature (f32 only, approximate). `min`, `max` and `clamp` are written out so that
//! signed zeros and NaN are handled the same on every target.

use crate::Real;

/// pi in the working precision.
#[cfg(not(feature = "f32"))]
pub const PI: Real = core::f64::consts::PI;
/// pi in the working precision.
#[cfg(feature = "f32")]
pub const PI: Real = core::f32::consts::PI;

/// Relative accuracy of the transcendental functions of this build (`ln`, `exp`,
/// `sin`, `cos`, `pow`): tests use it to set their tolerances.
#[cfg(not(feature = "f32"))]
pub const ACCURACY: Real = 1e-14;
/// Relative accuracy of the transcendental functions of this build.
#[cfg(all(feature = "f32", not(feature = "micromath")))]
pub const ACCURACY: Real = 1e-6;
/// Relative accuracy of the transcendental functions of this build.
#[cfg(feature = "micromath")]
pub const ACCURACY: Real = 5e-3;

/// Square root (correctly rounded on every target).
///
/// ```
/// assert_eq!(sdpd::math::sqrt(16.0), 4.0);
/// ```
#[inline(always)]
pub fn sqrt(x: Real) -> Real {
    #[cfg(not(feature = "f32"))]
    {
        sqrt_f64(x)
    }
    #[cfg(all(feature = "f32", feature = "std"))]
    {
        x.sqrt()
    }
    #[cfg(all(feature = "f32", not(feature = "std")))]
    {
        libm::sqrtf(x)
    }
}

/// Square root in double precision, whatever `Real` is (for statistics that
/// accumulate in `f64`).
///
/// ```
/// assert_eq!(sdpd::math::sqrt_f64(2.25), 1.5);
/// ```
#[inline(always)]
pub fn sqrt_f64(x: f64) -> f64 {
    #[cfg(feature = "std")]
    {
        x.sqrt()
    }
    #[cfg(not(feature = "std"))]
    {
        libm::sqrt(x)
    }
}

/// `x^y` in `f64` whatever the build's precision, for analytic answers that never
/// feed a trajectory: the standard library's with the `std` feature (the hosted
/// frontends), else libm's.
///
/// ```
/// assert_eq!(sdpd::math::pow_f64(2.0, 10.0), 1024.0);
/// ```
#[inline(always)]
pub fn pow_f64(x: f64, y: f64) -> f64 {
    #[cfg(feature = "std")]
    {
        x.powf(y)
    }
    #[cfg(not(feature = "std"))]
    {
        libm::pow(x, y)
    }
}

/// `e^x` in `f64` whatever the build's precision (libm's on every target), for
/// analytic answers that never feed a trajectory.
///
/// ```
/// assert_eq!(sdpd::math::exp_f64(0.0), 1.0);
/// ```
#[inline(always)]
pub fn exp_f64(x: f64) -> f64 {
    libm::exp(x)
}

/// `sin x` in `f64` (libm's on every target), for analytic answers.
///
/// ```
/// assert_eq!(sdpd::math::sin_f64(0.0), 0.0);
/// ```
#[inline(always)]
pub fn sin_f64(x: f64) -> f64 {
    libm::sin(x)
}

/// Largest integer value not greater than `x`.
#[inline(always)]
pub fn floor(x: Real) -> Real {
    #[cfg(not(feature = "f32"))]
    {
        libm::floor(x)
    }
    #[cfg(feature = "f32")]
    {
        libm::floorf(x)
    }
}

macro_rules! transcendental {
    ($(#[$doc:meta])* $name:ident, $f64:ident, $f32:ident, $mm:ident) => {
        $(#[$doc])*
        #[inline(always)]
        pub fn $name(x: Real) -> Real {
            #[cfg(not(feature = "f32"))]
            {
                libm::$f64(x)
            }
            #[cfg(all(feature = "f32", not(feature = "micromath")))]
            {
                libm::$f32(x)
            }
            #[cfg(feature = "micromath")]
            {
                micromath::F32(x).$mm().0
            }
        }
    };
}

transcendental!(
    /// Natural logarithm.
    ln, log, logf, ln
);
transcendental!(
    /// Exponential.
    exp, exp, expf, exp
);
transcendental!(
    /// Sine (radians).
    sin, sin, sinf, sin
);
transcendental!(
    /// Cosine (radians).
    cos, cos, cosf, cos
);

/// `x^y` for `x > 0`.
#[inline(always)]
pub fn pow(x: Real, y: Real) -> Real {
    #[cfg(not(feature = "f32"))]
    {
        libm::pow(x, y)
    }
    #[cfg(all(feature = "f32", not(feature = "micromath")))]
    {
        libm::powf(x, y)
    }
    #[cfg(feature = "micromath")]
    {
        micromath::F32(x).powf(micromath::F32(y)).0
    }
}

/// The larger of `a` and `b`; `b` when they compare equal or either is NaN.
#[inline(always)]
pub fn max(a: Real, b: Real) -> Real {
    if a > b { a } else { b }
}

/// The smaller of `a` and `b`; `b` when they compare equal or either is NaN.
#[inline(always)]
pub fn min(a: Real, b: Real) -> Real {
    if a < b { a } else { b }
}

/// Absolute value (clears the sign bit).
#[inline(always)]
pub fn abs(x: Real) -> Real {
    if x < 0.0 { -x } else { x }
}

/// `x` with its sign flipped when `flip`: exact, and without a branch on `flip`.
#[inline(always)]
pub fn negate_if(x: Real, flip: bool) -> Real {
    Real::from_bits(x.to_bits() ^ ((flip as crate::RealBits) << (crate::RealBits::BITS - 1)))
}

/// Round to the nearest integer, halves away from zero.
#[inline(always)]
pub fn round(x: Real) -> Real {
    #[cfg(not(feature = "f32"))]
    {
        libm::round(x)
    }
    #[cfg(feature = "f32")]
    {
        libm::roundf(x)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shim_values() {
        assert_eq!(sqrt(2.25), 1.5);
        assert_eq!(floor(-0.5), -1.0);
        let tol = 10.0 * max(ACCURACY, 1e-6);
        assert!(abs(ln(exp(1.5)) - 1.5) < tol);
        assert!(abs(sin(PI / 2.0) - 1.0) < tol);
        assert!(abs(cos(PI) + 1.0) < tol);
        assert!(abs(pow(2.0, 10.0) - 1024.0) < 1024.0 * tol);
        assert_eq!(max(-0.0, 0.0).to_bits(), (0.0 as Real).to_bits());
        assert_eq!(min(1.0, 2.0), 1.0);
        assert_eq!(round(2.5), 3.0);
        for x in [1.5, -0.25, 0.0, -0.0, 3e-300 as Real] {
            assert_eq!(negate_if(x, true).to_bits(), (-x).to_bits());
            assert_eq!(negate_if(x, false).to_bits(), x.to_bits());
        }
    }

    /// With `std` the square roots are the standard library's: they must be libm's
    /// bits for every input, or the `std` builds would leave the golden trajectories.
    /// Random bit patterns over every exponent (subnormals included), plus the edges.
    #[cfg(feature = "std")]
    #[test]
    fn square_roots_are_libms_bits() {
        let mut z = 0x2545_f491_4f6c_dd1du64;
        let mut next = move || {
            z ^= z << 13;
            z ^= z >> 7;
            z ^= z << 17;
            z
        };
        /// libm's square root in the working precision.
        #[cfg(not(feature = "f32"))]
        fn libm_sqrt(x: Real) -> Real {
            libm::sqrt(x)
        }
        #[cfg(feature = "f32")]
        fn libm_sqrt(x: Real) -> Real {
            libm::sqrtf(x)
        }
        /// A `Real` of random bits (sign clear) from 64 random bits.
        #[cfg(not(feature = "f32"))]
        fn word(w: u64) -> Real {
            Real::from_bits(w >> 1)
        }
        #[cfg(feature = "f32")]
        fn word(w: u64) -> Real {
            Real::from_bits((w >> 33) as u32)
        }
        let edges = [
            0.0,
            -0.0,
            f64::MIN_POSITIVE,
            5e-324,
            1.0,
            2.0,
            f64::MAX,
            f64::INFINITY,
        ];
        let words = (0..200_000).map(|_| next());
        for (x, r) in edges
            .map(|x| (x, x as Real))
            .into_iter()
            .chain(words.map(|w| (f64::from_bits(w >> 1), word(w))))
        {
            assert_eq!(sqrt_f64(x).to_bits(), libm::sqrt(x).to_bits(), "sqrt {x:e}");
            assert_eq!(sqrt(r).to_bits(), libm_sqrt(r).to_bits(), "sqrt {r:e}");
        }
    }
}
