//! The sdpd core in the browser: raw `extern "C"` exports over one fixed-capacity
//! simulation held in a `static`, for `wasm32-unknown-unknown` built with plain
//! cargo (no bindings generator).
//!
//! Conventions of the exports:
//! - Calls that can fail return an `i32` code: 0 for success, otherwise
//!   [`demo::Fail::code`]; the one-line message is then at
//!   `sdpd_message_ptr()`/`sdpd_message_len()` (UTF-8). A failed call leaves the
//!   previous simulation running (a failed step keeps the last good state).
//! - Arrays are read in place through typed-array views of the wasm memory: the
//!   `*_ptr` exports give byte addresses, the lengths come from `sdpd_len`,
//!   `sdpd_bond_count` and so on. The arrays stay in place from step to step; a
//!   view must be made again after memory growth.
//! - Text results (names, the hex hash) go to `sdpd_text_ptr()`/`sdpd_text_len()`.
//!
//! Everything lives in one `static`, an `App` behind a mutex, reached only through
//! one accessor, `app`: the storage with the simulation built in it, the scene, and the buffers
//! the exports hand out. The page is single-threaded, so the lock is never
//! contended; the addresses handed out stay valid because the static never moves.

pub mod demo;

use demo::{Buf, Change, Fail};
use sdpd::observe::{self, FlowSlab, Slab};
use sdpd::preset::Scene;
use sdpd::{Real, Sizes, Store};
use std::sync::Mutex;

/// Particle capacity: the core's `chain-3d` preset (14^3 = 2744; the page's own
/// scenes need at most 1152) and headroom.
pub const MAX_PARTICLES: usize = 3072;
/// Cell capacity (the presets need at most 136).
pub const MAX_CELLS: usize = 512;
/// Bond capacity: enough for any chain length that fits the lattice.
pub const MAX_BONDS: usize = MAX_PARTICLES;
/// Chain capacity: a melt of chains of 3 beads, or more of shorter ones.
pub const MAX_CHAINS: usize = 1024;
/// Most profile slabs.
pub const MAX_SLABS: usize = 128;
/// Numbers per profile slab: `y`, mean `v_x`, Newtonian `v_x(y)`, particle count,
/// number density of kind 0 (solvent) and kind 1 (beads).
pub const PROFILE_COLUMNS: usize = 6;

/// Layout of the observables array filled by [`sdpd_observe`].
pub mod stat {
    /// Step counter.
    pub const STEP: usize = 0;
    /// Simulation time (`Sim::time`: `step * dt` until the dt control changes `dt`,
    /// then counted on from the time reached).
    pub const TIME: usize = 1;
    /// Particles.
    pub const PARTICLES: usize = 2;
    /// Kinetic temperature along x, y, z (three entries).
    pub const TEMPERATURE: usize = 3;
    /// Mean kinetic temperature over the dimensions.
    pub const TEMPERATURE_MEAN: usize = 6;
    /// Root mean square radius of gyration over the chains (0 without chains).
    pub const RG_RMS: usize = 7;
    /// Time step.
    pub const DT: usize = 8;
    /// The binding stability limit of the time step now.
    pub const DT_LIMIT: usize = 9;
    /// Which limit binds: 0 sound, 1 viscous, 2 body force, 3 FENE.
    pub const DT_LIMIT_KIND: usize = 10;
    /// Largest bond stretch `r / R0`.
    pub const MAX_STRETCH: usize = 11;
    /// Mean number density.
    pub const DENSITY_MEAN: usize = 12;
    /// Chains.
    pub const CHAINS: usize = 13;
    /// Bonds.
    pub const BONDS: usize = 14;
    /// Dimension.
    pub const DIM: usize = 15;
    /// Box lengths (three entries).
    pub const BOX: usize = 16;
    /// Kinetic energy.
    pub const KINETIC_ENERGY: usize = 19;
    /// Peculiar kinetic temperature along x, y, z (three entries): the mean flow
    /// of each slab along y removed (`observe::peculiar_temperature`, slabs of
    /// about 2 dx).
    pub const PECULIAR_TEMPERATURE: usize = 20;
    /// Root mean square end-to-end distance over the chains (0 without chains).
    pub const RE_RMS: usize = 23;
    /// 1 when the scene drives a mean flow (a body force, a moving wall or
    /// shear: `Config::drives_flow`), 0 otherwise.
    pub const FLOW: usize = 24;
    /// Kind of the wall particles, -1 without walls.
    pub const WALL_KIND: usize = 25;
    /// Number of entries.
    pub const LEN: usize = 26;
}

