//! The queries of one build: the candidates of a row from either index, the rows of a chunk,
//! and the merge of the one-sided pairs into their rows.

use super::grid::Grid;
use super::{kd_tree, row_sort, QUERY_MARGIN};
use crate::math::{Real, Vec3};
use std::ops::Range;

/// The candidate index of one build.
pub(super) enum Index {
    /// The cell grid.
    Grid(Grid),
    /// kiddo's immutable kd-tree.
    Tree(kd_tree::Tree),
}

/// The index and the per-point data of one build.
pub(super) struct Query<'a> {
    /// The candidate index.
    pub index: &'a Index,
    /// The points.
    pub x: &'a [Vec3],
    /// Their squared search radii.
    pub rad2: &'a [Real],
    /// True when every radius is the same (no one-sided pairs).
    pub uniform: bool,
}

impl Query<'_> {
    /// Call `f(j, |x_ij|^2, R_j^2)` for every `j != i` with `|x_ij|^2 < R_i^2`, in the index's
    /// order (arbitrary: the callers sort).
    #[inline]
    pub fn for_each_candidate(&self, i: usize, mut f: impl FnMut(usize, Real, Real)) {
        match self.index {
            Index::Grid(g) => self.grid_candidates(g, i, f),
            Index::Tree(t) => t.for_each_candidate(self.x, i, self.rad2[i], |j, d2| f(j, d2, self.rad2[j])),
        }
    }

    /// [`Query::for_each_candidate`] on the cell grid.
    #[inline]
    fn grid_candidates(&self, g: &Grid, i: usize, mut f: impl FnMut(usize, Real, Real)) {
        scan_grid(g, self.x[i], self.rad2[i], |j, d2, r2j| {
            if j != i {
                f(j, d2, r2j)
            }
        });
    }

    /// Fill the rows `first..` of one chunk (at most `ends.len()` rows) into `buf` and `ends`, the
    /// rows outside `own` left empty, and push the one-sided pairs `(j, i)` with `j` in `own` into
    /// `extra`.
    pub fn fill_rows(
        &self,
        first: usize,
        buf: &mut Vec<u32>,
        ends: &mut [u32],
        own: &Range<usize>,
        extra: &mut Vec<u64>,
    ) {
        buf.clear();
        let mut scratch = Vec::new();
        for (k, end) in ends.iter_mut().enumerate() {
            let i = first + k;
            let start = buf.len();
            if own.contains(&i) {
                self.for_each_candidate(i, |j, d2, r2j| {
                    buf.push(j as u32);
                    if !self.uniform && own.contains(&j) && d2 >= r2j {
                        extra.push(((j as u64) << 32) | i as u64);
                    }
                });
            }
            row_sort::sort_row(&mut buf[start..], &mut scratch);
            *end = u32::try_from(buf.len()).expect("chunk of the neighbour list exceeds u32");
        }
        trim(buf);
    }
}

/// Call `f(k, |x - p_k|^2, R_k^2)` for every point `p_k` of the grid (`k` its index among the
/// grid's points) with `|x - p_k|^2 < r2`, in cell order. The scanned box is widened a little so
/// that rounding can never drop a point that the exact test keeps.
#[inline]
pub(super) fn scan_grid(g: &Grid, xi: Vec3, r2: Real, mut f: impl FnMut(usize, Real, Real)) {
    let reach = r2.sqrt() * (1.0 + QUERY_MARGIN);
    let reach2 = reach * reach;
    let c = g.cell;
    let (z0, z1) = (g.coord(xi.z - reach, 2), g.coord(xi.z + reach, 2));
    let (y0, y1) = (g.coord(xi.y - reach, 1), g.coord(xi.y + reach, 1));
    for iz in z0..=z1 {
        // Distance from xi to the slab of cell layer iz along z (0 inside).
        let zl = g.lo.z + iz as Real * c;
        let dz = (zl - xi.z).max(xi.z - (zl + c)).max(0.0);
        for iy in y0..=y1 {
            let yl = g.lo.y + iy as Real * c;
            let dy = (yl - xi.y).max(xi.y - (yl + c)).max(0.0);
            let dyz2 = dy * dy + dz * dz;
            if dyz2 > reach2 {
                continue;
            }
            let w = (reach2 - dyz2).sqrt() * (1.0 + QUERY_MARGIN);
            let (x0, x1) = (g.coord(xi.x - w, 0), g.coord(xi.x + w, 0));
            let row = (iz * g.dims[1] + iy) * g.dims[0];
            let (a, b) = (g.start[row + x0] as usize, g.start[row + x1 + 1] as usize);
            for k in a..b {
                let p = g.xs[k];
                // The brute force's distance, exactly, and symmetric in i and j.
                let d2 = (xi - Vec3::new(p[0], p[1], p[2])).norm_squared();
                if d2 < r2 {
                    f(g.id[k] as usize, d2, p[3]);
                }
            }
        }
    }
}

/// Merge the sorted one-sided additions `add` (keys `(j << 32) | i`, all rows `j` in this chunk)
/// into the sorted rows of the chunk starting at row `first`. An addition is never already in its
/// row (it failed that row's own test), so this is a plain merge.
pub(super) fn merge_chunk(first: usize, buf: &mut Vec<u32>, ends: &mut [u32], add: &[u64], scratch: &mut Vec<u32>) {
    scratch.clear();
    scratch.reserve(buf.len() + add.len());
    let mut a = 0;
    let mut start = 0;
    for (k, end) in ends.iter_mut().enumerate() {
        let row = &buf[start..*end as usize];
        start = *end as usize;
        let j = (first + k) as u64;
        let b0 = a;
        while a < add.len() && add[a] >> 32 == j {
            a += 1;
        }
        let extra = add[b0..a].iter().map(|k| *k as u32);
        let (mut p, mut e) = (0, extra.peekable());
        while p < row.len() {
            match e.peek() {
                Some(&w) if w < row[p] => {
                    scratch.push(w);
                    e.next();
                }
                _ => {
                    scratch.push(row[p]);
                    p += 1;
                }
            }
        }
        scratch.extend(e);
        *end = u32::try_from(scratch.len()).expect("chunk of the neighbour list exceeds u32");
    }
    std::mem::swap(buf, scratch);
    trim(buf);
}

/// Give back the growth slack of a chunk buffer (a pushed vector ends with up to twice the
/// capacity it needs; the lists are the largest arrays of a run). The next rebuild refills the
/// buffer in place and reallocates only if the chunk has grown.
pub(super) fn trim(buf: &mut Vec<u32>) {
    if buf.capacity() > buf.len() {
        buf.shrink_to_fit();
    }
}
