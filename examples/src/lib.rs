//! Examples and benchmarks of sdpd live in `examples/`; this library holds what
//! several of them share.

use sdpd::HeapStore;
use sdpd::scene::Lattice;
use sdpd::{Config, Params, Sim, Sizes};

/// Build the lattice scene `lattice` under `cfg` in heap storage sized for it, and
/// hand the simulation and its capacities to `f`.
pub fn with_lattice<T>(
    cfg: &Config,
    lattice: &Lattice,
    f: impl FnOnce(&mut Sim<'_>, Sizes) -> T,
) -> T {
    let params = Params::new(cfg).expect("parameters");
    let sizes = lattice.sizes(params.cells());
    let mut store = HeapStore::new(sizes);
    let mut sim = lattice.build(params, store.view(), cfg.kt).expect("scene");
    f(&mut sim, sizes)
}

/// The value after the flag `args[i]`, parsed; a missing or unparsable value ends
/// the program with exit code 2 and a message naming the flag, the value and what
/// the flag takes (`takes`, e.g. "a step count").
pub fn flag_value<T: std::str::FromStr>(args: &[String], i: usize, takes: &str) -> T {
    let flag = &args[i];
    match args.get(i + 1) {
        Some(v) => v.parse().unwrap_or_else(|_| {
            eprintln!("{flag} = {v}: not {takes}");
            std::process::exit(2)
        }),
        None => {
            eprintln!("{flag} needs a value: {takes}");
            std::process::exit(2)
        }
    }
}

/// End the program with exit code 2 for the unknown argument `arg`, listing the
/// `allowed` ones.
pub fn unknown_argument(arg: &str, allowed: &str) -> ! {
    eprintln!("unknown argument {arg}: allowed {allowed}");
    std::process::exit(2)
}