/// Everything the page keeps between calls.
struct App {
    /// Storage, holding the running simulation ([`Store::sim`]).
    store: Store<MAX_PARTICLES, MAX_CELLS, MAX_BONDS, MAX_CHAINS>,
    /// The scene of the running simulation, with the controls changed so far
    /// (none before the first: the first preset). A vector of at most one rather
    /// than an `Option`, so that the initial `App` is zero bytes and uninitialised
    /// ones only, which the module does not have to carry.
    scene: heapless::Vec<Scene, 1>,
    /// Index of the running browser preset.
    preset: u32,
    /// The last error message.
    message: Buf<512>,
    /// Text results.
    text: Buf<512>,
    /// The bonds as pairs of particle indices.
    bonds: [u32; 2 * MAX_BONDS],
    /// The observables of [`sdpd_observe`].
    stats: [f64; stat::LEN],
    /// Radius of gyration of each chain.
    rg: [f64; MAX_CHAINS],
    /// Slabs of the profile.
    slabs: [Slab; MAX_SLABS],
    /// The profile of [`sdpd_profile`].
    profile: [f64; PROFILE_COLUMNS * MAX_SLABS],
    /// Mean flow per slab of the peculiar temperature.
    flow: [FlowSlab; MAX_SLABS],
    /// One chain's bead positions, x y z each, of [`sdpd_chain_unwrapped`].
    chain: [f64; 3 * MAX_PARTICLES],
}

impl App {
    const fn new() -> Self {
        App {
            store: Store::new(),
            scene: heapless::Vec::new(),
            preset: 0,
            message: Buf::new(),
            text: Buf::new(),
            bonds: [0; 2 * MAX_BONDS],
            stats: [0.0; stat::LEN],
            rg: [0.0; MAX_CHAINS],
            slabs: [Slab {
                y: 0.0,
                vx: 0.0,
                vy: 0.0,
                vz: 0.0,
                count: 0,
                density: [0.0; sdpd::MAX_KINDS],
            }; MAX_SLABS],
            profile: [0.0; PROFILE_COLUMNS * MAX_SLABS],
            flow: [FlowSlab {
                mean_v: sdpd::Vec3::new(0.0, 0.0, 0.0),
                mass: 0.0,
            }; MAX_SLABS],
            chain: [0.0; 3 * MAX_PARTICLES],
        }
    }

    /// The scene of the running simulation, with the controls changed so far.
    fn scene(&self) -> Scene {
        self.scene
            .first()
            .copied()
            .unwrap_or(sdpd::preset::PRESETS[0])
    }

    /// Keep `scene` as the scene of the running simulation.
    fn set_scene(&mut self, scene: Scene) {
        self.scene.clear();
        // Cleared, so there is room for one.
        let _ = self.scene.push(scene);
    }

    /// Report the outcome of a call: 0, or the error code with its message stored.
    fn report(&mut self, r: Result<(), Fail>) -> i32 {
        match r {
            Ok(()) => {
                self.message.clear();
                0
            }
            Err(e) => {
                self.message.set(format_args!("{e}"));
                e.code()
            }
        }
    }

    /// Build `next` in the storage (which forgets the running simulation).
    fn build(&mut self, next: &Scene) -> Result<(), Fail> {
        demo::check_scene(next, capacity())?;
        let sim = next.build(self.store.view())?;
        for (k, b) in sim.bonds().iter().enumerate() {
            self.bonds[2 * k] = b.a;
            self.bonds[2 * k + 1] = b.b;
        }
        self.set_scene(*next);
        Ok(())
    }

