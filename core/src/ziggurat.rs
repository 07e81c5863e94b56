//! Marsaglia & Tsang's (2000) ziggurat for standard normal deviates, 128 layers.
//!
//! The tables are computed at compile time by `const fn` arithmetic (IEEE-exact in
//! Rust's const evaluation, so identical for every target) with series for `exp`
//! and `ln`. About 99% of deviates take one 32-bit draw, one compare and one
//! multiply; the rest fall back to the wedge and tail tests. The wedge test first
//! squeezes the curve between bounds around its chord in the layer (McFarland 2016
//! style), which decides all but about 1% of wedge points; only those, and the tail,
//! call the maths shim's `exp` and `ln`. With libm the squeeze takes the decision the
//! exact test would (tested), so the deviates are the same as without it.

use crate::{Real, math};

const LAYERS: usize = 128;
const M1: f64 = 2_147_483_648.0;
const R: f64 = 3.442_619_855_899;
const V: f64 = 9.912_563_035_262_17e-3;

/// `exp(x)` for `x <= 0` by range reduction and a Taylor series.
const fn cexp(x: f64) -> f64 {
    // x = k ln 2 + r, |r| <= ln2 / 2.
    let ln2 = core::f64::consts::LN_2;
    let k = (x / ln2 - 0.5) as i64; // x <= 0: rounds toward the nearest integer
    let r = x - k as f64 * ln2;
    let mut term = 1.0;
    let mut sum = 1.0;
    let mut n = 1;
    while n < 30 {
        term = term * r / n as f64;
        sum += term;
        n += 1;
    }
    let mut p = 1.0;
    let mut i = 0;
    while i < -k {
        p *= 0.5;
        i += 1;
    }
    sum * p
}

/// `ln(x)` for `x > 0`: `x = m 2^e` with `m` in `[1, 2)`, `ln m = 2 atanh((m-1)/(m+1))`.
const fn cln(x: f64) -> f64 {
    let bits = x.to_bits();
    let e = ((bits >> 52) & 0x7ff) as i64 - 1023;
    let m = f64::from_bits((bits & 0x000f_ffff_ffff_ffff) | 0x3ff0_0000_0000_0000);
    let t = (m - 1.0) / (m + 1.0);
    let t2 = t * t;
    let mut term = t;
    let mut sum = 0.0;
    let mut n = 1;
    while n < 80 {
        sum += term / n as f64;
        term *= t2;
        n += 2;
    }
    2.0 * sum + e as f64 * core::f64::consts::LN_2
}

/// `sqrt(x)` for `x > 0` by Newton's iteration.
const fn csqrt(x: f64) -> f64 {
    let mut y = if x > 1.0 { x } else { 1.0 };
    let mut i = 0;
    while i < 100 {
        y = 0.5 * (y + x / y);
        i += 1;
    }
    y
}

/// The ziggurat tables.
pub(crate) struct Tables {
    k: [u32; LAYERS],
    w: [Real; LAYERS],
    f: [Real; LAYERS],
    /// Outer edge `x_i` of layer `i >= 1` and `1/(x_i - x_{i-1})` (`x_0 = 0`).
    edge: [Real; LAYERS],
    inv_width: [Real; LAYERS],
    /// The squeeze of layer `i`'s wedge, in units of the wedge test's uniform `u`:
    /// `exp(-x^2/2)` lies between `t + lo` and `t + hi` (`t` the chord's value), so
    /// `u < t + lo` accepts and `u >= t + hi` rejects without calling `exp`.
    lo: [Real; LAYERS],
    hi: [Real; LAYERS],
}

/// Slack of the squeeze beyond its exact bounds, in units of `u`: it covers the
/// rounding of the chord and of the exact test in either precision, so that a squeezed
/// decision is the one the exact test would take.
const SQUEEZE_SLACK: f64 = 1e-3;

