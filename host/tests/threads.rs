//! The multi-threaded runner changes who computes a pair, never the order of an
//! addition: every preset gives the same bits (positions, velocities, forces,
//! densities, state hash) with 1 to 5 threads as with the serial step.

use sdpd::HeapStore;
use sdpd::exec::{Chunk, PairPass, Part, Runner, run_rest, run_top};
use sdpd::preset::{self, PRESETS};
use sdpd::{Params, Sim, StepError};
use sdpd_cli::parallel::{Task, Threads};
use std::ops::Range;
use std::sync::Mutex;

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
    run_scene(preset::find(name).expect("preset"), steps, runner)
}

fn run_scene<R: Runner>(scene: &preset::Scene, steps: u64, runner: &mut R) -> (u64, Vec<u64>) {
    let mut store = HeapStore::new(scene.sizes().expect("sizes"));
    let mut sim = scene.build(store.view()).expect("build");
    sim.run_with(steps, runner).expect("run");
    fingerprint(&sim)
}

/// A runner that adds every pair's shares exactly once but visits the cells in
/// reverse order: the same sums, formed in another order.
struct Reversed;

impl Runner for Reversed {
    fn run<P: PairPass>(&mut self, pass: &P, acc: &mut [P::Acc]) {
        for c in (0..pass.cells()).rev() {
            pass.visit(c..c + 1, |a, b, v| {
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

/// The golden scene sheared (Lees-Edwards, no body force, 12 sites along x), or between walls
/// (3 rows each, the bottom one at rest, the top one moving, a body force along x,
/// no chains): the crossing pass of the sliding boundary and the wall pairs.
fn golden_with(shear: bool) -> preset::Scene {
    let mut s = *preset::find("golden").expect("golden");
    if shear {
        s.config.body = sdpd::BodyForce::None;
        s.config.shear = Some(sdpd::LeesEdwards { gamma_dot: 0.3 });
        // At least four supports along x.
        s.lattice.n[0] = 12;
        s.config.box_len[0] = 12.0;
    } else {
        s.config.body = sdpd::BodyForce::Constant(sdpd::Vec3::new(0.05, 0.0, 0.0));
        s.config.kinds = 3;
        s.config.walls = Some(sdpd::Walls {
            kind: 2,
            lo: 3.0,
            hi: 7.0,
            u_lo: 0.0,
            u_hi: 0.2,
            extrapolate: true,
            repulsion: 0.0,
        });
        s.lattice.chains = 0;
    }
    s
}

#[test]
fn shear_and_walls_are_bit_identical_for_any_thread_count() {
    for shear in [true, false] {
        let scene = golden_with(shear);
        let serial = run_scene(&scene, 12, &mut sdpd::exec::Serial);
        for t in [1, 2, 3, 5] {
            let threaded = run_scene(&scene, 12, &mut Threads::new(t));
            assert!(threaded == serial, "shear {shear}: {t} threads differ");
        }
        assert!(
            run_scene(&scene, 12, &mut Scrambled) == serial,
            "shear {shear}"
        );
    }
}

/// A runner that runs the pair passes serially but cuts each per-particle loop at
/// uneven places (chunks of 1, 2, 4, ... items) and runs the chunks last first: the
/// loops must not depend on the cut or on the order of the chunks.
struct Scrambled;

impl Runner for Scrambled {
    fn run<P: PairPass>(&mut self, pass: &P, acc: &mut [P::Acc]) {
        sdpd::exec::Serial.run(pass, acc);
    }

    fn for_chunks<D: Chunk, E: Send, F: Fn(usize, D) -> Result<(), E> + Sync>(
        &mut self,
        data: D,
        f: F,
    ) -> Result<(), E> {
        let mut chunks = Vec::new();
        let (mut rest, mut start, mut len) = (data, 0, 1);
        while rest.items() > len {
            let (chunk, more) = rest.cut(len);
            chunks.push((start, chunk));
            (rest, start, len) = (more, start + len, 2 * len);
        }
        chunks.push((start, rest));
        let mut results: Vec<_> = chunks.into_iter().rev().map(|(s, c)| f(s, c)).collect();
        results.reverse();
        results.into_iter().find(|r| r.is_err()).unwrap_or(Ok(()))
    }
}

#[test]
fn per_particle_loops_give_the_same_bits_however_they_are_cut() {
    for name in ["golden", "melt-2d", "rpf-2d"] {
        let serial = run(name, 8, None);
        assert!(run_by(name, 8, &mut Scrambled) == serial, "{name}");
    }
}

/// Run `name` with a time step `scale` times its own until a step fails: the error,
/// the step it stopped at and the state it kept.
fn blow_up<R: Runner>(name: &str, scale: f64, runner: &mut R) -> (String, u64, (u64, Vec<u64>)) {
    let scene = preset::find(name).expect("preset");
    let mut store = HeapStore::new(scene.sizes().expect("sizes"));
    let mut sim = scene.build(store.view()).expect("build");
    let mut cfg = *sim.params().config();
    cfg.dt *= scale as sdpd::Real;
    sim.set_params(Params::new(&cfg).expect("params"))
        .expect("set_params");
    let err: StepError = sim.run_with(2000, runner).expect_err("the run blows up");
    (format!("{err:?}"), sim.step_count(), fingerprint(&sim))
}

#[test]
fn a_blow_up_fails_the_same_way_for_any_thread_count_and_cut() {
    // Steps far above the limits: the first failing particle (in particle order)
    // is reported, whichever chunk of a loop it falls in.
    for scale in [8.0, 40.0] {
        let serial = blow_up("rpf-solvent", scale, &mut sdpd::exec::Serial);
        for t in [2, 3] {
            let threaded = blow_up("rpf-solvent", scale, &mut Threads::new(t));
            assert_eq!(threaded.0, serial.0, "x{scale}, {t} threads");
            assert!(
                threaded == serial,
                "x{scale}, {t} threads: state after the failure"
            );
        }
        assert!(
            blow_up("rpf-solvent", scale, &mut Scrambled) == serial,
            "x{scale}, scrambled"
        );
    }
}

#[test]
fn threaded_loops_visit_each_item_once_and_report_the_first_failure() {
    let n = 5000;
    for t in 1..=5 {
        let mut runner = Threads::new(t);
        let mut seen = vec![0u32; n];
        let ok: Result<(), usize> = runner.for_chunks(&mut seen[..], |start, part| {
            for (k, s) in part.iter_mut().enumerate() {
                *s += (start + k) as u32 + 1;
            }
            Ok(())
        });
        assert_eq!(ok, Ok(()));
        assert!(
            seen.iter().enumerate().all(|(i, &s)| s == i as u32 + 1),
            "{t} threads"
        );
        // Failures at items 4100 and 1234 (different chunks for t >= 2): 1234 is
        // reported, with the items before it in its chunk done.
        let bad = |i: usize| i == 1234 || i == 4100;
        let ids: Vec<usize> = (0..n).collect();
        let mut out = vec![false; n];
        let first = runner.for_chunks((&ids[..], &mut out[..]), |_, (ids, out)| {
            for (i, o) in ids.iter().zip(out) {
                if bad(*i) {
                    return Err(*i);
                }
                *o = true;
            }
            Ok(())
        });
        assert_eq!(first, Err(1234), "{t} threads");
        assert!(out[..1234].iter().all(|&o| o), "{t} threads");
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
    fn build(params: Params, store: &mut HeapStore) -> Sim<'_> {
        let mut b = Builder::new(params, store.view()).expect("builder");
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
        b.build().expect("build")
    }
    let run = |runner: &mut dyn FnMut(&mut Sim<'_>) -> Result<(), sdpd::StepError>| {
        let params = Params::new(&Config::reduced(9)).expect("parameters");
        // A first simulation on a finer grid leaves the cell starts of its binning
        // (building bins the particles) in the cell slots past the 27 cells of the
        // second one.
        let finer = Params::new(&Config::reduced(11)).expect("parameters");
        assert!(finer.cells() > params.cells());
        let sizes = sdpd::Sizes {
            particles: 600,
            cells: finer.cells(),
            bonds: 0,
            chains: 0,
        };
        let mut store = HeapStore::new(sizes);
        let _ = build(finer, &mut store);
        let mut sim = build(params, &mut store);
        let r = runner(&mut sim);
        (format!("{r:?}"), fingerprint(&sim))
    };
    let serial = run(&mut |sim| sim.step_with(&mut Checked));
    for t in [2, 3] {
        let threaded = run(&mut |sim| sim.step_with(&mut Threads::new(t)));
        assert_eq!(threaded, serial, "{t} threads");
    }
}

/// A pass over `layers` layers of `per` cells of `k` slots each, whose values name
/// their pair and whose accumulators remember the order of their shares: each
/// particle pairs with the next one in its cell and with the same place one layer on
/// (cyclically), so every layer's pairs reach its own layer and the next.
/// The cells of the layers `slow` take a millisecond each, and the pass notes which
/// thread visits each layer.
struct Recorded {
    layers: usize,
    per: usize,
    k: usize,
    slow: std::ops::Range<usize>,
    seen: Mutex<Vec<(usize, std::thread::ThreadId)>>,
}

impl Recorded {
    fn new(layers: usize, per: usize, k: usize) -> Self {
        Recorded {
            layers,
            per,
            k,
            slow: 0..0,
            seen: Mutex::new(Vec::new()),
        }
    }

    /// The accumulators that the order of sdpd::exec gives, computed here from its
    /// rule: a slot in the lowest layer of its slab gets the pairs of the layer below
    /// first, any other slot the pairs of its own layer first.
    fn expected(&self) -> Vec<u64> {
        let n = self.cells() * self.k;
        let layers = self.layers;
        let slabs = sdpd::exec::Slabs::of(self);
        let lowest: Vec<bool> = (0..layers)
            .map(|x| (0..slabs.count()).any(|k| slabs.layers_of(k).start == x))
            .collect();
        // Each slot's shares, tagged (layer of the first cell, order of the visit).
        let mut shares: Vec<Vec<(usize, usize, u64, bool)>> = vec![Vec::new(); n];
        let mut seq = 0;
        for c in 0..self.cells() {
            for (a, b) in self.pairs(c) {
                let v = (a as u64) << 32 | b as u64;
                shares[a].push((c / self.per, seq, v, true));
                shares[b].push((c / self.per, seq, v, false));
                seq += 1;
            }
        }
        let mut expected = vec![0u64; n];
        for (s, list) in shares.iter_mut().enumerate() {
            let x = s / (self.per * self.k);
            let below = (x + layers - 1) % layers;
            let first = if lowest[x] { below } else { x };
            list.sort_by_key(|&(l, q, _, _)| (l != first, q));
            for &(_, _, v, is_first) in list.iter() {
                Recorded::mix(&mut expected[s], if is_first { v } else { !v });
            }
        }
        expected
    }

    /// The pairs of first cell `c`, in visiting order.
    fn pairs(&self, c: usize) -> Vec<(usize, usize)> {
        let cells = self.layers * self.per;
        let mut out = Vec::new();
        for a in c * self.k..(c + 1) * self.k {
            if a + 1 < (c + 1) * self.k {
                out.push((a, a + 1));
            }
            out.push((a, (a + self.per * self.k) % (cells * self.k)));
        }
        out
    }

    /// A share, mixed into an accumulator so that another order gives another value.
    fn mix(acc: &mut u64, v: u64) {
        *acc = (acc.rotate_left(7) ^ v).wrapping_mul(0x9E37_79B9_7F4A_7C15);
    }
}

impl PairPass for Recorded {
    type Value = u64;
    type Acc = u64;
    fn cells(&self) -> usize {
        self.layers * self.per
    }
    fn layers(&self) -> usize {
        self.layers
    }
    fn first_slot(&self, c: usize) -> usize {
        c * self.k
    }
    fn visit<I: Iterator<Item = usize>, F: FnMut(usize, usize, u64)>(&self, cells: I, mut emit: F) {
        for c in cells {
            let layer = c / self.per;
            if self.slow.contains(&layer) {
                std::thread::sleep(std::time::Duration::from_millis(1));
            }
            let me = std::thread::current().id();
            self.seen.lock().expect("not poisoned").push((layer, me));
            for (a, b) in self.pairs(c) {
                emit(a, b, (a as u64) << 32 | b as u64);
            }
        }
    }
    fn add_first(acc: &mut u64, v: u64) {
        Recorded::mix(acc, v);
    }
    fn add_second(acc: &mut u64, v: u64) {
        Recorded::mix(acc, !v);
    }
}

#[test]
fn each_slot_receives_its_shares_in_the_order_the_slabs_fix() {
    // The serial runner and 2 to 6 threads keep the order of the rule.
    for layers in [1, 2, 3, 4, 5, 7, 12] {
        let pass = Recorded::new(layers, 3, 200);
        let n = pass.cells() * pass.k;
        let slabs = sdpd::exec::Slabs::of(&pass);
        assert_eq!(slabs.count(), if layers >= 4 { layers / 2 } else { 1 });
        let expected = pass.expected();
        let mut got = vec![0u64; n];
        sdpd::exec::Serial.run(&pass, &mut got);
        assert!(got == expected, "{layers} layers: the serial order");
        for t in 2..=6 {
            let mut got = vec![0u64; n];
            Threads::new(t).run(&pass, &mut got);
            assert!(got == expected, "{layers} layers, {t} threads");
        }
    }
}

/// Run the slab tasks of `pass` in `order`, on this thread, each with its slots
/// (its runs of layers) in the parts a task may be given: one window per run (one
/// part, the other empty, where the run is all); and cut in two, the upper part
/// first (so that both parts are looked in). Both give the same bits, returned.
fn run_tasks(pass: &Recorded, order: &[Task]) -> Vec<u64> {
    let slabs = sdpd::exec::Slabs::of(pass);
    let runs = |task: Task| match task {
        Task::Top(k) => slabs.top_layers(k),
        Task::Rest(k) => slabs.rest_layers(k),
    };
    let mut got = Vec::new();
    for halves in [false, true] {
        let mut acc = vec![0u64; pass.cells() * pass.k];
        for &task in order {
            let [r1, r2] = runs(task).map(|r| slabs.slots_of(pass, r));
            let (p1, p2) = match (halves, r2.is_empty()) {
                (false, _) => (r1, r2),
                (true, true) => {
                    let mid = (r1.start + r1.end) / 2;
                    (mid..r1.end, r1.start..mid)
                }
                (true, false) => (r2, r1),
            };
            let (mut one, mut two) = parts(&mut acc, p1, p2);
            match task {
                Task::Top(k) => run_top(pass, &slabs, k, &mut one, &mut two),
                Task::Rest(k) => run_rest(pass, &slabs, k, &mut one, &mut two),
            }
        }
        got.push(acc);
    }
    assert!(got[0] == got[1], "the same bits from one part and from two");
    got.swap_remove(0)
}

/// The parts of `acc` that hold the slots `a` and `b` (disjoint ranges).
fn parts(acc: &mut [u64], a: Range<usize>, b: Range<usize>) -> (Part<'_, u64>, Part<'_, u64>) {
    if b.is_empty() {
        (Part::new(a.start, &mut acc[a]), Part::new(0, &mut []))
    } else if a.is_empty() {
        (Part::new(0, &mut []), Part::new(b.start, &mut acc[b]))
    } else if a.start < b.start {
        let (lo, hi) = acc.split_at_mut(b.start);
        let a_len = a.len();
        (
            Part::new(a.start, &mut lo[a.start..a.start + a_len]),
            Part::new(b.start, &mut hi[..b.len()]),
        )
    } else {
        let (two, one) = parts(acc, b, a);
        (one, two)
    }
}

#[test]
fn the_slab_tasks_give_the_serial_bits_in_any_order_that_keeps_their_rule() {
    // The rule: the top of slab k before the rest of slabs k and k + 1 (cyclically).
    // Checked against orders that keep it (a lane, tops first either way round, and
    // random ones; a grid of one to three layers is one slab, its own next), and
    // against one that breaks it (so the check can fail).
    for layers in [1, 2, 3, 4, 5, 7, 12, 17] {
        let pass = Recorded::new(layers, 2, 50);
        let count = sdpd::exec::Slabs::of(&pass).count();
        let expected = pass.expected();
        let lane: Vec<Task> = sdpd_cli::parallel::lane(0..count).collect();
        assert!(
            run_tasks(&pass, &lane) == expected,
            "{layers} layers: one lane"
        );
        let up: Vec<Task> = (0..count)
            .map(Task::Top)
            .chain((0..count).map(Task::Rest))
            .collect();
        assert!(
            run_tasks(&pass, &up) == expected,
            "{layers} layers: tops first"
        );
        let down: Vec<Task> = (0..count)
            .rev()
            .map(Task::Top)
            .chain((0..count).rev().map(Task::Rest))
            .collect();
        assert!(
            run_tasks(&pass, &down) == expected,
            "{layers} layers: tops first, downwards"
        );
        // Random orders: each time, any task whose tops have run.
        let mut seed = 0x2545_F491_4F6C_DD1Du64 ^ layers as u64;
        for round in 0..20 {
            let (mut order, mut topped) = (Vec::new(), vec![false; count]);
            let mut left: Vec<Task> = up.clone();
            while !left.is_empty() {
                let ready: Vec<usize> = (0..left.len())
                    .filter(|&i| match left[i] {
                        Task::Top(_) => true,
                        Task::Rest(k) => topped[k] && topped[(k + count - 1) % count],
                    })
                    .collect();
                seed ^= seed << 13;
                seed ^= seed >> 7;
                seed ^= seed << 17;
                let task = left.remove(ready[(seed % ready.len() as u64) as usize]);
                if let Task::Top(k) = task {
                    topped[k] = true;
                }
                order.push(task);
            }
            assert!(
                run_tasks(&pass, &order) == expected,
                "{layers} layers, order {round}: {order:?}"
            );
        }
        if count < 2 {
            continue;
        }
        // The rest of slab 1 before the top of slab 0 breaks the rule.
        let mut broken = up.clone();
        broken.retain(|&t| t != Task::Rest(1));
        broken.insert(0, Task::Rest(1));
        assert!(
            run_tasks(&pass, &broken) != expected,
            "{layers} layers: a broken order"
        );
    }
}

#[test]
fn a_thread_that_comes_free_takes_the_tasks_left_in_another_lane() {
    // Two lanes of three slabs; the lowest five layers are slow, all in the first
    // lane. The second thread ends its lane long before the first, then takes tasks
    // from the end of the first lane: the first lane's layers are visited by both
    // threads, and the bits are those of the rule.
    let mut pass = Recorded::new(12, 3, 100);
    pass.slow = 0..5;
    let count = sdpd::exec::Slabs::of(&pass).count();
    let n = pass.cells() * pass.k;
    assert_eq!(sdpd_cli::parallel::cuts(&pass, n, 2), vec![0, 3, 6]);
    let mut got = vec![0u64; n];
    Threads::new(2).run(&pass, &mut got);
    assert!(got == pass.expected(), "the order of the rule");
    let seen = pass.seen.lock().expect("not poisoned");
    let first_lane: std::collections::HashSet<_> = seen
        .iter()
        .filter(|(x, _)| *x < 6)
        .map(|(_, id)| *id)
        .collect();
    assert_eq!(
        first_lane.len(),
        2,
        "the first lane's layers were visited by one thread"
    );
    assert_eq!(count, 6);
}

#[test]
fn the_threaded_runs_above_run_their_passes_on_several_threads() {
    // The presets of the bit-identity tests above have slabs and particles enough
    // for two threads and more (else those tests would compare the serial step with
    // itself).
    struct Spread(Vec<usize>);
    impl Runner for Spread {
        fn run<P: PairPass>(&mut self, pass: &P, acc: &mut [P::Acc]) {
            let t = sdpd_cli::parallel::pass_threads(pass, acc.len(), 5);
            assert!(t <= sdpd::exec::Slabs::of(pass).count());
            self.0.push(t);
            sdpd::exec::Serial.run(pass, acc);
        }
    }
    let mut multi = 0;
    for p in PRESETS
        .iter()
        .filter(|p| p.sizes().expect("sizes").particles <= 3000)
    {
        let mut g = Spread(Vec::new());
        run_by(p.name, 1, &mut g);
        multi += usize::from(g.0.iter().all(|&k| k >= 2));
    }
    assert!(multi >= 3, "{multi} presets run on two threads or more");
    let mut g = Spread(Vec::new());
    run_by("rpf-solvent", 1, &mut g);
    assert!(g.0.iter().all(|&k| k >= 4), "{:?}", g.0);
}
