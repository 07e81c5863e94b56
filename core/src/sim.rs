//! Building a simulation: particles, bonds and chains go into fixed-capacity
//! storage through a [`Builder`], which checks them and becomes a [`Sim`].
//!
//! Building puts the particles in increasing id order, so the trajectory depends
//! only on the particles, never on the order they were added in. After building,
//! bonds and chains refer to storage indices, which never change.

use crate::cells::{CellGrid, min_image_sheared, wrap_coord};
use crate::error::{BuildError, CapacityError};
use crate::exec::Serial;
use crate::fene::Bond;
use crate::pairs::{self, Input};
use crate::params::{Limits, Params};
use crate::storage::{
    Chain, Counts, Eval, Run, ScratchView, Sizes, StateView, Storage, StoreInner, View, split,
};
use crate::{Real, Vec3, math};

/// One particle to add.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Particle {
    /// Unique id; it keys the noise and orders the storage.
    pub id: u32,
    /// Kind, below [`crate::Config::kinds`].
    pub kind: u8,
    /// Position (wrapped into the box when built).
    pub pos: Vec3,
    /// Velocity.
    pub vel: Vec3,
}

/// Collects particles, bonds and chains into fixed storage.
#[derive(Debug)]
pub struct Builder<'a> {
    pub(crate) params: Params,
    pub(crate) grid: CellGrid,
    pub(crate) s: View<'a>,
    pub(crate) n: usize,
    pub(crate) nb: usize,
    pub(crate) nc: usize,
}

impl Params {
    /// The cell grid these parameters imply.
    pub fn grid(&self) -> CellGrid {
        let c = self.config();
        CellGrid::new(c.dim, c.box_len, c.support).with_shear(c.shear.is_some())
    }

    /// Number of cells the storage must provide.
    pub fn cells(&self) -> usize {
        self.grid().cells()
    }
}

impl<'a> Builder<'a> {
    /// Start building in the given storage ([`crate::StoreInner::view`]), which
    /// forgets the simulation built in it before. Fails when it has fewer cell slots
    /// than [`Params::cells`].
    pub fn new(params: Params, s: View<'a>) -> Result<Self, BuildError> {
        s.run.clear();
        let grid = params.grid();
        if s.sc.cell_start.len() < grid.cells() {
            return Err(BuildError::Storage {
                field: "cell_start",
                len: s.sc.cell_start.len(),
                needed: grid.cells(),
            });
        }
        Ok(Builder {
            params,
            grid,
            s,
            n: 0,
            nb: 0,
            nc: 0,
        })
    }

    /// The capacities of the storage.
    pub fn capacity(&self) -> Sizes {
        self.s.sizes()
    }

    /// Particles added so far.
    pub fn len(&self) -> usize {
        self.n
    }

    /// Whether no particle was added.
    pub fn is_empty(&self) -> bool {
        self.n == 0
    }

    /// The parameters.
    pub fn params(&self) -> &Params {
        &self.params
    }

    /// Add a particle; when full, it is handed back.
    /// At most [`crate::storage::MAX_PARTICLES`] fit, whatever the storage.
    pub fn add_particle(&mut self, p: Particle) -> Result<(), CapacityError<Particle>> {
        if self.n == self.s.st.id.len() || self.n == crate::storage::MAX_PARTICLES {
            return Err(CapacityError {
                item: p,
                capacity: self.n,
            });
        }
        let i = self.n;
        self.s.st.id[i] = p.id;
        self.s.st.kind[i] = p.kind;
        self.s.st.pos[i] = p.pos;
        self.s.st.vel[i] = p.vel;
        self.n += 1;
        Ok(())
    }

    /// Add a FENE bond between two particle ids; when full, it is handed back.
    pub fn add_bond(&mut self, b: Bond) -> Result<(), CapacityError<Bond>> {
        if self.nb == self.s.st.bonds.len() {
            return Err(CapacityError {
                item: b,
                capacity: self.nb,
            });
        }
        self.s.st.bonds[self.nb] = b;
        self.nb += 1;
        Ok(())
    }

