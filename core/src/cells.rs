//! The static cell list: a periodic grid fixed at build time from the box and the
//! kernel support, re-binned every step by a stable counting sort into
//! preallocated arrays, and a half stencil that visits every pair once.
//!
//! Cells are at least as wide as the support, and at least 3 fit along every
//! periodic axis (checked by [`crate::Params::new`]), so the 26 (3D) or 8 (2D)
//! neighbours of a cell are distinct and each pair within the support lies in one
//! cell and one of its 13 (3D) or 4 (2D) forward neighbours, or in the same cell.

use crate::exec::Runner;
use crate::{Real, Vec3, math};
use core::convert::Infallible;

/// The half stencil in 3D: offsets lexicographically after `(0, 0, 0)`.
const STENCIL3: [[i32; 3]; 13] = [
    [0, 0, 1],
    [0, 1, -1],
    [0, 1, 0],
    [0, 1, 1],
    [1, -1, -1],
    [1, -1, 0],
    [1, -1, 1],
    [1, 0, -1],
    [1, 0, 0],
    [1, 0, 1],
    [1, 1, -1],
    [1, 1, 0],
    [1, 1, 1],
];

/// The half stencil in 2D.
const STENCIL2: [[i32; 3]; 4] = [[0, 1, 0], [1, -1, 0], [1, 0, 0], [1, 1, 0]];

/// A fixed periodic grid of cells.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CellGrid {
    dim: u8,
    n: [usize; 3],
    len: [Real; 3],
    inv_width: [Real; 3],
    sheared: bool,
}

impl CellGrid {
    /// The grid for a periodic box of lengths `len` and a kernel support `support`:
    /// `floor(L / support)` cells per axis (1 along z in 2D). The caller guarantees at
    /// least 3 per periodic axis ([`crate::Params::new`] checks it).
    pub fn new(dim: u8, len: [Real; 3], support: Real) -> Self {
        let mut n = [1usize; 3];
        let mut inv_width = [0.0; 3];
        for a in 0..3 {
            if a < dim as usize {
                n[a] = math::floor(len[a] / support) as usize;
                if n[a] < 1 {
                    n[a] = 1;
                }
            }
            inv_width[a] = n[a] as Real / len[a];
        }
        CellGrid {
            dim,
            n,
            len,
            inv_width,
            sheared: false,
        }
    }

    /// The same grid with the y boundary sliding (Lees-Edwards) or not: a sliding
    /// grid's pair scans ([`CellGrid::for_each_pair_in`]) leave out the pairs across
    /// the y boundary, which [`CellGrid::for_each_crossing_pair`] visits. At least 4
    /// cells must lie along x ([`crate::Params::new`] checks it).
    pub fn with_shear(mut self, sheared: bool) -> Self {
        self.sheared = sheared;
        self
    }

    /// Whether the y boundary slides.
    pub fn sheared(&self) -> bool {
        self.sheared
    }

    /// Number of cells along each axis.
    pub fn shape(&self) -> [usize; 3] {
        self.n
    }

    /// Total number of cells.
    pub fn cells(&self) -> usize {
        self.n[0] * self.n[1] * self.n[2]
    }

    /// Number of layers of cells along the first axis. The cells of layer `x` are
    /// the consecutive indices `x m..(x + 1) m` with `m = cells() / layers()`, and the
    /// half stencil of a cell reaches only its own layer and the next one (the first
    /// layer after the last).
    pub fn layers(&self) -> usize {
        self.n[0]
    }

    /// Box lengths.
    pub fn box_len(&self) -> [Real; 3] {
        self.len
    }

    #[inline(always)]
    fn axis_index(&self, a: usize, x: Real) -> usize {
        let i = (x * self.inv_width[a]) as usize;
        if i >= self.n[a] { self.n[a] - 1 } else { i }
    }

    /// The cell of a position inside the box.
    #[inline(always)]
    pub fn cell_of(&self, p: &Vec3) -> usize {
        let ix = self.axis_index(0, p.x);
        let iy = self.axis_index(1, p.y);
        let iz = if self.dim == 3 {
            self.axis_index(2, p.z)
        } else {
            0
        };
        (ix * self.n[1] + iy) * self.n[2] + iz
    }

