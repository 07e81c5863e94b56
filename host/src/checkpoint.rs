//! Checkpoints: the full state in a small binary format of exact little-endian
//! bits, written atomically (temporary file, then rename) with the previous one
//! kept as `<path>.prev`.
//!
//! Layout (all integers little-endian):
//!
//! | bytes | field |
//! |---|---|
//! | 8 | magic `SDPDCKPT` |
//! | 4 | format version (`u32`, [`FORMAT`]) |
//! | 1 | bytes of a `Real` (8 for f64 builds, 4 for f32) |
//! | 3 | zero |
//! | 8 | physics hash of the scene (`u64`) |
//! | 8 | step (`u64`) |
//! | 8 | state hash at that step (`u64`, the core's `state_hash`) |
//! | 8, 8, 8 | particles, bonds, chains (`u64`) |
//! | 4 + n | sdpd version (`u32` length, UTF-8) |
//! | 4 + n | resolved scene file (`u32` length, UTF-8 TOML) |
//! | per particle, in id order | id `u32`, kind `u8`, position, velocity, force (3 `Real` each) |
//! | per chain | first bead id `u32`, beads `u32` |
//! | per bond | ids `u32`, `u32` |
//! | 8 | FNV-1a 64 of every byte before it |

use crate::error::{Failure, InputContext, Result};
use sdpd::HeapStore;
use sdpd::fene::Bond;
use sdpd::{Builder, Chain, Params, Particle, Real, Sim, Sizes, Vec3};
use std::path::{Path, PathBuf};

/// File magic.
pub const MAGIC: &[u8; 8] = b"SDPDCKPT";
/// Format version written and accepted.
pub const FORMAT: u32 = 1;
const REAL: usize = size_of::<Real>();
const HEADER: usize = 8 + 4 + 4 + 8 * 6;
/// Bytes per particle record.
pub const PER_PARTICLE: usize = 4 + 1 + 9 * REAL;

fn fnv(bytes: &[u8]) -> u64 {
    sdpd::hash::fnv1a(0xcbf2_9ce4_8422_2325, bytes)
}

/// A checkpoint read back.
#[derive(Clone, Debug, PartialEq)]
pub struct Checkpoint {
    /// Physics hash of the scene ([`crate::identity::physics_hash`]; in checkpoints
    /// of earlier versions [`crate::render::legacy_physics_hash`]).
    pub scene_hash: u64,
    /// Step of the state.
    pub step: u64,
    /// State hash of the state.
    pub state_hash: u64,
    /// sdpd version that wrote it.
    pub version: String,
    /// The resolved scene file.
    pub scene_toml: String,
    /// Particles in id order.
    pub particles: Vec<Particle>,
    /// Forces in id order.
    pub forces: Vec<Vec3>,
    /// Chains (first bead id, beads).
    pub chains: Vec<Chain>,
    /// Bonds as id pairs.
    pub bonds: Vec<Bond>,
}

fn put_real(out: &mut Vec<u8>, x: Real) {
    out.extend_from_slice(&x.to_bits().to_le_bytes());
}

fn put_str(out: &mut Vec<u8>, s: &str) {
    out.extend_from_slice(&(s.len() as u32).to_le_bytes());
    out.extend_from_slice(s.as_bytes());
}

/// Encode the state of `sim`.
pub fn encode(scene_toml: &str, scene_hash: u64, sim: &Sim<'_>) -> Vec<u8> {
    let n = sim.len();
    let ids = sim.ids();
    let mut out = Vec::with_capacity(HEADER + n * PER_PARTICLE + scene_toml.len() + 64);
    out.extend_from_slice(MAGIC);
    out.extend_from_slice(&FORMAT.to_le_bytes());
    out.extend_from_slice(&[REAL as u8, 0, 0, 0]);
    for v in [
        scene_hash,
        sim.step_count(),
        sim.state_hash(),
        n as u64,
        sim.bonds().len() as u64,
        sim.chains().len() as u64,
    ] {
        out.extend_from_slice(&v.to_le_bytes());
    }
    put_str(&mut out, crate::VERSION);
    put_str(&mut out, scene_toml);
    let (pos, vel, force, kinds) = (sim.positions(), sim.velocities(), sim.forces(), sim.kinds());
    for i in 0..n {
        out.extend_from_slice(&ids[i].to_le_bytes());
        out.push(kinds[i]);
        for v in [&pos[i], &vel[i], &force[i]] {
            for a in 0..3 {
                put_real(&mut out, v[a]);
            }
        }
    }
    for c in sim.chains() {
        out.extend_from_slice(&ids[c.first as usize].to_le_bytes());
        out.extend_from_slice(&c.len.to_le_bytes());
    }
    for b in sim.bonds() {
        out.extend_from_slice(&ids[b.a as usize].to_le_bytes());
        out.extend_from_slice(&ids[b.b as usize].to_le_bytes());
    }
    let sum = fnv(&out);
    out.extend_from_slice(&sum.to_le_bytes());
    out
}

