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

include!("../../golden_hashes.rs");

/// Particle capacity: the golden lattice, 9 x 10 x 11 sites.
const PARTICLES: usize = 990;
/// Cells of the golden grid (box 9 x 10 x 11, support 2.7: 3 x 3 x 4).
const CELLS: usize = 36;
/// Bonds: 3 chains of 7 beads.
const BONDS: usize = 18;
/// Chains.
const CHAINS: usize = 3;

type Store = sdpd::Store<PARTICLES, CELLS, BONDS, CHAINS>;

#[entry]
fn main() -> ! {
    // cortex-m-rt turns a `static mut` of the entry function into a safe
    // `&'static mut`: the storage lives in .bss, never on the stack.
    static mut STORE: Store = Store::new();

    let painted = stack::paint();
    let result = run(STORE);
    hprintln!(
        "stack: {} bytes used at most (of {} painted)",
        stack::used(painted),
        painted.len
    );
    let code = match result {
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
        "scene golden: {} particles, {} cells, {} bonds, {} chains; capacity {} particles, {} bytes of storage",
        need.particles,
        need.cells,
        need.bonds,
        need.chains,
        PARTICLES,
        core::mem::size_of::<Store>()
    );
    let hash = golden_run(store.view())?;
    hprintln!(
        "golden target=thumbv7em-none-eabihf backend={} steps={} hash=0x{:016x}",
        backend,
        GOLDEN_STEPS,
        hash
    );
    Ok(())
}

/// Stack high-water mark: fill the free stack below the current stack pointer with
/// a pattern, and later find the lowest word that was overwritten.
mod stack {
    const PATTERN: u32 = 0xdead_beef;
    /// Bytes painted (the stack grows down from the top of RAM, far from .bss).
    const PAINT: usize = 64 * 1024;

    /// The painted range.
    #[derive(Clone, Copy)]
    pub struct Painted {
        base: usize,
        top: usize,
        pub len: usize,
    }

    #[inline(never)]
    pub fn paint() -> Painted {
        // Everything below the stack pointer of this frame is free.
        let top = (cortex_m::register::msp::read() as usize - 64) & !3;
        let base = top - PAINT;
        let mut a = base;
        while a < top {
            // SAFETY: [base, top) is free stack RAM below the live frames
            // (RAM is 0x20000000..0x20400000, .bss ends below 0x20040000).
            unsafe { core::ptr::write_volatile(a as *mut u32, PATTERN) };
            a += 4;
        }
        Painted {
            base,
            top,
            len: PAINT,
        }
    }

    /// Bytes of the painted range that were written since [`paint`], counted from
    /// the frame that painted.
    pub fn used(p: Painted) -> usize {
        let mut a = p.base;
        // SAFETY: reads of the painted range, which is RAM.
        while a < p.top && unsafe { core::ptr::read_volatile(a as *const u32) } == PATTERN {
            a += 4;
        }
        p.top - a
    }
}

#[panic_handler]
fn panic(info: &PanicInfo) -> ! {
    hprintln!("panic: {}", info);
    debug::exit(debug::EXIT_FAILURE);
    #[allow(clippy::empty_loop)]
    loop {}
}