    /// Add a chain of `len` beads with consecutive ids from `first`, and its
    /// `len - 1` bonds. When the chain or its bonds do not fit, nothing is added and
    /// the chain is handed back.
    pub fn add_chain(&mut self, c: Chain) -> Result<(), CapacityError<Chain>> {
        let bonds = c.len.saturating_sub(1) as usize;
        if self.nc == self.s.st.chains.len() {
            return Err(CapacityError {
                item: c,
                capacity: self.nc,
            });
        }
        if self.nb + bonds > self.s.st.bonds.len() {
            return Err(CapacityError {
                item: c,
                capacity: self.s.st.bonds.len(),
            });
        }
        for k in 0..bonds as u32 {
            self.s.st.bonds[self.nb] = Bond {
                a: c.first + k,
                b: c.first + k + 1,
            };
            self.nb += 1;
        }
        self.s.st.chains[self.nc] = c;
        self.nc += 1;
        Ok(())
    }

    /// Velocities added so far, in insertion order.
    pub fn velocities_mut(&mut self) -> &mut [Vec3] {
        &mut self.s.st.vel[..self.n]
    }

    /// Kinds added so far, in insertion order.
    pub fn kinds(&self) -> &[u8] {
        &self.s.st.kind[..self.n]
    }

    /// Remove the mean momentum of the fluid (every particle but the walls'):
    /// `v_i -= P / M`.
    pub fn zero_momentum(&mut self) {
        let cfg = self.params.config();
        let (masses, wall) = (cfg.masses, cfg.walls.map(|w| w.kind));
        let mut p = Vec3::zeros();
        let mut m = 0.0;
        for i in 0..self.n {
            let k = self.s.st.kind[i];
            if Some(k) != wall {
                let mi = masses[(k as usize) % masses.len()];
                p += self.s.st.vel[i] * mi;
                m += mi;
            }
        }
        if m > 0.0 {
            let u = p / m;
            let (vel, kind) = (&mut self.s.st.vel[..self.n], &self.s.st.kind[..self.n]);
            for (v, &k) in vel.iter_mut().zip(kind) {
                if Some(k) != wall {
                    *v -= u;
                }
            }
        }
    }

