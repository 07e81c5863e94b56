//! The pair passes of the SDPD force field (paper Eq. 1-5 with the corrections of the model
//! reference): summation density, equation of state, pressure, viscous friction
//! and thermal noise per pair, FENE bonds and the body force.
//!
//! With `F_ij = -W'(r)/r`, `e = r_ij/r` and `v_ij = v_i - v_j`, the pair force on `i` is
//!
//! ```text
//! (p_i/d_i^2 + p_j/d_j^2) F r_ij                 pressure
//! - friction(v_ij) + R_ij                        viscous friction and noise, by variant:
//!   paper, full      -gamma v_ij,  gamma = eta (1/d_i^2 + 1/d_j^2) F
//!   espanol-revenga  -gamma_ER (v_ij + e (e.v_ij)),  gamma_ER = a F/(d_i d_j),
//!                    a = 2 eta (D+2)/(D+3)  (5 eta/3 in 3D)
//!   central          -b e (e.v_ij),  b = (D+2) eta (1/d_i^2 + 1/d_j^2) F
//! ```
//!
//! and `-` the same on `j`. Every pair term is antisymmetric, so the total momentum
//! changes only by the body force. The noise `R_ij` is the impulse of
//! [`crate::noise`] divided by `dt`. In 2D the `espanol-revenga` coefficient
//! `a = 8 eta/5` gives shear viscosity `eta` and bulk viscosity `2 eta/5`.

use crate::cells::{Bins, CellGrid, NearMut, Shearing, min_image_sheared};
use crate::error::{Quantity, StepError};
use crate::exec::{PairPass, Runner};
use crate::fene::Bond;
use crate::noise::{NoiseVariant, Shape, StepKey, TAG_PAIR};
use crate::params::{BodyForce, Params};
use crate::{Real, Vec3, math};
use core::convert::Infallible;

/// Mutable per-particle work arrays of one force evaluation: the forces in slot
/// order, the densities in particle order, `1/d` and `p/d^2` in slot order.
pub(crate) struct Work<'s> {
    pub force: &'s mut [Vec3],
    pub dens: &'s mut [Real],
    pub inv_d: &'s mut [Real],
    pub pterm: &'s mut [Real],
    pub bin: Binning<'s>,
}

/// The arrays of one binning ([`CellGrid::bin`]), to fill.
pub(crate) struct Binning<'s> {
    pub near_x: &'s mut [f32],
    pub near_y: &'s mut [f32],
    pub near_z: &'s mut [f32],
    pub order: &'s mut [u32],
    pub slot: &'s mut [u32],
    pub cell_start: &'s mut [u32],
}

impl Binning<'_> {
    /// The binning of the last [`CellGrid::bin`] over `n` particles.
    fn bins(&self, n: usize) -> Bins<'_> {
        Bins::first(
            n,
            [self.near_x, self.near_y, self.near_z],
            self.order,
            self.cell_start,
        )
    }
}

/// Read-only particle state of one force evaluation.
#[derive(Clone, Copy)]
pub(crate) struct Input<'s> {
    pub id: &'s [u32],
    pub kind: &'s [u8],
    pub pos: &'s [Vec3],
    pub vel: &'s [Vec3],
    pub bonds: &'s [Bond],
    /// The sliding images at the evaluation's time, under Lees-Edwards shear.
    pub shear: Option<Shearing>,
}

/// The density pass: `W(r_ij)` of every pair within the support.
struct DensityPass<'s> {
    p: &'s Params,
    grid: &'s CellGrid,
    pos: &'s [Vec3],
    bins: Bins<'s>,
}

impl PairPass for DensityPass<'_> {
    type Value = Real;
    type Acc = Real;

    fn cells(&self) -> usize {
        self.grid.cells()
    }

    fn first_slot(&self, c: usize) -> usize {
        first_slot(self.grid, &self.bins, self.pos.len(), c)
    }

    fn layers(&self) -> usize {
        self.grid.layers()
    }

    #[inline(always)]
    fn visit<I: Iterator<Item = usize>, F: FnMut(usize, usize, Real)>(
        &self,
        cells: I,
        mut emit: F,
    ) {
        let k = self.p.kernel();
        let support = k.support();
        self.grid
            .for_each_pair_in(cells, self.pos, self.bins, support, |a, b, _, _, _, r2| {
                emit(a, b, k.w(math::sqrt(r2)))
            });
    }

    #[inline(always)]
    fn add_first(acc: &mut Real, v: Real) {
        *acc += v;
    }

    #[inline(always)]
    fn add_second(acc: &mut Real, v: Real) {
        *acc += v;
    }
}

