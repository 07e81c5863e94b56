//! Scene building in the core, identical on every target: a cubic (3D) or square
//! (2D) lattice, jitter from the seed, chains laid serpentine through the lattice,
//! and Maxwell velocities at `kT` with zero total momentum.
//!
//! Lattice sites are numbered along a serpentine (boustrophedon) path: z runs
//! forward on even rows and backward on odd ones, rows (along y) run forward in even
//! planes and backward in odd ones, and the planes follow each other along x (in 2D,
//! with one site along z, y runs forward in even planes and backward in odd ones). So
//! consecutive sites are always nearest neighbours and a chain's bonds start at
//! length `dx` (plus jitter) wherever it turns. The site number is the particle id,
//! so a chain is a run of consecutive ids. x is the slowest axis because the cell
//! list's layers lie along x: the particles of a layer are then near each other in
//! memory, and each thread of a multi-threaded step keeps to its own part of the
//! arrays (measured: 4-5% faster steps on one thread and on two, `docs/performance.md`).

use crate::error::CapacityError;
use crate::noise::{NormalMethod, Stream, TAG_JITTER, TAG_MAXWELL};
use crate::sim::{Builder, Particle};
use crate::storage::{Chain, Sizes};
use crate::{Real, Vec3, math};
use core::fmt;

/// Where chains sit along the serpentine path.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Placement {
    /// Evenly spread: chain `c` starts at site `c * (sites / chains)`.
    Spread,
    /// Back to back from site 0 (a melt when they fill the box).
    Packed,
}

impl Placement {
    /// Name used in scene files.
    pub const fn name(self) -> &'static str {
        match self {
            Placement::Spread => "spread",
            Placement::Packed => "packed",
        }
    }

    /// Parse a name written by [`Placement::name`].
    pub fn from_name(s: &str) -> Option<Self> {
        [Placement::Spread, Placement::Packed]
            .into_iter()
            .find(|p| p.name() == s)
    }
}

/// A lattice scene.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lattice {
    /// Sites per axis (z = 1 in 2D).
    pub n: [u32; 3],
    /// Lattice spacing.
    pub dx: Real,
    /// Uniform jitter of each coordinate, as a fraction of `dx` (`0 <= jitter < 0.5`).
    pub jitter: Real,
    /// Kind of solvent particles.
    pub solvent_kind: u8,
    /// Kind of chain beads.
    pub bead_kind: u8,
    /// Number of chains.
    pub chains: u32,
    /// Beads per chain (>= 1 when there are chains).
    pub beads: u32,
    /// Where chains go.
    pub placement: Placement,
}

/// A lattice scene that cannot be built.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SceneError {
    /// The chains need more sites than the lattice has.
    ChainsDoNotFit {
        /// Sites the chains need.
        needed: u64,
        /// Sites available (for spread chains: per chain).
        available: u64,
    },
    /// Jitter outside `0 <= jitter < 0.5`.
    Jitter(f64),
    /// The lattice does not match the box (`n * dx` must equal the box length).
    BoxMismatch {
        /// Axis.
        axis: u8,
    },
    /// A wall surface ([`crate::Walls`]) is not on a lattice plane (a multiple of dx).
    WallOffLattice {
        /// The surface's `y`.
        y: f64,
    },
    /// A chain bead falls on a wall site.
    ChainInWall {
        /// The chain.
        chain: u32,
    },
    /// Storage too small.
    Capacity {
        /// What ran out: "particles", "bonds" or "chains".
        what: &'static str,
        /// The capacity.
        capacity: usize,
    },
}

impl fmt::Display for SceneError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            SceneError::ChainsDoNotFit { needed, available } => write!(
                f,
                "chains need {needed} lattice sites but {available} are available: \
                 allowed chains * beads <= sites (spread: beads <= sites / chains)"
            ),
            SceneError::Jitter(j) => {
                write!(f, "jitter = {j} is out of range: allowed 0 <= jitter < 0.5")
            }
            SceneError::BoxMismatch { axis } => write!(
                f,
                "lattice sites times dx differ from box.{} of the parameters",
                ["x", "y", "z"][axis as usize % 3]
            ),
            SceneError::WallOffLattice { y } => write!(
                f,
                "a wall surface at y = {y} is not on a lattice plane: allowed walls.lo and \
                 walls.hi a whole number of dx"
            ),
            SceneError::ChainInWall { chain } => write!(
                f,
                "chain {chain} has beads on wall sites: allowed chains within the fluid"
            ),
            SceneError::Capacity { what, capacity } => {
                write!(f, "storage holds {capacity} {what}, too few for the scene")
            }
        }
    }
}

impl core::error::Error for SceneError {}

