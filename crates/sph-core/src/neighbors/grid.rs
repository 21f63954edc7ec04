//! The cell grid of the default neighbour search: points binned into cubic cells by a counting
//! sort, their coordinates and radii copied in cell order.

use crate::math::{Real, Vec3};
use rayon::prelude::*;

/// A uniform grid of cubic cells over the points' bounding box, the points sorted by cell (a
/// counting sort, stable, so the order inside a cell is ascending index) with their coordinates
/// copied in that order. Cells are numbered x fastest, so the cells `ix0..=ix1` of one `(iy, iz)`
/// row are one contiguous run of sorted points.
pub(super) struct Grid {
    /// Lowest corner of the bounding box (m).
    pub lo: Vec3,
    /// Cell edge (m).
    pub cell: Real,
    /// Cells along x, y, z.
    pub dims: [usize; 3],
    /// Start of each cell's points in the sorted order (`cells + 1` entries).
    pub start: Vec<u32>,
    /// Point indices in cell order.
    pub id: Vec<u32>,
    /// Their coordinates and squared search radii `[x, y, z, R^2]`, in cell order (one load per
    /// candidate).
    pub xs: Vec<[Real; 4]>,
}

/// Cells per smallest search radius: a finer grid scans less volume outside the search sphere,
/// at the price of more cell runs per query.
const CELLS_PER_RADIUS: Real = 2.0;

/// At most this many cells per point (a few far outliers must not make the grid huge).
const MAX_CELLS_PER_POINT: usize = 8;

impl Grid {
    /// The grid of points `x` with squared search radii `rad2`.
    pub fn new(x: &[Vec3], rad2: &[Real]) -> Grid {
        let n = x.len();
        let (lo, hi) = x
            .par_iter()
            .fold(
                || (Vec3::repeat(Real::INFINITY), Vec3::repeat(Real::NEG_INFINITY)),
                |(lo, hi), p| (lo.inf(p), hi.sup(p)),
            )
            .reduce(
                || (Vec3::repeat(Real::INFINITY), Vec3::repeat(Real::NEG_INFINITY)),
                |a, b| (a.0.inf(&b.0), a.1.sup(&b.1)),
            );
        let r_min = rad2.iter().cloned().fold(Real::INFINITY, Real::min).sqrt();
        let ext = hi - lo;
        let mut cell = (r_min / CELLS_PER_RADIUS).max(ext.max() * 1e-6).max(Real::MIN_POSITIVE);
        let cap = (MAX_CELLS_PER_POINT * n).max(1 << 16);
        let count_cells = |c: Real| (0..3).map(|d| (ext[d] / c) as usize + 1).fold(1usize, |a, k| a.saturating_mul(k));
        while count_cells(cell) > cap {
            cell *= 1.25;
        }
        let dims = [(ext.x / cell) as usize + 1, (ext.y / cell) as usize + 1, (ext.z / cell) as usize + 1];
        let cells = dims[0] * dims[1] * dims[2];
        let mut g = Grid { lo, cell, dims, start: Vec::new(), id: Vec::new(), xs: Vec::new() };
        let key: Vec<u32> = x.par_iter().map(|p| g.cell_of(p) as u32).collect();
        let mut start = vec![0u32; cells + 1];
        for &k in &key {
            start[k as usize + 1] += 1;
        }
        for c in 0..cells {
            start[c + 1] += start[c];
        }
        let mut fill = start.clone();
        let mut id = vec![0u32; n];
        for (i, &k) in key.iter().enumerate() {
            let f = &mut fill[k as usize];
            id[*f as usize] = i as u32;
            *f += 1;
        }
        drop((key, fill));
        g.xs = id
            .par_iter()
            .map(|&i| {
                let (p, r2) = (x[i as usize], rad2[i as usize]);
                [p.x, p.y, p.z, r2]
            })
            .collect();
        g.start = start;
        g.id = id;
        g
    }

    /// Cell coordinate of `v` along `d` (clamped to the grid).
    #[inline]
    pub fn coord(&self, v: Real, d: usize) -> usize {
        let k = ((v - self.lo[d]) / self.cell).floor();
        if k <= 0.0 {
            0
        } else {
            (k as usize).min(self.dims[d] - 1)
        }
    }

    /// Cell index of point `p`.
    #[inline]
    fn cell_of(&self, p: &Vec3) -> usize {
        (self.coord(p.z, 2) * self.dims[1] + self.coord(p.y, 1)) * self.dims[0] + self.coord(p.x, 0)
    }
}