/// The first slot of cell `c` (`n` from the last cell on: the storage may hold
/// more cell slots than the grid has cells).
fn first_slot(grid: &CellGrid, bins: &Bins<'_>, n: usize, c: usize) -> usize {
    if c < grid.cells() {
        bins.start[c] as usize
    } else {
        n
    }
}

/// Move values from slot order to particle order: `to[i] = from[slot[i]]`, in
/// `runner`'s chunks of `to` (each item a copy).
pub(crate) fn gather<T: Copy + Send + Sync, R: Runner>(
    runner: &mut R,
    from: &[T],
    slot: &[u32],
    to: &mut [T],
) {
    let Ok(()) = runner.for_chunks(to, |first, part| {
        for (k, t) in part.iter_mut().enumerate() {
            *t = from[slot[first + k] as usize];
        }
        Ok::<(), Infallible>(())
    });
}

/// Set every value of `vals` to `v`.
fn fill<T: Copy + Send + Sync, R: Runner>(runner: &mut R, vals: &mut [T], v: T) {
    let Ok(()) = runner.for_chunks(vals, |_, part| {
        part.fill(v);
        Ok::<(), Infallible>(())
    });
}

/// Bin the particles and compute densities (in particle order), `1/d` and `p/d^2`
/// (in slot order: the order of the binning, which the force pass reads); clear the
/// force accumulators `w.force` (slot order) for the force pass.
pub(crate) fn density<R: Runner>(
    p: &Params,
    grid: &CellGrid,
    st: Input<'_>,
    w: &mut Work<'_>,
    step: u64,
    runner: &mut R,
) -> Result<(), StepError> {
    let n = st.pos.len();
    let near = NearMut {
        x: w.bin.near_x,
        y: w.bin.near_y,
        z: w.bin.near_z,
    };
    grid.bin(
        runner,
        st.pos,
        near,
        w.bin.slot,
        w.bin.order,
        w.bin.cell_start,
    );
    // The sums accumulate in `pterm`, slot by slot, which then receives p/d^2.
    let sums = &mut w.pterm[..n];
    fill(runner, sums, p.kernel().w(0.0));
    let pass = DensityPass {
        p,
        grid,
        pos: st.pos,
        bins: w.bin.bins(n),
    };
    runner.run(&pass, sums);
    if let Some(sh) = st.shear {
        // The pairs across the sliding boundary, after all others, in one order.
        let k = p.kernel();
        let bins = w.bin.bins(n);
        grid.for_each_crossing_pair(st.pos, bins, k.support(), &sh, |a, b, _, _, _, r2| {
            let v = k.w(math::sqrt(r2));
            sums[a] += v;
            sums[b] += v;
        });
    }
    let (order, slot) = (&*w.bin.order, &*w.bin.slot);
    gather(runner, sums, slot, &mut w.dens[..n]);
    let cfg = p.config();
    // The same round clears the force accumulators (slot order) for the force pass.
    let out = (&mut w.inv_d[..n], (&mut w.pterm[..n], &mut w.force[..n]));
    let bad = runner.for_chunks(out, |first, (inv_d, (pterm, force))| {
        force.fill(Vec3::zeros());
        for (k, (io, po)) in inv_d.iter_mut().zip(pterm).enumerate() {
            let d = *po;
            let i = order[first + k] as usize;
            let inv = 1.0 / d;
            let pr = cfg.eos.pressure(cfg.masses[st.kind[i] as usize] * d);
            *io = inv;
            *po = pr * inv * inv;
            if !(d.is_finite() && d > 0.0 && po.is_finite()) {
                return Err(());
            }
        }
        Ok(())
    });
    if bad.is_err() {
        // Report the first particle, in particle order, that fails.
        for (i, &d) in w.dens[..n].iter().enumerate() {
            let inv = 1.0 / d;
            let pr = cfg.eos.pressure(cfg.masses[st.kind[i] as usize] * d);
            let particle = st.id[i];
            if !d.is_finite() || (d > 0.0 && !(pr * inv * inv).is_finite()) {
                return Err(StepError::NonFinite {
                    step,
                    particle,
                    quantity: Quantity::Density,
                });
            } else if d <= 0.0 {
                return Err(StepError::DensityNotPositive {
                    step,
                    particle,
                    value: d as f64,
                });
            }
        }
    }
    Ok(())
}

