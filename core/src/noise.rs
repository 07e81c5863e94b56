//! Thermal noise: the four variants of the model, and the counter-based random
//! stream they draw from.
//!
//! Per pair and step a random impulse `+X` goes to the lower id and `-X` to the
//! higher. Its covariance per unit time is `alpha I + beta e e^T` (frame of the unit
//! separation `e`), sampled exactly from a `D`-vector `g` of iid normals as
//! `sqrt(alpha) g + (sqrt(alpha + beta) - sqrt(alpha)) (g.e) e`. The friction that
//! each variant pairs with the noise is applied in [`crate::pairs`].
//!
//! | variant | friction | `(alpha, alpha+beta)` / `(2 kT gamma)` | FDT |
//! |---|---|---|---|
//! | `paper` | `-gamma v` | 3D `(1, 4/3)`, 2D `(1, 1)` | 2D only (3D: `T -> 10/9 T_set`) |
//! | `full` | `-gamma v` | `(1, 1)` | yes |
//! | `espanol-revenga` | `-gamma_ER (v + e(e.v))` | `(1, 2)` with `gamma_ER` | yes |
//! | `central` | `-b e(e.v)` | `(0, 1)` with `b` | yes, conserves angular momentum |
//!
//! The stream for a pair is keyed by a splitmix64 hash of `(seed, step, i, j)`, with
//! `i < j` the two particles' storage indices: the ranks of their ids, since
//! particles are held in id order (the ids themselves when they are `0..n`, as every
//! scene builds them; other ids in the same order give the same numbers, and the
//! pair loop need not look the ids up). Its first four 32-bit words are
//! the two 64-bit hash values themselves (enough for a pair's three ziggurat normals
//! 96% of the time), the rest come from an `XorShiftRng` seeded from them
//! ([`StepKey::stream`]). So the numbers do not depend on the order pairs are
//! visited in, nor on thread count or cell order. At `kT = 0` no number is drawn.

use crate::ziggurat::Bits32;
use crate::{Real, Vec3, math};
use rand_core::{Rng, SeedableRng};
use rand_xorshift::XorShiftRng;

/// The thermal-noise scheme.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum NoiseVariant {
    /// The paper's Eq. 4-5 taken literally: traceless symmetric `dW`, Morris friction.
    /// Breaks the FDT in 3D.
    Paper,
    /// Morris friction with the full `dW` matrix: `D` iid normals along `e` and across.
    Full,
    /// Español & Revenga (2003) with zero bulk viscosity, as LAMMPS'
    /// `sdpd/taitwater/isothermal`.
    EspanolRevenga,
    /// Central friction and one normal per pair along `e` (Hu-Adams style, Mirheo).
    Central,
}

impl NoiseVariant {
    /// Every variant.
    pub const ALL: [NoiseVariant; 4] = [
        NoiseVariant::Paper,
        NoiseVariant::Full,
        NoiseVariant::EspanolRevenga,
        NoiseVariant::Central,
    ];

    /// Name used in scene files.
    pub const fn name(self) -> &'static str {
        match self {
            NoiseVariant::Paper => "paper",
            NoiseVariant::Full => "full",
            NoiseVariant::EspanolRevenga => "espanol-revenga",
            NoiseVariant::Central => "central",
        }
    }

    /// Parse a name written by [`NoiseVariant::name`].
    pub fn from_name(s: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|k| k.name() == s)
    }

    /// Whether the variant satisfies the fluctuation-dissipation theorem in `dim`.
    pub const fn fdt_exact(self, dim: u8) -> bool {
        !matches!(self, NoiseVariant::Paper) || dim == 2
    }

    /// `(alpha, alpha + beta)` of the impulse covariance in units of its variant's
    /// `2 kT gamma dt` (see the module table).
    pub const fn covariance_shape(self, dim: u8) -> (Real, Real) {
        match self {
            NoiseVariant::Paper if dim == 3 => (1.0, 4.0 / 3.0),
            NoiseVariant::Paper | NoiseVariant::Full => (1.0, 1.0),
            NoiseVariant::EspanolRevenga => (1.0, 2.0),
            NoiseVariant::Central => (0.0, 1.0),
        }
    }
}