    /// Build `next`; when that fails after the old simulation was dropped, rebuild
    /// the old scene (from step 0) so the page always has a simulation.
    fn build_or_restore(&mut self, next: &Scene) -> Result<(), Fail> {
        let old = self.scene();
        let had = self.store.sim().is_some();
        match self.build(next) {
            Ok(()) => Ok(()),
            Err(e) => {
                if had && self.store.sim().is_none() {
                    let _ = self.build(&old);
                }
                Err(e)
            }
        }
    }
}

/// The page's one simulation, its scene and its buffers.
static APP: Mutex<App> = Mutex::new(App::new());

/// Run `f` on the page's [`App`] (the only way to reach it).
fn app<R>(f: impl FnOnce(&mut App) -> R) -> R {
    let mut guard = APP.lock().unwrap_or_else(|e| e.into_inner());
    f(&mut guard)
}

/// The last error message (empty after a successful call), for native callers.
pub fn message_str() -> String {
    app(|a| a.message.as_str().into())
}

/// The text buffer's content, for native callers.
pub fn text_str() -> String {
    app(|a| a.text.as_str().into())
}

/// Write `args` to the text buffer; its length.
fn set_text(args: core::fmt::Arguments<'_>) -> u32 {
    app(|a| a.text.set(args) as u32)
}

fn capacity() -> Sizes {
    Sizes {
        particles: MAX_PARTICLES,
        cells: MAX_CELLS,
        bonds: MAX_BONDS,
        chains: MAX_CHAINS,
    }
}

/// Number of browser presets.
#[unsafe(no_mangle)]
pub extern "C" fn sdpd_preset_count() -> u32 {
    demo::BROWSER_PRESETS.len() as u32
}

/// Write the name of browser preset `i` to the text buffer; its length (0 if none).
#[unsafe(no_mangle)]
pub extern "C" fn sdpd_preset_name(i: u32) -> u32 {
    let name = demo::BROWSER_PRESETS.get(i as usize).copied().unwrap_or("");
    set_text(format_args!("{name}"))
}

/// Write the one-line description of browser preset `i` to the text buffer.
#[unsafe(no_mangle)]
pub extern "C" fn sdpd_preset_about(i: u32) -> u32 {
    let about = demo::browser_scene(i, -1.0).map_or("", |s| s.about);
    set_text(format_args!("{about}"))
}

/// Write the CLI arguments that give browser preset `i` from the core preset of
/// that name to the text buffer (` --set box.n=[10,10,10]`, or nothing); its length.
#[unsafe(no_mangle)]
pub extern "C" fn sdpd_preset_args(i: u32) -> u32 {
    let name = demo::BROWSER_PRESETS.get(i as usize).copied().unwrap_or("");
    app(|a| {
        a.text.clear();
        let _ = demo::cli_args(name, &mut a.text);
        a.text.bytes().len() as u32
    })
}

/// Index of the running browser preset.
#[unsafe(no_mangle)]
pub extern "C" fn sdpd_preset_index() -> u32 {
    app(|a| a.preset)
}

/// Build browser preset `preset` exactly as the core defines it, with `seed`
/// (negative: the preset's own seed). Clears every earlier control change.
#[unsafe(no_mangle)]
pub extern "C" fn sdpd_init(preset: u32, seed: f64) -> i32 {
    app(|a| {
        let r = demo::browser_scene(preset, seed).and_then(|s| {
            a.build_or_restore(&s)?;
            a.preset = preset;
            Ok(())
        });
        a.report(r)
    })
}

/// Rebuild the current scene (the preset with the controls changed so far) at step 0.
#[unsafe(no_mangle)]
pub extern "C" fn sdpd_reset() -> i32 {
    app(|a| {
        let s = a.scene();
        let r = a.build_or_restore(&s);
        a.report(r)
    })
}

/// Advance `n` steps; stops at the first failed step (the last good state is kept).
#[unsafe(no_mangle)]
pub extern "C" fn sdpd_step(n: u32) -> i32 {
    app(|a| {
        let r = match a.store.sim() {
            Some(mut sim) => sim.run(n as u64).map_err(Fail::from),
            None => Err(Fail::NoSim),
        };
        a.report(r)
    })
}