/// What a pair pass visits besides plain pairs, as a const parameter of the pair
/// loop: nothing, the pairs across a sliding boundary, or pairs next to walls whose
/// friction extrapolates the fluid's velocity into the wall ([`crate::Walls`]).
const PLAIN: u8 = 0;
const CROSS: u8 = 1;
const WALLS: u8 = 2;

/// Friction form, as a const parameter of the pair loop.
const MORRIS: u8 = 0;
const ER: u8 = 1;
const CENTRAL: u8 = 2;

/// Compute densities and all forces at `step` for the state `st`. The forces are
/// left in `w.force` in slot order (the pair sums, then the bonds and the body
/// force, as each particle would receive them in its own order); [`gather`] with
/// `w.bin.slot` moves them to particle order.
pub(crate) fn forces<R: Runner>(
    p: &Params,
    grid: &CellGrid,
    st: Input<'_>,
    w: &mut Work<'_>,
    step: u64,
    runner: &mut R,
) -> Result<(), StepError> {
    density(p, grid, st, w, step, runner)?;
    let n = st.pos.len();
    let force = &mut *w.force;
    let dens = Dens {
        pterm: w.pterm,
        inv_d: w.inv_d,
        bins: w.bin.bins(n),
    };
    let pass = ForcePass {
        p,
        grid,
        st,
        d: dens,
        step,
    };
    runner.run(&pass, &mut force[..n]);
    if st.shear.is_some() {
        // The pairs across the sliding boundary, after all others, in one order.
        pair_forces_by::<CROSS, _>(&pass, 0..0, |a, b, _, _, _, f| {
            force[a] += *f;
            force[b] -= *f;
        });
    }
    let (order, slot) = (&w.bin.order[..n], &w.bin.slot[..n]);
    if !st.bonds.is_empty() {
        bonds(p, st, force, slot, step)?;
    }
    body(p, st, force, order);
    let finite = |f: &Vec3| f.x.is_finite() && f.y.is_finite() && f.z.is_finite();
    let bad = runner.for_chunks(&force[..n], |_, part| {
        if part.iter().all(finite) {
            Ok(())
        } else {
            Err(())
        }
    });
    if bad.is_err() {
        // Report the first particle, in particle order, that fails.
        if let Some(i) = (0..n).find(|&i| !finite(&force[slot[i] as usize])) {
            return Err(StepError::NonFinite {
                step,
                particle: st.id[i],
                quantity: Quantity::Force,
            });
        }
    }
    Ok(())
}

/// `p/d^2` and `1/d` (slot order) and the binning of one evaluation, read-only.
#[derive(Clone, Copy)]
pub(crate) struct Dens<'s> {
    pub pterm: &'s [Real],
    pub inv_d: &'s [Real],
    pub bins: Bins<'s>,
}

/// The force pass: the total pair force of every pair within the support.
#[derive(Clone, Copy)]
struct ForcePass<'s> {
    p: &'s Params,
    grid: &'s CellGrid,
    st: Input<'s>,
    d: Dens<'s>,
    step: u64,
}

impl PairPass for ForcePass<'_> {
    type Value = Vec3;
    type Acc = Vec3;

    fn cells(&self) -> usize {
        self.grid.cells()
    }

    fn first_slot(&self, c: usize) -> usize {
        first_slot(self.grid, &self.d.bins, self.st.pos.len(), c)
    }

    fn layers(&self) -> usize {
        self.grid.layers()
    }

    #[inline(always)]
    fn visit<I: Iterator<Item = usize>, F: FnMut(usize, usize, Vec3)>(
        &self,
        cells: I,
        mut emit: F,
    ) {
        if self.p.extrapolates() {
            pair_forces_by::<WALLS, _>(self, cells, |a, b, _, _, _, f| emit(a, b, *f));
        } else {
            pair_forces_by::<PLAIN, _>(self, cells, |a, b, _, _, _, f| emit(a, b, *f));
        }
    }

    #[inline(always)]
    fn add_first(acc: &mut Vec3, v: Vec3) {
        *acc += v;
    }

    #[inline(always)]
    fn add_second(acc: &mut Vec3, v: Vec3) {
        *acc -= v;
    }
}

