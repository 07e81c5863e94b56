//! The exports run natively: the browser presets give the same state hash as the
//! core run directly, bad values are refused with a message and leave the
//! simulation alone, and controls survive a reset but not a new preset.

use sdpd::{HeapStore, Sizes};
use sdpd_wasm::demo::{self, Buf, Fail, P_BEADS, P_ETA, P_KT, P_SEED};
use sdpd_wasm::*;

/// The core alone, in heap storage: the hash of `name` after `steps` steps, with
/// the page's own lattice where it has one (chain-3d: 10^3).
fn direct_hash(name: &str, steps: u64) -> u64 {
    let mut scene = *sdpd::preset::find(name).unwrap();
    if let Some((_, n, _)) = demo::DEMO_BOX.iter().find(|d| d.0 == name) {
        scene.lattice.n = *n;
        scene.config.box_len = [n[0] as sdpd::Real, n[1] as sdpd::Real, n[2] as sdpd::Real];
    }
    let mut store = HeapStore::new(scene.sizes().unwrap());
    let mut sim = scene.build(store.view()).unwrap();
    sim.run(steps).unwrap();
    sim.state_hash()
}

#[test]
fn exports_match_the_core_and_refuse_bad_values() {
    // One test: the exports share one static simulation.
    for (i, name) in demo::BROWSER_PRESETS.iter().enumerate() {
        assert_eq!(sdpd_init(i as u32, -1.0), 0, "{}", message_str());
        assert_eq!(sdpd_step(5), 0, "{}", message_str());
        assert_eq!(sdpd_hash(), direct_hash(name, 5), "{name}");
        sdpd_hash_hex();
        assert_eq!(text_str(), format!("0x{:016x}", direct_hash(name, 5)));
    }

    assert_eq!(sdpd_preset_args(1), 23);
    assert_eq!(text_str(), " --set box.n=[10,10,10]");

    assert_eq!(sdpd_init(0, -1.0), 0);
    sdpd_step(2);
    let h = sdpd_hash();
    assert_eq!(sdpd_set(P_KT, -1.0), 2);
    assert!(
        message_str().starts_with("kt = -1 is out of range"),
        "{}",
        message_str()
    );
    assert_eq!(sdpd_set(P_KT, f64::NAN), 2);
    assert_eq!(sdpd_set(99, 0.0), 1);
    assert_eq!(sdpd_set(P_SEED, -3.0), 1);
    assert_eq!(sdpd_set(P_BEADS, 0.0), 1);
    assert_eq!(sdpd_profile(0), 1);
    assert_eq!(sdpd_profile(129), 1);
    assert_eq!(sdpd_hash(), h, "refused changes must not touch the state");

    assert_eq!(sdpd_set(P_ETA, 7.5), 0);
    assert_eq!(message_str(), "");
    assert_eq!(sdpd_get(P_ETA), 7.5);
    assert_eq!(sdpd_reset(), 0);
    assert_eq!(sdpd_get(P_ETA), 7.5, "reset keeps the controls");
    assert_eq!(sdpd_init(0, -1.0), 0);
    assert_eq!(sdpd_get(P_ETA), 5.0, "a new preset clears them");
}

#[test]
fn capacity_and_text_buffers() {
    let scene = demo::browser_scene(1, -1.0).unwrap();
    let cap = Sizes {
        particles: 100,
        cells: 1000,
        bonds: 1000,
        chains: 10,
    };
    let e = demo::check_scene(&scene, cap).unwrap_err();
    assert_eq!(
        e,
        Fail::Capacity {
            what: "particles",
            needed: 1000,
            capacity: 100
        }
    );
    assert_eq!(
        e.to_string(),
        "the scene needs 1000 particles but the page holds 100: allowed particles <= 100"
    );
    let page = Sizes {
        particles: MAX_PARTICLES,
        cells: MAX_CELLS,
        bonds: MAX_BONDS,
        chains: MAX_CHAINS,
    };
    for i in 0..3 {
        demo::check_scene(&demo::browser_scene(i, -1.0).unwrap(), page).unwrap();
    }
    let mut b = Buf::<4>::new();
    assert_eq!(b.set(format_args!("h\u{e9}llo")), 4);
    assert_eq!(b.as_str(), "h\u{e9}l");
    let mut b = Buf::<2>::new();
    b.set(format_args!("\u{e9}\u{e9}"));
    assert_eq!(b.as_str(), "\u{e9}");
}

#[test]
fn the_page_scene_of_chain_3d_is_the_core_preset_in_a_smaller_box() {
    let core = *sdpd::preset::find("chain-3d").unwrap();
    let page = demo::browser_scene(1, -1.0).unwrap();
    assert_eq!(page.lattice.n, [10, 10, 10]);
    assert_eq!(page.config.box_len, [10.0, 10.0, 10.0]);
    // Everything else as the core's.
    let mut same = page;
    same.lattice.n = core.lattice.n;
    same.config.box_len = core.config.box_len;
    same.about = core.about;
    assert_eq!(same, core);
    let mut args = Buf::<64>::new();
    demo::cli_args("chain-3d", &mut args).unwrap();
    assert_eq!(args.as_str(), " --set box.n=[10,10,10]");
    args.clear();
    demo::cli_args("rpf-2d", &mut args).unwrap();
    assert_eq!(args.as_str(), "");
}