    /// Check everything, order by id and compute the initial forces at step 0.
    pub fn build(self) -> Result<Sim<'a>, BuildError> {
        self.finish(0, None)
    }

    /// As [`Builder::build`] for a state saved at `step`, with its saved forces (one
    /// per particle, in increasing id order: [`Sim::forces`] of the saved run).
    /// The saved forces are used as they are, so a resumed run continues the saved
    /// one bit for bit.
    pub fn build_resumed(self, step: u64, forces: &[Vec3]) -> Result<Sim<'a>, BuildError> {
        if forces.len() != self.n {
            return Err(BuildError::Storage {
                field: "forces",
                len: forces.len(),
                needed: self.n,
            });
        }
        self.finish(step, Some(forces))
    }

    fn finish(mut self, step: u64, forces: Option<&[Vec3]>) -> Result<Sim<'a>, BuildError> {
        let n = self.n;
        let cfg = *self.params.config();
        self.sort_by_id();
        let s = &mut self.s.st;
        for i in 0..n {
            if i > 0 && s.id[i] == s.id[i - 1] {
                return Err(BuildError::DuplicateId(s.id[i]));
            }
            if s.kind[i] >= cfg.kinds {
                return Err(BuildError::UnknownKind {
                    id: s.id[i],
                    kind: s.kind[i],
                });
            }
            let (p, v) = (s.pos[i], s.vel[i]);
            if !(p.iter().chain(v.iter()).all(|x| x.is_finite())) {
                return Err(BuildError::NonFinite { id: s.id[i] });
            }
            for a in 0..3 {
                s.pos[i][a] = if a < cfg.dim as usize {
                    wrap_coord(p[a], cfg.box_len[a])
                } else {
                    0.0
                };
                if a >= cfg.dim as usize {
                    s.vel[i][a] = 0.0;
                }
            }
        }
        if let Some(w) = cfg.walls {
            check_walls(&w, &s.id[..n], &s.kind[..n], &s.pos[..n], &s.vel[..n])?;
        }
        let ids = &s.id[..n];
        let index = |id: u32| ids.binary_search(&id).ok();
        for k in 0..self.nb {
            let b = s.bonds[k];
            let a = index(b.a).ok_or(BuildError::BadBond { bond: k, id: b.a })?;
            let c = index(b.b).ok_or(BuildError::BadBond { bond: k, id: b.b })?;
            if a == c {
                return Err(BuildError::BadBond { bond: k, id: b.b });
            }
            let d = s.pos[a] - s.pos[c];
            let t = step as Real * cfg.dt;
            let shear = cfg
                .shear
                .map(|le| crate::cells::Shearing::at(le.gamma_dot, &cfg.box_len, t));
            let r = min_image_sheared(shear.as_ref(), d, &cfg.box_len).norm();
            if cfg.walls.is_some() && math::abs(d.y) > 0.5 * cfg.box_len[1] {
                return Err(BuildError::Wall {
                    id: s.id[a],
                    rule: "a bond crosses a wall: allowed only bonds within the fluid",
                });
            }
            if r >= cfg.fene.r0 {
                return Err(BuildError::BondTooLong {
                    bond: k,
                    length: r as f64,
                    r0: cfg.fene.r0 as f64,
                });
            }
            s.bonds[k] = Bond {
                a: a as u32,
                b: c as u32,
            };
        }
        for k in 0..self.nc {
            let c = s.chains[k];
            let first = index(c.first).ok_or(BuildError::BadChain { chain: k })?;
            let last = first + c.len as usize;
            if c.len == 0 || last > n || ids[last - 1] != c.first + (c.len - 1) {
                return Err(BuildError::BadChain { chain: k });
            }
            s.chains[k] = Chain {
                first: first as u32,
                len: c.len,
            };
        }
        let View { run, st, sc } = self.s;
        *st.counts = Counts {
            step,
            n,
            nb: self.nb,
            nc: self.nc,
        };
        run.clear();
        // Cleared, so there is room for one.
        let _ = run.push(Run {
            params: self.params,
            grid: self.grid,
            since: None,
            reflections: 0,
        });
        let run = &mut run[0];
        let mut sim = Sim { run, st, sc };
        match forces {
            Some(f) => {
                sim.st.force[..n].copy_from_slice(f);
                sim.refresh_density()?;
            }
            None => sim.initial_forces()?,
        }
        Ok(sim)
    }

    /// Permute all per-particle arrays into increasing id order (stable for equal
    /// ids), using `order` as the permutation.
    fn sort_by_id(&mut self) {
        let n = self.n;
        let (s, order) = (&mut self.s.st, &mut *self.s.sc.order);
        for (k, o) in order[..n].iter_mut().enumerate() {
            *o = k as u32;
        }
        let ids = &s.id[..n];
        order[..n].sort_unstable_by_key(|&k| (ids[k as usize], k));
        // Apply new[j] = old[order[j]] cycle by cycle.
        for i in 0..n {
            if order[i] as usize == i {
                continue;
            }
            let mut j = i;
            loop {
                let k = order[j] as usize;
                order[j] = j as u32;
                if k == i {
                    break;
                }
                s.id.swap(j, k);
                s.kind.swap(j, k);
                s.pos.swap(j, k);
                s.vel.swap(j, k);
                j = k;
            }
        }
    }
}

