//! The multi-threaded runner changes who computes a pair, never the order of an
//! addition: every preset gives the same bits (positions, velocities, forces,
//! densities, state hash) with 1 to 5 threads as with the serial step.

use sdpd::Sim;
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
    let scene = preset::find(name).expect("preset");
    let mut store = HeapStore::new(scene.sizes().expect("sizes"));
    let mut sim = scene.build(store.slices()).expect("build");
    match threads {
        None => sim.run(steps).expect("serial run"),
        Some(t) => sim
            .run_with(steps, &mut Threads::new(t))
            .expect("threaded run"),
    }
    fingerprint(&sim)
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
    // 31,755 particles: many chunks per pass, so the in-flight window is exercised.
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
