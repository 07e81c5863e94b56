//! Core throughput on the paper's 44^3 fluid (Lucy h = 2.7 dx, reduced units):
//! one row per physics option, so the cost of each switched-on term shows.
//!
//! ```text
//! cargo run --release -p sdpd-cli --example bench -- [--steps N] [--n SITES] [--case KEY]...
//! ```
//!
//! `--case` (repeatable) runs only the named rows: `er`, `kt0`, `chains`, `rpf`,
//! `full`, `central`; `--list` prints the keys. `--threads N` runs the pair passes
//! on N worker threads (`sdpd_cli::parallel::Threads`; same trajectory).

use sdpd::noise::NoiseVariant;
use sdpd::scene::Lattice;
use sdpd::storage::BYTES_PER_PARTICLE;
use sdpd::{BodyForce, Config};
use sdpd_cli::parallel::Threads;
use sdpd_examples::{flag_value, unknown_argument};
use std::time::Instant;

struct Row {
    key: &'static str,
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
    let mut cases: Vec<String> = Vec::new();
    let mut list = false;
    let mut threads = 1usize;
    let mut normals = sdpd::noise::NormalMethod::Ziggurat;
    let mut i = 0;
    while i < args.len() {
        let value = || args.get(i + 1).cloned().unwrap_or_default();
        match args[i].as_str() {
            "--steps" => steps = flag_value(&args, i, "a step count"),
            "--n" => n = flag_value(&args, i, "a number of lattice sites per axis"),
            "--case" => cases.push(value()),
            "--threads" => threads = flag_value(&args, i, "a thread count"),
            "--normals" => {
                normals = sdpd::noise::NormalMethod::from_name(&value()).unwrap_or_else(|| {
                    eprintln!("--normals: ziggurat, box-muller or uniform");
                    std::process::exit(2)
                })
            }
            "--list" => {
                list = true;
                i += 1;
                continue;
            }
            other => unknown_argument(
                other,
                "--steps N, --n SITES, --case KEY, --threads N, --normals NAME, --list",
            ),
        }
        i += 2;
    }
    let rows = [
        Row {
            key: "er",
            name: "noise on (espanol-revenga)",
            kt: 1.0,
            chains: 0,
            body: false,
            noise: NoiseVariant::EspanolRevenga,
        },
        Row {
            key: "kt0",
            name: "kT = 0 (no noise pass)",
            kt: 0.0,
            chains: 0,
            body: false,
            noise: NoiseVariant::EspanolRevenga,
        },
        Row {
            key: "chains",
            name: "noise on, 200 chains of 20",
            kt: 1.0,
            chains: 200,
            body: false,
            noise: NoiseVariant::EspanolRevenga,
        },
        Row {
            key: "rpf",
            name: "noise on, reverse-Poiseuille",
            kt: 1.0,
            chains: 0,
            body: true,
            noise: NoiseVariant::EspanolRevenga,
        },
        Row {
            key: "full",
            name: "noise on (full)",
            kt: 1.0,
            chains: 0,
            body: false,
            noise: NoiseVariant::Full,
        },
        Row {
            key: "central",
            name: "noise on (central)",
            kt: 1.0,
            chains: 0,
            body: false,
            noise: NoiseVariant::Central,
        },
    ];
    if list {
        for r in &rows {
            println!("{:<8} {}", r.key, r.name);
        }
        return;
    }
    for c in &cases {
        if !rows.iter().any(|r| r.key == c) {
            let keys: Vec<_> = rows.iter().map(|r| r.key).collect();
            eprintln!("--case {c}: no such case: allowed {}", keys.join(", "));
            std::process::exit(2);
        }
    }
    let rows: Vec<&Row> = rows
        .iter()
        .filter(|r| cases.is_empty() || cases.iter().any(|c| c == r.key))
        .collect();
    println!(
        "sdpd {} core benchmark: {n}^3 = {} particles, Lucy h = 2.7 dx, {steps} steps per row, {} thread(s), precision {}",
        sdpd::VERSION,
        n as u64 * n as u64 * n as u64,
        Threads::new(threads).count(),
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
    for r in rows {
        let mut cfg = Config::reduced(n);
        cfg.kt = r.kt as sdpd::Real;
        cfg.noise = r.noise;
        cfg.normals = normals;
        if r.body {
            cfg.body = BodyForce::ReversePoiseuille { g: 0.01 };
        }
        let lattice = Lattice {
            chains: r.chains,
            beads: 20,
            ..Lattice::solvent([n, n, n], 1.0, 0.05)
        };
        sdpd_examples::with_lattice(&cfg, &lattice, |sim, sizes| {
            let mut runner = Threads::new(threads);
            sim.run_with(2, &mut runner).expect("warm-up");
            let t = Instant::now();
            sim.run_with(steps, &mut runner).expect("run");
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
        });
    }
    println!("storage: {BYTES_PER_PARTICLE} bytes per particle plus cells, bonds and chains");
}