    /// Bin particles by a stable counting sort: afterwards the particles of cell `c`
    /// are `order[start[c]..end(c)]` in increasing index, `slot[i]` is the slot of
    /// particle `i` (`order[slot[i]] == i`), and `near.x[k]`, `near.y[k]`,
    /// `near.z[k]` are the coordinates of particle `order[k]` rounded to `f32` (the
    /// cell-ordered copy the pair scans test candidates on). `near`, `slot` and
    /// `order` have one entry per particle (`pos.len()`) or more, `start` one per
    /// cell. The cells of the particles and the `f32` copy are computed item by item
    /// in `runner`'s chunks; only the counting and placing run in one piece.
    pub fn bin<R: Runner>(
        &self,
        runner: &mut R,
        pos: &[Vec3],
        near: NearMut<'_>,
        slot: &mut [u32],
        order: &mut [u32],
        start: &mut [u32],
    ) {
        let n = pos.len();
        let (slot, order) = (&mut slot[..n], &mut order[..n]);
        // Each particle's cell, in `slot` until the placing below turns it into
        // the particle's slot.
        let Ok(()) = runner.for_chunks(&mut *slot, |first, cells| {
            for (k, c) in cells.iter_mut().enumerate() {
                *c = self.cell_of(&pos[first + k]) as u32;
            }
            Ok::<(), Infallible>(())
        });
        let nc = self.cells();
        let start = &mut start[..nc];
        start.fill(0);
        for &c in slot.iter() {
            start[c as usize] += 1;
        }
        let mut acc = 0u32;
        for s in start.iter_mut() {
            let c = *s;
            *s = acc;
            acc += c;
        }
        // Place in increasing index: `start[c]` walks to the end of cell c, then is
        // restored by the shift below.
        for (i, s) in slot.iter_mut().enumerate() {
            let at = &mut start[*s as usize];
            order[*at as usize] = i as u32;
            *s = *at;
            *at += 1;
        }
        for c in (1..nc).rev() {
            start[c] = start[c - 1];
        }
        start[0] = 0;
        let order = &*order;
        let near = (&mut near.x[..n], (&mut near.y[..n], &mut near.z[..n]));
        let Ok(()) = runner.for_chunks(near, |first, (x, (y, z))| {
            for (k, ((x, y), z)) in x.iter_mut().zip(y).zip(z).enumerate() {
                let p = &pos[order[first + k] as usize];
                (*x, *y, *z) = (p.x as f32, p.y as f32, p.z as f32);
            }
            Ok::<(), Infallible>(())
        });
    }

    /// Visit every pair `(i, j)` with `|r_ij| < cutoff` once, as
    /// `f(i, j, r_ij, r^2)` with `r_ij = r_i - r_j` (minimum image). Pairs come in a
    /// fixed order: cells in index order, the half stencil in the order above, and
    /// particles in the order of the last [`CellGrid::bin`], whose `near`, `order`
    /// and `start` these are.
    #[inline(always)]
    pub fn for_each_pair<F: FnMut(usize, usize, Vec3, Real)>(
        &self,
        pos: &[Vec3],
        bins: Bins<'_>,
        cutoff: Real,
        mut f: F,
    ) {
        self.for_each_pair_in(0..self.cells(), pos, bins, cutoff, |_, _, i, j, r, r2| {
            f(i, j, r, r2)
        })
    }