/// How standard normal deviates are made from uniform bits.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum NormalMethod {
    /// Marsaglia-Tsang ziggurat: exact normals, usually one 32-bit draw each.
    Ziggurat,
    /// Box-Muller: exact normals, one `ln`, `sqrt`, `sin`, `cos` per two deviates.
    BoxMuller,
    /// Uniform on `[-sqrt 3, sqrt 3]`: mean 0 and variance 1 but not Gaussian; cheap.
    /// Adequate for DPD-type thermostats whose per-step increments add up.
    Uniform,
}

impl NormalMethod {
    /// Every method.
    pub const ALL: [NormalMethod; 3] = [
        NormalMethod::Ziggurat,
        NormalMethod::BoxMuller,
        NormalMethod::Uniform,
    ];

    /// Name used in scene files.
    pub const fn name(self) -> &'static str {
        match self {
            NormalMethod::Ziggurat => "ziggurat",
            NormalMethod::BoxMuller => "box-muller",
            NormalMethod::Uniform => "uniform",
        }
    }

    /// Parse a name written by [`NormalMethod::name`].
    pub fn from_name(s: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|k| k.name() == s)
    }
}

/// splitmix64 finaliser (Steele, Lea & Flood 2014).
#[inline(always)]
pub const fn splitmix64(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// Stream-domain tags: pair noise, lattice jitter, Maxwell velocities.
pub(crate) const TAG_PAIR: u64 = 0;
pub(crate) const TAG_JITTER: u64 = 1;
pub(crate) const TAG_MAXWELL: u64 = 2;

/// What the second hash of a stream key is taken of: `key ^ SECOND`.
const SECOND: u64 = 0xD1B5_4A32_D192_ED03;

/// The part of a stream key shared by every pair of one step: `(seed, tag, step)`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct StepKey(u64);

impl StepKey {
    /// The key of `(seed, tag, step)`.
    #[inline]
    pub const fn new(seed: u64, tag: u64, step: u64) -> Self {
        StepKey(splitmix64(seed ^ splitmix64(tag ^ splitmix64(step))))
    }

    /// The stream of `(a, b)` under this key: the 32-bit halves of
    /// `s0 = splitmix64(x)` and `s1 = splitmix64(x ^ SECOND)` with
    /// `x = key ^ (a << 32 | b)` and the constant `SECOND` (two hashes that do not
    /// wait for each other), low half first, then (rarely needed: a pair's three
    /// ziggurat normals take more than four words about 4% of the time) an
    /// `XorShiftRng` seeded with `splitmix64(s1)` and `splitmix64(splitmix64(s1))`.
    #[inline(always)]
    pub fn stream(&self, a: u32, b: u32, method: NormalMethod) -> Stream {
        Stream {
            bits: Bits {
                head: self.head(a, b),
                used: 0,
                tail: None,
            },
            method,
            spare: None,
        }
    }

    /// The four head words of the stream of `(a, b)`.
    #[inline(always)]
    fn head(&self, a: u32, b: u32) -> [u32; 4] {
        let x = self.0 ^ (((a as u64) << 32) | b as u64);
        let (s0, s1) = (splitmix64(x), splitmix64(x ^ SECOND));
        [s0 as u32, (s0 >> 32) as u32, s1 as u32, (s1 >> 32) as u32]
    }

    /// `self.stream(a, b, method).normal_vec(dim)`, the same numbers, without
    /// building the stream in the usual case (ziggurat normals whose head words all
    /// land in their rectangles).
    #[inline(always)]
    pub fn normal_vec(&self, a: u32, b: u32, method: NormalMethod, dim: u8) -> Vec3 {
        if method == NormalMethod::Ziggurat {
            let (g, inside) = rectangles_or_not(&self.head(a, b), dim);
            if inside {
                return g;
            }
        }
        self.stream_normal_vec(a, b, method, dim)
    }

    /// [`StepKey::normal_vec`] through the stream.
    #[cold]
    #[inline(never)]
    fn stream_normal_vec(&self, a: u32, b: u32, method: NormalMethod, dim: u8) -> Vec3 {
        self.stream(a, b, method).normal_vec(dim)
    }
}

/// The ziggurat normals of the first `dim` head words if each lands in its
/// rectangle (one test for all): the numbers one at a time would give.
#[inline(always)]
fn rectangles(h: &[u32; 4], dim: u8) -> Option<Vec3> {
    let (g, inside) = rectangles_or_not(h, dim);
    inside.then_some(g)
}

/// [`rectangles`] as the deviates and whether they are the ones (no branch).
#[inline(always)]
fn rectangles_or_not(h: &[u32; 4], dim: u8) -> (Vec3, bool) {
    let (x, ax) = crate::ziggurat::rectangle(h[0]);
    let (y, ay) = crate::ziggurat::rectangle(h[1]);
    let (z, az) = crate::ziggurat::rectangle(h[2]);
    let z = if dim == 3 { z } else { 0.0 };
    (Vec3::new(x, y, z), ax & ay & (az | (dim != 3)))
}

/// The random words of one stream: four from the key's hash, then a generator.
#[derive(Clone, Debug)]
struct Bits {
    head: [u32; 4],
    used: usize,
    tail: Option<XorShiftRng>,
}

impl Bits {
    /// Past the four head words: the generator, seeded from the last of them.
    #[cold]
    fn tail_u32(&mut self) -> u32 {
        let h = self.head;
        let tail = self.tail.get_or_insert_with(|| {
            let t0 = splitmix64((h[3] as u64) << 32 | h[2] as u64);
            let t1 = splitmix64(t0);
            let mut bytes = [0u8; 16];
            bytes[..8].copy_from_slice(&t0.to_le_bytes());
            bytes[8..].copy_from_slice(&t1.to_le_bytes());
            XorShiftRng::from_seed(bytes)
        });
        tail.next_u32()
    }
}

impl Bits32 for Bits {
    #[inline(always)]
    fn next_u32(&mut self) -> u32 {
        if self.used < 4 {
            let x = self.head[self.used];
            self.used += 1;
            x
        } else {
            self.tail_u32()
        }
    }
}

/// A counter-based random stream keyed by `(seed, tag, step, a, b)`.
#[derive(Clone, Debug)]
pub struct Stream {
    bits: Bits,
    method: NormalMethod,
    spare: Option<Real>,
}

impl Stream {
    /// The stream of one key. For pair noise `a` and `b` are the lower and the higher of
    /// the two particle indices (the ranks of their ids).
    ///
    /// ```
    /// use sdpd::noise::{NormalMethod, Stream};
    /// let x = Stream::new(7, 0, 3, 1, 2, NormalMethod::BoxMuller).normal();
    /// let y = Stream::new(7, 0, 3, 1, 2, NormalMethod::BoxMuller).normal();
    /// assert_eq!(x, y);
    /// ```
    #[inline]
    pub fn new(seed: u64, tag: u64, step: u64, a: u32, b: u32, method: NormalMethod) -> Self {
        StepKey::new(seed, tag, step).stream(a, b, method)
    }

    /// A uniform deviate in the open interval `(0, 1)`.
    #[inline(always)]
    pub fn uniform(&mut self) -> Real {
        #[cfg(not(feature = "f32"))]
        {
            let hi = (self.bits.next_u32() >> 5) as u64; // 27 bits
            let lo = (self.bits.next_u32() >> 6) as u64; // 26 bits
            ((hi << 26 | lo) as Real + 0.5) * (1.0 / 9_007_199_254_740_992.0)
        }
        #[cfg(feature = "f32")]
        {
            ((self.bits.next_u32() >> 8) as Real + 0.5) * (1.0 / 16_777_216.0)
        }
    }

    /// A deviate of mean 0 and variance 1 (a standard normal for Box-Muller).
    #[inline(always)]
    pub fn normal(&mut self) -> Real {
        match self.method {
            NormalMethod::Uniform => (2.0 * self.uniform() - 1.0) * SQRT3,
            NormalMethod::Ziggurat => crate::ziggurat::normal(&mut self.bits),
            NormalMethod::BoxMuller => {
                if let Some(z) = self.spare.take() {
                    return z;
                }
                let r = math::sqrt(-2.0 * math::ln(self.uniform()));
                let t = 2.0 * math::PI * self.uniform();
                self.spare = Some(r * math::sin(t));
                r * math::cos(t)
            }
        }
    }

    /// A vector of `dim` iid deviates (z = 0 in 2D).
    #[inline(always)]
    pub fn normal_vec(&mut self, dim: u8) -> Vec3 {
        if self.method == NormalMethod::Ziggurat
            && self.bits.used == 0
            && let Some(g) = rectangles(&self.bits.head, dim)
        {
            // The usual case: each of the first `dim` head words lands in its
            // rectangle.
            self.bits.used = dim as usize;
            return g;
        }
        let x = self.normal();
        let y = self.normal();
        let z = if dim == 3 { self.normal() } else { 0.0 };
        Vec3::new(x, y, z)
    }
}

#[cfg(not(feature = "f32"))]
const SQRT3: Real = 1.732_050_807_568_877_2;
#[cfg(feature = "f32")]
const SQRT3: Real = 1.732_050_8;

/// The shape of one variant's pair noise in `dim` dimensions, ready to sample.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Shape {
    dim: u8,
    sa: Real,
    sab: Real,
    central: bool,
}