/// Set control `param` (see the `P_*` constants of [`demo`]) to `value`: running
/// parameters go through `Sim::set_params`, chain length and seed rebuild the scene.
#[unsafe(no_mangle)]
pub extern "C" fn sdpd_set(param: u32, value: f64) -> i32 {
    app(|a| {
        let sc = a.scene();
        let change = demo::change(&sc, a.store.sim().as_ref(), param, value);
        let r = change.and_then(|c| match c {
            Change::Params(cfg) => {
                let p = sdpd::Params::new(&cfg)?;
                if let Some(mut sim) = a.store.sim() {
                    sim.set_params(p)?;
                }
                a.set_scene(Scene { config: cfg, ..sc });
                Ok(())
            }
            Change::Rebuild(next) => a.build_or_restore(&next),
        });
        a.report(r)
    })
}

/// The current value of control `param` (NaN for an unknown control).
#[unsafe(no_mangle)]
pub extern "C" fn sdpd_get(param: u32) -> f64 {
    app(|a| {
        let sc = a.scene();
        demo::get(&sc, a.store.sim().as_ref(), param)
    })
}

/// Write the name of choice `i` of a choice control to the text buffer; its length
/// (0 when there is no such choice).
#[unsafe(no_mangle)]
pub extern "C" fn sdpd_choice_name(param: u32, i: u32) -> u32 {
    let name = demo::choice_name(param, i).unwrap_or("");
    set_text(format_args!("{name}"))
}

/// The page's capacity: 0 particles, 1 cells, 2 bonds, 3 chains.
#[unsafe(no_mangle)]
pub extern "C" fn sdpd_capacity(what: u32) -> u32 {
    let c = capacity();
    [c.particles, c.cells, c.bonds, c.chains]
        .get(what as usize)
        .copied()
        .unwrap_or(0) as u32
}

/// Address of the last error message.
#[unsafe(no_mangle)]
pub extern "C" fn sdpd_message_ptr() -> *const u8 {
    app(|a| a.message.bytes().as_ptr())
}

/// Length of the last error message in bytes (0 after a successful call).
#[unsafe(no_mangle)]
pub extern "C" fn sdpd_message_len() -> u32 {
    app(|a| a.message.bytes().len() as u32)
}

/// Address of the text buffer.
#[unsafe(no_mangle)]
pub extern "C" fn sdpd_text_ptr() -> *const u8 {
    app(|a| a.text.bytes().as_ptr())
}

/// Length of the text buffer's content.
#[unsafe(no_mangle)]
pub extern "C" fn sdpd_text_len() -> u32 {
    app(|a| a.text.bytes().len() as u32)
}

/// Bytes per real number in the arrays: 8 (f64) or 4 (f32 builds).
#[unsafe(no_mangle)]
pub extern "C" fn sdpd_real_bytes() -> u32 {
    core::mem::size_of::<Real>() as u32
}

/// The step counter (0 without a simulation; cheaper than [`sdpd_observe`]).
#[unsafe(no_mangle)]
pub extern "C" fn sdpd_step_count() -> f64 {
    app(|a| a.store.sim().map_or(0.0, |s| s.step_count() as f64))
}

/// Number of particles (0 without a simulation).
#[unsafe(no_mangle)]
pub extern "C" fn sdpd_len() -> u32 {
    app(|a| a.store.sim().map_or(0, |s| s.len() as u32))
}

/// Dimension of the running scene.
#[unsafe(no_mangle)]
pub extern "C" fn sdpd_dim() -> u32 {
    app(|a| a.scene().config.dim as u32)
}

/// Address of the positions: `3 * sdpd_len()` reals, x y z per particle in
/// increasing id order.
#[unsafe(no_mangle)]
pub extern "C" fn sdpd_positions_ptr() -> *const Real {
    app(|a| {
        a.store
            .sim()
            .map_or(core::ptr::null(), |s| s.positions().as_ptr() as *const Real)
    })
}

/// Address of the velocities: `3 * sdpd_len()` reals.
#[unsafe(no_mangle)]
pub extern "C" fn sdpd_velocities_ptr() -> *const Real {
    app(|a| {
        a.store.sim().map_or(core::ptr::null(), |s| {
            s.velocities().as_ptr() as *const Real
        })
    })
}

