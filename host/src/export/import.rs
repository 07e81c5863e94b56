//! `sdpd import lammps DIR`: the trace of a LAMMPS run of an exported scene.
//!
//! The folder is the one `sdpd export lammps` wrote (`scene.toml`, `data.lmp`)
//! after LAMMPS ran `in.lmp` in it (`dump.lammpstrj`, `log.lammps`). The dump is
//! read frame by frame; each frame becomes a core [`Sim`] state (the dumped
//! positions and velocities of the exported particles, bonds and chains) and goes
//! through the same trace writer as `sdpd run`, so `/particles`, `/chains`,
//! `/observables` and `/profiles` have the native schemas and are computed by the
//! same `sdpd::observe` functions. The summation densities (and with them the
//! density statistics) are sdpd's of the dumped positions, not LAMMPS's
//! continuity densities.

use super::dump::{self, Data, Dump, Frame, Log};
use super::lammps::{DUMP, SCENE};
use crate::error::{Failure, Result};
use crate::scenefile::Spec;
use crate::setup;
use crate::trace::{End, Meta, Trace};
use clap::Args;
use sdpd::fene::Bond;
use sdpd::{Builder, Chain, HeapStore, Params, Particle, Sim};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Options of `sdpd import`.
#[derive(Args, Debug)]
pub struct ImportArgs {
    /// Source engine: `lammps`.
    pub engine: String,
    /// Folder of `sdpd export lammps` after LAMMPS ran `in.lmp` in it.
    pub dir: PathBuf,
    /// Trace to write [default: DIR/lammps.mcap].
    #[arg(short, long, value_name = "TRACE.mcap")]
    pub out: Option<PathBuf>,
}

/// The exported particles, bonds and chains, by sdpd id.
struct Topology {
    params: Params,
    kinds: Vec<u8>,
    ids: Vec<u32>,
    chains: Vec<Chain>,
    /// Bonds beyond those of the chains, by id.
    bonds: Vec<Bond>,
}

/// Run `sdpd import`.
pub fn cmd_import(a: &ImportArgs) -> Result<()> {
    if a.engine != "lammps" {
        return Err(Failure::input(format!(
            "import engine `{}`: allowed lammps",
            a.engine
        )));
    }
    let dir = &a.dir;
    let scene = dir.join(SCENE);
    if !scene.is_file() {
        return Err(Failure::input(format!(
            "{}: no such file: expected the folder of `sdpd export lammps` (it writes {SCENE})",
            scene.display()
        )));
    }
    let (spec, src, sizes) = crate::app::load(&scene.display().to_string(), &[])?;
    if let Some(le) = spec.config.shear {
        return Err(src.bad(
            "shear.gamma_dot",
            format!(
                "shear.gamma_dot = {:?}: cannot import a sheared LAMMPS run: its dump has the tilted box of fix deform (bounds and tilt that change every step), which the import does not read: allowed a scene without [shear] (read profiles.txt and stress.txt of the run instead)",
                le.gamma_dot as f64
            ),
        ));
    }
    let mut store = HeapStore::new(sizes);
    let top = {
        let sim = setup::build(&spec, &src, &mut store)?;
        topology(&sim)
    };
    let data_path = dir.join("data.lmp");
    let data = dump::read_data(&data_path)?;
    check_data(&data_path, &data, &top, &spec)?;
    let log = dump::read_log(&dir.join("log.lammps"))?;
    let out = a.out.clone().unwrap_or_else(|| dir.join("lammps.mcap"));
    let (path, frames) = write_trace(&spec, &top, &data, &log, dir, &out, &mut store)?;
    println!(
        "imported {} frames of the LAMMPS run of {} ({} on {} ranks, {} steps) into {}",
        frames,
        spec.name,
        log.version,
        log.ranks,
        log.steps,
        path.display()
    );
    Ok(())
}

/// The particles, chains and other bonds of the exported state.
fn topology(sim: &Sim<'_>) -> Topology {
    let ids = sim.ids();
    let chains: Vec<Chain> = sim
        .chains()
        .iter()
        .map(|c| Chain {
            first: ids[c.first as usize],
            len: c.len,
        })
        .collect();
    let in_chains: usize = chains
        .iter()
        .map(|c| c.len.saturating_sub(1) as usize)
        .sum();
    Topology {
        params: *sim.params(),
        kinds: sim.kinds().to_vec(),
        ids: ids.to_vec(),
        chains,
        bonds: sim.bonds()[in_chains.min(sim.bonds().len())..]
            .iter()
            .map(|b| Bond {
                a: ids[b.a as usize],
                b: ids[b.b as usize],
            })
            .collect(),
    }
}

/// `data.lmp` must hold the scene's atoms (ids, types), box and bond count.
fn check_data(path: &Path, d: &Data, t: &Topology, spec: &Spec) -> Result<()> {
    let bad = |what: String| {
        Failure::input(format!(
            "{}: {what} (scene.toml of the same folder): a data file of another scene?",
            path.display()
        ))
    };
    if d.atoms.len() != t.ids.len() {
        return Err(bad(format!(
            "{} atoms: expected {}",
            d.atoms.len(),
            t.ids.len()
        )));
    }
    for (k, (&(id, ty), (&sid, &kind))) in
        d.atoms.iter().zip(t.ids.iter().zip(&t.kinds)).enumerate()
    {
        if id != sid as u64 + 1 || ty != kind as u32 + 1 {
            return Err(bad(format!(
                "atom {k}: id {id} type {ty}: expected id {} type {}",
                sid as u64 + 1,
                kind as u32 + 1
            )));
        }
    }
    let nb: usize = t.bonds.len()
        + t.chains
            .iter()
            .map(|c| c.len.saturating_sub(1) as usize)
            .sum::<usize>();
    if d.bonds.len() != nb {
        return Err(bad(format!("{} bonds: expected {nb}", d.bonds.len())));
    }
    let l = spec.config.box_len;
    if d.box_len != l {
        return Err(bad(format!("box {:?}: expected {:?}", d.box_len, l)));
    }
    Ok(())
}

