//! The MCAP trace of a run: `/particles` (foxglove.PointCloud), `/chains`
//! (foxglove.SceneUpdate line strips), `/observables` and `/profiles` (JSON with a
//! JSON Schema), a `sdpd` metadata record with the resolved scene, and a
//! `sdpd.end` record with how the run ended. Chunked, zstd-compressed.
//!
//! The file is written as `<path>.part` and renamed to `<path>` when finished (also
//! after Ctrl-C or a failed step), so a file at `<path>` is always complete. The
//! run holds the stem while it writes ([`crate::lock`]), so the name is its own.
//! When the file cannot be written to the end (a full disk), [`seal`] finishes it
//! after its last intact record ([`crate::salvage`]).

use crate::error::{Failure, InputContext, Result, WriteContext};
use crate::scenefile::Output;
use base64::Engine as _;
use mcap::records::{MessageHeader, Metadata};
use mcap::{Compression, WriteOptions, Writer};
use sdpd::observe::{self, Slab, StressSlab};
use sdpd::{Real, Sim, Vec3};
use serde::Serialize;
use serde_json::{Value, json};
use std::collections::BTreeMap;
use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};

/// Topics, in channel order.
pub const TOPICS: [&str; 4] = ["/particles", "/chains", "/observables", "/profiles"];
/// Schema names, in topic order.
pub const SCHEMAS: [&str; 4] = [
    "foxglove.PointCloud",
    "foxglove.SceneUpdate",
    "sdpd.Observables",
    "sdpd.Profiles",
];
/// Bytes per point in `/particles`: x, y, z, vx as float32, kind as uint32.
pub const POINT_STRIDE: usize = 20;
/// Uncompressed bytes of a chunk (a quarter of the mcap default): a killed run
/// loses at most the chunk it was writing. On the default scene the trace is 0.5%
/// larger than with 1 MiB chunks and the run time is the same within its noise.
pub const CHUNK_BYTES: u64 = 256 * 1024;
/// Frame id of every message.
pub const FRAME_ID: &str = "sdpd";

/// Log-time ticks per unit of simulation time: 1e9 (ns per second in SI), times ten
/// until one step is at least one tick.
pub fn ticks_per_time_unit(dt: Real) -> f64 {
    let mut s = 1e9f64;
    while (dt as f64) * s < 1.0 && s < 1e300 {
        s *= 10.0;
    }
    s
}

/// Log-time ticks per unit of simulation time for a trace that ends at step
/// `last_step`: [`ticks_per_time_unit`], divided by ten while the log time of the
/// last step, `last_step * dt * S`, would not fit in the u64 log time (and one step
/// stays at least one tick). So no log time saturates; a run whose last step
/// cannot be given one tick per step within u64 (beyond 1.8e18 to 1.8e19 steps) is
/// refused with the reason.
pub fn log_time_scale(dt: Real, last_step: u64) -> Result<f64, String> {
    let dt = dt as f64;
    let mut s = ticks_per_time_unit(dt as Real);
    let limit = u64::MAX as f64;
    let end = |s: f64| last_step as f64 * dt * s;
    while end(s) >= limit && dt * s >= 10.0 {
        s /= 10.0;
    }
    if end(s) >= limit {
        let most = (limit / (dt * s)).floor();
        return Err(format!(
            "steps = {last_step} with time.dt = {}: the trace's log time (u64 ticks, at least one per step, {s:e} per time unit) cannot reach step {last_step}: allowed steps <= {most:e}",
            crate::number::real(dt as Real)
        ));
    }
    Ok(s)
}

/// Everything the metadata record holds.
#[derive(Clone, Debug)]
pub struct Meta {
    /// Resolved scene file.
    pub scene_toml: String,
    /// Scene name.
    pub name: String,
    /// The legacy physics hash of the scene ([`crate::render::legacy_physics_hash`]):
    /// the key that joins the segments of a run, the same in traces of every version.
    pub scene_hash: u64,
    /// Seed.
    pub seed: u64,
    /// `si` or `reduced`.
    pub units: &'static str,
    /// Step the trace starts at (non-zero for a resumed run).
    pub first_step: u64,
    /// Time step.
    pub dt: Real,
    /// Step the run ends at (sets the log-time scale, [`log_time_scale`]).
    pub last_step: u64,
    /// Checkpoint this run was resumed from, if any.
    pub resumed_from: Option<String>,
}