/// Check the particles against the walls: fluid particles between the wall surfaces,
/// wall particles in a wall moving with it.
fn check_walls(
    w: &crate::Walls,
    id: &[u32],
    kind: &[u8],
    pos: &[Vec3],
    vel: &[Vec3],
) -> Result<(), BuildError> {
    for i in 0..id.len() {
        let y = pos[i].y;
        let inside = y >= w.lo && y < w.hi;
        let rule = if kind[i] != w.kind {
            (!inside).then_some("a fluid particle inside a wall: allowed walls.lo <= y < walls.hi")
        } else if inside {
            Some("a wall particle between the walls: allowed y < walls.lo or y >= walls.hi")
        } else {
            let u = if y < w.lo { w.u_lo } else { w.u_hi };
            (vel[i] != Vec3::new(u, 0.0, 0.0))
                .then_some("a wall particle not moving with its wall: allowed velocity (u, 0, 0) of walls.u_lo or walls.u_hi")
        };
        if let Some(rule) = rule {
            return Err(BuildError::Wall { id: id[i], rule });
        }
    }
    Ok(())
}

impl<S: Storage> StoreInner<S> {
    /// The simulation last built in this store, where it was left: `None` if none
    /// was built, or building failed, since the store was last borrowed by a
    /// [`crate::Builder`].
    pub fn sim(&mut self) -> Option<Sim<'_>> {
        let View { run, st, sc } = self.view();
        run.first_mut().map(|run| Sim { run, st, sc })
    }
}

/// A running simulation over fixed storage. Particles are held in increasing id
/// order. It borrows its store ([`crate::StoreInner`]), which keeps everything the
/// simulation is: dropping a `Sim` loses nothing, [`crate::StoreInner::sim`] finds
/// it again where it was left.
#[derive(Debug)]
pub struct Sim<'a> {
    pub(crate) run: &'a mut Run,
    pub(crate) st: StateView<'a>,
    pub(crate) sc: ScratchView<'a>,
}

impl<'a> Sim<'a> {
    fn initial_forces(&mut self) -> Result<(), crate::StepError> {
        let step = self.st.counts.step;
        let shear = self.shearing_at(step);
        let (mut input, mut w) = split(&self.st, &mut self.sc, Eval::Current);
        input.shear = shear;
        pairs::forces(
            &self.run.params,
            &self.run.grid,
            input,
            &mut w,
            step,
            &mut Serial,
        )?;
        let n = self.len();
        pairs::gather(
            &mut Serial,
            &self.sc.force_next[..n],
            &self.sc.slot[..n],
            &mut self.st.force[..n],
        );
        Ok(())
    }