/// Visit every pair within the support with its total pair force on `i`
/// (pressure, friction and noise) as `sink(i, j, r_ij, f_ij)`; `-f_ij` acts on `j`.
/// Under shear, the pairs across the sliding boundary come last, `r_ij` to the
/// image of `j`.
pub(crate) fn pair_forces<S: FnMut(usize, usize, &Vec3, &Vec3)>(
    p: &Params,
    grid: &CellGrid,
    st: Input<'_>,
    d: Dens<'_>,
    step: u64,
    mut sink: S,
) {
    let pass = ForcePass {
        p,
        grid,
        st,
        d,
        step,
    };
    let mut sink = |_: usize, _: usize, i: usize, j: usize, r: &Vec3, f: &Vec3| sink(i, j, r, f);
    if p.extrapolates() {
        pair_forces_by::<WALLS, _>(&pass, 0..grid.cells(), &mut sink);
    } else {
        pair_forces_by::<PLAIN, _>(&pass, 0..grid.cells(), &mut sink);
    }
    if st.shear.is_some() {
        pair_forces_by::<CROSS, _>(&pass, 0..0, &mut sink);
    }
}

/// [`pair_forces`] for the pairs of `pass` whose first cell is one of `cells`
/// (`EDGE` = `PLAIN` or `WALLS`), or for the pairs across the sliding boundary
/// (`CROSS`, `cells` unused), as `sink(a, b, i, j, r_ij, f_ij)` with the slots `a`, `b` of
/// `i`, `j`.
#[inline(always)]
fn pair_forces_by<const EDGE: u8, S: FnMut(usize, usize, usize, usize, &Vec3, &Vec3)>(
    pass: &ForcePass<'_>,
    cells: impl Iterator<Item = usize>,
    sink: S,
) {
    if pass.p.config().dim == 3 {
        pairs_by::<true, EDGE, S>(pass, cells, sink)
    } else {
        pairs_by::<false, EDGE, S>(pass, cells, sink)
    }
}

/// [`pairs`] for the friction form and noise of the pass, in 3D or 2D (`D3`).
#[inline(always)]
fn pairs_by<const D3: bool, const EDGE: u8, S: FnMut(usize, usize, usize, usize, &Vec3, &Vec3)>(
    pass: &ForcePass<'_>,
    c: impl Iterator<Item = usize>,
    sink: S,
) {
    let noise = pass.p.config().kt > 0.0;
    match (pass.p.config().noise, noise) {
        (NoiseVariant::Paper | NoiseVariant::Full, false) => {
            pairs::<MORRIS, false, D3, EDGE, S>(pass, c, sink)
        }
        (NoiseVariant::Paper | NoiseVariant::Full, true) => {
            pairs::<MORRIS, true, D3, EDGE, S>(pass, c, sink)
        }
        (NoiseVariant::EspanolRevenga, false) => pairs::<ER, false, D3, EDGE, S>(pass, c, sink),
        (NoiseVariant::EspanolRevenga, true) => pairs::<ER, true, D3, EDGE, S>(pass, c, sink),
        (NoiseVariant::Central, false) => pairs::<CENTRAL, false, D3, EDGE, S>(pass, c, sink),
        (NoiseVariant::Central, true) => pairs::<CENTRAL, true, D3, EDGE, S>(pass, c, sink),
    }
}

/// The pair forces of the pass's pairs in `cells`, or (`CROSS`) across the sliding
/// boundary, where `j` is seen as its image above the box, moving `jump` faster;
/// with `WALLS`, fluid-wall pairs' friction (and so their noise) scaled by the
/// velocity extrapolation into the wall ([`wall_factor`]).
#[inline(always)]
fn pairs<
    const FRICTION: u8,
    const NOISE: bool,
    const D3: bool,
    const EDGE: u8,
    S: FnMut(usize, usize, usize, usize, &Vec3, &Vec3),