/// How a run ended, for the `sdpd.end` record.
#[derive(Clone, Debug)]
pub struct End {
    /// `completed`, `interrupted` or `failed`.
    pub status: &'static str,
    /// Last step in the trace (the last good state).
    pub last_step: u64,
    /// State hash at that step.
    pub state_hash: u64,
    /// The core's error for a failed run.
    pub error: Option<String>,
}

/// An open trace.
pub struct Trace {
    w: Writer<BufWriter<File>>,
    part: PathBuf,
    path: PathBuf,
    channels: [u16; 4],
    seq: u32,
    ticks: f64,
    slabs: Vec<Slab>,
    output: Output,
    /// Wave numbers of `S(k)` (empty: none).
    ks: Vec<Real>,
    stress: Vec<StressSlab>,
    modes: Vec<Vec3>,
    scratch: Vec<Vec3>,
    /// Messages written per topic.
    pub counts: [u64; 4],
    last_frame: Option<u64>,
    last_obs: Option<u64>,
    last_temperature: Real,
}

fn time_json(ticks: u64) -> Value {
    json!({"sec": ticks / 1_000_000_000, "nsec": ticks % 1_000_000_000})
}

fn num(v: Real) -> f64 {
    v as f64
}

/// The `.part` file a trace is written to.
pub fn part_path(path: &Path) -> PathBuf {
    let mut p = path.as_os_str().to_owned();
    p.push(".part");
    PathBuf::from(p)
}

/// Create the folder of `path` and check that a file can be written there, without
/// leaving anything behind and without touching any other file: the probe is a
/// new file of a name of this process's own (`<path>.probe.<pid>`), created only
/// if it does not exist.
pub fn probe_writable(path: &Path, what: &str) -> Result<()> {
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).input(format!(
            "{what} {}: cannot create the folder {}",
            path.display(),
            dir.display()
        ))?;
    }
    if path.is_dir() {
        return Err(crate::error::Failure::input(format!(
            "{what} {}: is a folder: allowed a file path",
            path.display()
        )));
    }
    let mut probe = path.as_os_str().to_owned();
    probe.push(format!(".probe.{}", std::process::id()));
    let probe = PathBuf::from(probe);
    match std::fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(&probe)
    {
        Ok(f) => {
            drop(f);
            let _ = std::fs::remove_file(&probe);
            Ok(())
        }
        // Left by an earlier probe of a process with this PID: still writable.
        Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => Ok(()),
        Err(e) => Err(Failure::input(format!(
            "{what} {}: cannot write: {e}",
            path.display()
        ))),
    }
}

impl Trace {
    /// Create `<path>.part` (and its folder) and write the header, schemas, channels
    /// and the metadata record. `output` says what `/observables` and `/profiles`
    /// hold beyond the always-present fields; `ks` are the wave numbers of `S(k)`
    /// ([`Output::wave_numbers`]).
    pub fn create(path: &Path, meta: &Meta, output: &Output, ks: &[f64]) -> Result<Trace> {
        let part = part_path(path);
        let t = Self::create_part(path, &part, meta, output, ks);
        if t.is_err() {
            // Nothing of the run is in it yet.
            let _ = std::fs::remove_file(&part);
        }
        t
    }

