//! The static cell list against a brute-force pair search, over random boxes and
//! positions in 2D and 3D.

use proptest::prelude::*;
use sdpd::cells::{Bins, CellGrid, Near, NearMut, min_image};
use sdpd::exec::Serial;
use sdpd::{Real, Vec3};

fn brute(pos: &[Vec3], len: &[Real; 3], rc: Real) -> Vec<(usize, usize, Vec3)> {
    let mut out = Vec::new();
    for i in 0..pos.len() {
        for j in i + 1..pos.len() {
            let r = min_image(pos[i] - pos[j], len);
            if r.norm_squared() < rc * rc {
                out.push((i, j, r));
            }
        }
    }
    out
}

fn near_mut(near: &mut [Vec<f32>; 3]) -> NearMut<'_> {
    let [x, y, z] = near;
    NearMut { x, y, z }
}

fn bins<'a>(near: &'a [Vec<f32>; 3], order: &'a [u32], start: &'a [u32]) -> Bins<'a> {
    let [x, y, z] = near;
    Bins {
        near: Near { x, y, z },
        order,
        start,
    }
}

/// The arrays of one serial binning of `pos` on `grid`.
fn bin(grid: &CellGrid, pos: &[Vec3]) -> ([Vec<f32>; 3], Vec<u32>, Vec<u32>, Vec<u32>) {
    let n = pos.len();
    let mut near = [vec![0.0f32; n], vec![0.0f32; n], vec![0.0f32; n]];
    let (mut order, mut slot) = (vec![0u32; n], vec![0u32; n]);
    let mut start = vec![0u32; grid.cells()];
    let near_mut = near_mut(&mut near);
    grid.bin(
        &mut Serial,
        pos,
        near_mut,
        &mut slot,
        &mut order,
        &mut start,
    );
    (near, order, slot, start)
}

fn check(dim: u8, len: [Real; 3], rc: Real, pos: &[Vec3]) {
    let grid = CellGrid::new(dim, len, rc);
    let (near, order, slot, start) = bin(&grid, pos);
    let cell_of: Vec<usize> = pos.iter().map(|p| grid.cell_of(p)).collect();
    // Binning is a stable counting sort: cells in order, particles increasing.
    for w in order.windows(2) {
        let (a, b) = (w[0] as usize, w[1] as usize);
        assert!(cell_of[a] < cell_of[b] || (cell_of[a] == cell_of[b] && a < b));
    }
    // Each particle's slot is the inverse of the order.
    for (i, &k) in slot.iter().enumerate() {
        assert_eq!(order[k as usize] as usize, i);
    }
    let mut found = Vec::new();
    // The f32 copy is the position of each slot, in cell order.
    for (k, &i) in order.iter().enumerate() {
        let p = pos[i as usize];
        let got = [near[0][k], near[1][k], near[2][k]];
        assert_eq!(got, [p.x as f32, p.y as f32, p.z as f32]);
    }
    let bins = bins(&near, &order, &start);
    grid.for_each_pair(pos, bins, rc, |i, j, r, r2| {
        assert!((r.norm_squared() - r2).abs() <= 1e-12 * r2.max(1.0));
        let (a, b, r) = if i < j { (i, j, r) } else { (j, i, -r) };
        found.push((a, b, r));
    });
    let mut expect = brute(pos, &len, rc);
    // Pairs within rounding of the cutoff may fall either way (the cell list and the
    // minimum image round the periodic shift differently): compare the rest exactly.
    let tol: Real = if sdpd_tests::SINGLE { 1e-4 } else { 1e-10 };
    let inner = |p: &(usize, usize, Vec3)| p.2.norm_squared() < rc * rc * (1.0 - tol);
    found.retain(inner);
    expect.retain(inner);
    found.sort_by_key(|p| (p.0, p.1));
    expect.sort_by_key(|p| (p.0, p.1));
    assert_eq!(found.len(), expect.len(), "pair count");
    for (f, e) in found.iter().zip(&expect) {
        assert_eq!((f.0, f.1), (e.0, e.1));
        let eps: Real = if sdpd_tests::SINGLE { 1e-4 } else { 1e-9 };
        assert!(
            (f.2 - e.2).norm() < eps * (1.0 + len[0] + len[1] + len[2]),
            "separation {f:?} vs {e:?}"
        );
    }
}