    /// [`CellGrid::for_each_pair`] for the pairs whose first cell (the one the half
    /// stencil starts from) lies in `cells`, in the same order, as
    /// `f(a, b, i, j, r_ij, r^2)` with the slots `a`, `b` of particles `i`, `j`.
    /// Visiting consecutive ranges one after the other visits exactly the pairs of
    /// the whole grid, in the whole grid's order.
    ///
    /// Candidates are tested in two stages: branch-free on the cell-ordered `f32`
    /// copy with the cutoff widened by a bound on its rounding error, then exactly,
    /// on `pos`, for the few that pass. The exact test alone decides, so the pairs
    /// and their `r_ij` are those of a scan of `pos` alone, bit for bit. The first
    /// stage tests a segment's candidates for `G` particles of the cell at once
    /// (into bit masks, by `masks`); their pairs are then visited particle by
    /// particle, lowest slot first, the order of one particle at a time.
    #[inline(always)]
    pub fn for_each_pair_in<F: FnMut(usize, usize, usize, usize, Vec3, Real)>(
        &self,
        cells: impl Iterator<Item = usize>,
        pos: &[Vec3],
        bins: Bins<'_>,
        cutoff: Real,
        mut f: F,
    ) {
        let Bins { near, order, start } = bins;
        let n = pos.len() as u32;
        let nc = self.cells();
        let rc2 = cutoff * cutoff;
        let wide2 = self.widened2(cutoff);
        let stencil: &[[i32; 3]] = if self.dim == 3 { &STENCIL3 } else { &STENCIL2 };
        let end = |c: usize| if c + 1 < nc { start[c + 1] } else { n } as usize;
        let [nx, ny, nz] = self.n;
        for c in cells.take_while(|&c| c < nc) {
            let (ix, iy, iz) = (c / (ny * nz), (c / nz) % ny, c % nz);
            let (c0, c1) = (start[c] as usize, end(c));
            if c0 == c1 {
                continue;
            }
            // Segment 0 is the cell itself (each unordered pair once: slots after
            // `a`), then the half stencil, each neighbour cell joined to the segment
            // before it when its slots follow on under the same shift (a row of cells
            // along the last axis is one scan). The pairs, and the order in which each
            // particle meets them, are those of one cell at a time.
            let mut segs = [(0usize, 0usize, [0.0 as Real; 3]); 14];
            segs[0] = (c0, c1, [0.0; 3]);
            let mut count = 1;
            for o in stencil {
                // Under shear, pairs across the y boundary are the crossing pass's.
                if self.sheared && ((o[1] > 0 && iy + 1 == ny) || (o[1] < 0 && iy == 0)) {
                    continue;
                }
                let (jx, sx) = wrap(ix, o[0], nx, self.len[0]);
                let (jy, sy) = wrap(iy, o[1], ny, self.len[1]);
                let (jz, sz) = wrap(iz, o[2], nz, self.len[2]);
                let d = (jx * ny + jy) * nz + jz;
                let (d0, d1, shift) = (start[d] as usize, end(d), [sx, sy, sz]);
                let last = &mut segs[count - 1];
                if d0 == last.1 && shift == last.2 {
                    last.1 = d1;
                } else {
                    segs[count] = (d0, d1, shift);
                    count += 1;
                }
            }
            // One loop over the segments, so `f` is inlined at one site.
            for (s, &(d0, d1, shift)) in segs[..count].iter().enumerate() {
                if d0 == d1 {
                    continue;
                }
                // Periodic image of the neighbour cell as seen from cell c (a zero
                // shift leaves a position unchanged).
                let shift = Vec3::new(shift[0], shift[1], shift[2]);
                let shift32 = [shift.x as f32, shift.y as f32, shift.z as f32];
                // Particle `a`'s candidates start at `from` (past `a` in its own cell);
                // `more`: `from` continues `a`'s scan past its first 2 BLOCK slots (a
                // segment that long is scanned one particle at a time).
                let q_at = |k: usize| {
                    [
                        near.x[k] - shift32[0],
                        near.y[k] - shift32[1],
                        near.z[k] - shift32[2],
                    ]
                };
                let start_of = |a: usize| if s == 0 { a + 1 } else { d0 };
                let mut a = c0;
                let mut from = start_of(a);
                let mut more = false;
                while a < c1 {
                    // (particle slot, first candidate slot, masks), for `group` particles.
                    let mut items = [(0usize, 0usize, [0u64; 2]); G];
                    let group;
                    if !more && a + G <= c1 && d1 - from <= 2 * BLOCK {
                        let mut q = [[0.0f32; 3]; G];
                        for g in 0..G {
                            q[g] = q_at(a + g);
                        }
                        let mut m = masks::<G>(q, near, from..d1, wide2);
                        if s == 0 {
                            // Slots a + 1 .. a + g are particle a + g itself and the
                            // ones before it in the cell.
                            for g in 1..G {
                                m[g][0] &= !((1u64 << g) - 1);
                            }
                        }
                        for g in 0..G {
                            items[g] = (a + g, from, m[g]);
                        }
                        group = G;
                        a += G;
                        from = start_of(a);
                    } else {
                        let stop = if d1 - from > 2 * BLOCK {
                            from + 2 * BLOCK
                        } else {
                            d1
                        };
                        items[0] = (a, from, masks::<1>([q_at(a)], near, from..stop, wide2)[0]);
                        group = 1;
                        more = stop < d1;
                        if more {
                            from = stop;
                        } else {
                            a += 1;
                            from = start_of(a);
                        }
                    }
                    for &(pa, base, m) in &items[..group] {
                        let i = order[pa] as usize;
                        let pi = pos[i] - shift;
                        for (w, &mw) in m.iter().enumerate() {
                            let mut mw = mw;
                            while mw != 0 {
                                let b = base + w * BLOCK + mw.trailing_zeros() as usize;
                                mw &= mw - 1;
                                let j = order[b] as usize;
                                let rij = pi - pos[j];
                                let r2 = rij.norm_squared();
                                if r2 < rc2 {
                                    f(pa, b, i, j, rij, r2);
                                }
                            }
                        }
                    }
                }
            }
        }
    }

