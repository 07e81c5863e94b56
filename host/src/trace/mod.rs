//! The MCAP trace of a run: `/particles` (foxglove.PointCloud), `/chains`
//! (foxglove.SceneUpdate line strips), `/observables` and `/profiles` (JSON with a
//! JSON Schema), a `sdpd` metadata record with the resolved scene, and a
//! `sdpd.end` record with how the run ended. Chunked, zstd-compressed. This module
//! is the writer; the format is in `format`, the JSON messages in `message`.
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
use serde_json::{Value, json};
use std::collections::BTreeMap;
use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};

mod format;
mod message;

pub use format::*;
use message::num;
pub use message::{Density, Observables, Profiles, StressColumns};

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
    /// Messages written per topic, indexed by [`Topic::index`].
    pub counts: [u64; 4],
    last_frame: Option<u64>,
    last_obs: Option<u64>,
    last_temperature: Real,
    /// Solvent tracers: particle indices, their last stored positions and
    /// their unwrapped positions.
    tracers: Tracers,
}

/// The solvent tracers of a trace (`output.tracers`), chosen at the first
/// observation.
#[derive(Default)]
struct Tracers {
    ids: Vec<u32>,
    last: Vec<Vec3>,
    unwrapped: Vec<Vec3>,
}

impl Tracers {
    /// `k` particle indices evenly spaced among those in no chain.
    fn choose(sim: &Sim<'_>, k: usize) -> Vec<u32> {
        let mut chained = vec![false; sim.len()];
        for c in sim.chains() {
            for i in c.first as usize..(c.first + c.len) as usize {
                if let Some(x) = chained.get_mut(i) {
                    *x = true;
                }
            }
        }
        let solvent: Vec<u32> = (0..sim.len() as u32)
            .filter(|&i| !chained[i as usize])
            .collect();
        let k = k.min(solvent.len());
        (0..k).map(|j| solvent[j * solvent.len() / k]).collect()
    }

    /// Advance the unwrapped positions to the current state (choosing the
    /// tracers first if there are none yet); `true` on the first call.
    fn advance(&mut self, sim: &Sim<'_>, k: usize) -> bool {
        let pos = sim.positions();
        if self.ids.is_empty() {
            self.ids = Self::choose(sim, k);
            self.last = self.ids.iter().map(|&i| pos[i as usize]).collect();
            self.unwrapped = self.last.clone();
            return true;
        }
        for (j, &i) in self.ids.iter().enumerate() {
            let now = pos[i as usize];
            self.unwrapped[j] += sim.min_image(now - self.last[j]);
            self.last[j] = now;
        }
        false
    }
}

fn time_json(ticks: u64) -> Value {
    json!({"sec": ticks / 1_000_000_000, "nsec": ticks % 1_000_000_000})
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
        let mut channels = [0u16; 4];
        let mut meta_ch = BTreeMap::new();
        meta_ch.insert("frame_id".to_string(), FRAME_ID.to_string());
        for topic in Topic::ALL {
            let data = serde_json::to_vec(&topic.schema()).expect("schema serialises");
            let sid = w
                .add_schema(topic.schema_name(), "jsonschema", &data)
                .written(&ctx)?;
            channels[topic.index()] = w
                .add_channel(sid, topic.name(), "json", &meta_ch)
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
            tracers: Tracers::default(),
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

    fn put(&mut self, topic: Topic, log_time: u64, data: &[u8]) -> Result<()> {
        self.seq = self.seq.wrapping_add(1);
        let header = MessageHeader {
            channel_id: self.channels[topic.index()],
            sequence: self.seq,
            log_time,
            publish_time: log_time,
        };
        self.w
            .write_to_known_channel(&header, data)
            .written(format_args!("trace {}: cannot write", self.part.display()))?;
        self.counts[topic.index()] += 1;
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
        self.put(Topic::Particles, lt, &bytes)?;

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
        self.put(Topic::Chains, lt, &bytes)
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
        self.put(Topic::Observables, lt, &bytes)?;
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
            vy: self.slabs.iter().map(|s| num(s.vy)).collect(),
            vz: self.slabs.iter().map(|s| num(s.vz)).collect(),
            count: self.slabs.iter().map(|s| s.count).collect(),
            number_density: (0..kinds)
                .map(|k| self.slabs.iter().map(|s| num(s.density[k])).collect())
                .collect(),
            stress,
        };
        let bytes = serde_json::to_vec(&p).expect("json");
        self.put(Topic::Profiles, lt, &bytes)?;
        self.last_temperature = t;
        Ok(t)
    }

    /// The optional per-chain observables the scene asked for.
    fn extras(&mut self, sim: &Sim<'_>, o: &mut Observables) {
        let chains = sim.chains().len();
        if self.output.tracers > 0 {
            let first = self.tracers.advance(sim, self.output.tracers as usize);
            let r = &self.tracers.unwrapped;
            o.tracers = Some(r.iter().map(|x| [num(x.x), num(x.y), num(x.z)]).collect());
            if first {
                o.tracer_ids = Some(self.tracers.ids.clone());
            }
        }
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

    /// Write a further metadata record `name` (e.g. where an imported trace came
    /// from); readers that do not know the name skip it.
    pub fn metadata(&mut self, name: &str, record: BTreeMap<String, String>) -> Result<()> {
        self.w
            .write_metadata(&Metadata {
                name: name.into(),
                metadata: record,
            })
            .written(format_args!("trace {}: cannot write", self.part.display()))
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