impl Shape {
    /// The shape of `variant` in `dim` dimensions (see [`NoiseVariant::covariance_shape`]).
    pub fn new(variant: NoiseVariant, dim: u8) -> Self {
        let (a, ab) = variant.covariance_shape(dim);
        Shape {
            dim,
            sa: math::sqrt(a),
            sab: math::sqrt(ab),
            central: matches!(variant, NoiseVariant::Central),
        }
    }

    /// One pair's dimensionless random vector: covariance `alpha I + beta e e^T`
    /// (one normal along `e` for `central`, `dim` normals otherwise). The impulse on the
    /// lower id is this times `sqrt(2 kT gamma dt)` with the variant's `gamma`.
    #[inline(always)]
    pub fn sample(&self, s: &mut Stream, e: &Vec3) -> Vec3 {
        self.sample_along(s, e, 1.0, 1.0)
    }

    /// [`Shape::sample`] for `e = r / |r|` given as the separation `r`, its length
    /// and `1/|r|^2` (what the pair loop has at hand): the projections on `e` are
    /// formed as `r (g.r) / |r|^2`, without dividing `r` by its length. For `r = 0`
    /// (`len = inv_len2 = 0`) there is no direction: `central` gives zero, the others
    /// their isotropic part.
    #[inline(always)]
    pub fn sample_along(&self, s: &mut Stream, r: &Vec3, len: Real, inv_len2: Real) -> Vec3 {
        if self.central {
            let n = s.normal();
            if len > 0.0 {
                r * (n / len)
            } else {
                Vec3::zeros()
            }
        } else {
            shaped(&s.normal_vec(self.dim), r, inv_len2, self.sa, self.sab)
        }
    }