impl Lattice {
    /// A lattice of `n` sites with spacing `dx` and jitter `jitter`, all solvent
    /// (kind 0; chains, when added with struct update, are kind 1), spread placement.
    ///
    /// ```
    /// let l = sdpd::scene::Lattice::solvent([4, 5, 6], 1.0, 0.05);
    /// assert_eq!((l.sites(), l.chains), (120, 0));
    /// ```
    pub const fn solvent(n: [u32; 3], dx: Real, jitter: Real) -> Lattice {
        Lattice {
            n,
            dx,
            jitter,
            solvent_kind: 0,
            bead_kind: 1,
            chains: 0,
            beads: 0,
            placement: Placement::Spread,
        }
    }

    /// Number of sites.
    pub fn sites(&self) -> u64 {
        self.n[0] as u64 * self.n[1] as u64 * self.n[2] as u64
    }

    /// Particles, bonds and chains of the scene (cells from the parameters).
    pub fn sizes(&self, cells: usize) -> Sizes {
        let beads = if self.chains > 0 {
            self.beads as usize
        } else {
            0
        };
        Sizes {
            particles: self.sites() as usize,
            cells,
            bonds: self.chains as usize * beads.saturating_sub(1),
            chains: self.chains as usize,
        }
    }

    /// Box lengths `n * dx`.
    pub fn box_len(&self) -> [Real; 3] {
        [
            self.n[0] as Real * self.dx,
            self.n[1] as Real * self.dx,
            self.n[2] as Real * self.dx,
        ]
    }

    /// The site of serpentine number `k`.
    pub fn site(&self, k: u64) -> [u32; 3] {
        let (ny, nz) = (self.n[1] as u64, self.n[2] as u64);
        let plane = k / (ny * nz);
        let within = k % (ny * nz);
        let row = within / nz;
        let col = within % nz;
        let iy = if plane.is_multiple_of(2) {
            row
        } else {
            ny - 1 - row
        };
        let iz = if (plane * ny + row).is_multiple_of(2) {
            col
        } else {
            nz - 1 - col
        };
        [plane as u32, iy as u32, iz as u32]
    }

    /// First site of chain `c`.
    fn chain_start(&self, c: u32) -> u64 {
        match self.placement {
            Placement::Packed => c as u64 * self.beads as u64,
            Placement::Spread => {
                let stride = self.sites() / self.chains as u64;
                c as u64 * stride + (stride - self.beads as u64) / 2
            }
        }
    }

    /// Check that the chains fit and the jitter is in range.
    pub fn validate(&self) -> Result<(), SceneError> {
        if !(self.jitter >= 0.0 && self.jitter < 0.5) {
            return Err(SceneError::Jitter(self.jitter as f64));
        }
        if self.chains == 0 {
            return Ok(());
        }
        let need = self.chains as u64 * self.beads as u64;
        let ok = match self.placement {
            Placement::Packed => need <= self.sites(),
            Placement::Spread => self.beads as u64 <= self.sites() / self.chains as u64,
        };
        if !ok || self.beads == 0 {
            let available = match self.placement {
                Placement::Packed => self.sites(),
                Placement::Spread => self.sites() / self.chains as u64,
            };
            return Err(SceneError::ChainsDoNotFit {
                needed: need,
                available,
            });
        }
        Ok(())
    }

