//! The golden determinism check on a bare-metal Cortex-M4F: owned static storage,
//! no allocator. Builds the `golden` preset, runs it, prints the state hash over
//! semihosting and exits QEMU with its status.
//!
//! ```text
//! cargo run --release [--features f32|micromath]   # from tests/embedded
//! ```

#![no_std]
#![no_main]

use core::panic::PanicInfo;

use cortex_m_rt::entry;
use cortex_m_semihosting::{debug, hprintln};
use sdpd::Owned;

include!("../../golden_hashes.rs");

/// Particle capacity: the golden lattice, 9 x 10 x 11 sites.
const PARTICLES: usize = 990;
/// Cells of the golden grid (box 9 x 10 x 11, support 2.7: 3 x 3 x 4).
const CELLS: usize = 36;
/// Bonds: 3 chains of 7 beads.
const BONDS: usize = 18;
/// Chains.
const CHAINS: usize = 3;

type Store = Owned<PARTICLES, CELLS, BONDS, CHAINS>;

#[entry]
fn main() -> ! {
    // cortex-m-rt turns a `static mut` of the entry function into a safe
    // `&'static mut`: the storage lives in .bss, never on the stack.
    static mut STORE: Store = Store::new();

    let code = match run(STORE) {
        Ok(()) => debug::EXIT_SUCCESS,
        Err(e) => {
            hprintln!("error: {}", e);
            debug::EXIT_FAILURE
        }
    };
    debug::exit(code);
    #[allow(clippy::empty_loop)]
    loop {}
}

fn run(store: &mut Store) -> Result<(), GoldenError> {
    let backend = golden_backend();
    let need = golden_scene()?.sizes().map_err(GoldenError::Setup)?;
    hprintln!(
        "target=thumbv7em-none-eabihf backend={} steps={} particles={} (capacity {}) cells={} bonds={} chains={}",
        backend,
        GOLDEN_STEPS,
        need.particles,
        PARTICLES,
        need.cells,
        need.bonds,
        need.chains
    );
    let hash = golden_run(store.slices())?;
    hprintln!("hash 0x{:016x}", hash);
    Ok(())
}

#[panic_handler]
fn panic(info: &PanicInfo) -> ! {
    hprintln!("panic: {}", info);
    debug::exit(debug::EXIT_FAILURE);
    #[allow(clippy::empty_loop)]
    loop {}
}