>(
    pass: &ForcePass<'_>,
    cells: impl Iterator<Item = usize>,
    mut sink: S,
) {
    let ForcePass {
        p,
        grid,
        st,
        d,
        step,
    } = *pass;
    let cfg = p.config();
    let k = p.kernel();
    // The dimension as a constant: the noise's third deviate is known to be drawn
    // (3D) or not (2D) where the code is compiled.
    let dim: u8 = if D3 { 3 } else { 2 };
    let dimr = dim as Real;
    let eta = cfg.eta;
    let er_a = 2.0 * eta * (dimr + 2.0) / (dimr + 3.0);
    let central_b = (dimr + 2.0) * eta;
    // Noise amplitude: sqrt(2 kT gamma / dt) times the covariance shape.
    let shape = Shape::new(cfg.noise, dim);
    let two_kt_dt = 2.0 * cfg.kt / cfg.dt;
    let key = StepKey::new(cfg.seed, TAG_PAIR, step);
    let normals = cfg.normals;
    let (pterm, inv_d) = (d.pterm, d.inv_d);
    let support = k.support();
    let shear = st.shear.unwrap_or(Shearing {
        offset: 0.0,
        jump: 0.0,
    });
    let jump = Vec3::new(shear.jump, 0.0, 0.0);
    let walls = cfg.walls.unwrap_or(crate::Walls {
        kind: u8::MAX,
        lo: 0.0,
        hi: 0.0,
        u_lo: 0.0,
        u_hi: 0.0,
        extrapolate: false,
        repulsion: 0.0,
    });
    let body = |sa, sb, i: usize, j: usize, rij: Vec3, r2| {
        let r = math::sqrt(r2);
        let (fk, sqrt_fk) = if NOISE {
            k.f_and_sqrt_f(r)
        } else {
            (k.f(r), 0.0)
        };
        // 1/r^2 for the projections on e = r_ij/r: e (e.v) = r_ij (r_ij.v)/r^2
        // (no projection for coincident particles).
        let inv_r2 = if r2 > 0.0 { 1.0 / r2 } else { 0.0 };
        let vij = if EDGE == CROSS {
            st.vel[i] - (st.vel[j] + jump)
        } else {
            st.vel[i] - st.vel[j]
        };
        let mut fij = rij * ((pterm[sa] + pterm[sb]) * fk);
        // The friction coefficient is `gamma = c F`, `c` from the densities.
        let mut c = match FRICTION {
            MORRIS => eta * (inv_d[sa] * inv_d[sa] + inv_d[sb] * inv_d[sb]),
            ER => er_a * inv_d[sa] * inv_d[sb],
            _ => central_b * (inv_d[sa] * inv_d[sa] + inv_d[sb] * inv_d[sb]),
        };
        if EDGE == WALLS {
            c *= wall_factor(&walls, st, i, j);
        }
        match FRICTION {
            MORRIS => fij -= vij * (c * fk),
            ER => fij -= (vij + rij * (rij.dot(&vij) * inv_r2)) * (c * fk),
            _ => fij -= rij * (c * fk * rij.dot(&vij) * inv_r2),
        }
        if NOISE {
            // Keyed by the particle indices, the ranks of the ids ([`crate::noise`]).
            let (a, b) = (i as u32, j as u32);
            let (lo, hi) = if a < b { (a, b) } else { (b, a) };
            let x = shape.sample_pair(&key, (lo, hi), normals, &rij, r, inv_r2);
            // sqrt(2 kT gamma / dt) = sqrt(2 kT c / dt) sqrt(F): the root of `c`
            // does not wait for `r`, and Lucy's sqrt(F) needs none. +X on the
            // lower id: which one that is is a coin flip in cell order, so the
            // sign is set without a branch.
            let amp = math::sqrt(two_kt_dt * c) * sqrt_fk;
            fij += x * math::negate_if(amp, b < a);
        }
        sink(sa, sb, i, j, &rij, &fij);
    };
    if EDGE == CROSS {
        grid.for_each_crossing_pair(st.pos, d.bins, support, &shear, body);
    } else {
        grid.for_each_pair_in(cells, st.pos, d.bins, support, body);
    }
}

/// The largest factor of the wall extrapolation (Morris, Fox & Zhu 1997).
const BETA_MAX: Real = 1.5;

