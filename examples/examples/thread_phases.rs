//! Where the threaded step's time goes, on the 44^3 benchmark fluid (f64, noise on):
//! the two pair passes timed under the serial runner, under `exec::run_slots` over one
//! range and over two ranges run one after the other (the extra is the work the two
//! threads share at their boundaries), and under `Threads::new(2)`, with the whole step.
//!
//! ```text
//! cargo run --release -p sdpd-examples --example thread_phases
//! ```

use sdpd::Config;
use sdpd::exec::{PairPass, Runner};
use sdpd::scene::Lattice;
use std::time::Instant;
/// A runner that adds the time spent in its passes.
struct Timed<R>(R, f64);
impl<R: Runner> Runner for Timed<R> {
    fn run<P: PairPass>(&mut self, pass: &P, acc: &mut [P::Acc]) {
        let t = Instant::now();
        self.0.run(pass, acc);
        self.1 += t.elapsed().as_secs_f64();
    }
}
/// `run_slots` over the `.0` ranges `Threads::new(.0)` would use, one after another.
struct Halves(usize);
impl Runner for Halves {
    fn run<P: PairPass>(&mut self, pass: &P, acc: &mut [P::Acc]) {
        let t = self.0;
        let cuts = sdpd_cli::parallel::cuts(pass, acc.len(), t);
        let mut rest = acc;
        for k in 0..t {
            let (part, tail) = rest.split_at_mut(cuts[k + 1] - cuts[k]);
            sdpd::exec::run_slots(pass, cuts[k]..cuts[k + 1], part);
            rest = tail;
        }
    }
}
fn main() {
    let n = 44;
    let cfg = Config::reduced(n);
    let lattice = Lattice::solvent([n, n, n], 1.0, 0.05);
    sdpd_examples::with_lattice(&cfg, &lattice, |sim, _| {
        sim.run(2).unwrap();
        let steps = 15;
        for rep in 0..2 {
            let mut r = Timed(sdpd::exec::Serial, 0.0);
            sim.run_with(steps, &mut r).unwrap();
            print!("rep {rep}: serial {:.1}", r.1 * 1e3 / steps as f64);
            for h in [1, 2] {
                let mut r = Timed(Halves(h), 0.0);
                sim.run_with(steps, &mut r).unwrap();
                print!("  {h} range(s) {:.1}", r.1 * 1e3 / steps as f64);
            }
            let mut r = Timed(sdpd_cli::parallel::Threads::new(2), 0.0);
            let t = Instant::now();
            sim.run_with(steps, &mut r).unwrap();
            println!(
                "  2 threads: passes {:.1}, step {:.1} ms",
                r.1 * 1e3 / steps as f64,
                t.elapsed().as_secs_f64() * 1e3 / steps as f64
            );
        }
    });
}