fn scenario(dim: u8) -> impl Strategy<Value = ([Real; 3], Real, Vec<Vec3>)> {
    (
        1.0..3.0f64,
        3usize..7,
        3usize..7,
        3usize..7,
        0.0..0.99f64,
        0usize..120,
    )
        .prop_flat_map(move |(rc, nx, ny, nz, extra, n)| {
            let rc = rc as Real;
            // Cells at least rc wide, at least 3 per axis, box not a multiple of rc.
            let l = |k: usize| (k as Real + extra as Real) * rc;
            let len = [l(nx), l(ny), if dim == 3 { l(nz) } else { 1.0 }];
            let p = (0.0..1.0f64, 0.0..1.0f64, 0.0..1.0f64).prop_map(move |(x, y, z)| {
                Vec3::new(
                    x as Real * len[0] * 0.999_999,
                    y as Real * len[1] * 0.999_999,
                    if dim == 3 {
                        z as Real * len[2] * 0.999_999
                    } else {
                        0.0
                    },
                )
            });
            (Just(len), Just(rc), proptest::collection::vec(p, n))
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]
    #[test]
    fn cell_list_matches_brute_force_3d((len, rc, pos) in scenario(3)) {
        check(3, len, rc, &pos);
    }

    #[test]
    fn cell_list_matches_brute_force_2d((len, rc, pos) in scenario(2)) {
        check(2, len, rc, &pos);
    }
}

#[test]
fn particles_on_cell_faces_and_box_edges() {
    // Exactly on cell boundaries and at the last representable coordinate.
    let len = [9.0, 9.0, 9.0];
    let mut pos = Vec::new();
    for &x in &[0.0, 3.0, 6.0, 8.999_999] {
        for &y in &[0.0, 2.999_999, 6.0] {
            pos.push(Vec3::new(x, y, 9.0 - 1e-9));
            pos.push(Vec3::new(x, y, 0.0));
        }
    }
    check(3, len, 3.0, &pos);
}

#[test]
fn pairs_at_the_cutoff_are_decided_by_the_exact_test() {
    // In a box of 1000 the f32 copy the scans pre-test on errs by ~3e-5, far more
    // than these pairs' distance from the cutoff: the candidate test must let all of
    // them through, and the exact test alone decide (no shift inside the box, so the
    // pair separation is pos[i] - pos[j] exactly).
    let len: [Real; 3] = [1000.0, 1000.0, 1000.0];
    let rc: Real = 2.5;
    let gap: Real = if sdpd_tests::SINGLE { 1e-6 } else { 1e-12 };
    let mut pos = Vec::new();
    let mut k = 0u32;
    for a in 0..12 {
        for b in 0..12 {
            for c in 0..12 {
                // Centres 80 apart, well inside the box; partner on a direction that
                // varies with k, just inside or just outside the cutoff.
                let centre = Vec3::new(
                    20.0 + 80.0 * a as Real + 0.37 * k as Real % 7.0,
                    20.0 + 80.0 * b as Real,
                    20.0 + 80.0 * c as Real,
                );
                let t = k as Real * 0.618;
                let u = Vec3::new(t.cos() * 0.6, t.sin() * 0.6, 0.8).normalize();
                let r = if k.is_multiple_of(2) {
                    rc * (1.0 - gap)
                } else {
                    rc * (1.0 + gap)
                };
                pos.push(centre);
                pos.push(centre + u * r);
                k += 1;
            }
        }
    }
    let grid = CellGrid::new(3, len, rc);
    let n = pos.len();
    let (near, order, _, start) = bin(&grid, &pos);
    let bins = bins(&near, &order, &start);
    let mut found = Vec::new();
    grid.for_each_pair(&pos, bins, rc, |i, j, r, r2| {
        assert_eq!(r2, r.norm_squared());
        found.push((i.min(j), i.max(j)));
    });
    found.sort();
    let expect: Vec<(usize, usize)> = (0..n / 2)
        .map(|p| (2 * p, 2 * p + 1))
        .filter(|&(i, j)| (pos[i] - pos[j]).norm_squared() < rc * rc)
        .collect();
    assert!(expect.len() > 800, "{} pairs inside", expect.len());
    assert_eq!(found, expect);
}

#[test]
fn dense_cells_span_several_scan_blocks() {
    // About 60 particles a cell: a scan segment of one to three cells holds from
    // under 32 to well over 128 candidates, so the candidate test's partial and
    // whole 32-slot chunks, its two-particle groups and its one-particle scans of
    // long segments in 128-slot pieces all occur (a lost or repeated mask bit shows
    // as a pair count or pair mismatch).
    let mut uniform = xorshift(0x2545_f491_4f6c_dd1d);
    for (dim, n) in [(3u8, 1700usize), (2, 600)] {
        let len: [Real; 3] = [3.3, 3.2, if dim == 3 { 3.1 } else { 1.0 }];
        check(dim, len, 1.0, &scatter(dim, len, n, &mut uniform));
    }
}

/// A uniform deviate in [0, 1) from a xorshift64 stream seeded with `seed`.
fn xorshift(mut seed: u64) -> impl FnMut() -> Real {
    move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as Real / (1u64 << 53) as Real
    }
}

