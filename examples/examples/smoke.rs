use sdpd::{observe, preset};
use sdpd_cli::HeapStore;
use std::time::Instant;
fn main() {
    let name = std::env::args().nth(1).unwrap_or("default".into());
    let steps: u64 = std::env::args()
        .nth(2)
        .map(|s| s.parse().unwrap())
        .unwrap_or(1000);
    let sc = preset::find(&name).unwrap();
    let mut store = HeapStore::new(sc.sizes().unwrap());
    let mut sim = sc.build(store.slices()).unwrap();
    let t = Instant::now();
    for k in 0..steps {
        sim.step().unwrap();
        if k % (steps / 10).max(1) == 0 {
            let kin = observe::kinetic(&sim);
            let d = observe::density(&sim);
            println!(
                "{k} T={:?} P={:?} d={:?} stretch={}",
                kin.temperature,
                kin.momentum,
                d,
                observe::max_stretch(&sim)
            );
        }
    }
    let el = t.elapsed().as_secs_f64();
    println!(
        "{} particles {} steps {:.2}s {:.0} p-steps/s hash {:#018x}",
        sim.len(),
        steps,
        el,
        sim.len() as f64 * steps as f64 / el,
        sim.state_hash()
    );
}
