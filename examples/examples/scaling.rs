//! Cost against particle count: a 3D lattice fluid (Lucy h = 2.7 dx, reduced units,
//! espanol-revenga noise at kT = 1) of 10^3 to 10^6 particles, a few steps each,
//! best of two timings. Prints CSV `build,particles,steps,seconds,psps,bytes`.
//!
//! ```text
//! cargo run --release -p sdpd-examples --example scaling -- [--max N] [--header]
//! ```

use sdpd::scene::Lattice;
use sdpd::{Config, Real};
use std::time::Instant;

fn main() {
    let mut max = 1_000_000u64;
    let mut header = false;
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut i = 0;
    while i < args.len() {
        match args[i].as_str() {
            "--header" => header = true,
            "--max" if i + 1 < args.len() => {
                max = match args[i + 1].parse() {
                    Ok(v) => v,
                    Err(_) => {
                        eprintln!("--max = {} is not a particle count", args[i + 1]);
                        std::process::exit(2);
                    }
                };
                i += 1;
            }
            other => {
                eprintln!("unknown argument {other}: allowed --max N, --header");
                std::process::exit(2);
            }
        }
        i += 1;
    }
    let build = if cfg!(feature = "micromath") {
        "f32+micromath"
    } else if std::mem::size_of::<Real>() == 4 {
        "f32"
    } else {
        "f64"
    };
    if header {
        println!("build,particles,steps,seconds,psps,bytes");
    }
    for n in [10u32, 16, 22, 34, 46, 74, 100] {
        let count = n as u64 * n as u64 * n as u64;
        if count > max {
            break;
        }
        let cfg = Config::reduced(n);
        let lattice = Lattice::solvent([n, n, n], 1.0, 0.05);
        sdpd_examples::with_lattice(&cfg, &lattice, |sim, sizes| {
            sim.run(1).expect("warm-up");
            // About 0.6 million particle-steps per timing, at least 2 steps.
            let steps = (600_000 / count).max(2);
            let mut best = f64::INFINITY;
            for _ in 0..2 {
                let t = Instant::now();
                sim.run(steps).expect("run");
                let s = t.elapsed().as_secs_f64();
                if s < best {
                    best = s;
                }
            }
            let psps = count as f64 * steps as f64 / best;
            println!(
                "{build},{count},{steps},{best:.4},{psps:.0},{}",
                sizes.bytes() / sizes.particles
            );
        });
    }
}