/// Address of the kinds: `sdpd_len()` bytes (0 solvent, 1 bead).
#[unsafe(no_mangle)]
pub extern "C" fn sdpd_kinds_ptr() -> *const u8 {
    app(|a| {
        a.store
            .sim()
            .map_or(core::ptr::null(), |s| s.kinds().as_ptr())
    })
}

/// Number of bonds.
#[unsafe(no_mangle)]
pub extern "C" fn sdpd_bond_count() -> u32 {
    app(|a| a.store.sim().map_or(0, |s| s.bonds().len() as u32))
}

/// Address of the bonds: `2 * sdpd_bond_count()` u32 particle indices, in pairs.
#[unsafe(no_mangle)]
pub extern "C" fn sdpd_bonds_ptr() -> *const u32 {
    app(|a| a.bonds.as_ptr())
}

/// Number of chains.
#[unsafe(no_mangle)]
pub extern "C" fn sdpd_chain_count() -> u32 {
    app(|a| a.store.sim().map_or(0, |s| s.chains().len() as u32))
}

/// Compute the observables (layout: [`stat`]) and the radius of gyration of every
/// chain (at `sdpd_rg_ptr()`); the address of the observables, null without a
/// simulation.
#[unsafe(no_mangle)]
pub extern "C" fn sdpd_observe() -> *const f64 {
    app(|a| {
        let Some(sim) = a.store.sim() else {
            return core::ptr::null();
        };
        let (st, rg) = (&mut a.stats, &mut a.rg);
        let cfg = sim.params().config();
        let kin = observe::kinetic(&sim);
        let (name, limit) = demo::binding(&sim);
        st[stat::STEP] = sim.step_count() as f64;
        st[stat::TIME] = sim.time() as f64;
        st[stat::PARTICLES] = sim.len() as f64;
        for ax in 0..3 {
            st[stat::TEMPERATURE + ax] = kin.temperature[ax] as f64;
            st[stat::BOX + ax] = cfg.box_len[ax] as f64;
        }
        st[stat::TEMPERATURE_MEAN] = kin.mean_temperature(cfg.dim) as f64;
        let slabs = ((cfg.box_len[1] / 2.0 + 0.5) as usize).clamp(1, MAX_SLABS);
        let peculiar = observe::peculiar_temperature(&sim, 1, &mut a.flow[..slabs]);
        for (ax, t) in peculiar.iter().enumerate() {
            st[stat::PECULIAR_TEMPERATURE + ax] = *t as f64;
        }
        let (mut rg2, mut re2) = (0.0, 0.0);
        for c in 0..sim.chains().len() {
            let s = observe::chain_shape(&sim, c);
            rg[c] = sdpd::math::sqrt(s.rg2) as f64;
            rg2 += s.rg2 as f64;
            re2 += s.re2 as f64;
        }
        let nc = sim.chains().len();
        let rms = |sum: f64| {
            if nc > 0 {
                sdpd::math::sqrt((sum / nc as f64) as Real) as f64
            } else {
                0.0
            }
        };
        st[stat::RG_RMS] = rms(rg2);
        st[stat::RE_RMS] = rms(re2);
        st[stat::FLOW] = f64::from(u8::from(cfg.drives_flow()));
        st[stat::WALL_KIND] = cfg.walls.map_or(-1.0, |w| f64::from(w.kind));
        st[stat::DT] = cfg.dt as f64;
        st[stat::DT_LIMIT] = limit as f64;
        st[stat::DT_LIMIT_KIND] = sdpd::Limits::NAMES
            .iter()
            .position(|&n| n == name)
            .unwrap_or(0) as f64;
        st[stat::MAX_STRETCH] = observe::max_stretch(&sim) as f64;
        st[stat::DENSITY_MEAN] = observe::density(&sim).mean as f64;
        st[stat::CHAINS] = nc as f64;
        st[stat::BONDS] = sim.bonds().len() as f64;
        st[stat::DIM] = cfg.dim as f64;
        st[stat::KINETIC_ENERGY] = kin.energy as f64;
        st.as_ptr()
    })
}