fn with_suffix(path: &Path, suffix: &str) -> PathBuf {
    let mut p = path.as_os_str().to_owned();
    p.push(suffix);
    PathBuf::from(p)
}

/// Write `bytes` to `path` atomically: `<path>.tmp`, synced, then renamed; an
/// existing `<path>` becomes `<path>.prev`. The run holds the stem of `path`
/// ([`crate::lock`]), so the temporary name is its own; it is removed when any
/// step fails, and the previous checkpoint stays at `<path>`.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    use std::io::Write;
    let tmp = with_suffix(path, ".tmp");
    let written = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()
    })();
    if let Err(e) = written {
        let _ = std::fs::remove_file(&tmp);
        return Err(e);
    }
    let prev = with_suffix(path, ".prev");
    let moved = path.exists();
    if moved && let Err(e) = std::fs::rename(path, &prev) {
        let _ = std::fs::remove_file(&tmp);
        return Err(e);
    }
    std::fs::rename(&tmp, path).inspect_err(|_| {
        let _ = std::fs::remove_file(&tmp);
        if moved {
            let _ = std::fs::rename(&prev, path);
        }
    })
}

/// Save the state of `sim` to `path`.
pub fn save(path: &Path, scene_toml: &str, scene_hash: u64, sim: &Sim<'_>) -> Result<()> {
    write_atomic(path, &encode(scene_toml, scene_hash, sim))
        .at_run(format!("checkpoint {}: cannot write", path.display()))
}

struct Reader<'a> {
    b: &'a [u8],
    at: usize,
}

impl Reader<'_> {
    fn take(&mut self, n: usize) -> Option<&[u8]> {
        let end = self.at.checked_add(n)?;
        let s = self.b.get(self.at..end)?;
        self.at = end;
        Some(s)
    }
    fn u32(&mut self) -> Option<u32> {
        Some(u32::from_le_bytes(self.take(4)?.try_into().ok()?))
    }
    fn u64(&mut self) -> Option<u64> {
        Some(u64::from_le_bytes(self.take(8)?.try_into().ok()?))
    }
    fn real(&mut self) -> Option<Real> {
        let b = self.take(REAL)?;
        #[cfg(not(feature = "f32"))]
        let x = Real::from_bits(u64::from_le_bytes(b.try_into().ok()?));
        #[cfg(feature = "f32")]
        let x = Real::from_bits(u32::from_le_bytes(b.try_into().ok()?));
        Some(x)
    }
    fn vec(&mut self) -> Option<Vec3> {
        Some(Vec3::new(self.real()?, self.real()?, self.real()?))
    }
    fn string(&mut self) -> Option<String> {
        let n = self.u32()? as usize;
        String::from_utf8(self.take(n)?.to_vec()).ok()
    }
}

