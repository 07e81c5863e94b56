//! Examples and benchmarks of sdpd live in `examples/`; this library holds what
//! several of them share.

use sdpd::scene::Lattice;
use sdpd::{Config, Params, Sim, Sizes};
use sdpd_cli::HeapStore;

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
    let mut sim = lattice
        .build(params, store.slices(), cfg.kt)
        .expect("scene");
    f(&mut sim, sizes)
}
