//! # sdpd
//!
//! Smoothed Dissipative Particle Dynamics (Español & Revenga 2003) for polymer
//! chains and polymer solutions, after Litvinov, Xie, Hu, Adams & Ellero,
//! *Fluids* 2016, 1, 7: a fixed-capacity, allocation-free, `no_std` engine whose
//! trajectories are bit-identical on every target.
//!
//! ```
//! use sdpd::{Builder, Config, Owned, Params, scene::{Lattice, Placement}};
//!
//! let mut cfg = Config::reduced(9);
//! cfg.seed = 3;
//! let params = Params::new(&cfg).unwrap();
//! let scene = Lattice {
//!     n: [9, 9, 9], dx: 1.0, jitter: 0.05, solvent_kind: 0, bead_kind: 1,
//!     chains: 1, beads: 5, placement: Placement::Spread,
//! };
//! // 729 particles, 27 cells, 4 bonds, 1 chain.
//! let mut store: Box<Owned<729, 27, 4, 1>> = Box::new(Owned::new());
//! let mut b = Builder::new(params, store.slices()).unwrap();
//! scene.populate(&mut b, cfg.kt).unwrap();
//! let mut sim = b.build().unwrap();
//! sim.run(3).unwrap();
//! assert_eq!(sim.step_count(), 3);
//! ```
//!
//! Modules are named after the physics: [`kernel`], [`eos`], [`pairs`] (the pair
//! forces), [`noise`], [`fene`], [`cells`], [`integrate`], [`scene`], [`observe`].
//! All maths goes through [`math`], the only caller of `libm`/`micromath`.

#![no_std]
#![forbid(unsafe_code)]
#![deny(missing_docs)]

#[cfg(feature = "std")]
extern crate std;

#[cfg(all(feature = "micromath", not(feature = "f32")))]
compile_error!("the `micromath` feature needs `f32`");

pub mod cells;
pub mod eos;
pub mod error;
pub mod exec;
pub mod fene;
pub mod hash;
pub mod integrate;
pub mod kernel;
pub mod math;
pub mod noise;
pub mod observe;
pub mod pairs;
pub mod params;
pub mod preset;
pub mod scene;
pub mod sim;
pub mod stats;
pub mod storage;
mod ziggurat;

/// The working precision: `f64`, or `f32` with the `f32` feature.
#[cfg(not(feature = "f32"))]
pub type Real = f64;
/// The working precision: `f64`, or `f32` with the `f32` feature.
#[cfg(feature = "f32")]
pub type Real = f32;

/// The unsigned integer holding the IEEE bits of a [`Real`] (`u64` or `u32`):
/// `Real::from_bits(RealBits::from_le_bytes(b))` reads back `x.to_bits().to_le_bytes()`.
#[cfg(not(feature = "f32"))]
pub type RealBits = u64;
/// The unsigned integer holding the IEEE bits of a [`Real`] (`u64` or `u32`).
#[cfg(feature = "f32")]
pub type RealBits = u32;

/// The numeric backend of this build: `"f64"`, `"f32"` or `"micromath"` (each has
/// its own golden hash). Dependent crates should read this rather than their own
/// features, which need not match the core's.
pub const BACKEND: &str = if cfg!(feature = "micromath") {
    "micromath"
} else if cfg!(feature = "f32") {
    "f32"
} else {
    "f64"
};

/// A 3-vector of [`Real`] (z = 0 in 2D).
pub type Vec3 = nalgebra::Vector3<Real>;

pub use error::{BuildError, CapacityError, ParamError, Quantity, StepError};
pub use exec::{PairPass, Runner, Serial};
pub use params::{BodyForce, Config, Limits, MAX_KINDS, Params};
pub use sim::{Builder, Particle, Sim};
pub use storage::{Chain, Owned, Sizes, Slices};

/// Crate version.
pub const VERSION: &str = env!("CARGO_PKG_VERSION");