/// Decode a checkpoint, refusing anything that is not a whole, intact checkpoint of
/// this format, precision and sdpd version. `name` is used in messages.
pub fn decode(name: &str, b: &[u8]) -> Result<Checkpoint> {
    let bad = |what: String| Failure::input(format!("checkpoint {name}: {what}"));
    if b.len() < 8 || &b[..8] != MAGIC {
        return Err(bad(
            "not an sdpd checkpoint (wrong magic): allowed a file written by sdpd run or resume"
                .into(),
        ));
    }
    if b.len() < HEADER + 8 {
        return Err(bad(format!(
            "truncated ({} bytes): allowed a complete checkpoint",
            b.len()
        )));
    }
    let mut r = Reader { b, at: 8 };
    let format = r.u32().unwrap_or(0);
    if format != FORMAT {
        return Err(bad(format!(
            "format version {format}: allowed {FORMAT} (written by another sdpd version)"
        )));
    }
    let real = r.take(4).map_or(0, |x| x[0]) as usize;
    if real != REAL {
        return Err(bad(format!(
            "written with {}-byte reals: allowed {REAL}-byte reals (this build is f{})",
            real,
            8 * REAL
        )));
    }
    let (body, tail) = b.split_at(b.len() - 8);
    let sum = u64::from_le_bytes(tail.try_into().expect("8 bytes"));
    if fnv(body) != sum {
        return Err(bad(
            "checksum mismatch (corrupt or truncated): allowed an intact checkpoint".into(),
        ));
    }
    let corrupt = || bad("corrupt layout: allowed an intact checkpoint".into());
    let scene_hash = r.u64().ok_or_else(corrupt)?;
    let step = r.u64().ok_or_else(corrupt)?;
    let state_hash = r.u64().ok_or_else(corrupt)?;
    let n = r.u64().ok_or_else(corrupt)?;
    let nb = r.u64().ok_or_else(corrupt)?;
    let nc = r.u64().ok_or_else(corrupt)?;
    let version = r.string().ok_or_else(corrupt)?;
    if version != crate::VERSION {
        return Err(bad(format!(
            "written by sdpd {version}: allowed checkpoints of sdpd {} (a resumed run must continue bit for bit)",
            crate::VERSION
        )));
    }
    let scene_toml = r.string().ok_or_else(corrupt)?;
    // The counts must account for exactly the bytes left, before anything is allocated.
    let rest = (body.len() - r.at) as u128;
    if n as u128 * PER_PARTICLE as u128 + (nb as u128 + nc as u128) * 8 != rest {
        return Err(corrupt());
    }
    let mut particles = Vec::with_capacity(n as usize);
    let mut forces = Vec::with_capacity(n as usize);
    for _ in 0..n {
        let id = r.u32().ok_or_else(corrupt)?;
        let kind = r.take(1).ok_or_else(corrupt)?[0];
        let pos = r.vec().ok_or_else(corrupt)?;
        let vel = r.vec().ok_or_else(corrupt)?;
        forces.push(r.vec().ok_or_else(corrupt)?);
        particles.push(Particle { id, kind, pos, vel });
    }
    let mut chains = Vec::with_capacity(nc as usize);
    for _ in 0..nc {
        chains.push(Chain {
            first: r.u32().ok_or_else(corrupt)?,
            len: r.u32().ok_or_else(corrupt)?,
        });
    }
    let mut bonds = Vec::with_capacity(nb as usize);
    for _ in 0..nb {
        bonds.push(Bond {
            a: r.u32().ok_or_else(corrupt)?,
            b: r.u32().ok_or_else(corrupt)?,
        });
    }
    Ok(Checkpoint {
        scene_hash,
        step,
        state_hash,
        version,
        scene_toml,
        particles,
        forces,
        chains,
        bonds,
    })
}

/// Read and decode a checkpoint file.
pub fn read(path: &Path) -> Result<Checkpoint> {
    let b = std::fs::read(path).input(format!("checkpoint {}", path.display()))?;
    decode(&path.display().to_string(), &b)
}

impl Checkpoint {
    /// Storage sizes for the saved state with these parameters.
    pub fn sizes(&self, params: &Params) -> Sizes {
        Sizes {
            particles: self.particles.len(),
            cells: params.cells(),
            bonds: self.bonds.len(),
            chains: self.chains.len(),
        }
    }

    /// Rebuild the saved state into `store` (sized by [`Checkpoint::sizes`]): the
    /// particles, the chains with their bonds, any other bonds, and the saved forces.
    /// The result continues the saved run bit for bit; its state hash is checked.
    pub fn restore<'a>(&self, params: Params, store: &'a mut HeapStore) -> Result<Sim<'a>> {
        let bad = |what: String| Failure::input(format!("checkpoint: {what}"));
        let mut b = Builder::new(params, store.view()).map_err(|e| bad(e.to_string()))?;
        for p in &self.particles {
            b.add_particle(*p).map_err(|e| bad(e.to_string()))?;
        }
        let mut chain_bonds = 0usize;
        for c in &self.chains {
            b.add_chain(*c).map_err(|e| bad(e.to_string()))?;
            chain_bonds += c.len.saturating_sub(1) as usize;
        }
        if chain_bonds > self.bonds.len() {
            return Err(bad("chains need more bonds than saved".into()));
        }
        for bond in &self.bonds[chain_bonds..] {
            b.add_bond(*bond).map_err(|e| bad(e.to_string()))?;
        }
        let sim = b
            .build_resumed(self.step, &self.forces)
            .map_err(|e| bad(format!("cannot rebuild the state: {e}")))?;
        let ids = sim.ids();
        let same_bonds = sim
            .bonds()
            .iter()
            .zip(&self.bonds)
            .all(|(x, y)| ids[x.a as usize] == y.a && ids[x.b as usize] == y.b);
        if !same_bonds || sim.state_hash() != self.state_hash {
            return Err(bad(format!(
                "the rebuilt state differs from the saved one (state hash 0x{:016x}, saved 0x{:016x})",
                sim.state_hash(),
                self.state_hash
            )));
        }
        Ok(sim)
    }
}