/// Fill the chain buffer (at `sdpd_chain_buf_ptr()`) with the beads of chain `c`
/// in order, x y z each as f64, unwrapped across the periodic box around the
/// chain's centre of mass (`observe::for_each_unwrapped_centred`); the number of
/// beads (0 for no such chain).
#[unsafe(no_mangle)]
pub extern "C" fn sdpd_chain_unwrapped(c: u32) -> u32 {
    app(|a| {
        let Some(sim) = a.store.sim() else { return 0 };
        let c = c as usize;
        if c >= sim.chains().len() {
            return 0;
        }
        let out = &mut a.chain;
        observe::for_each_unwrapped_centred(&sim, c, |k, r| {
            for ax in 0..3 {
                out[3 * k + ax] = r[ax] as f64;
            }
        });
        sim.chains()[c].len
    })
}

/// Index of the first bead of chain `c` (its beads are consecutive); 0 for no such chain.
#[unsafe(no_mangle)]
pub extern "C" fn sdpd_chain_first(c: u32) -> u32 {
    app(|a| {
        a.store
            .sim()
            .and_then(|s| s.chains().get(c as usize).map(|ch| ch.first))
            .unwrap_or(0)
    })
}

/// Address of the chain buffer filled by [`sdpd_chain_unwrapped`].
#[unsafe(no_mangle)]
pub extern "C" fn sdpd_chain_buf_ptr() -> *const f64 {
    app(|a| a.chain.as_ptr())
}

/// Address of the radii of gyration, `sdpd_chain_count()` f64, after [`sdpd_observe`].
#[unsafe(no_mangle)]
pub extern "C" fn sdpd_rg_ptr() -> *const f64 {
    app(|a| a.rg.as_ptr())
}

/// Fill the profile along y over `slabs` equal slabs (1 to [`MAX_SLABS`]):
/// [`PROFILE_COLUMNS`] f64 per slab at `sdpd_profile_ptr()`. Returns 0 or an error code.
#[unsafe(no_mangle)]
pub extern "C" fn sdpd_profile(slabs: u32) -> i32 {
    app(|a| {
        let r = (|| {
            let sim = a.store.sim().ok_or(Fail::NoSim)?;
            let n = slabs as usize;
            if n == 0 || n > MAX_SLABS {
                return Err(Fail::Range {
                    field: "slabs",
                    value: slabs as f64,
                    allowed: "1 to 128",
                });
            }
            let sl = &mut a.slabs[..n];
            let out = &mut a.profile;
            observe::profile(&sim, sl);
            for (k, s) in sl.iter().enumerate() {
                let row = &mut out[PROFILE_COLUMNS * k..PROFILE_COLUMNS * (k + 1)];
                row[0] = s.y as f64;
                row[1] = s.vx as f64;
                row[2] = sdpd::analytic::steady_vx(sim.params(), s.y) as f64;
                row[3] = s.count as f64;
                row[4] = s.density[0] as f64;
                row[5] = s.density[1] as f64;
            }
            Ok(())
        })();
        a.report(r)
    })
}

/// Address of the profile filled by [`sdpd_profile`].
#[unsafe(no_mangle)]
pub extern "C" fn sdpd_profile_ptr() -> *const f64 {
    app(|a| a.profile.as_ptr())
}

/// The state hash of the running simulation (0 without one).
#[unsafe(no_mangle)]
pub extern "C" fn sdpd_hash() -> u64 {
    app(|a| a.store.sim().map_or(0, |s| s.state_hash()))
}

/// Write the state hash as `0x` and 16 hex digits to the text buffer; its length.
#[unsafe(no_mangle)]
pub extern "C" fn sdpd_hash_hex() -> u32 {
    let h = sdpd_hash();
    set_text(format_args!("0x{h:016x}"))
}

/// Write the name of the binding time-step limit to the text buffer; its length.
#[unsafe(no_mangle)]
pub extern "C" fn sdpd_binding_name() -> u32 {
    app(|a| {
        let name = a.store.sim().map_or("", |s| demo::binding(&s).0);
        a.text.set(format_args!("{name}")) as u32
    })
}
