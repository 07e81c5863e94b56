//! The std frontend of sdpd: scene files (storage sized from the scene), MCAP
//! traces, checkpoints and the `sdpd` command line. No physics lives here: every
//! force, integrator, scene builder and observable comes from the core.

pub mod accuracy;
pub mod analyze;
pub mod app;
pub mod checkpoint;
pub mod cli;
pub mod error;
pub mod export;
pub mod identity;
pub mod inspect;
pub mod keys;
pub mod lock;
pub mod number;
pub mod parallel;
pub mod pool;
pub mod progress;
pub mod readout;
pub mod recover;
pub mod render;
pub mod run;
pub mod salvage;
pub mod scenefile;
pub mod setup;
pub mod source;
pub mod stability;
pub mod trace;

/// The sdpd version and the git commit it was built from (`unknown` outside a
/// git checkout).
pub const VERSION: &str = sdpd::VERSION;
/// Git commit of the build, or `unknown`.
pub const COMMIT: &str = env!("SDPD_COMMIT");