const fn tables() -> Tables {
    let mut k = [0u32; LAYERS];
    let mut w = [0.0f64; LAYERS];
    let mut f = [0.0f64; LAYERS];
    let mut dn = R;
    let mut tn = dn;
    let q = V / cexp(-0.5 * dn * dn);
    k[0] = (dn / q * M1) as u32;
    k[1] = 0;
    w[0] = q / M1;
    w[LAYERS - 1] = dn / M1;
    f[0] = 1.0;
    f[LAYERS - 1] = cexp(-0.5 * dn * dn);
    let mut edge = [0.0f64; LAYERS];
    edge[LAYERS - 1] = dn;
    let mut i = LAYERS - 2;
    while i >= 1 {
        dn = csqrt(-2.0 * cln(V / dn + cexp(-0.5 * dn * dn)));
        k[i + 1] = (dn / tn * M1) as u32;
        tn = dn;
        f[i] = cexp(-0.5 * dn * dn);
        w[i] = dn / M1;
        edge[i] = dn;
        i -= 1;
    }
    let mut wr = [0.0 as Real; LAYERS];
    let mut fr = [0.0 as Real; LAYERS];
    let mut er = [0.0 as Real; LAYERS];
    let mut iw = [0.0 as Real; LAYERS];
    let mut lo = [0.0 as Real; LAYERS];
    let mut hi = [0.0 as Real; LAYERS];
    let mut j = 0;
    while j < LAYERS {
        wr[j] = w[j] as Real;
        fr[j] = f[j] as Real;
        if j >= 1 {
            // On [a, b] the curve differs from its chord by at most (b-a)^2/8 max|f''|,
            // f'' = (x^2 - 1) exp(-x^2/2): below the chord where convex (x >= 1),
            // above it where concave (x <= 1).
            let (a, b) = (edge[j - 1], edge[j]);
            let df = f[j - 1] - f[j];
            let bend = if a >= 1.0 {
                b * b - 1.0
            } else if b <= 1.0 {
                1.0 - a * a
            } else {
                1.0
            };
            let gap = (b - a) * (b - a) / 8.0 * bend * cexp(-0.5 * a * a) / df;
            lo[j] = (if b <= 1.0 { 0.0 } else { -gap } - SQUEEZE_SLACK) as Real;
            hi[j] = (if a >= 1.0 { 0.0 } else { gap } + SQUEEZE_SLACK) as Real;
            er[j] = b as Real;
            iw[j] = (1.0 / (b - a)) as Real;
        }
        j += 1;
    }
    Tables {
        k,
        w: wr,
        f: fr,
        edge: er,
        inv_width: iw,
        lo,
        hi,
    }
}

pub(crate) static TABLES: Tables = tables();

/// A source of 32 random bits at a time.
pub(crate) trait Bits32 {
    /// The next 32 bits.
    fn next_u32(&mut self) -> u32;
}

/// A uniform deviate in `(0, 1)` from 24 random bits (the slow paths only).
#[inline]
fn uni<G: Bits32>(g: &mut G) -> Real {
    ((g.next_u32() >> 8) as Real + 0.5) * (1.0 / 16_777_216.0)
}

/// The ziggurat's fast path for the word `hz`: the deviate it gives when the word
/// lands inside its layer's rectangle, and whether it does (about 99% of words).
/// [`normal`] takes this path for every word it draws.
#[inline(always)]
pub(crate) fn rectangle(hz: u32) -> (Real, bool) {
    let t = &TABLES;
    let hz = hz as i32;
    let iz = (hz & 127) as usize;
    (hz as Real * t.w[iz], hz.unsigned_abs() < t.k[iz])
}

/// A standard normal deviate drawn from `g`.
#[inline(always)]
pub(crate) fn normal<G: Bits32>(g: &mut G) -> Real {
    loop {
        let hz = g.next_u32();
        let (x, inside) = rectangle(hz);
        if inside {
            return x;
        }
        let iz = (hz & 127) as usize;
        if iz == 0 {
            // The tail beyond R (Marsaglia 1964).
            loop {
                let x = -math::ln(uni(g)) / R as Real;
                let y = -math::ln(uni(g));
                if y + y >= x * x {
                    return if (hz as i32) > 0 {
                        R as Real + x
                    } else {
                        -(R as Real) - x
                    };
                }
            }
        }
        if wedge(iz, x, uni(g)) {
            return x;
        }
    }
}