    /// Visit every pair `(i, j)` within `cutoff` across the sliding y boundary of a
    /// sheared grid once, as `f(a, b, i, j, r_ij, r^2)`: `i` in the top row of cells,
    /// `j` in the bottom row seen in the image above the box (`r_ij = r_i - r_j -
    /// (delta, Ly, 0)`, up to whole periods along x and z; its velocity is `v_j +
    /// jump`). Pairs come in a fixed order: top cells in index order, the four image
    /// cells along x that can reach each (from the lowest), the three along z, then
    /// slots in bin order. Visits nothing on a grid that does not slide.
    pub fn for_each_crossing_pair<F: FnMut(usize, usize, usize, usize, Vec3, Real)>(
        &self,
        pos: &[Vec3],
        bins: Bins<'_>,
        cutoff: Real,
        sh: &Shearing,
        mut f: F,
    ) {
        if !self.sheared {
            return;
        }
        let Bins { order, start, .. } = bins;
        let n = pos.len() as u32;
        let nc = self.cells();
        let rc2 = cutoff * cutoff;
        let end = |c: usize| if c + 1 < nc { start[c + 1] } else { n } as usize;
        let [nx, ny, nz] = self.n;
        let width = self.len[0] / nx as Real;
        // The image row is displaced by `s` cells along x.
        let s = sh.offset / width;
        let zs: &[i32] = if self.dim == 3 { &[-1, 0, 1] } else { &[0] };
        for ix in 0..nx {
            // Image cells k reach cell ix when ix - 2 - s < k < ix + 2 - s: four
            // from the first (three when s is whole, the fourth then out of reach).
            let k0 = math::floor(ix as Real - 1.0 - s) as i64;
            for iz in 0..nz {
                let c = (ix * ny + ny - 1) * nz + iz;
                let (c0, c1) = (start[c] as usize, end(c));
                if c0 == c1 {
                    continue;
                }
                for k in k0..k0 + 4 {
                    let jx = (k % nx as i64 + nx as i64) % nx as i64;
                    let sx = sh.offset + (k - jx) as Real / nx as Real * self.len[0];
                    for &oz in zs {
                        let (jz, sz) = wrap(iz, oz, nz, self.len[2]);
                        let d = (jx as usize * ny) * nz + jz;
                        let shift = Vec3::new(sx, self.len[1], sz);
                        for a in c0..c1 {
                            let i = order[a] as usize;
                            let pi = pos[i] - shift;
                            for b in start[d] as usize..end(d) {
                                let j = order[b] as usize;
                                let rij = pi - pos[j];
                                let r2 = rij.norm_squared();
                                if r2 < rc2 {
                                    f(a, b, i, j, rij, r2);
                                }
                            }
                        }
                    }
                }
            }
        }
    }

