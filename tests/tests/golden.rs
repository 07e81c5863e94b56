//! The golden determinism check on the host (x86_64): the `golden` preset, run for
//! `GOLDEN_STEPS` steps, must end in the committed state hash of the active backend
//! (f64, f32, or f32 with micromath), the same hash the wasm32-wasip1 and Cortex-M4
//! builds print (tests/ci/suite-portability.sh). Also: the insertion order of the
//! particles and chains does not matter, and the seed does.

use sdpd::HeapStore;
use sdpd::{Builder, Particle, Sim, storage::Chain};

include!("../golden_hashes.rs");

const WHAT_BREAKS: &str = "\
What usually breaks determinism:
  - a changed dependency version in Cargo.lock (libm, micromath, nalgebra, simba,
    num-traits, rand_core, rand_xorshift, heapless): a different version may round
    differently;
  - a fused multiply-add: `mul_add`, or a compiler allowed to contract a * b + c
    (fast-math flags, target-cpu with FMA and a crate that asks for contraction);
  - std float methods (`x.sqrt()`, `x.exp()`, `x.powi(n)`, `x.max(y)`...) in core
    instead of `crate::math`: they call the platform's maths library;
  - a change of iteration order (cells, neighbours, bonds, the noise pair keys):
    float sums are not associative;
  - a deliberate physics change (forces, integrator, noise, the golden preset).
Re-mint the constants in tests/golden_hashes.rs only after the x86_64, wasm32-wasip1
and Cortex-M4 builds all print the same hash for every backend:
    bash tests/ci/suite-portability.sh --mint
(see docs/determinism.md).";

fn store() -> HeapStore {
    let scene = golden_scene().unwrap();
    HeapStore::new(scene.sizes().unwrap())
}

fn run_to_hash(sim: &mut Sim<'_>) -> u64 {
    sim.run(GOLDEN_STEPS).unwrap();
    sim.state_hash()
}

#[test]
fn golden_hash_matches_the_committed_constant() {
    let backend = golden_backend();
    let expected = golden_expected(backend).unwrap();
    let mut st = store();
    let got = golden_run(st.view()).unwrap_or_else(|e| panic!("{e}"));
    // Read by tests/ci/suite-portability.sh (run with --nocapture).
    println!("golden target=x86_64 backend={backend} steps={GOLDEN_STEPS} hash=0x{got:016x}");
    assert!(
        got == expected,
        "golden hash mismatch on x86_64, backend {backend}, {GOLDEN_STEPS} steps:\n  \
         got      0x{got:016x}\n  expected 0x{expected:016x} (tests/golden_hashes.rs)\n{WHAT_BREAKS}"
    );
}

#[test]
fn the_insertion_order_does_not_change_the_hash() {
    let scene = golden_scene().unwrap();
    let mut st0 = store();
    let reference = scene.build(st0.view()).unwrap();
    // The built state at step 0, in id order.
    let parts: Vec<Particle> = (0..reference.len())
        .map(|i| Particle {
            id: reference.ids()[i],
            kind: reference.kinds()[i],
            pos: reference.positions()[i],
            vel: reference.velocities()[i],
        })
        .collect();
    // Chains refer to storage indices after building; map them back to ids.
    let chains: Vec<Chain> = reference
        .chains()
        .iter()
        .map(|c| Chain {
            first: reference.ids()[c.first as usize],
            len: c.len,
        })
        .collect();
    assert!(chains.len() > 1 && parts.len() > 100);
    let initial = reference.state_hash();
    let mut reference = reference;
    let expected = run_to_hash(&mut reference);

    let n = parts.len();
    // Reversed, and a fixed stride permutation (7 is coprime with 990).
    let orders: [Vec<usize>; 2] = [
        (0..n).rev().collect(),
        (0..n).map(|k| (k * 7) % n).collect(),
    ];
    for (o, order) in orders.iter().enumerate() {
        let mut st = store();
        let mut b = Builder::new(*reference.params(), st.view()).unwrap();
        for &i in order {
            b.add_particle(parts[i]).unwrap();
        }
        for c in chains.iter().rev() {
            b.add_chain(*c).unwrap();
        }
        let mut sim = b.build().unwrap();
        assert_eq!(
            sim.state_hash(),
            initial,
            "order {o}: initial state differs"
        );
        let got = run_to_hash(&mut sim);
        assert!(
            got == expected,
            "order {o}: hash 0x{got:016x} after {GOLDEN_STEPS} steps, in id order 0x{expected:016x}: \
             the trajectory depends on the insertion order\n{WHAT_BREAKS}"
        );
    }
}

/// The pair noise is keyed by the pair's particle indices, the ranks of their ids
/// (particles are held in id order): other ids in the same order give the same
/// trajectory (here without the chains, which need consecutive ids).
#[test]
fn the_noise_follows_the_rank_of_the_ids_not_their_values() {
    let scene = golden_scene().unwrap();
    let mut st0 = store();
    let reference = scene.build(st0.view()).unwrap();
    let run_with_ids = |id: &dyn Fn(usize) -> u32| {
        let mut st = store();
        let mut b = Builder::new(*reference.params(), st.view()).unwrap();
        for i in 0..reference.len() {
            b.add_particle(Particle {
                id: id(i),
                kind: reference.kinds()[i],
                pos: reference.positions()[i],
                vel: reference.velocities()[i],
            })
            .unwrap();
        }
        let mut sim = b.build().unwrap();
        sim.run(GOLDEN_STEPS).unwrap();
        (sim.positions().to_vec(), sim.velocities().to_vec())
    };
    let dense = run_with_ids(&|i| i as u32);
    let spread = run_with_ids(&|i| 5 + 3 * i as u32);
    assert!(
        dense == spread,
        "ids 5 + 3k and ids k (the same ranks) give different trajectories"
    );
}

#[test]
fn the_same_seed_gives_the_same_hash_and_another_seed_another() {
    let scene = golden_scene().unwrap();
    let hash_with_seed = |seed: u64| {
        let mut s = *scene;
        s.config.seed = seed;
        let mut st = store();
        let mut sim = s.build(st.view()).unwrap();
        run_to_hash(&mut sim)
    };
    let seed = scene.config.seed;
    let a = hash_with_seed(seed);
    let b = hash_with_seed(seed);
    assert_eq!(a, b, "two runs with seed {seed} differ\n{WHAT_BREAKS}");
    let c = hash_with_seed(seed + 1);
    assert_ne!(a, c, "seeds {seed} and {} give the same hash", seed + 1);
}