/// The factor on the friction of a pair of a fluid particle `a` and a wall particle
/// `b` (either way round; 1 for any other pair): the wall particle is given the
/// velocity that extrapolates the fluid's, relative to the wall, linearly through
/// zero at the wall surface, `v_b = v_w - (d_b/d_a)(v_a - v_w)` with `d_a`, `d_b`
/// their distances from the surface, so that the pair's relative velocity is
/// `beta (v_a - v_w)`, `beta = min(1.5, 1 + d_b/d_a)` (1.5 for a fluid particle at
/// or beyond the surface). Scaling the friction coefficient by `beta` scales the
/// noise's variance with it, so the pair keeps its fluctuation-dissipation balance.
#[inline(always)]
fn wall_factor(w: &crate::Walls, st: Input<'_>, i: usize, j: usize) -> Real {
    let (wi, wj) = (st.kind[i] == w.kind, st.kind[j] == w.kind);
    if wi == wj {
        return 1.0;
    }
    let (a, b) = if wj { (i, j) } else { (j, i) };
    let (ya, yb) = (st.pos[a].y, st.pos[b].y);
    let (da, db) = if yb < w.lo {
        (ya - w.lo, w.lo - yb)
    } else {
        (w.hi - ya, yb - w.hi)
    };
    if da > 0.0 {
        math::min(BETA_MAX, 1.0 + db / da)
    } else {
        BETA_MAX
    }
}

/// Add the bond forces to `force` (slot order, `slot` the slot of each particle).
fn bonds(
    p: &Params,
    st: Input<'_>,
    force: &mut [Vec3],
    slot: &[u32],
    step: u64,
) -> Result<(), StepError> {
    bond_forces(p, st, step, |a, c, _, f| {
        force[slot[a] as usize] += *f;
        force[slot[c] as usize] -= *f;
    })
}

/// Visit every FENE bond `(a, b)` with `r_ab` and the force on `a` as
/// `sink(a, b, r_ab, f_ab)`; fails at the first bond at or beyond `R0`.
pub(crate) fn bond_forces<S: FnMut(usize, usize, &Vec3, &Vec3)>(
    p: &Params,
    st: Input<'_>,
    step: u64,
    mut sink: S,
) -> Result<(), StepError> {
    let fene = p.config().fene;
    let len = p.config().box_len;
    for (k, b) in st.bonds.iter().enumerate() {
        let (a, c) = (b.a as usize, b.b as usize);
        let d = st.pos[a] - st.pos[c];
        let r = min_image_sheared(st.shear.as_ref(), d, &len);
        let r2 = r.norm_squared();
        match fene.force(&r, r2) {
            Some(f) => sink(a, c, &r, &f),
            None => {
                return Err(StepError::BondBroken {
                    step,
                    bond: k,
                    length: math::sqrt(r2) as f64,
                    r0: fene.r0 as f64,
                });
            }
        }
    }
    Ok(())
}

/// Add the body force to `force` (slot order, `order` the particle of each slot).
fn body(p: &Params, st: Input<'_>, force: &mut [Vec3], order: &[u32]) {
    let cfg = p.config();
    let slots = force.iter_mut().zip(order).map(|(f, &i)| (f, i as usize));
    match cfg.body {
        BodyForce::None => {}
        BodyForce::Constant(g) => {
            for (f, i) in slots {
                *f += g * cfg.masses[st.kind[i] as usize];
            }
        }
        BodyForce::ReversePoiseuille { g } => {
            let half = 0.5 * cfg.box_len[1];
            for (f, i) in slots {
                let mg = g * cfg.masses[st.kind[i] as usize];
                f.x += if st.pos[i].y < half { mg } else { -mg };
            }
        }
    }
    if let Some(w) = cfg.walls
        && w.repulsion > 0.0
    {
        wall_repulsion(&w, cfg.dx, st, force, order);
    }
}

/// Add the walls' repulsion ([`crate::Walls::repulsion`]) to the fluid particles
/// within half a lattice spacing of a wall surface (slot order, `order` the
/// particle of each slot).
fn wall_repulsion(w: &crate::Walls, dx: Real, st: Input<'_>, force: &mut [Vec3], order: &[u32]) {
    let reach = 0.5 * dx;
    for (f, &i) in force.iter_mut().zip(order) {
        let i = i as usize;
        if st.kind[i] == w.kind {
            continue;
        }
        let y = st.pos[i].y;
        let (d_lo, d_hi) = (y - w.lo, w.hi - y);
        if d_lo < reach {
            f.y += w.repulsion * (1.0 - d_lo / reach);
        } else if d_hi < reach {
            f.y -= w.repulsion * (1.0 - d_hi / reach);
        }
    }
}