    fn create_part(
        path: &Path,
        part: &Path,
        meta: &Meta,
        output: &Output,
        ks: &[f64],
    ) -> Result<Trace> {
        let slabs = output.profile_slabs;
        probe_writable(path, "trace")?;
        let ticks = log_time_scale(meta.dt, meta.last_step).map_err(Failure::input)?;
        let file = File::create(part).input(format!("trace {}: cannot write", path.display()))?;
        let opts = WriteOptions::new()
            .compression(Some(Compression::Zstd))
            .compression_threads(0)
            .chunk_size(Some(CHUNK_BYTES))
            .profile("")
            .library(format!("sdpd {}", crate::VERSION));
        let ctx = format!("trace {}: cannot write", part.display());
        let mut w = opts.create(BufWriter::new(file)).written(&ctx)?;
        let schemas = [
            point_cloud_schema(),
            scene_update_schema(),
            observables_schema(),
            profiles_schema(),
        ];
        let mut channels = [0u16; 4];
        let mut meta_ch = BTreeMap::new();
        meta_ch.insert("frame_id".to_string(), FRAME_ID.to_string());
        for i in 0..4 {
            let data = serde_json::to_vec(&schemas[i]).expect("schema serialises");
            let sid = w
                .add_schema(SCHEMAS[i], "jsonschema", &data)
                .written(&ctx)?;
            channels[i] = w
                .add_channel(sid, TOPICS[i], "json", &meta_ch)
                .written(&ctx)?;
        }
        let mut m = BTreeMap::new();
        m.insert("scene".into(), meta.scene_toml.clone());
        m.insert("scene_name".into(), meta.name.clone());
        m.insert("scene_hash".into(), format!("0x{:016x}", meta.scene_hash));
        m.insert("sdpd_version".into(), crate::VERSION.into());
        m.insert("commit".into(), crate::COMMIT.into());
        m.insert("seed".into(), meta.seed.to_string());
        m.insert("units".into(), meta.units.into());
        m.insert(
            "time_unit".into(),
            if meta.units == "si" { "s" } else { "reduced" }.into(),
        );
        m.insert("log_time_per_time_unit".into(), format!("{ticks:e}"));
        m.insert("first_step".into(), meta.first_step.to_string());
        m.insert("dt".into(), crate::number::real(meta.dt));
        m.insert("precision".into(), format!("f{}", 8 * size_of::<Real>()));
        if let Some(r) = &meta.resumed_from {
            m.insert("resumed_from".into(), r.clone());
        }
        w.write_metadata(&Metadata {
            name: "sdpd".into(),
            metadata: m,
        })
        .written(&ctx)?;
        Ok(Trace {
            w,
            part: part.to_path_buf(),
            path: path.to_path_buf(),
            channels,
            seq: 0,
            ticks,
            slabs: vec![Slab::default(); slabs as usize],
            output: *output,
            ks: ks.iter().map(|&k| k as Real).collect(),
            stress: if output.stress {
                vec![StressSlab::default(); slabs as usize]
            } else {
                Vec::new()
            },
            modes: vec![Vec3::zeros(); output.rouse_modes as usize],
            scratch: Vec::new(),
            counts: [0; 4],
            last_frame: None,
            last_obs: None,
            last_temperature: 0.0,
        })
    }

    /// The final path (the file is at `<path>.part` until [`Trace::finish`]).
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The `.part` file being written.
    pub fn part(&self) -> &Path {
        &self.part
    }

    /// Stop writing (after a write error): close the file as it is, for [`seal`].
    pub fn abandon(self) {
        drop(self);
    }

    fn log_time(&self, sim: &Sim<'_>) -> u64 {
        let t = (sim.time() as f64 * self.ticks).round();
        if t.is_finite() && t >= 0.0 {
            t as u64
        } else {
            0
        }
    }

    fn put(&mut self, topic: usize, log_time: u64, data: &[u8]) -> Result<()> {
        self.seq = self.seq.wrapping_add(1);
        let header = MessageHeader {
            channel_id: self.channels[topic],
            sequence: self.seq,
            log_time,
            publish_time: log_time,
        };
        self.w
            .write_to_known_channel(&header, data)
            .written(format_args!("trace {}: cannot write", self.part.display()))?;
        self.counts[topic] += 1;
        Ok(())
    }

    /// Write `/particles` and `/chains` for the current state (once per step).
    pub fn frame(&mut self, sim: &Sim<'_>) -> Result<()> {
        let step = sim.step_count();
        if self.last_frame == Some(step) {
            return Ok(());
        }
        self.last_frame = Some(step);
        let lt = self.log_time(sim);
        let mut data = Vec::with_capacity(sim.len() * POINT_STRIDE);
        for ((p, v), &k) in sim
            .positions()
            .iter()
            .zip(sim.velocities())
            .zip(sim.kinds())
        {
            for x in [p.x, p.y, p.z, v.x] {
                data.extend_from_slice(&(x as f32).to_le_bytes());
            }
            data.extend_from_slice(&(k as u32).to_le_bytes());
        }
        let field = |name: &str, offset: usize, ty: u32| json!({"name": name, "offset": offset, "type": ty});
        let cloud = json!({
            "timestamp": time_json(lt),
            "frame_id": FRAME_ID,
            "pose": identity_pose(),
            "point_stride": POINT_STRIDE,
            "fields": [field("x", 0, 7), field("y", 4, 7), field("z", 8, 7), field("vx", 12, 7), field("kind", 16, 5)],
            "data": base64::engine::general_purpose::STANDARD.encode(&data),
        });
        let bytes = serde_json::to_vec(&cloud).expect("json");
        self.put(0, lt, &bytes)?;

        let dx = sim.params().config().dx as f64;
        let mut lines = Vec::with_capacity(sim.chains().len());
        for c in 0..sim.chains().len() {
            let mut points = Vec::with_capacity(sim.chains()[c].len as usize);
            observe::for_each_unwrapped(sim, c, |_, r| {
                points.push(json!({"x": num(r.x), "y": num(r.y), "z": num(r.z)}));
            });
            let (r, g, b) = palette(c);
            lines.push(json!({
                "type": 0,
                "pose": identity_pose(),
                "thickness": 0.3 * dx,
                "scale_invariant": false,
                "points": points,
                "color": {"r": r, "g": g, "b": b, "a": 1.0},
                "colors": [],
                "indices": [],
            }));
        }
        let update = json!({
            "deletions": [],
            "entities": [{
                "timestamp": time_json(lt),
                "frame_id": FRAME_ID,
                "id": "chains",
                "lifetime": {"sec": 0, "nsec": 0},
                "frame_locked": false,
                "metadata": [],
                "arrows": [], "cubes": [], "spheres": [], "cylinders": [],
                "lines": lines,
                "triangles": [], "texts": [], "models": [],
            }],
        });
        let bytes = serde_json::to_vec(&update).expect("json");
        self.put(1, lt, &bytes)
    }

