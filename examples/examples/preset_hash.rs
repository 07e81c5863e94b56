//! Native reference for the browser demo: build a preset exactly as the core
//! defines it (optionally with another seed, and with another lattice as the page
//! uses for chain-3d: `--set box.n=[10,10,10]`, the CLI's key), run it, and print
//! its state hash and the stepping speed.
//!
//! ```text
//! cargo run --release -p sdpd-examples --example preset_hash -- NAME STEPS [SEED] [--set box.n=[NX,NY,NZ]]
//! ```
//!
//! prints `state-hash: 0x<16 hex>`, then `steps/s: <rate>` (stepping only, not
//! building).

use sdpd::HeapStore;
use sdpd::preset;
use std::io::Write;
use std::process::ExitCode;
use std::time::Instant;

const USAGE: &str = "usage: preset_hash NAME STEPS [SEED] [--set box.n=[NX,NY,NZ]]";

/// The lattice of `--set box.n=[NX,NY,NZ]`.
fn box_n(value: &str) -> Result<[u32; 3], String> {
    let bad = || format!("box.n = {value:?} is out of range: allowed [NX,NY,NZ], integers >= 1");
    let inner = value
        .strip_prefix("box.n=[")
        .and_then(|v| v.strip_suffix(']'));
    let parts: Vec<u32> = inner
        .ok_or_else(bad)?
        .split(',')
        .map(|x| x.trim().parse().map_err(|_| bad()))
        .collect::<Result<_, _>>()?;
    match parts[..] {
        [x, y, z] if x >= 1 && y >= 1 && z >= 1 => Ok([x, y, z]),
        _ => Err(bad()),
    }
}

fn run(args: &[String]) -> Result<(), String> {
    let mut args = args.to_vec();
    let mut lattice = None;
    if let Some(k) = args.iter().position(|a| a == "--set") {
        let value = args.get(k + 1).ok_or(USAGE)?;
        lattice = Some(box_n(value)?);
        args.drain(k..k + 2);
    }
    let [name, steps, rest @ ..] = &args[..] else {
        return Err(USAGE.into());
    };
    if rest.len() > 1 {
        return Err(USAGE.into());
    }
    let names: Vec<&str> = preset::PRESETS.iter().map(|s| s.name).collect();
    let mut scene = *preset::find(name)
        .ok_or_else(|| format!("preset = {name:?} is unknown: allowed {}", names.join(", ")))?;
    let steps: u64 = steps
        .parse()
        .map_err(|_| format!("steps = {steps:?} is out of range: allowed an integer >= 0"))?;
    if let Some(seed) = rest.first() {
        scene.config.seed = seed.parse().map_err(|_| {
            format!("seed = {seed:?} is out of range: allowed an integer 0 to 2^64-1")
        })?;
    }
    if let Some(n) = lattice {
        scene.lattice.n = n;
        scene.config.box_len = scene.lattice.box_len();
    }
    let sizes = scene.sizes().map_err(|e| e.to_string())?;
    let mut store = HeapStore::new(sizes);
    let mut sim = scene.build(store.view()).map_err(|e| e.to_string())?;
    let t = Instant::now();
    sim.run(steps).map_err(|e| e.to_string())?;
    let secs = t.elapsed().as_secs_f64();
    let mut out = std::io::stdout().lock();
    let write = |e: std::io::Error| format!("cannot write the result: {e}");
    writeln!(out, "state-hash: 0x{:016x}", sim.state_hash()).map_err(write)?;
    if steps > 0 && secs > 0.0 {
        writeln!(out, "steps/s: {:.1}", steps as f64 / secs).map_err(write)?;
    }
    Ok(())
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match run(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}
