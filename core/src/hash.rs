//! The state hash: 64-bit FNV-1a over the canonical little-endian bytes of
//!
//! 1. the step counter (`u64`),
//! 2. the particle count (`u64`),
//! 3. for each particle in increasing id order: id (`u32`), position x, y, z and
//!    velocity x, y, z (each the IEEE bits of `Real`: 8 bytes in f64, 4 in f32),
//!
//! with `-0.0` written as `+0.0`. NaN is never hashed: a step that produces one
//! fails and keeps the last good state. Every frontend prints this value as
//! `0x` and 16 hex digits.
//!
//! ```
//! assert_eq!(sdpd::hash::fnv1a(0xcbf2_9ce4_8422_2325, b"a"), 0xaf63_dc4c_8601_ec8c);
//! ```

use crate::{Real, Vec3};

const OFFSET: u64 = 0xcbf2_9ce4_8422_2325;
const PRIME: u64 = 0x0000_0100_0000_01b3;

/// Fold `bytes` into an FNV-1a state.
pub fn fnv1a(mut h: u64, bytes: &[u8]) -> u64 {
    for &b in bytes {
        h ^= b as u64;
        h = h.wrapping_mul(PRIME);
    }
    h
}

#[inline]
fn real(h: u64, x: Real) -> u64 {
    let x = if x == 0.0 { 0.0 } else { x };
    fnv1a(h, &x.to_bits().to_le_bytes())
}

/// Hash of a state given as parallel slices in increasing id order.
pub fn state_hash(step: u64, ids: &[u32], pos: &[Vec3], vel: &[Vec3]) -> u64 {
    let mut h = fnv1a(OFFSET, &step.to_le_bytes());
    h = fnv1a(h, &(ids.len() as u64).to_le_bytes());
    for ((id, p), v) in ids.iter().zip(pos).zip(vel) {
        h = fnv1a(h, &id.to_le_bytes());
        for x in p.iter().chain(v.iter()) {
            h = real(h, *x);
        }
    }
    h
}
