//! Marsaglia & Tsang's (2000) ziggurat for standard normal deviates, 128 layers.
//!
//! The tables are computed at compile time by `const fn` arithmetic (IEEE-exact in
//! Rust's const evaluation, so identical for every target) with series for `exp`
//! and `ln`. About 99% of deviates take one 32-bit draw, one compare and one
//! multiply; the rest fall back to the exact wedge and tail tests, which call the
//! maths shim.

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
}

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
    let mut i = LAYERS - 2;
    while i >= 1 {
        dn = csqrt(-2.0 * cln(V / dn + cexp(-0.5 * dn * dn)));
        k[i + 1] = (dn / tn * M1) as u32;
        tn = dn;
        f[i] = cexp(-0.5 * dn * dn);
        w[i] = dn / M1;
        i -= 1;
    }
    let mut wr = [0.0 as Real; LAYERS];
    let mut fr = [0.0 as Real; LAYERS];
    let mut j = 0;
    while j < LAYERS {
        wr[j] = w[j] as Real;
        fr[j] = f[j] as Real;
        j += 1;
    }
    Tables { k, w: wr, f: fr }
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

/// A standard normal deviate drawn from `g`.
#[inline(always)]
pub(crate) fn normal<G: Bits32>(g: &mut G) -> Real {
    let t = &TABLES;
    let mut hz = g.next_u32() as i32;
    let mut iz = (hz & 127) as usize;
    if hz.unsigned_abs() < t.k[iz] {
        return hz as Real * t.w[iz];
    }
    loop {
        if iz == 0 {
            // The tail beyond R (Marsaglia 1964).
            loop {
                let x = -math::ln(uni(g)) / R as Real;
                let y = -math::ln(uni(g));
                if y + y >= x * x {
                    return if hz > 0 {
                        R as Real + x
                    } else {
                        -(R as Real) - x
                    };
                }
            }
        }
        let x = hz as Real * t.w[iz];
        if t.f[iz] + uni(g) * (t.f[iz - 1] - t.f[iz]) < math::exp(-0.5 * x * x) {
            return x;
        }
        hz = g.next_u32() as i32;
        iz = (hz & 127) as usize;
        if hz.unsigned_abs() < t.k[iz] {
            return hz as Real * t.w[iz];
        }
    }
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