    /// Write `/observables` and `/profiles` for the current state (once per step);
    /// returns the mean kinetic temperature.
    pub fn observe(&mut self, sim: &Sim<'_>) -> Result<Real> {
        let step = sim.step_count();
        if self.last_obs == Some(step) {
            return Ok(self.last_temperature);
        }
        let mut o = Observables::of(sim);
        self.extras(sim, &mut o);
        let t = o.mean_temperature as Real;
        self.last_obs = Some(step);
        let lt = self.log_time(sim);
        let bytes = serde_json::to_vec(&o).expect("json");
        self.put(2, lt, &bytes)?;
        observe::profile(sim, &mut self.slabs);
        let kinds = sim.params().config().kinds as usize;
        let stress = if self.output.stress {
            observe::stress_profile(sim, &mut self.stress);
            Some(StressColumns {
                tau_xy: self.stress.iter().map(|s| num(s.tau_xy())).collect(),
                n1: self.stress.iter().map(|s| num(s.n1())).collect(),
                n2: self.stress.iter().map(|s| num(s.n2())).collect(),
                sigma_diag: self
                    .stress
                    .iter()
                    .map(|s| {
                        let m = s.stress();
                        [num(m[(0, 0)]), num(m[(1, 1)]), num(m[(2, 2)])]
                    })
                    .collect(),
            })
        } else {
            None
        };
        let p = Profiles {
            step,
            time: num(sim.time()),
            y: self.slabs.iter().map(|s| num(s.y)).collect(),
            vx: self.slabs.iter().map(|s| num(s.vx)).collect(),
            count: self.slabs.iter().map(|s| s.count).collect(),
            density: (0..kinds)
                .map(|k| self.slabs.iter().map(|s| num(s.density[k])).collect())
                .collect(),
            stress,
        };
        let bytes = serde_json::to_vec(&p).expect("json");
        self.put(3, lt, &bytes)?;
        self.last_temperature = t;
        Ok(t)
    }

    /// The optional per-chain observables the scene asked for.
    fn extras(&mut self, sim: &Sim<'_>, o: &mut Observables) {
        let chains = sim.chains().len();
        if self.output.chains {
            o.com = Some(
                (0..chains)
                    .map(|c| {
                        let r = observe::chain_shape(sim, c).com;
                        [num(r.x), num(r.y), num(r.z)]
                    })
                    .collect(),
            );
        }
        if !self.modes.is_empty() {
            let mut all = Vec::with_capacity(chains);
            for c in 0..chains {
                observe::rouse_modes(sim, c, &mut self.modes);
                all.push(
                    self.modes
                        .iter()
                        .map(|x| [num(x.x), num(x.y), num(x.z)])
                        .collect(),
                );
            }
            o.rouse = Some(all);
        }
        if !self.ks.is_empty() {
            let mut all = Vec::with_capacity(chains);
            let mut out = vec![0.0 as Real; self.ks.len()];
            for c in 0..chains {
                let n = sim.chains()[c].len as usize;
                if self.scratch.len() < n {
                    self.scratch.resize(n, Vec3::zeros());
                }
                observe::structure_factor(sim, c, &self.ks, &mut self.scratch, &mut out);
                all.push(out.iter().map(|&x| num(x)).collect());
            }
            o.k = Some(self.ks.iter().map(|&k| num(k)).collect());
            o.sk = Some(all);
        }
    }

