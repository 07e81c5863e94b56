//! Where the step's time goes, on the 44^3 benchmark fluid (f64, noise on; `--kt 0`
//! for none): the density and force passes and the rest of the step under the serial
//! runner, and the two passes under `Threads::new(2)`, with the whole step.
//!
//! ```text
//! cargo run --release -p sdpd-examples --example thread_phases [-- --kt 0]
//! ```

use sdpd::Config;
use sdpd::exec::{Chunk, PairPass, Runner};
use sdpd::scene::Lattice;
use std::time::Instant;
/// A runner that adds the time spent in its passes (`.1`), and of them in the
/// density pass (`.2`: the pass whose value is one number, the force pass's is a vector).
struct Timed<R>(R, f64, f64);
impl<R: Runner> Runner for Timed<R> {
    fn run<P: PairPass>(&mut self, pass: &P, acc: &mut [P::Acc]) {
        let t = Instant::now();
        self.0.run(pass, acc);
        let dt = t.elapsed().as_secs_f64();
        self.1 += dt;
        if std::mem::size_of::<P::Value>() == std::mem::size_of::<sdpd::Real>() {
            self.2 += dt;
        }
    }

    fn for_chunks<D: Chunk, E: Send, F: Fn(usize, D) -> Result<(), E> + Sync>(
        &mut self,
        data: D,
        f: F,
    ) -> Result<(), E> {
        self.0.for_chunks(data, f)
    }
}
fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut kt: f64 = 1.0;
    let mut i = 0;
    while i < args.len() {
        match args[i].as_str() {
            "--kt" => kt = sdpd_examples::flag_value(&args, i, "a temperature (0 or more)"),
            other => sdpd_examples::unknown_argument(other, "--kt KT"),
        }
        i += 2;
    }
    let n = 44;
    let mut cfg = Config::reduced(n);
    cfg.kt = kt as sdpd::Real;
    let lattice = Lattice::solvent([n, n, n], 1.0, 0.05);
    sdpd_examples::with_lattice(&cfg, &lattice, |sim, _| {
        sim.run(2).unwrap();
        let steps = 15;
        let ms = |s: f64| s * 1e3 / steps as f64;
        for rep in 0..2 {
            let mut r = Timed(sdpd::exec::Serial, 0.0, 0.0);
            let t = Instant::now();
            sim.run_with(steps, &mut r).unwrap();
            let step = t.elapsed().as_secs_f64();
            print!(
                "rep {rep}: serial {:.1} (density {:.1}, force {:.1}; rest of the step {:.1})",
                ms(r.1),
                ms(r.2),
                ms(r.1 - r.2),
                ms(step - r.1)
            );
            let mut r = Timed(sdpd_cli::parallel::Threads::new(2), 0.0, 0.0);
            let t = Instant::now();
            sim.run_with(steps, &mut r).unwrap();
            println!(
                "  2 threads: passes {:.1}, step {:.1} ms",
                ms(r.1),
                ms(t.elapsed().as_secs_f64())
            );
        }
    });
}