    fn current(&self) -> Input<'_> {
        let Counts { n, nb, .. } = *self.st.counts;
        Input {
            id: &self.st.id[..n],
            kind: &self.st.kind[..n],
            pos: &self.st.pos[..n],
            vel: &self.st.vel[..n],
            bonds: &self.st.bonds[..nb],
            shear: self.shearing_at(self.step_count()),
        }
    }

    /// The sliding images of Lees-Edwards shear at step `step` (at its time,
    /// [`Sim::time_of`]); `None` without shear.
    pub fn shearing_at(&self, step: u64) -> Option<crate::cells::Shearing> {
        let c = self.run.params.config();
        c.shear
            .map(|le| crate::cells::Shearing::at(le.gamma_dot, &c.box_len, self.time_of(step)))
    }

    /// Minimum-image separation `r_i - r_j` of the current state, across the sliding
    /// boundary under shear.
    pub fn min_image(&self, d: Vec3) -> Vec3 {
        let len = self.run.params.config().box_len;
        min_image_sheared(self.shearing_at(self.step_count()).as_ref(), d, &len)
    }

    /// Visit every interacting pair of the current state with its total SDPD pair
    /// force on `i` (pressure, friction with the current velocities, and the noise
    /// of the current step, identical to the step's draws) as `f(i, j, r_ij, f_ij)`.
    pub fn for_each_pair_force(&self, f: impl FnMut(usize, usize, &Vec3, &Vec3)) {
        let n = self.len();
        let sc = &self.sc;
        let d = pairs::Dens {
            pterm: &sc.pterm[..n],
            inv_d: &sc.inv_d[..n],
            bins: crate::cells::Bins::first(
                n,
                [sc.near_x, sc.near_y, sc.near_z],
                sc.order,
                sc.cell_start,
            ),
        };
        let step = self.step_count();
        pairs::pair_forces(&self.run.params, &self.run.grid, self.current(), d, step, f);
    }

    /// Visit every bond of the current state with its FENE force on `a` as
    /// `f(a, b, r_ab, f_ab)`.
    pub fn for_each_bond_force(&self, f: impl FnMut(usize, usize, &Vec3, &Vec3)) {
        // Bonds of a built or stepped state are shorter than R0.
        let _ = pairs::bond_forces(&self.run.params, self.current(), self.step_count(), f);
    }

    /// Recompute densities (and the cell list) for the current positions.
    pub(crate) fn refresh_density(&mut self) -> Result<(), crate::StepError> {
        let step = self.st.counts.step;
        let shear = self.shearing_at(step);
        let (mut input, mut w) = split(&self.st, &mut self.sc, Eval::Current);
        input.shear = shear;
        pairs::density(
            &self.run.params,
            &self.run.grid,
            input,
            &mut w,
            step,
            &mut Serial,
        )
    }

    /// The parameters.
    pub fn params(&self) -> &Params {
        &self.run.params
    }

    /// How many times a fluid particle was reflected at a wall since the simulation
    /// was built ([`crate::Walls`]); 0 without walls.
    pub fn wall_reflections(&self) -> u64 {
        self.run.reflections
    }

    /// Replace the parameters of a running simulation (temperature, viscosity, body
    /// force, time step, noise, ...). The dimension, box and cell grid must stay the
    /// same and every kind in use must keep a mass; forces are recomputed at the
    /// current step with the new parameters. A new time step applies from the
    /// current step on: [`Sim::time`] goes on from the time reached.
    pub fn set_params(&mut self, params: Params) -> Result<(), BuildError> {
        let (old, new) = (self.run.params.config(), params.config());
        if new.dim != old.dim || new.box_len != old.box_len || params.grid() != self.run.grid {
            return Err(BuildError::Param(crate::ParamError::OutOfRange {
                field: "support",
                value: new.support as f64,
                allowed: "the same dimension, box and cell grid as the running simulation",
            }));
        }
        for (&id, &kind) in self.ids().iter().zip(self.kinds()) {
            if kind >= new.kinds {
                return Err(BuildError::UnknownKind { id, kind });
            }
        }
        let keep = *self.run;
        if new.dt != old.dt {
            self.run.since = Some((self.step_count(), self.time()));
        }
        self.run.params = params;
        if let Err(e) = self.initial_forces() {
            *self.run = keep;
            self.initial_forces()?;
            return Err(e.into());
        }
        Ok(())
    }

    /// The cell grid.
    pub fn grid(&self) -> &CellGrid {
        &self.run.grid
    }

    /// Steps taken (the step counter of the current state).
    pub fn step_count(&self) -> u64 {
        self.st.counts.step
    }

    /// Simulation time: `step * dt` while `dt` is the one the simulation was built
    /// (or resumed) with; after [`Sim::set_params`] changed `dt` at step `s0` and time
    /// `t0`, `t0 + (step - s0) * dt`.
    ///
    /// ```
    /// # #[cfg(feature = "alloc")] {
    /// use sdpd::{Config, HeapStore, Params, scene::Lattice};
    /// let mut cfg = Config::reduced(9);
    /// cfg.dt = 0.01;
    /// let lattice = Lattice::solvent([9, 9, 9], 1.0, 0.05);
    /// let params = Params::new(&cfg).unwrap();
    /// let mut store = HeapStore::new(lattice.sizes(params.cells()));
    /// let mut sim = lattice.build(params, store.view(), cfg.kt).unwrap();
    /// sim.run(4).unwrap();
    /// assert_eq!(sim.time(), 4.0 * 0.01);
    /// cfg.dt = 0.005;
    /// sim.set_params(Params::new(&cfg).unwrap()).unwrap();
    /// sim.run(2).unwrap();
    /// assert_eq!(sim.time(), 4.0 * 0.01 + 2.0 * 0.005);
    /// # }
    /// ```
    pub fn time(&self) -> Real {
        self.time_of(self.step_count())
    }

    /// The time of step `step` at or after the last change of `dt` ([`Sim::time`]).
    pub fn time_of(&self, step: u64) -> Real {
        let dt = self.run.params.config().dt;
        match self.run.since {
            None => step as Real * dt,
            Some((s0, t0)) => t0 + (step - s0) as Real * dt,
        }
    }

    /// Number of particles.
    pub fn len(&self) -> usize {
        self.st.counts.n
    }

    /// Whether the simulation holds no particle.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Particle ids, increasing.
    pub fn ids(&self) -> &[u32] {
        &self.st.id[..self.len()]
    }

    /// Particle kinds.
    pub fn kinds(&self) -> &[u8] {
        &self.st.kind[..self.len()]
    }

    /// Positions, inside `[0, L)` per axis.
    pub fn positions(&self) -> &[Vec3] {
        &self.st.pos[..self.len()]
    }

    /// Velocities.
    pub fn velocities(&self) -> &[Vec3] {
        &self.st.vel[..self.len()]
    }

    /// Total forces of the current state (what a checkpoint must save).
    pub fn forces(&self) -> &[Vec3] {
        &self.st.force[..self.len()]
    }

    /// Number densities `d_i` of the current state.
    pub fn densities(&self) -> &[Real] {
        &self.sc.dens[..self.len()]
    }

    /// Bonds, as storage indices.
    pub fn bonds(&self) -> &[Bond] {
        &self.st.bonds[..self.st.counts.nb]
    }

    /// Chains, as storage index of the first bead and length.
    pub fn chains(&self) -> &[Chain] {
        &self.st.chains[..self.st.counts.nc]
    }

    /// Mass of particle `i`.
    #[inline]
    pub fn mass(&self, i: usize) -> Real {
        self.run.params.config().masses[self.st.kind[i] as usize]
    }

    /// Largest speed of any particle.
    pub fn max_speed(&self) -> Real {
        let mut v2: Real = 0.0;
        for v in self.velocities() {
            v2 = math::max(v2, v.norm_squared());
        }
        math::sqrt(v2)
    }

    /// Longest bond length.
    pub fn max_bond_length(&self) -> Real {
        let pos = self.positions();
        let mut r2: Real = 0.0;
        for b in self.bonds() {
            r2 = math::max(
                r2,
                self.min_image(pos[b.a as usize] - pos[b.b as usize])
                    .norm_squared(),
            );
        }
        math::sqrt(r2)
    }

    /// The time-step limits of the current state: `|v|max` its largest speed, the
    /// longest bond its longest bond ([`Params::limits`]).
    pub fn limits(&self) -> Limits {
        self.params()
            .limits(self.max_speed(), self.max_bond_length())
    }

    /// The `|v|max` of the limits at the start of a run: the fastest particle (the
    /// thermal speeds of a built state) plus the peak of the flow that will develop
    /// ([`crate::analytic::flow_speed`]).
    pub fn start_speed(&self) -> Real {
        self.max_speed() + crate::analytic::flow_speed(self.params())
    }

    /// The time-step limits at the start of a run: `|v|max` from
    /// [`Sim::start_speed`], the longest bond of the current state.
    pub fn start_limits(&self) -> Limits {
        self.params()
            .limits(self.start_speed(), self.max_bond_length())
    }

    /// The 64-bit state hash (see [`crate::hash`]).
    pub fn state_hash(&self) -> u64 {
        crate::hash::state_hash(
            self.step_count(),
            self.ids(),
            self.positions(),
            self.velocities(),
        )
    }
}
