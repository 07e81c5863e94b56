//! Where the step's time goes, on the 44^3 benchmark fluid (f64, noise on; `--kt 0`
//! for none): the density and force passes and the rest of the step under the serial
//! runner, and the two passes under `Threads::new(2)`, with the whole step; then 60
//! serial and two-thread steps alternating, step against step.
//!
//! ```text
//! cargo run --release -p sdpd-cli --example thread_phases [-- --kt 0]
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
        // Step against step, alternating (a busy host slows both alike): the serial
        // step, then one on two threads, `pairs` times.
        let pairs = 60;
        let mut two = sdpd_cli::parallel::Threads::new(2);
        let (mut one_t, mut two_t) = (Vec::new(), Vec::new());
        for _ in 0..pairs {
            let t = Instant::now();
            sim.step().unwrap();
            one_t.push(t.elapsed().as_secs_f64());
            let t = Instant::now();
            sim.step_with(&mut two).unwrap();
            two_t.push(t.elapsed().as_secs_f64());
        }
        let (a, b) = (quartiles(&mut one_t), quartiles(&mut two_t));
        println!(
            "{pairs} alternating steps, ms per step (fastest / first quartile / median / mean):"
        );
        println!(
            "  1 thread   {:.1} / {:.1} / {:.1} / {:.1}",
            a[0], a[1], a[2], a[3]
        );
        println!(
            "  2 threads  {:.1} / {:.1} / {:.1} / {:.1}",
            b[0], b[1], b[2], b[3]
        );
        println!(
            "  ratio      {:.2}x / {:.2}x / {:.2}x / {:.2}x",
            a[0] / b[0],
            a[1] / b[1],
            a[2] / b[2],
            a[3] / b[3]
        );
    });
}

/// The fastest, first quartile, median and mean of `v` (seconds), in ms.
fn quartiles(v: &mut [f64]) -> [f64; 4] {
    v.sort_by(f64::total_cmp);
    let mean = v.iter().sum::<f64>() / v.len() as f64;
    [v[0], v[v.len() / 4], v[v.len() / 2], mean].map(|x| x * 1e3)
}