    /// The squared cutoff of the `f32` candidate test: `cutoff` widened by more than
    /// the rounding error of an `f32` separation in this box. Positions lie in
    /// `[0, L)` and shifts are `0` or `±L`, so each of the three roundings (two
    /// coordinates and the shift) and the two subtractions errs by at most
    /// `2 L_max 2^-24` per axis; `16 sqrt(3) L_max 2^-24` bounds the error of the
    /// length with room to spare, and the relative slack covers the squaring.
    fn widened2(&self, cutoff: Real) -> f32 {
        let mut lmax: Real = 0.0;
        for a in 0..self.dim as usize {
            if self.len[a] > lmax {
                lmax = self.len[a];
            }
        }
        let margin = 16.0 * 1.75 * lmax / 16_777_216.0;
        let w = (cutoff + margin) as f32;
        w * w * (1.0 + 1.0 / 1_048_576.0)
    }
}

/// The cell-ordered `f32` coordinates a pair scan tests candidates on, one array
/// per axis (so the distance test runs in SIMD lanes).
#[derive(Clone, Copy, Debug)]
pub struct Near<'s> {
    /// x of each slot.
    pub x: &'s [f32],
    /// y of each slot.
    pub y: &'s [f32],
    /// z of each slot.
    pub z: &'s [f32],
}

/// [`Near`], to fill.
#[derive(Debug)]
pub struct NearMut<'s> {
    /// x of each slot.
    pub x: &'s mut [f32],
    /// y of each slot.
    pub y: &'s mut [f32],
    /// z of each slot.
    pub z: &'s mut [f32],
}

/// The binning of one evaluation ([`CellGrid::bin`]): the `f32` positions in cell
/// order, the cell order (storage index per slot) and each cell's first slot.
#[derive(Clone, Copy, Debug)]
pub struct Bins<'s> {
    /// `f32` coordinates of each slot.
    pub near: Near<'s>,
    /// Storage index of each slot.
    pub order: &'s [u32],
    /// First slot of each cell.
    pub start: &'s [u32],
}

impl<'s> Bins<'s> {
    /// The binning of the first `n` slots of the given arrays (`near` as x, y, z).
    pub(crate) fn first(
        n: usize,
        near: [&'s [f32]; 3],
        order: &'s [u32],
        start: &'s [u32],
    ) -> Self {
        Bins {
            near: Near {
                x: &near[0][..n],
                y: &near[1][..n],
                z: &near[2][..n],
            },
            order: &order[..n],
            start,
        }
    }
}

/// Candidates tested per block: one bit each in a `u64` mask.
const BLOCK: usize = 64;

/// Particles of a cell whose candidates are tested together: each candidate's
/// coordinates are loaded once for both (2 measured best: 3 and 4 run short of
/// registers).
const G: usize = 2;

/// `BIT[t] = 1 << t`: the mask bit of lane `t` of a half block, as a table so that
/// the candidate test builds the mask in SIMD lanes (compare, and, or).
const BIT: [u32; 32] = {
    let mut b = [0u32; 32];
    let mut i = 0;
    while i < 32 {
        b[i] = 1 << i;
        i += 1;
    }
    b
};

/// The candidate masks of the slots `range` (at most `2 BLOCK`) for `G` particles
/// at `q`: bit `t` of block `w` set when slot `range.start + 64 w + t` lies within
/// `sqrt(wide2)` of the particle. One loop over the coordinate arrays per 32 slots,
/// which compiles to packed subtractions, products, compares and or-reductions
/// (`BIT` turns a lane's compare into its bit), without a branch per candidate.
#[inline(always)]
fn masks<const G: usize>(
    q: [[f32; 3]; G],
    near: Near<'_>,
    range: core::ops::Range<usize>,
    wide2: f32,
) -> [[u64; 2]; G] {
    let mut out = [[0u64; 2]; G];
    let mut k = range.start;
    let mut w = 0;
    while k < range.end {
        let stop = if range.end - k > 32 {
            k + 32
        } else {
            range.end
        };
        let n = stop - k;
        let (xs, ys, zs, bit) = (
            &near.x[k..stop],
            &near.y[k..stop],
            &near.z[k..stop],
            &BIT[..n],
        );
        let mut m = [0u32; G];
        for t in 0..n {
            let (x, y, z) = (xs[t], ys[t], zs[t]);
            for g in 0..G {
                let (dx, dy, dz) = (q[g][0] - x, q[g][1] - y, q[g][2] - z);
                let r2 = dx * dx + dy * dy + dz * dz;
                m[g] |= 0u32.wrapping_sub((r2 < wide2) as u32) & bit[t];
            }
        }
        for g in 0..G {
            out[g][w / 2] |= (m[g] as u64) << (32 * (w % 2));
        }
        w += 1;
        k = stop;
    }
    out
}

/// Neighbour index along one axis and the shift of its periodic image.
#[inline(always)]
fn wrap(i: usize, o: i32, n: usize, len: Real) -> (usize, Real) {
    let j = i as i64 + o as i64;
    if j < 0 {
        ((j + n as i64) as usize, -len)
    } else if j >= n as i64 {
        ((j - n as i64) as usize, len)
    } else {
        (j as usize, 0.0)
    }
}

/// The sliding images of Lees-Edwards shear at one instant: the image above the box
/// is displaced by `offset` (in `[0, Lx)`) along x and moves at `jump` (`gamma_dot
/// Ly`) along x; the image below by the opposite.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Shearing {
    /// Displacement along x of the image above, in `[0, Lx)`.
    pub offset: Real,
    /// Velocity along x of the image above relative to the box.
    pub jump: Real,
}

