//! The static cell list: a periodic grid fixed at build time from the box and the
//! kernel support, re-binned every step by a stable counting sort into
//! preallocated arrays, and a half stencil that visits every pair once.
//!
//! Cells are at least as wide as the support, and at least 3 fit along every
//! periodic axis (checked by [`crate::Params::new`]), so the 26 (3D) or 8 (2D)
//! neighbours of a cell are distinct and each pair within the support lies in one
//! cell and one of its 13 (3D) or 4 (2D) forward neighbours, or in the same cell.

use crate::{Real, Vec3, math};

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
        }
    }

    /// Number of cells along each axis.
    pub fn shape(&self) -> [usize; 3] {
        self.n
    }

    /// Total number of cells.
    pub fn cells(&self) -> usize {
        self.n[0] * self.n[1] * self.n[2]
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
    /// are `order[start[c]..end(c)]` in increasing index. `cell_of` and `order` have
    /// one entry per particle (`pos.len()`), `start` one per cell.
    pub fn bin(&self, pos: &[Vec3], cell_of: &mut [u32], order: &mut [u32], start: &mut [u32]) {
        let nc = self.cells();
        let start = &mut start[..nc];
        start.fill(0);
        for (p, c) in pos.iter().zip(cell_of.iter_mut()) {
            let k = self.cell_of(p);
            *c = k as u32;
            start[k] += 1;
        }
        let mut acc = 0u32;
        for s in start.iter_mut() {
            let c = *s;
            *s = acc;
            acc += c;
        }
        // Place in increasing index: `start[c]` walks to the end of cell c, then is
        // restored by the shift below.
        for (i, &c) in cell_of[..pos.len()].iter().enumerate() {
            let s = &mut start[c as usize];
            order[*s as usize] = i as u32;
            *s += 1;
        }
        for c in (1..nc).rev() {
            start[c] = start[c - 1];
        }
        start[0] = 0;
    }

    /// Visit every pair `(i, j)` with `|r_ij| < cutoff` once, as
    /// `f(i, j, r_ij, r^2)` with `r_ij = r_i - r_j` (minimum image). Pairs come in a
    /// fixed order: cells in index order, the half stencil in the order above, and
    /// particles in the order of the last [`CellGrid::bin`].
    #[inline(always)]
    pub fn for_each_pair<F: FnMut(usize, usize, Vec3, Real)>(
        &self,
        pos: &[Vec3],
        order: &[u32],
        start: &[u32],
        cutoff: Real,
        f: F,
    ) {
        self.for_each_pair_in(0..self.cells(), pos, order, start, cutoff, f)
    }

    /// [`CellGrid::for_each_pair`] for the pairs whose first cell (the one the half
    /// stencil starts from) lies in `cells`, in the same order: visiting consecutive
    /// ranges one after the other visits exactly the pairs of the whole grid, in the
    /// whole grid's order.
    #[inline(always)]
    pub fn for_each_pair_in<F: FnMut(usize, usize, Vec3, Real)>(
        &self,
        cells: core::ops::Range<usize>,
        pos: &[Vec3],
        order: &[u32],
        start: &[u32],
        cutoff: Real,
        mut f: F,
    ) {
        let n = pos.len() as u32;
        let nc = self.cells();
        let rc2 = cutoff * cutoff;
        let stencil: &[[i32; 3]] = if self.dim == 3 { &STENCIL3 } else { &STENCIL2 };
        let end = |c: usize| if c + 1 < nc { start[c + 1] } else { n } as usize;
        let [nx, ny, nz] = self.n;
        let last = if cells.end < nc { cells.end } else { nc };
        for c in cells.start..last {
            let (ix, iy, iz) = (c / (ny * nz), (c / nz) % ny, c % nz);
            let cell = &order[start[c] as usize..end(c)];
            // Same cell: each unordered pair once.
            for (a, &i) in cell.iter().enumerate() {
                let pi = pos[i as usize];
                for &j in &cell[a + 1..] {
                    let rij = pi - pos[j as usize];
                    let r2 = rij.norm_squared();
                    if r2 < rc2 {
                        f(i as usize, j as usize, rij, r2);
                    }
                }
            }
            for o in stencil {
                let (jx, sx) = wrap(ix, o[0], nx, self.len[0]);
                let (jy, sy) = wrap(iy, o[1], ny, self.len[1]);
                let (jz, sz) = wrap(iz, o[2], nz, self.len[2]);
                let d = (jx * ny + jy) * nz + jz;
                // Periodic image of the neighbour cell as seen from cell c.
                let shift = Vec3::new(sx, sy, sz);
                let other = &order[start[d] as usize..end(d)];
                for &i in cell {
                    let pi = pos[i as usize] - shift;
                    for &j in other {
                        let rij = pi - pos[j as usize];
                        let r2 = rij.norm_squared();
                        if r2 < rc2 {
                            f(i as usize, j as usize, rij, r2);
                        }
                    }
                }
            }
        }
    }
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