    /// Finish the current chunk and flush it to the file.
    pub fn flush(&mut self) -> Result<()> {
        self.w
            .flush()
            .written(format_args!("trace {}: cannot write", self.part.display()))
    }

    /// Write the `sdpd.end` record and the summary, and rename the file into place.
    pub fn finish(mut self, end: &End) -> Result<PathBuf> {
        let ctx = format!("trace {}: cannot write", self.part.display());
        let m = end.record();
        self.w
            .write_metadata(&Metadata {
                name: "sdpd.end".into(),
                metadata: m,
            })
            .written(&ctx)?;
        self.w.finish().written(&ctx)?;
        let file = self
            .w
            .into_inner()
            .into_inner()
            .map_err(|e| e.into_error())
            .written(&ctx)?;
        file.sync_all().written(&ctx)?;
        drop(file);
        std::fs::rename(&self.part, &self.path).written(&ctx)?;
        Ok(self.path)
    }
}

impl End {
    /// The keys of the `sdpd.end` record.
    pub fn record(&self) -> BTreeMap<String, String> {
        let mut m = BTreeMap::new();
        m.insert("status".into(), self.status.into());
        m.insert("last_step".into(), self.last_step.to_string());
        m.insert("state_hash".into(), format!("0x{:016x}", self.state_hash));
        if let Some(e) = &self.error {
            m.insert("error".into(), e.clone());
        }
        m
    }
}

/// Finish the trace `part` in place after its last intact record
/// ([`crate::salvage::scan`]) with the end record `end` (its `last_step` set to
/// the last step the kept records hold), and rename it to `path`. The space of
/// any cut-off record is given back first, so this works on a full disk when the
/// few kilobytes of the summary fit there. Returns the last step kept; on an
/// error the file is left as the intact prefix (at `part`, recoverable) and the
/// error is returned.
pub fn seal(part: &Path, path: &Path, end: &BTreeMap<String, String>) -> std::io::Result<u64> {
    use std::io::{Seek, SeekFrom, Write};
    let buf = std::fs::read(part)?;
    let scan = crate::salvage::scan(&buf);
    if scan.meta().is_none() {
        return Err(std::io::Error::other(
            "it holds no sdpd metadata record: nothing to keep",
        ));
    }
    let last = scan.step_reached().unwrap_or(0);
    let mut end = end.clone();
    end.insert("last_step".into(), last.to_string());
    let (at, tail) = crate::salvage::tail(&scan, &end);
    drop(buf);
    let mut f = std::fs::OpenOptions::new().write(true).open(part)?;
    f.set_len(at)?;
    let written = (|| {
        f.seek(SeekFrom::Start(at))?;
        f.write_all(&tail)?;
        f.sync_all()
    })();
    if let Err(e) = written {
        let _ = f.set_len(at);
        let _ = f.sync_all();
        return Err(e);
    }
    drop(f);
    std::fs::rename(part, path)?;
    Ok(last)
}

/// One `/observables` message.
#[derive(Serialize, Debug)]
pub struct Observables {
    /// Step.
    pub step: u64,
    /// Simulation time `step * dt`.
    pub time: f64,
    /// Per-axis kinetic temperature (energy units).
    pub temperature: [f64; 3],
    /// Mean of the per-axis temperatures over the dimensions.
    pub mean_temperature: f64,
    /// Kinetic energy.
    pub kinetic_energy: f64,
    /// Total momentum.
    pub momentum: [f64; 3],
    /// Number density statistics.
    pub density: Density,
    /// Largest `r / R0` of any bond (0 without bonds).
    pub max_bond_stretch: f64,
    /// Kinetic temperature of each particle kind (`sdpd::observe::kind_temperatures`).
    pub kind_temperature: Vec<f64>,
    /// `Rg^2` of each chain.
    pub rg2: Vec<f64>,
    /// `Re^2` of each chain.
    pub re2: Vec<f64>,
    /// Centre of mass of each chain, unwrapped from its first bead (`output.chains`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub com: Option<Vec<[f64; 3]>>,
    /// Rouse modes `rouse[chain][p - 1] = X_p` (`output.rouse_modes`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rouse: Option<Vec<Vec<[f64; 3]>>>,
    /// Wave numbers of `sk` (`output.structure_factor`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub k: Option<Vec<f64>>,
    /// Single-chain structure factor `sk[chain][i] = S(k[i])`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sk: Option<Vec<Vec<f64>>>,
}

