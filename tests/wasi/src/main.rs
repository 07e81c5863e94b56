//! The golden determinism check as a wasm32-wasip1 command: builds the `golden`
//! preset in static storage, runs it and prints the state hash.
//!
//! ```text
//! cargo build --release --target wasm32-wasip1 [--features f32|micromath]
//! node run.mjs <target dir>/wasm32-wasip1/release/sdpd-wasi.wasm
//! ```

use std::process::ExitCode;
use std::sync::Mutex;

include!("../../golden_hashes.rs");

/// Capacities of the golden scene: 9 x 10 x 11 particles, 3 x 3 x 4 cells,
/// 3 chains of 7 beads.
type Store = sdpd::Store<990, 36, 18, 3>;

/// Static storage, as on the microcontroller (nothing large on the stack).
static STORE: Mutex<Store> = Mutex::new(Store::new());

fn main() -> ExitCode {
    let backend = golden_backend();
    let mut store = STORE.lock().unwrap_or_else(|e| e.into_inner());
    let target = if cfg!(target_arch = "wasm32") {
        "wasm32-wasip1"
    } else {
        std::env::consts::ARCH
    };
    match golden_run(store.view()) {
        Ok(hash) => {
            println!(
                "golden target={target} backend={backend} steps={GOLDEN_STEPS} hash=0x{hash:016x}"
            );
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}
