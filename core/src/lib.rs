//! # sdpd
//!
//! Smoothed Dissipative Particle Dynamics (Español & Revenga 2003) for polymer
//! chains and polymer solutions, after Litvinov, Xie, Hu, Adams & Ellero,
//! *Fluids* 2016, 1, 7: a fixed-capacity, `no_std` engine whose trajectories are
//! bit-identical on every target. Storage ([`storage`]) is owned const-generic
//! arrays ([`Store`]) or, with the `alloc` feature, boxed slices sized at run time
//! (`HeapStore`); the engine itself never allocates.
//!
//! ```
//! use sdpd::{Builder, Config, Params, Store, scene::{Lattice, Placement}};
//! use std::sync::Mutex;
//!
//! let mut cfg = Config::reduced(9);
//! cfg.seed = 3;
//! let params = Params::new(&cfg).unwrap();
//! let scene = Lattice {
//!     n: [9, 9, 9], dx: 1.0, jitter: 0.05, solvent_kind: 0, bead_kind: 1,
//!     chains: 1, beads: 5, placement: Placement::Spread,
//! };
//! // 729 particles, 27 cells, 4 bonds, 1 chain, in a static (never on the stack).
//! static STORE: Mutex<Store<729, 27, 4, 1>> = Mutex::new(Store::new());
//! let mut store = STORE.lock().unwrap();
//! let mut b = Builder::new(params, store.view()).unwrap();
//! scene.populate(&mut b, cfg.kt).unwrap();
//! let mut sim = b.build().unwrap();
//! sim.run(3).unwrap();
//! assert_eq!(sim.step_count(), 3);
//! ```
//!
//! Modules are named after the physics: [`kernel`], [`eos`], [`pairs`] (the pair
//! forces), [`noise`], [`fene`], [`cells`], [`integrate`], [`scene`], [`observe`],
//! and [`analytic`], the exact answers the tests and analyses use; [`storage`] holds
//! a simulation's arrays. The modules form layers without a loop: [`math`] and
//! [`error`]; [`kernel`], [`eos`], [`fene`], [`noise`], [`exec`], [`hash`],
//! [`stats`]; [`cells`] and [`params`]; [`analytic`] and the pair passes
//! ([`pairs`]); [`storage`]; [`sim`] and [`integrate`]; then [`scene`], [`preset`]
//! and [`observe`] (`tests/ci/import-loops.sh` checks that no loop comes back).
//! All maths goes through [`math`], the only caller of `libm`/`micromath`.

#![no_std]
#![forbid(unsafe_code)]
#![deny(missing_docs)]

#[cfg(feature = "alloc")]
extern crate alloc;
#[cfg(feature = "std")]
extern crate std;

#[cfg(all(feature = "micromath", not(feature = "f32")))]
compile_error!("the `micromath` feature needs `f32`");

pub mod analytic;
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
pub use params::{BodyForce, Config, LeesEdwards, Limits, MAX_KINDS, Params, Walls};
pub use sim::{Builder, Particle, Sim};
#[cfg(feature = "alloc")]
pub use storage::HeapStore;
pub use storage::{Chain, Sizes, Storage, Store, StoreInner, View};

/// Crate version.
pub const VERSION: &str = env!("CARGO_PKG_VERSION");
