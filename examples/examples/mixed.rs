//! What a long run's mixing costs: the 44^3 benchmark fluid (Lucy h = 2.7 dx,
//! espanol-revenga noise at kT = 1, f64) with particle ids, which order the storage,
//! given along the lattice (`ordered`, as a freshly built scene) or in a random
//! spatial order (`shuffle`, as after a long run has mixed the fluid).
//!
//! ```text
//! cargo run --release -p sdpd-examples --example mixed [-- shuffle]
//! ```
use sdpd::sim::{Builder, Particle};
use sdpd::{Config, Params, Sizes, Vec3};
use sdpd_cli::HeapStore;
use std::time::Instant;
fn main() {
    let shuffle = std::env::args().nth(1).as_deref() == Some("shuffle");
    let n = 44u32;
    let mut cfg = Config::reduced(n);
    cfg.kt = 1.0;
    let params = Params::new(&cfg).unwrap();
    let np = (n * n * n) as usize;
    let sizes = Sizes {
        particles: np,
        cells: params.cells(),
        bonds: 0,
        chains: 0,
    };
    let mut store = HeapStore::new(sizes);
    let mut b = Builder::new(params, store.slices()).unwrap();
    let mut perm: Vec<usize> = (0..np).collect();
    if shuffle {
        let mut x = 88172645463325252u64;
        for i in (1..np).rev() {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            perm.swap(i, (x % (i as u64 + 1)) as usize);
        }
    }
    let mut x = 1234567u64;
    let mut u = || {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        (x >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    for (id, &site) in perm.iter().enumerate() {
        let (i, j, k) = (
            site / (n * n) as usize,
            (site / n as usize) % n as usize,
            site % n as usize,
        );
        let pos = Vec3::new(
            i as f64 + 0.5 + 0.1 * u(),
            j as f64 + 0.5 + 0.1 * u(),
            k as f64 + 0.5 + 0.1 * u(),
        );
        let vel = Vec3::new(u(), u(), u()) * 3.4;
        b.add_particle(Particle {
            id: id as u32,
            kind: 0,
            pos,
            vel,
        })
        .unwrap();
    }
    b.zero_momentum();
    let mut sim = b.build().unwrap();
    sim.run(2).unwrap();
    let t = Instant::now();
    sim.run(20).unwrap();
    let s = t.elapsed().as_secs_f64();
    println!(
        "{} {:.0} particle-steps/s",
        if shuffle { "shuffled" } else { "ordered" },
        np as f64 * 20.0 / s
    );
}
