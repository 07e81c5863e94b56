//! Gaussian (random-walk) chains placed by hand: the core's Rouse modes and `Rg^2`
//! (the observables the trace writes) averaged with the analysis estimators agree
//! with the exact discrete-chain formulas
//! `<X_p^2> = b^2 / (8 N sin^2(p pi / 2N))` and `<Rg^2> = b^2 (N^2 - 1) / (6 N)`.

use sdpd::HeapStore;
use sdpd::sim::{Builder, Particle};
use sdpd::storage::Chain;
use sdpd::{Params, Real, Sizes, Vec3};
use sdpd_cli::analyze::estimate::block_average;

struct Rng(u64);
impl Rng {
    fn u01(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^= z >> 31;
        ((z >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }
    fn normal(&mut self) -> f64 {
        let (a, b) = (self.u01(), self.u01());
        (-2.0 * a.ln()).sqrt() * (2.0 * std::f64::consts::PI * b).cos()
    }
}

#[test]
fn random_walk_chains_have_the_exact_rouse_amplitudes_and_rg() {
    let (n, chains, modes) = (12usize, 1500usize, 4usize);
    let b2 = 1.0f64; // mean squared bond length: N(0, 1/3) per axis
    let mut cfg = sdpd::preset::find("single-chain").unwrap().config;
    cfg.box_len = [120.0; 3];
    cfg.fene.r0 = 50.0;
    cfg.kt = 0.0;
    let params = Params::new(&cfg).expect("params");
    let sizes = Sizes {
        particles: n * chains,
        cells: params.cells(),
        bonds: (n - 1) * chains,
        chains,
    };
    let mut store = HeapStore::new(sizes);
    let mut b = Builder::new(params, store.view()).expect("builder");
    let mut rng = Rng(7);
    let mut id = 0u32;
    for c in 0..chains {
        // Start points spread over the box; the core wraps and unwraps them.
        let mut r = Vec3::new(
            (c % 10) as Real * 12.0,
            (c / 10 % 10) as Real * 12.0,
            (c / 100) as Real * 8.0,
        );
        for k in 0..n {
            if k > 0 {
                let s = (b2 / 3.0).sqrt();
                let mut d = || (s * rng.normal()) as Real;
                r += Vec3::new(d(), d(), d());
            }
            b.add_particle(Particle {
                id: id + k as u32,
                kind: 1,
                pos: r,
                vel: Vec3::zeros(),
            })
            .unwrap();
        }
        b.add_chain(Chain {
            first: id,
            len: n as u32,
        })
        .unwrap();
        id += n as u32;
    }
    let sim = b.build().expect("build");
    let mut x = vec![Vec3::zeros(); modes];
    let mut x2 = vec![Vec::with_capacity(chains); modes];
    let mut rg2 = Vec::with_capacity(chains);
    for c in 0..chains {
        sdpd::observe::rouse_modes(&sim, c, &mut x);
        for p in 0..modes {
            x2[p].push(x[p].norm_squared() as f64);
        }
        rg2.push(sdpd::observe::chain_shape(&sim, c).rg2 as f64);
    }
    let nf = n as f64;
    for p in 1..=modes {
        let s = (p as f64 * std::f64::consts::PI / (2.0 * nf)).sin();
        let exact = b2 / (8.0 * nf * s * s);
        let e = block_average(&x2[p - 1], 50);
        assert!(
            (e.value - exact).abs() < 4.0 * e.err,
            "p = {p}: {e:?} vs {exact}"
        );
        assert!(e.err < 0.1 * exact);
    }
    let exact = b2 * (nf * nf - 1.0) / (6.0 * nf);
    let e = block_average(&rg2, 50);
    assert!((e.value - exact).abs() < 4.0 * e.err, "{e:?} vs {exact}");
    assert!(e.err < 0.05 * exact);
}