/// The trace metadata: the scene's, as a native run of it would write.
fn meta(spec: &Spec, last_step: u64) -> Meta {
    Meta {
        scene_toml: crate::render::to_toml(spec),
        name: spec.name.clone(),
        scene_hash: crate::render::legacy_physics_hash(spec),
        seed: spec.config.seed,
        units: spec.units.name(),
        first_step: 0,
        dt: spec.config.dt,
        last_step,
        resumed_from: None,
    }
}

/// The `sdpd.import` record: where the trace came from.
fn origin(spec: &Spec, log: &Log, dir: &Path) -> BTreeMap<String, String> {
    let mut m = BTreeMap::new();
    m.insert("engine".into(), "lammps".into());
    m.insert("lammps_version".into(), log.version.clone());
    m.insert("ranks".into(), log.ranks.to_string());
    m.insert("steps".into(), log.steps.to_string());
    m.insert("folder".into(), dir.display().to_string());
    m.insert("exported_scene".into(), spec.name.clone());
    m.insert(
        "exported_scene_hash".into(),
        format!("0x{:016x}", crate::render::legacy_physics_hash(spec)),
    );
    m.insert(
        "density".into(),
        "sdpd's summation density of the dumped positions (LAMMPS integrated drho/dt)".into(),
    );
    m
}

/// The state of one frame, built in `store`.
fn state<'a>(t: &Topology, f: &Frame, store: &'a mut HeapStore, dump: &Path) -> Result<Sim<'a>> {
    let bad = |e: String| {
        Failure::input(format!(
            "{} step {}: cannot build the state: {e}",
            dump.display(),
            f.step
        ))
    };
    let mut b = Builder::new(t.params, store.view()).map_err(|e| bad(e.to_string()))?;
    for k in 0..t.ids.len() {
        b.add_particle(Particle {
            id: t.ids[k],
            kind: t.kinds[k],
            pos: f.pos[k],
            vel: f.vel[k],
        })
        .map_err(|e| bad(e.to_string()))?;
    }
    for c in &t.chains {
        b.add_chain(*c).map_err(|e| bad(e.to_string()))?;
    }
    for bond in &t.bonds {
        b.add_bond(*bond).map_err(|e| bad(e.to_string()))?;
    }
    let zeros = vec![sdpd::Vec3::zeros(); t.ids.len()];
    b.build_resumed(f.step, &zeros)
        .map_err(|e| bad(e.to_string()))
}

fn due(every: u64, step: u64) -> bool {
    every > 0 && step.is_multiple_of(every)
}

/// Write the trace; returns its path and the number of dump frames read. The
/// `.part` file is removed on an error.
fn write_trace(
    spec: &Spec,
    t: &Topology,
    data: &Data,
    log: &Log,
    dir: &Path,
    out: &Path,
    store: &mut HeapStore,
) -> Result<(PathBuf, u64)> {
    let o = spec.output;
    let ks = o.wave_numbers(&spec.config);
    let mut trace = Trace::create(out, &meta(spec, log.steps), &o, &ks)?;
    let r = fill(&mut trace, spec, t, data, log, dir, store);
    match r {
        Ok((frames, end)) => Ok((trace.finish(&end)?, frames)),
        Err(e) => {
            let part = trace.part().to_path_buf();
            trace.abandon();
            let _ = std::fs::remove_file(part);
            Err(e)
        }
    }
}

/// Stream the dump into `trace`: `/particles` and `/chains` at the scene's
/// `frames_every`, `/observables` and `/profiles` at its `observe_every`, and
/// both at the last frame, as `sdpd run` writes them.
fn fill(
    trace: &mut Trace,
    spec: &Spec,
    t: &Topology,
    data: &Data,
    log: &Log,
    dir: &Path,
    store: &mut HeapStore,
) -> Result<(u64, End)> {
    trace.metadata("sdpd.import", origin(spec, log, dir))?;
    let o = spec.output;
    let path = dir.join(DUMP);
    let mut dump = Dump::open(&path, data)?;
    let (mut f, mut last) = (Frame::default(), Frame::default());
    let mut frames = 0u64;
    while dump.next_frame(&mut f)? {
        frames += 1;
        let sim = state(t, &f, store, &path)?;
        if due(o.frames_every, f.step) {
            trace.frame(&sim)?;
        }
        if due(o.observe_every, f.step) {
            trace.observe(&sim)?;
        }
        std::mem::swap(&mut f, &mut last);
    }
    if frames == 0 {
        return Err(dump::at(
            &path,
            0,
            "no frame: expected the dump of a LAMMPS run of in.lmp",
        ));
    }
    let sim = state(t, &last, store, &path)?;
    if o.frames_every > 0 {
        trace.frame(&sim)?;
    }
    if o.observe_every > 0 {
        trace.observe(&sim)?;
    }
    Ok((
        frames,
        End {
            status: "completed",
            last_step: last.step,
            state_hash: sim.state_hash(),
            error: None,
        },
    ))
}
