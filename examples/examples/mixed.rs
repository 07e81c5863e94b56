//! What a long run's mixing costs: the 44^3 benchmark fluid of `bench` (Lucy
//! h = 2.7 dx, espanol-revenga noise at kT = 1, f64) as built, with particle ids (which
//! order the storage) along the lattice, or (`shuffle`) the same particles relabelled
//! with ids in a random order, so that the storage is in a random spatial order, as
//! after a long run has mixed the fluid.
//!
//! ```text
//! cargo run --release -p sdpd-examples --example mixed [-- shuffle]
//! ```

use sdpd::HeapStore;
use sdpd::scene::Lattice;
use sdpd::sim::{Builder, Particle};
use sdpd::{Config, Params, Sim};
use std::time::Instant;

/// Time 20 steps after 2 of warm-up and print the rate.
fn time(name: &str, sim: &mut Sim<'_>) {
    sim.run(2).expect("warm-up");
    let t = Instant::now();
    sim.run(20).expect("run");
    let rate = sim.len() as f64 * 20.0 / t.elapsed().as_secs_f64();
    println!("{name} {rate:.0} particle-steps/s");
}

fn main() {
    let shuffle = std::env::args().nth(1).as_deref() == Some("shuffle");
    let n = 44;
    let mut cfg = Config::reduced(n);
    cfg.kt = 1.0;
    let lattice = Lattice::solvent([n, n, n], 1.0, 0.05);
    sdpd_examples::with_lattice(&cfg, &lattice, |sim, sizes| {
        if !shuffle {
            return time("ordered", sim);
        }
        // A random permutation of the ids (Fisher-Yates on a xorshift stream).
        let mut ids: Vec<u32> = (0..sim.len() as u32).collect();
        let mut x = 88_172_645_463_325_252u64;
        for i in (1..ids.len()).rev() {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            ids.swap(i, (x % (i as u64 + 1)) as usize);
        }
        let mut store = HeapStore::new(sizes);
        let params = Params::new(&cfg).expect("parameters");
        let mut b = Builder::new(params, store.view()).expect("storage");
        for k in 0..sim.len() {
            let p = Particle {
                id: ids[k],
                kind: sim.kinds()[k],
                pos: sim.positions()[k],
                vel: sim.velocities()[k],
            };
            b.add_particle(p).expect("capacity");
        }
        time("shuffled", &mut b.build().expect("scene"));
    });
}