/// The wedge test of layer `iz >= 1` for `x` and the uniform `u`: is
/// `f_iz + u (f_(iz-1) - f_iz) < exp(-x^2/2)`? The chord squeeze decides almost
/// always; `exp` is called only in its narrow band of doubt.
#[inline]
fn wedge(iz: usize, x: Real, u: Real) -> bool {
    let t = &TABLES;
    let chord = chord(iz, x);
    if u < chord + t.lo[iz] {
        return true;
    }
    if u >= chord + t.hi[iz] {
        return false;
    }
    exact_wedge(iz, x, u)
}

/// The chord of layer `iz`'s wedge at `x`, in units of the wedge test's uniform:
/// 1 at the layer's inner edge, 0 at its outer one.
#[inline]
fn chord(iz: usize, x: Real) -> Real {
    let t = &TABLES;
    (t.edge[iz] - math::abs(x)) * t.inv_width[iz]
}

/// The wedge test evaluated as written.
#[inline]
fn exact_wedge(iz: usize, x: Real, u: Real) -> bool {
    let t = &TABLES;
    t.f[iz] + u * (t.f[iz - 1] - t.f[iz]) < math::exp(-0.5 * x * x)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn const_maths_is_accurate() {
        for x in [-0.1, -1.0, -5.9, -12.0] {
            assert!(
                (cexp(x) / libm::exp(x) - 1.0) < 1e-14 && (cexp(x) / libm::exp(x) - 1.0) > -1e-14
            );
        }
        for x in [0.01, 0.5, 1.0, 3.7, 1e5] {
            let d = cln(x) - libm::log(x);
            assert!(d < 1e-13 && d > -1e-13, "ln {x}");
            let s = csqrt(x) / libm::sqrt(x) - 1.0;
            assert!(s < 1e-15 && s > -1e-15, "sqrt {x}");
        }
    }

    #[test]
    fn squeeze_takes_the_exact_decision_and_rarely_doubts() {
        // A grid over every layer's wedge (x between the layer's inner and outer
        // edges, u in (0, 1)): a squeezed decision must agree with the exact test,
        // and the exact test must be needed for few points.
        let t = &TABLES;
        let (mut doubt, mut all) = (0u32, 0u32);
        for iz in 1..LAYERS {
            let inner = if iz == 1 { 0.0 } else { t.edge[iz - 1] };
            for a in 0..200 {
                let x = inner + (t.edge[iz] - inner) * (a as Real + 0.5) / 200.0;
                for b in 0..200 {
                    let u = (b as Real + 0.5) / 200.0;
                    let x = if b % 2 == 0 { x } else { -x };
                    let chord = chord(iz, x);
                    // The decision in f64 with libm's exp, whatever the backend.
                    let (f0, f1, xd) = (t.f[iz - 1] as f64, t.f[iz] as f64, x as f64);
                    let exact = f1 + u as f64 * (f0 - f1) < libm::exp(-0.5 * xd * xd);
                    if u < chord + t.lo[iz] {
                        assert!(exact, "layer {iz}: x {x} u {u} squeezed in, exact out");
                    } else if u >= chord + t.hi[iz] {
                        assert!(!exact, "layer {iz}: x {x} u {u} squeezed out, exact in");
                    } else {
                        doubt += 1;
                    }
                    all += 1;
                }
            }
        }
        assert!(doubt * 50 < all, "exact test needed for {doubt} of {all}");
    }

    #[test]
    fn tables_are_the_published_ones() {
        // Marsaglia & Tsang (2000): kn[0] = (dn/q) m1 and the outermost width.
        let t = &TABLES;
        assert_eq!(t.k[1], 0);
        assert!(t.k[127] > 0 && t.k[2] > 0);
        assert!(((t.w[127] as f64) * M1 - R).abs() < 1e-6);
        assert_eq!(t.f[0], 1.0);
        // Layer widths grow toward the base.
        for i in 2..LAYERS {
            assert!(t.w[i] >= t.w[i - 1], "layer {i}");
        }
    }
}