    /// Build the scene under `params` in `store` (at least [`Lattice::sizes`]):
    /// [`Lattice::populate`] with Maxwell velocities at `kt`, then initial forces.
    pub fn build<'a>(
        &self,
        params: crate::Params,
        store: crate::View<'a>,
        kt: Real,
    ) -> Result<crate::Sim<'a>, SetupError> {
        let mut b = Builder::new(params, store).map_err(SetupError::Build)?;
        self.populate(&mut b, kt).map_err(SetupError::Scene)?;
        b.build().map_err(SetupError::Build)
    }

    /// Add the scene to a builder: particles (ids = serpentine site numbers), chains
    /// and their bonds, Maxwell velocities at `kt` (zero when `kt = 0`) with zero
    /// total momentum.
    pub fn populate(&self, b: &mut Builder<'_>, kt: Real) -> Result<(), SceneError> {
        self.validate()?;
        let cfg = *b.params().config();
        let want = self.box_len();
        for a in 0..cfg.dim as usize {
            if math::abs(want[a] - cfg.box_len[a]) > 1e-6 * cfg.box_len[a] {
                return Err(SceneError::BoxMismatch { axis: a as u8 });
            }
        }
        if let Some(w) = cfg.walls {
            for y in [w.lo, w.hi] {
                let planes = y / self.dx;
                if math::abs(planes - math::round(planes)) > 1e-6 * planes {
                    return Err(SceneError::WallOffLattice { y: y as f64 });
                }
            }
        }
        let seed = cfg.seed;
        let cap = b.capacity();
        // The wall a site belongs to, by its centre: its velocity along x.
        let wall_of = |site: [u32; 3]| -> Option<Real> {
            let w = cfg.walls?;
            let y = (site[1] as Real + 0.5) * self.dx;
            if y < w.lo {
                Some(w.u_lo)
            } else if y >= w.hi {
                Some(w.u_hi)
            } else {
                None
            }
        };
        // The chain a site's bead belongs to, if any.
        let chain_of = |k: u64| -> Option<u32> {
            if self.chains == 0 {
                return None;
            }
            let c = match self.placement {
                Placement::Packed => k / self.beads as u64,
                Placement::Spread => k / (self.sites() / self.chains as u64),
            };
            if c >= self.chains as u64 {
                return None;
            }
            let s = self.chain_start(c as u32);
            (k >= s && k < s + self.beads as u64).then_some(c as u32)
        };
        let three_d = cfg.dim == 3;
        for k in 0..self.sites() {
            let site = self.site(k);
            let id = k as u32;
            let wall = wall_of(site);
            // Wall particles sit on the lattice without jitter and move with their wall.
            let jitter = if wall.is_some() { 0.0 } else { self.jitter };
            let mut j = Stream::new(seed, TAG_JITTER, 0, id, 0, NormalMethod::Uniform);
            let mut pos = Vec3::zeros();
            for a in 0..cfg.dim as usize {
                let u = j.uniform();
                pos[a] = (site[a] as Real + 0.5 + jitter * (2.0 * u - 1.0)) * self.dx;
            }
            let bead = chain_of(k);
            if let (Some(chain), Some(_)) = (bead, wall) {
                return Err(SceneError::ChainInWall { chain });
            }
            let kind = match (wall, cfg.walls) {
                (Some(_), Some(w)) => w.kind,
                _ if bead.is_some() => self.bead_kind,
                _ => self.solvent_kind,
            };
            let mut vel = Vec3::zeros();
            if let Some(u) = wall {
                vel.x = u;
            } else if kt > 0.0 {
                let m = cfg.masses[kind as usize % cfg.masses.len()];
                let mut g = Stream::new(seed, TAG_MAXWELL, 0, id, 0, NormalMethod::Ziggurat);
                vel = g.normal_vec(if three_d { 3 } else { 2 }) * math::sqrt(kt / m);
            }
            b.add_particle(Particle { id, kind, pos, vel }).map_err(
                |e: CapacityError<Particle>| SceneError::Capacity {
                    what: "particles",
                    capacity: e.capacity,
                },
            )?;
        }
        for c in 0..self.chains {
            let first = self.chain_start(c) as u32;
            b.add_chain(Chain {
                first,
                len: self.beads,
            })
            .map_err(|_| SceneError::Capacity {
                what: "chains or bonds",
                capacity: cap.chains,
            })?;
        }
        if kt > 0.0 {
            b.zero_momentum();
        }
        Ok(())
    }
}

/// Setting up a scene failed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SetupError {
    /// A model parameter is invalid.
    Param(crate::ParamError),
    /// The lattice or chains are invalid.
    Scene(SceneError),
    /// The particles could not be built into a simulation.
    Build(crate::BuildError),
}

impl core::fmt::Display for SetupError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            SetupError::Param(e) => e.fmt(f),
            SetupError::Scene(e) => e.fmt(f),
            SetupError::Build(e) => e.fmt(f),
        }
    }
}

impl core::error::Error for SetupError {}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_serpentine_visits_every_site_once_by_nearest_neighbours_with_x_slowest() {
        for n in [[4, 5, 6], [3, 3, 3], [5, 4, 1], [2, 7, 1], [1, 3, 4]] {
            let lat = Lattice::solvent(n, 1.0, 0.0);
            let sites = lat.sites();
            assert_eq!(sites, (n[0] * n[1] * n[2]) as u64);
            let mut seen = [false; 120];
            let mut last: Option<[u32; 3]> = None;
            for k in 0..sites {
                let s = lat.site(k);
                assert!((0..3).all(|a| s[a] < n[a]), "{n:?}: site {k} = {s:?}");
                let idx = ((s[0] * n[1] + s[1]) * n[2] + s[2]) as usize;
                assert!(!seen[idx], "{n:?}: site {s:?} twice");
                seen[idx] = true;
                if let Some(p) = last {
                    // One step along one axis: consecutive sites are nearest neighbours.
                    let d: u32 = (0..3).map(|a| p[a].abs_diff(s[a])).sum();
                    assert_eq!(d, 1, "{n:?}: {p:?} -> {s:?}");
                    // x, the axis of the cell list's layers, never goes back.
                    assert!(s[0] >= p[0], "{n:?}: x goes back at {k}");
                }
                last = Some(s);
            }
        }
    }
}
