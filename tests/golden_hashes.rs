// The golden determinism check, shared by every target: the x86_64 test
// (tests/tests/golden.rs), the wasm32-wasip1 binary (tests/wasi) and the bare-metal
// Cortex-M4 binary (tests/embedded) `include!` this file, and
// tests/ci/suite-portability.sh reads the constants from it, so the targets cannot
// drift apart. It is plain `core` Rust: no std, no allocation.
//
// Re-mint the hashes only after every target prints the same value for every
// backend (see docs/determinism.md):
//     bash tests/ci/suite-portability.sh --mint

/// Steps of the `golden` preset run before hashing.
pub const GOLDEN_STEPS: u64 = 10;

/// Expected `sim.state_hash()` after [`GOLDEN_STEPS`] steps, by backend name.
pub const GOLDEN_HASHES: [(&str, u64); 3] = [
    ("f64", 0xa19476269df1fbb8),
    ("f32", 0x38e5b334db7a6023),
    ("micromath", 0xb5c90c62eeef40e0),
];

/// The backend the linked `sdpd` was built with: `f64` (libm), `f32` (libm) or
/// `micromath` (f32 with micromath's transcendentals).
pub fn golden_backend() -> &'static str {
    if core::mem::size_of::<sdpd::Real>() == 8 {
        "f64"
    } else if sdpd::math::ACCURACY > 1e-4 {
        // Only micromath's approximations are this coarse (see sdpd::math::ACCURACY).
        "micromath"
    } else {
        "f32"
    }
}

/// The committed hash for `backend`.
pub fn golden_expected(backend: &str) -> Option<u64> {
    GOLDEN_HASHES
        .iter()
        .find(|(name, _)| *name == backend)
        .map(|&(_, h)| h)
}

/// Why the golden run could not produce a hash.
#[derive(Debug)]
pub enum GoldenError {
    /// The preset is missing.
    NoPreset,
    /// The scene did not set up (parameters, lattice, storage).
    Setup(sdpd::preset::SetupError),
    /// A step failed.
    Step(sdpd::StepError),
}

impl core::fmt::Display for GoldenError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            GoldenError::NoPreset => write!(f, "no preset called `golden`"),
            GoldenError::Setup(e) => write!(f, "golden scene: {e}"),
            GoldenError::Step(e) => write!(f, "golden run: {e}"),
        }
    }
}

/// The golden scene.
pub fn golden_scene() -> Result<&'static sdpd::preset::Scene, GoldenError> {
    sdpd::preset::find("golden").ok_or(GoldenError::NoPreset)
}

/// Build the golden scene in `store` (at least `golden_scene()?.sizes()`), run
/// [`GOLDEN_STEPS`] steps and return the state hash.
pub fn golden_run(store: sdpd::View<'_>) -> Result<u64, GoldenError> {
    let scene = golden_scene()?;
    let mut sim = scene.build(store).map_err(GoldenError::Setup)?;
    sim.run(GOLDEN_STEPS).map_err(GoldenError::Step)?;
    Ok(sim.state_hash())
}