/// Density statistics.
#[derive(Serialize, Debug)]
pub struct Density {
    /// Minimum.
    pub min: f64,
    /// Mean.
    pub mean: f64,
    /// Maximum.
    pub max: f64,
}

impl Observables {
    /// The observables of the current state, all from `sdpd::observe`.
    pub fn of(sim: &Sim<'_>) -> Self {
        let k = observe::kinetic(sim);
        let d = observe::density(sim);
        let dim = sim.params().config().dim;
        let kinds = sim.params().config().kinds as usize;
        let shapes: Vec<_> = (0..sim.chains().len())
            .map(|c| observe::chain_shape(sim, c))
            .collect();
        Observables {
            step: sim.step_count(),
            time: num(sim.time()),
            temperature: k.temperature.map(num),
            mean_temperature: num(k.mean_temperature(dim)),
            kinetic_energy: num(k.energy),
            momentum: [num(k.momentum.x), num(k.momentum.y), num(k.momentum.z)],
            density: Density {
                min: num(d.min),
                mean: num(d.mean),
                max: num(d.max),
            },
            max_bond_stretch: num(observe::max_stretch(sim)),
            kind_temperature: observe::kind_temperatures(sim)[..kinds]
                .iter()
                .map(|&t| num(t))
                .collect(),
            rg2: shapes.iter().map(|s| num(s.rg2)).collect(),
            re2: shapes.iter().map(|s| num(s.re2)).collect(),
            com: None,
            rouse: None,
            k: None,
            sk: None,
        }
    }
}

#[derive(Serialize)]
struct Profiles {
    step: u64,
    time: f64,
    y: Vec<f64>,
    vx: Vec<f64>,
    count: Vec<u32>,
    density: Vec<Vec<f64>>,
    #[serde(flatten, skip_serializing_if = "Option::is_none")]
    stress: Option<StressColumns>,
}

#[derive(Serialize)]
struct StressColumns {
    tau_xy: Vec<f64>,
    n1: Vec<f64>,
    n2: Vec<f64>,
    sigma_diag: Vec<[f64; 3]>,
}

fn palette(c: usize) -> (f64, f64, f64) {
    const P: [(f64, f64, f64); 8] = [
        (0.90, 0.30, 0.24),
        (0.20, 0.60, 0.86),
        (0.18, 0.80, 0.44),
        (0.95, 0.77, 0.06),
        (0.61, 0.35, 0.71),
        (0.90, 0.49, 0.13),
        (0.10, 0.74, 0.61),
        (0.93, 0.44, 0.63),
    ];
    P[c % P.len()]
}

fn identity_pose() -> Value {
    json!({"position": {"x": 0.0, "y": 0.0, "z": 0.0}, "orientation": {"x": 0.0, "y": 0.0, "z": 0.0, "w": 1.0}})
}

// ---------------------------------------------------------------- schemas

fn number() -> Value {
    json!({"type": "number"})
}

fn xyz(title: &str, names: &[&str]) -> Value {
    let mut props = serde_json::Map::new();
    for n in names {
        props.insert((*n).to_string(), number());
    }
    json!({"title": title, "type": "object", "properties": props})
}

fn time_schema() -> Value {
    json!({"type": "object", "title": "time", "properties": {
        "sec": {"type": "integer", "minimum": 0},
        "nsec": {"type": "integer", "minimum": 0, "maximum": 999_999_999}}})
}

fn pose_schema() -> Value {
    json!({"title": "foxglove.Pose", "type": "object", "properties": {
        "position": xyz("foxglove.Vector3", &["x", "y", "z"]),
        "orientation": xyz("foxglove.Quaternion", &["x", "y", "z", "w"])}})
}