    /// [`Shape::sample_along`] with the stream `key.stream(a, b, method)`, the same
    /// numbers (the usual case without building the stream: [`StepKey::normal_vec`]).
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    pub fn sample_pair(
        &self,
        key: &StepKey,
        (a, b): (u32, u32),
        method: NormalMethod,
        r: &Vec3,
        len: Real,
        inv_len2: Real,
    ) -> Vec3 {
        if self.central {
            self.sample_along(&mut key.stream(a, b, method), r, len, inv_len2)
        } else {
            let g = key.normal_vec(a, b, method, self.dim);
            shaped(&g, r, inv_len2, self.sa, self.sab)
        }
    }
}

/// Sample a vector of covariance `alpha I + beta e e^T` from iid deviates `g`:
/// `sqrt(alpha) g + (sqrt(alpha + beta) - sqrt(alpha)) (g.e) e`, written with
/// `sa = sqrt(alpha)` and `sab = sqrt(alpha + beta)` precomputed, and with the
/// direction given as any vector `r` and `inv_r2 = 1/|r|^2` (`e = r/|r|`, so
/// `(g.e) e = r (g.r)/|r|^2`; for a unit `e`, pass `e` and 1).
///
/// ```
/// use sdpd::{Vec3, noise::shaped};
/// let e = Vec3::new(1.0, 0.0, 0.0);
/// let v = shaped(&Vec3::new(1.0, 1.0, 0.0), &e, 1.0, 1.0, 2.0);
/// assert_eq!((v.x, v.y), (2.0, 1.0));
/// // The same direction, not normalised.
/// let w = shaped(&Vec3::new(1.0, 1.0, 0.0), &(e * 4.0), 1.0 / 16.0, 1.0, 2.0);
/// assert_eq!((w.x, w.y), (2.0, 1.0));
/// ```
#[inline(always)]
pub fn shaped(g: &Vec3, r: &Vec3, inv_r2: Real, sa: Real, sab: Real) -> Vec3 {
    g * sa + r * ((sab - sa) * g.dot(r) * inv_r2)
}