impl Shearing {
    /// The images at time `t` for shear rate `gamma_dot` in a box `len`:
    /// `offset = gamma_dot Ly t` modulo `Lx`.
    pub fn at(gamma_dot: Real, len: &[Real; 3], t: Real) -> Self {
        let jump = gamma_dot * len[1];
        Shearing {
            offset: wrap_coord(jump * t, len[0]),
            jump,
        }
    }

    /// Minimum-image separation across the sliding boundary: `d = r_i - r_j` with
    /// `|d_y| > Ly/2` means `j`'s image above (or below) is nearer, displaced along x
    /// by the offset; then the usual minimum image along x and z.
    #[inline]
    pub fn min_image(&self, mut d: Vec3, len: &[Real; 3]) -> Vec3 {
        let crossed = if d.y > 0.5 * len[1] {
            d.y -= len[1];
            d.x -= self.offset;
            true
        } else if d.y < -0.5 * len[1] {
            d.y += len[1];
            d.x += self.offset;
            true
        } else {
            false
        };
        if crossed {
            // The offset can take d_x beyond one period.
            d.x -= len[0] * math::round(d.x / len[0]);
        }
        min_image(d, len)
    }
}

/// Minimum-image separation `d = r_i - r_j`, across the sliding boundary when
/// `shear` is given: the one rule the builder, the observers and the bonds share.
#[inline]
pub fn min_image_sheared(shear: Option<&Shearing>, d: Vec3, len: &[Real; 3]) -> Vec3 {
    match shear {
        Some(sh) => sh.min_image(d, len),
        None => min_image(d, len),
    }
}

/// Minimum-image separation in a periodic box whose positions lie in `[0, L)`.
#[inline(always)]
pub fn min_image(mut d: Vec3, len: &[Real; 3]) -> Vec3 {
    for a in 0..3 {
        let l = len[a];
        if d[a] > 0.5 * l {
            d[a] -= l;
        } else if d[a] < -0.5 * l {
            d[a] += l;
        }
    }
    d
}

/// Wrap one coordinate into `[0, L)`.
#[inline(always)]
pub fn wrap_coord(x: Real, l: Real) -> Real {
    let mut y = x;
    if y >= l {
        y -= l;
        if y >= l {
            y -= l * math::floor(y / l);
        }
    } else if y < 0.0 {
        y += l;
        if y < 0.0 {
            y -= l * math::floor(y / l);
        }
    }
    // Rounding can land exactly on L.
    if y >= l { 0.0 } else { y }
}
