//! Core throughput on the paper's 44^3 fluid (Lucy h = 2.7 dx, reduced units):
//! one row per physics option, so the cost of each switched-on term shows.
//!
//! ```text
//! cargo run --release -p sdpd-examples --example bench -- [--steps N] [--n SITES]
//! ```

use sdpd::noise::NoiseVariant;
use sdpd::scene::{Lattice, Placement};
use sdpd::storage::BYTES_PER_PARTICLE;
use sdpd::{BodyForce, Builder, Config, Params};
use sdpd_cli::HeapStore;
use std::time::Instant;

struct Row {
    name: &'static str,
    kt: f64,
    chains: u32,
    body: bool,
    noise: NoiseVariant,
}

fn main() {
    let mut steps = 20u64;
    let mut n = 44u32;
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut i = 0;
    while i < args.len() {
        match args[i].as_str() {
            "--steps" => steps = args[i + 1].parse().expect("--steps N"),
            "--n" => n = args[i + 1].parse().expect("--n SITES"),
            other => panic!("unknown argument {other}"),
        }
        i += 2;
    }
    let rows = [
        Row {
            name: "noise on (espanol-revenga)",
            kt: 1.0,
            chains: 0,
            body: false,
            noise: NoiseVariant::EspanolRevenga,
        },
        Row {
            name: "kT = 0 (no noise pass)",
            kt: 0.0,
            chains: 0,
            body: false,
            noise: NoiseVariant::EspanolRevenga,
        },
        Row {
            name: "noise on, 200 chains of 20",
            kt: 1.0,
            chains: 200,
            body: false,
            noise: NoiseVariant::EspanolRevenga,
        },
        Row {
            name: "noise on, reverse-Poiseuille",
            kt: 1.0,
            chains: 0,
            body: true,
            noise: NoiseVariant::EspanolRevenga,
        },
        Row {
            name: "noise on (full)",
            kt: 1.0,
            chains: 0,
            body: false,
            noise: NoiseVariant::Full,
        },
        Row {
            name: "noise on (central)",
            kt: 1.0,
            chains: 0,
            body: false,
            noise: NoiseVariant::Central,
        },
    ];
    println!(
        "sdpd {} core benchmark: {n}^3 = {} particles, Lucy h = 2.7 dx, {steps} steps per row, precision {}",
        sdpd::VERSION,
        n as u64 * n as u64 * n as u64,
        if std::mem::size_of::<sdpd::Real>() == 4 {
            "f32"
        } else {
            "f64"
        }
    );
    println!(
        "{:<32} {:>10} {:>10} {:>16} {:>8}",
        "case", "particles", "seconds", "particle-steps/s", "B/part"
    );
    for r in &rows {
        let mut cfg = Config::reduced(n);
        cfg.kt = r.kt as sdpd::Real;
        cfg.noise = r.noise;
        if r.body {
            cfg.body = BodyForce::ReversePoiseuille { g: 0.01 };
        }
        let lattice = Lattice {
            n: [n, n, n],
            dx: 1.0,
            jitter: 0.05,
            solvent_kind: 0,
            bead_kind: 1,
            chains: r.chains,
            beads: 20,
            placement: Placement::Spread,
        };
        let params = Params::new(&cfg).expect("parameters");
        let sizes = lattice.sizes(params.cells());
        let mut store = HeapStore::new(sizes);
        let mut b = Builder::new(params, store.slices()).expect("storage");
        lattice.populate(&mut b, cfg.kt).expect("scene");
        let mut sim = b.build().expect("build");
        sim.run(2).expect("warm-up");
        let t = Instant::now();
        sim.run(steps).expect("run");
        let s = t.elapsed().as_secs_f64();
        let rate = sim.len() as f64 * steps as f64 / s;
        println!(
            "{:<32} {:>10} {:>10.3} {:>16.0} {:>8}",
            r.name,
            sim.len(),
            s,
            rate,
            sizes.bytes() / sizes.particles
        );
    }
    println!("storage: {BYTES_PER_PARTICLE} bytes per particle plus cells, bonds and chains");
}
