//! The multi-threaded runner changes who computes a pair, never the order of an
//! addition: every preset gives the same bits (positions, velocities, forces,
//! densities, state hash) with 1 to 5 threads as with the serial step.

use sdpd::Sim;
use sdpd::exec::{PairPass, Runner};
use sdpd::preset::{self, PRESETS};
use sdpd_cli::HeapStore;
use sdpd_cli::parallel::Threads;

/// Every bit of the state a step produces.
fn fingerprint(sim: &Sim<'_>) -> (u64, Vec<u64>) {
    let mut bits = Vec::new();
    for v in sim.forces() {
        bits.extend(v.iter().map(|x| x.to_bits() as u64));
    }
    bits.extend(sim.densities().iter().map(|x| x.to_bits() as u64));
    (sim.state_hash(), bits)
}

fn run(name: &str, steps: u64, threads: Option<usize>) -> (u64, Vec<u64>) {
    match threads {
        None => run_by(name, steps, &mut sdpd::exec::Serial),
        Some(t) => run_by(name, steps, &mut Threads::new(t)),
    }
}

fn run_by<R: Runner>(name: &str, steps: u64, runner: &mut R) -> (u64, Vec<u64>) {
    let scene = preset::find(name).expect("preset");
    let mut store = HeapStore::new(scene.sizes().expect("sizes"));
    let mut sim = scene.build(store.slices()).expect("build");
    sim.run_with(steps, runner).expect("run");
    fingerprint(&sim)
}

/// A runner that adds every pair's shares exactly once but visits the cells in
/// reverse order: the same sums, formed in another order.
struct Reversed;

impl Runner for Reversed {
    fn run<P: PairPass>(&mut self, pass: &P, acc: &mut [P::Acc]) {
        let all = 0..acc.len();
        for c in (0..pass.cells()).rev() {
            pass.visit(c..c + 1, all.clone(), |a, b, v| {
                P::add_first(&mut acc[a], v);
                P::add_second(&mut acc[b], v);
            });
        }
    }
}

#[test]
fn the_order_of_the_additions_shows_in_the_bits() {
    // What the tests above guard against: a runner that forms the same sums in
    // another order gives another trajectory (so bit equality is a real check).
    let serial = run("golden", 5, None);
    let reversed = run_by("golden", 5, &mut Reversed);
    assert_ne!(
        reversed.1, serial.1,
        "reversed order left every bit unchanged"
    );
}

#[test]
fn every_small_preset_is_bit_identical_for_any_thread_count() {
    let small: Vec<_> = PRESETS
        .iter()
        .filter(|p| p.sizes().expect("sizes").particles <= 3000)
        .map(|p| p.name)
        .collect();
    assert!(small.len() >= 5, "{small:?}");
    for name in small {
        let serial = run(name, 12, None);
        for t in [1, 2, 3, 5] {
            let threaded = run(name, 12, Some(t));
            assert_eq!(
                threaded.0, serial.0,
                "{name}: state hash with {t} threads differs from the serial step"
            );
            assert!(
                threaded.1 == serial.1,
                "{name}: forces or densities with {t} threads differ"
            );
        }
    }
}

#[test]
fn a_large_3d_solvent_is_bit_identical_with_two_and_four_threads() {
    // 31,755 particles: 15,877 or 7,938 per thread, so the ranges meet inside the
    // box and across its periodic faces.
    let serial = run("rpf-solvent", 2, None);
    for t in [2, 4] {
        assert_eq!(run("rpf-solvent", 2, Some(t)), serial, "{t} threads");
    }
}

#[test]
fn zero_threads_means_one_per_core() {
    let n = std::thread::available_parallelism().map_or(1, |n| n.get());
    assert_eq!(Threads::new(0).count(), n);
    assert_eq!(Threads::new(3).count(), 3);
}

#[test]
fn the_cli_prints_the_same_hash_for_any_thread_count() {
    let dir = tempfile::tempdir().expect("tempdir");
    let hash = |t: &str| {
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_sdpd"))
            .args(["run", "golden", "--steps", "25", "--print-hash", "--quiet"])
            .args(["--threads", t, "--out"])
            .arg(dir.path().join(format!("t{t}.mcap")))
            .output()
            .expect("sdpd runs");
        assert!(out.status.success(), "{out:?}");
        String::from_utf8(out.stdout).expect("utf8")
    };
    let one = hash("1");
    assert!(one.contains("state-hash: 0x"), "{one}");
    assert_eq!(hash("2"), one);
    assert_eq!(hash("0"), one);
}

/// A runner that checks the pass's slot bookkeeping, then runs it serially.
struct Checked;

impl Runner for Checked {
    fn run<P: PairPass>(&mut self, pass: &P, acc: &mut [P::Acc]) {
        let cells = pass.cells();
        assert_eq!(pass.first_slot(0), 0);
        assert_eq!(
            pass.first_slot(cells),
            acc.len(),
            "first_slot past the last cell"
        );
        for c in 0..cells {
            assert!(pass.first_slot(c) <= pass.first_slot(c + 1), "cell {c}");
        }
        sdpd::exec::Serial.run(pass, acc);
    }
}

#[test]
fn a_crowded_last_cell_in_storage_with_spare_cell_slots() {
    // 600 particles packed into one corner cell of the box, in storage with spare cell slots
    // holding stale values: the thread cuts fall past the last cell, where the
    // pass must report the slot count (not a stale slot), and serial and threaded
    // steps agree bit for bit (or fail alike).
    use sdpd::{Builder, Config, Params, Particle, Real, Vec3};
    let run = |runner: &mut dyn FnMut(&mut Sim<'_>) -> Result<(), sdpd::StepError>| {
        let cfg = Config::reduced(9);
        let params = Params::new(&cfg).expect("parameters");
        let sizes = sdpd::Sizes {
            particles: 600,
            cells: params.cells() + 5,
            bonds: 0,
            chains: 0,
        };
        let mut store = HeapStore::new(sizes);
        let slices = store.slices();
        slices.cell_start.fill(1_000_000);
        let mut b = Builder::new(params, slices).expect("builder");
        for k in 0..600u32 {
            let (x, y, z) = ((k % 10) as Real, ((k / 10) % 10) as Real, (k / 100) as Real);
            let pos = Vec3::new(8.0 + 0.09 * x, 8.0 + 0.09 * y, 8.0 + 0.15 * z);
            let vel = Vec3::zeros();
            b.add_particle(Particle {
                id: k,
                kind: 0,
                pos,
                vel,
            })
            .expect("fits");
        }
        let mut sim = b.build().expect("build");
        let r = runner(&mut sim);
        (format!("{r:?}"), fingerprint(&sim))
    };
    let serial = run(&mut |sim| sim.step_with(&mut Checked));
    for t in [2, 3] {
        let threaded = run(&mut |sim| sim.step_with(&mut Threads::new(t)));
        assert_eq!(threaded, serial, "{t} threads");
    }
}