/// `n` positions uniform in the box `len` (z = 0 in 2D).
fn scatter(dim: u8, len: [Real; 3], n: usize, uniform: &mut impl FnMut() -> Real) -> Vec<Vec3> {
    (0..n)
        .map(|_| {
            let (x, y) = (uniform() * len[0], uniform() * len[1]);
            let z = if dim == 3 { uniform() * len[2] } else { 0.0 };
            Vec3::new(x, y, z)
        })
        .collect()
}

/// The cell of each slot after a binning.
fn slot_cells(start: &[u32], n: usize) -> Vec<usize> {
    let mut cell = vec![0; n];
    for c in 0..start.len() {
        let end = start.get(c + 1).map_or(n, |&s| s as usize);
        for k in start[c] as usize..end {
            cell[k] = c;
        }
    }
    cell
}

#[test]
fn a_pair_reaches_only_its_first_cells_layer_and_the_next() {
    // Dense random particles, so that every pair of neighbouring cells has pairs
    // within the cutoff: the second cell of every pair the scan finds lies in the
    // first cell's layer along x or the next one (the first after the last), which
    // is what fixes the order of the additions (sdpd::exec), and every such layer
    // pair occurs.
    let mut uniform = xorshift(0x9e37_79b9_7f4a_7c15);
    for (dim, shape) in [
        (3u8, [6usize, 5, 4]),
        (3, [3, 3, 3]),
        (3, [4, 7, 3]),
        (2, [6, 5, 1]),
    ] {
        let len = [shape[0] as Real, shape[1] as Real, shape[2] as Real];
        let grid = CellGrid::new(dim, len, 1.0);
        let nc = grid.cells();
        let layers = grid.layers();
        assert_eq!(layers, shape[0]);
        assert_eq!(nc % layers, 0);
        let per = nc / layers;
        let n = 60 * nc;
        let pos = scatter(dim, len, n, &mut uniform);
        let (near, order, _, start) = bin(&grid, &pos);
        let cell = slot_cells(&start, n);
        let bins = bins(&near, &order, &start);
        let mut seen = vec![[false; 2]; layers];
        grid.for_each_pair_in(0..nc, &pos, bins, 1.0, |a, b, i, j, _, _| {
            // The layer of a slot's cell is that of its position.
            let x = |k: usize, p: usize| {
                let l = cell[k] / per;
                assert_eq!(l, (pos[p].x * (layers as Real / len[0])) as usize);
                l
            };
            let (la, lb) = (x(a, i), x(b, j));
            let step = (lb + layers - la) % layers;
            assert!(step <= 1, "{shape:?}: pair from layer {la} to layer {lb}");
            seen[la][step] = true;
        });
        assert!(seen.iter().all(|s| s[0] && s[1]), "{shape:?}: {seen:?}");
    }
}
