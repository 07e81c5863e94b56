//! The walled and sheared presets: each runs, and a short run from rest moves its
//! velocity profile toward the analytic one (walls: [`sdpd::analytic::walls_vx`];
//! Lees-Edwards: `v_x = gamma_dot (y - Ly/2)`), by the distance at the start, not
//! by a hard-coded speed.

use sdpd::observe::{self, Slab};
use sdpd::preset::{Scene, find};
use sdpd::{HeapStore, Real, Sim};

/// Steps of each short run.
const STEPS: u32 = 600;

fn scene(name: &str) -> &'static Scene {
    find(name).unwrap_or_else(|| panic!("preset {name}"))
}

/// The root-mean-square distance of the fluid's mean `v_x` per lattice row from
/// `want(y)`, over the rows with `keep(y)`.
fn distance(sim: &Sim<'_>, want: &dyn Fn(Real) -> Real, keep: &dyn Fn(Real) -> bool) -> f64 {
    let rows = (sim.params().config().box_len[1] / sim.params().config().dx).round() as usize;
    let mut slabs = vec![Slab::default(); rows];
    observe::profile(sim, &mut slabs);
    let (mut sum, mut n) = (0.0f64, 0usize);
    for s in slabs.iter().filter(|s| keep(s.y) && s.count > 0) {
        let d = (s.vx - want(s.y)) as f64;
        sum += d * d;
        n += 1;
    }
    (sum / n.max(1) as f64).sqrt()
}

/// Run `name` for [`STEPS`] and return the distance to its analytic profile at the
/// start and at the end.
fn approach(name: &str) -> (f64, f64) {
    let s = scene(name);
    let mut store = HeapStore::new(s.sizes().unwrap());
    let mut sim = s.build(store.view()).unwrap();
    let params = *sim.params();
    let c = *params.config();
    let want: Box<dyn Fn(Real) -> Real> = match (c.walls, c.shear) {
        (Some(_), _) => Box::new(move |y| sdpd::analytic::walls_vx(&params, y)),
        (None, Some(le)) => Box::new(move |y| le.gamma_dot * (y - 0.5 * c.box_len[1])),
        _ => panic!("{name} has neither walls nor shear"),
    };
    let keep = move |y: Real| c.walls.is_none_or(|w| y >= w.lo && y < w.hi);
    let before = distance(&sim, &want, &keep);
    for _ in 0..STEPS {
        sim.step().unwrap();
    }
    (before, distance(&sim, &want, &keep))
}

#[test]
fn channel_walls_moves_toward_its_poiseuille_profile() {
    let (before, after) = approach("channel-walls");
    assert!(before > 0.0 && after < 0.8 * before, "{before} -> {after}");
}

#[test]
fn couette_walls_moves_toward_its_couette_profile() {
    let (before, after) = approach("couette-walls");
    assert!(before > 0.0 && after < 0.8 * before, "{before} -> {after}");
}

#[test]
fn shear_solvent_moves_toward_the_linear_profile() {
    let (before, after) = approach("shear-solvent");
    assert!(before > 0.0 && after < 0.8 * before, "{before} -> {after}");
}

/// The sheared solution runs: finite, and its chains intact (the build's and the
/// steps' own checks).
#[test]
fn shear_solution_runs() {
    let s = scene("shear-solution");
    assert!(s.config.shear.is_some() && s.lattice.chains > 0);
    let mut store = HeapStore::new(s.sizes().unwrap());
    let mut sim = s.build(store.view()).unwrap();
    for _ in 0..20 {
        sim.step().unwrap();
    }
    assert!(
        sim.velocities()
            .iter()
            .all(|v| v.iter().all(|x| x.is_finite()))
    );
}