/// The `foxglove.PointCloud` JSON Schema.
pub fn point_cloud_schema() -> Value {
    let types = [
        "UNKNOWN", "UINT8", "INT8", "UINT16", "INT16", "UINT32", "INT32", "FLOAT32", "FLOAT64",
    ];
    let one_of: Vec<Value> = types
        .iter()
        .enumerate()
        .map(|(i, t)| json!({"title": t, "const": i}))
        .collect();
    json!({
        "title": "foxglove.PointCloud",
        "description": "A collection of N-dimensional points, which may contain additional fields with information like normals, intensity, etc.",
        "type": "object",
        "properties": {
            "timestamp": time_schema(),
            "frame_id": {"type": "string"},
            "pose": pose_schema(),
            "point_stride": {"type": "integer", "minimum": 0},
            "fields": {"type": "array", "items": {
                "title": "foxglove.PackedElementField", "type": "object", "properties": {
                    "name": {"type": "string"},
                    "offset": {"type": "integer", "minimum": 0},
                    "type": {"title": "foxglove.NumericType", "oneOf": one_of}}}},
            "data": {"type": "string", "contentEncoding": "base64"}
        }
    })
}

/// The `foxglove.SceneUpdate` JSON Schema (the parts sdpd writes: entities of line
/// primitives).
pub fn scene_update_schema() -> Value {
    let color = xyz("foxglove.Color", &["r", "g", "b", "a"]);
    let line = json!({
        "title": "foxglove.LinePrimitive", "type": "object", "properties": {
            "type": {"title": "foxglove.LineType", "oneOf": [
                {"title": "LINE_STRIP", "const": 0}, {"title": "LINE_LOOP", "const": 1}, {"title": "LINE_LIST", "const": 2}]},
            "pose": pose_schema(),
            "thickness": number(),
            "scale_invariant": {"type": "boolean"},
            "points": {"type": "array", "items": xyz("foxglove.Point3", &["x", "y", "z"])},
            "color": color,
            "colors": {"type": "array", "items": color},
            "indices": {"type": "array", "items": {"type": "integer", "minimum": 0}}}});
    let any_array = json!({"type": "array", "items": {"type": "object"}});
    json!({
        "title": "foxglove.SceneUpdate",
        "description": "An update to the entities displayed in a 3D scene",
        "type": "object",
        "properties": {
            "deletions": {"type": "array", "items": {"title": "foxglove.SceneEntityDeletion", "type": "object", "properties": {
                "timestamp": time_schema(),
                "type": {"title": "foxglove.SceneEntityDeletionType", "oneOf": [{"title": "MATCHING_ID", "const": 0}, {"title": "ALL", "const": 1}]},
                "id": {"type": "string"}}}},
            "entities": {"type": "array", "items": {"title": "foxglove.SceneEntity", "type": "object", "properties": {
                "timestamp": time_schema(),
                "frame_id": {"type": "string"},
                "id": {"type": "string"},
                "lifetime": {"type": "object", "title": "duration", "properties": {
                    "sec": {"type": "integer"}, "nsec": {"type": "integer", "minimum": 0, "maximum": 999_999_999}}},
                "frame_locked": {"type": "boolean"},
                "metadata": {"type": "array", "items": {"title": "foxglove.KeyValuePair", "type": "object", "properties": {
                    "key": {"type": "string"}, "value": {"type": "string"}}}},
                "arrows": any_array, "cubes": any_array, "spheres": any_array, "cylinders": any_array,
                "lines": {"type": "array", "items": line},
                "triangles": any_array, "texts": any_array, "models": any_array}}}
        }
    })
}

fn vec3_schema(description: &str) -> Value {
    json!({"type": "array", "items": number(), "minItems": 3, "maxItems": 3, "description": description})
}

fn per_chain(description: &str) -> Value {
    json!({"type": "array", "items": number(), "description": description})
}

