//! The simulated time across changes of the time step: `Sim::time` goes on from
//! the time reached when `set_params` changes `dt`, and stays `step * dt` otherwise.

use sdpd::{Config, Params, Real};
use sdpd_tests::{lattice_sim, solvent};

fn with_dt(mut cfg: Config, dt: Real) -> Params {
    cfg.dt = dt;
    Params::new(&cfg).expect("parameters")
}

#[test]
fn time_goes_on_from_the_time_reached_when_dt_changes() {
    let mut cfg = Config::reduced(9);
    cfg.dt = 0.01;
    let mut sim = lattice_sim(cfg, &solvent([9, 9, 9], 0.05));
    sim.run(7).unwrap();
    assert_eq!(sim.time(), 7.0 * 0.01);
    let before = sim.time();
    sim.set_params(with_dt(cfg, 0.004)).unwrap();
    assert_eq!(sim.time(), before, "a new dt does not move the clock");
    sim.run(5).unwrap();
    assert_eq!(sim.time(), before + 5.0 * 0.004);
    // Not step * dt_new, which the clock was before it kept the last change.
    assert!(sim.time() > sim.step_count() as Real * 0.004);
    let again = sim.time();
    sim.set_params(with_dt(cfg, 0.008)).unwrap();
    sim.run(3).unwrap();
    assert_eq!(sim.time(), again + 3.0 * 0.008);
}

#[test]
fn time_is_step_times_dt_while_dt_stays() {
    let mut cfg = Config::reduced(9);
    cfg.dt = 0.01;
    let mut sim = lattice_sim(cfg, &solvent([9, 9, 9], 0.05));
    sim.run(3).unwrap();
    cfg.kt = 0.5;
    sim.set_params(Params::new(&cfg).unwrap()).unwrap();
    sim.run(4).unwrap();
    assert_eq!(sim.time(), 7.0 * 0.01);
}