/// The `sdpd.Observables` JSON Schema.
pub fn observables_schema() -> Value {
    json!({
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "title": "sdpd.Observables",
        "description": "Observables of one state, computed by sdpd::observe. Units are the scene's.",
        "type": "object",
        "required": ["step", "time", "temperature", "mean_temperature", "kinetic_energy", "momentum", "density", "max_bond_stretch", "rg2", "re2"],
        "additionalProperties": false,
        "properties": {
            "step": {"type": "integer", "minimum": 0, "description": "step counter"},
            "time": {"type": "number", "description": "simulation time step * dt"},
            "temperature": vec3_schema("per-axis kinetic temperature sum m (v_a - u_a)^2 / (N - 1), energy units (z = 0 in 2D)"),
            "mean_temperature": {"type": "number", "description": "mean of the per-axis temperatures over dim axes"},
            "kinetic_energy": {"type": "number", "description": "sum m v^2 / 2"},
            "momentum": vec3_schema("total momentum sum m v"),
            "density": {"type": "object", "required": ["min", "mean", "max"], "additionalProperties": false,
                "description": "number density d_i statistics",
                "properties": {"min": number(), "mean": number(), "max": number()}},
            "max_bond_stretch": {"type": "number", "minimum": 0, "description": "largest r / R0 of any bond (0 without bonds)"},
            "kind_temperature": {"type": "array", "items": number(),
                "description": "kinetic temperature of each particle kind, sum over the kind of m |v - u|^2 / (dim n_kind), u the centre-of-mass velocity of all particles, energy units (0 for a kind without particles)"},
            "rg2": per_chain("squared radius of gyration of each chain"),
            "re2": per_chain("squared end-to-end distance of each chain"),
            "com": {"type": "array", "items": vec3_schema("centre of mass"),
                "description": "centre of mass of each chain, unwrapped from its first bead (output.chains; jumps by a box length when the first bead crosses the boundary)"},
            "rouse": {"type": "array", "items": {"type": "array", "items": vec3_schema("X_p")},
                "description": "Rouse modes rouse[chain][p-1] = X_p = (1/N) sum_n cos(p pi (n - 1/2)/N) r_n (output.rouse_modes)"},
            "k": {"type": "array", "items": number(), "description": "wave numbers of sk (output.structure_factor)"},
            "sk": {"type": "array", "items": {"type": "array", "items": number()},
                "description": "single-chain structure factor sk[chain][i] = S(k[i]) = (1/N) sum_ij sin(k r_ij)/(k r_ij)"}
        }
    })
}

/// The `sdpd.Profiles` JSON Schema.
pub fn profiles_schema() -> Value {
    json!({
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "title": "sdpd.Profiles",
        "description": "Profiles along y over slabs of equal width, computed by sdpd::observe::profile.",
        "type": "object",
        "required": ["step", "time", "y", "vx", "count", "density"],
        "additionalProperties": false,
        "properties": {
            "step": {"type": "integer", "minimum": 0},
            "time": {"type": "number"},
            "y": {"type": "array", "items": number(), "description": "slab centres along y"},
            "vx": {"type": "array", "items": number(), "description": "mean v_x of each slab (0 when empty)"},
            "count": {"type": "array", "items": {"type": "integer", "minimum": 0}, "description": "particles in each slab"},
            "density": {"type": "array", "items": {"type": "array", "items": number()},
                "description": "number density of each kind in each slab: density[kind][slab], per unit volume (area in 2D)"},
            "tau_xy": {"type": "array", "items": number(), "description": "Irving-Kirkwood shear stress of each slab, sigma_yx = -(sum m u_y u_x + sum r_y f_x)/V (output.stress)"},
            "n1": {"type": "array", "items": number(), "description": "first normal-stress difference sigma_xx - sigma_yy of each slab (output.stress)"},
            "n2": {"type": "array", "items": number(), "description": "second normal-stress difference sigma_yy - sigma_zz of each slab (output.stress)"},
            "sigma_diag": {"type": "array", "items": {"type": "array", "items": number(), "minItems": 3, "maxItems": 3},
                "description": "diagonal [sigma_xx, sigma_yy, sigma_zz] of the Irving-Kirkwood stress of each slab (minus the pressure tensor; output.stress)"}
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn log_times_never_saturate() {
        // The usual scale is unchanged.
        assert_eq!(log_time_scale(0.015, 4000), Ok(1e9));
        assert_eq!(log_time_scale(1e-12, 10), Ok(1e12));
        // dx = 1e9, dt = 1.25e7, 2000 steps: 2.5e10 time units do not fit at 1e9.
        let s = log_time_scale(1.25e7, 2000).unwrap();
        assert_eq!(s, 1e8);
        assert!(2000.0 * 1.25e7 * s < u64::MAX as f64);
        // Every step at least one tick, the last one within u64.
        for (dt, n) in [(1e300, 1u64), (3.0, 1 << 60), (0.1, i64::MAX as u64)] {
            let s = log_time_scale(dt, n).unwrap();
            assert!(
                dt * s >= 1.0 && n as f64 * dt * s < u64::MAX as f64,
                "{dt} {n} {s}"
            );
        }
        // One tick per step cannot reach 9e18 steps when a step is 9 ticks.
        let e = log_time_scale(0.009, 9_000_000_000_000_000_000).unwrap_err();
        assert!(e.contains("allowed steps <="), "{e}");
    }
}
