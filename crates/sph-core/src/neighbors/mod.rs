//! Neighbour search on a uniform cell grid, into a compressed-sparse-row list with a Verlet skin
//! (the list is rebuilt only when particles have moved or `h` has grown by more than the skin
//! allows). A brute-force search is kept for tests.
//!
//! Pair rule: `j` is a neighbour of `i` when `|x_ij| < R_i` or `|x_ij| < R_j`, with
//! `R_k = SUPPORT h_k + skin`: symmetric, so every pair that can interact (`|x_ij| < SUPPORT h_ij`
//! with `h_ij = (h_i + h_j)/2`) is listed on both sides. Each row is sorted, which makes every sum
//! over neighbours independent of the number of threads.
//!
//! **Search.** The points are binned into cubic cells of half the smallest search radius (a
//! counting sort, coordinates copied in cell order). A query scans, for every `(y, z)` row of cells
//! that the sphere of radius `R_i` reaches, the one contiguous run of cells that the sphere's
//! chord covers along `x`, and keeps the points with `|x_ij|^2 < R_i^2` in exactly the brute
//! force's arithmetic. This replaced kiddo's immutable kd-tree (its radius queries, one recursion
//! and one growing result vector per point, took about half of a rebuild).
//!
//! **Build.** The rows are stored in chunks of [`CHUNK_ROWS`] consecutive rows, one buffer per
//! chunk, so that every chunk is filled by one rayon task without a shared write cursor, the
//! buffers of the previous list are reused (no allocation per row or per rebuild once the sizes
//! have settled) and no second copy of the list is ever made. Each row is the grid query of its
//! own radius `R_i`, sorted. With
//! unequal radii the rule also lists `i` in row `j` when `R_j <= |x_ij| < R_i`: those "one-sided"
//! pairs are recognised during the queries (both radii are known there), collected, sorted as
//! `(j, i)` keys and merged into the rows of `j`, chunk by chunk in parallel; there are few of them
//! when `h` varies smoothly.
//!
//! **Searches.** The candidates of a row come from one of two interchangeable indexes, chosen by
//! `[sph] neighbour_search` ([`NeighbourSearch`]): the cell grid above (the default) or kiddo's
//! immutable kd-tree ([`kd_tree`], the paper's tree search). Both apply the same exact test in the
//! same arithmetic and everything after the candidates (rows sorted, one-sided pairs, chunks) is
//! shared, so the lists, and hence the runs, are bit-identical with either search.

pub mod kd_tree;
pub mod row_sort;

use crate::math::{Real, Vec3};
use rayon::prelude::*;
use serde::Deserialize;

/// Which index finds the neighbour candidates (`[sph] neighbour_search`). The lists are the same
/// with either.
#[derive(Clone, Copy, Debug, Deserialize, Default, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum NeighbourSearch {
    /// Uniform cell grid (the default, faster).
    #[default]
    CellGrid,
    /// kiddo's immutable kd-tree with radius queries.
    KdTree,
}

impl NeighbourSearch {
    /// The name used in scenario files and by `sph plan`.
    pub fn name(self) -> &'static str {
        match self {
            NeighbourSearch::CellGrid => "cell_grid",
            NeighbourSearch::KdTree => "kd_tree",
        }
    }
}

/// Rows per storage chunk (one rayon task each).
pub const CHUNK_ROWS: usize = 1024;

/// Relative widening of the scanned cells, so that rounding can never drop a candidate that the
/// exact test `|x_ij|^2 < R^2` keeps.
const QUERY_MARGIN: Real = 1e-9;

/// Neighbour rows for the first `rows` points, in CSR form split into chunks of [`CHUNK_ROWS`]
/// rows.
#[derive(Clone, Debug, Default)]
pub struct NeighbourList {
    /// End of row `i` inside the buffer of its chunk `i / CHUNK_ROWS` (its start is the end of the
    /// previous row of the chunk, or 0).
    ends: Vec<u32>,
    /// Neighbour indices of each chunk of rows (never `i` itself), ascending within a row.
    chunks: Vec<Vec<u32>>,
    /// Total directed pairs listed.
    pairs: usize,
}

impl NeighbourList {
    /// The neighbours of `i`.
    #[inline]
    pub fn row(&self, i: usize) -> &[u32] {
        let local = i % CHUNK_ROWS;
        let start = if local == 0 { 0 } else { self.ends[i - 1] as usize };
        &self.chunks[i / CHUNK_ROWS][start..self.ends[i] as usize]
    }
    /// Number of rows.
    pub fn rows(&self) -> usize {
        self.ends.len()
    }
    /// Total directed pairs listed.
    pub fn pairs(&self) -> usize {
        self.pairs
    }
    /// Bytes held on the heap (capacity, not length: what the allocator gave).
    pub fn heap_bytes(&self) -> usize {
        self.ends.capacity() * 4
            + self.chunks.capacity() * std::mem::size_of::<Vec<u32>>()
            + self.chunks.iter().map(|c| c.capacity() * 4).sum::<usize>()
    }
    /// The list as plain CSR `(offsets, indices)` (for tests and comparisons).
    pub fn to_csr(&self) -> (Vec<usize>, Vec<u32>) {
        let mut offsets = Vec::with_capacity(self.rows() + 1);
        offsets.push(0);
        let mut indices = Vec::with_capacity(self.pairs);
        for i in 0..self.rows() {
            indices.extend_from_slice(self.row(i));
            offsets.push(indices.len());
        }
        (offsets, indices)
    }
    fn from_rows(rows: Vec<Vec<u32>>) -> Self {
        let mut nl = NeighbourList::default();
        nl.chunks.resize_with(rows.len().div_ceil(CHUNK_ROWS), Vec::new);
        for (i, r) in rows.iter().enumerate() {
            let buf = &mut nl.chunks[i / CHUNK_ROWS];
            buf.extend_from_slice(r);
            nl.ends.push(u32::try_from(buf.len()).expect("chunk of the neighbour list exceeds u32"));
            nl.pairs += r.len();
        }
        nl
    }

    /// Rebuild the rows of points `0..rows` among all `x` (ghost rows included as candidates) with
    /// the cell grid, reusing this list's buffers. The result equals [`build`]'s.
    pub fn rebuild(&mut self, x: &[Vec3], h: &[Real], rows: usize, support: Real, skin: Real) {
        self.rebuild_with(NeighbourSearch::CellGrid, x, h, rows, support, skin)
    }

    /// [`NeighbourList::rebuild`] with kiddo's immutable kd-tree instead of the cell grid: the
    /// same list.
    pub fn rebuild_kd_tree(&mut self, x: &[Vec3], h: &[Real], rows: usize, support: Real, skin: Real) {
        self.rebuild_with(NeighbourSearch::KdTree, x, h, rows, support, skin)
    }

    /// [`NeighbourList::rebuild`] with the given search (the list does not depend on it).
    pub fn rebuild_with(
        &mut self,
        search: NeighbourSearch,
        x: &[Vec3],
        h: &[Real],
        rows: usize,
        support: Real,
        skin: Real,
    ) {
        let n = x.len();
        assert!(rows <= n && h.len() == n, "neighbour search: {rows} rows of {n} points, {} h", h.len());
        let n_chunks = rows.div_ceil(CHUNK_ROWS);
        self.chunks.resize_with(n_chunks, Vec::new);
        self.ends.clear();
        self.ends.resize(rows, 0);
        self.pairs = 0;
        if n == 0 {
            return;
        }
        let rad2: Vec<Real> = h
            .par_iter()
            .map(|h| {
                let r = support * h + skin;
                r * r
            })
            .collect();
        let index = match search {
            NeighbourSearch::CellGrid => Index::Grid(Grid::new(x, &rad2)),
            NeighbourSearch::KdTree => Index::Tree(kd_tree::Tree::new(x)),
        };
        let uniform = rad2.iter().all(|r| *r == rad2[0]);
        let q = Query { index: &index, x, rad2: &rad2, uniform };

        // Own-radius rows of the real points, chunk by chunk; with unequal radii also the one-sided
        // pairs, as `(j << 32) | i` keys.
        let one_sided: Vec<Vec<u64>> = self
            .chunks
            .par_iter_mut()
            .zip(self.ends.par_chunks_mut(CHUNK_ROWS))
            .enumerate()
            .map(|(c, (buf, ends))| {
                let mut extra = Vec::new();
                q.fill_rows(c * CHUNK_ROWS, buf, ends, rows, &mut extra);
                extra
            })
            .collect();
        if uniform {
            self.pairs = self.chunks.iter().map(Vec::len).sum();
            return;
        }
        // Ghost points with a larger radius than a real neighbour list themselves in its row.
        let ghost_sided: Vec<Vec<u64>> = (rows..n)
            .into_par_iter()
            .chunks(CHUNK_ROWS)
            .map(|ghosts| {
                let mut extra = Vec::new();
                for g in ghosts {
                    q.for_each_candidate(g, |j, d2, r2j| {
                        if j < rows && d2 >= r2j {
                            extra.push(((j as u64) << 32) | g as u64);
                        }
                    });
                }
                extra
            })
            .collect();
        let mut keys: Vec<u64> = one_sided.into_iter().chain(ghost_sided).flatten().collect();
        if keys.is_empty() {
            self.pairs = self.chunks.iter().map(Vec::len).sum();
            return;
        }
        // Unique keys: the sorted order does not depend on the number of threads.
        keys.par_sort_unstable();
        let bounds: Vec<usize> =
            (0..=n_chunks).map(|c| keys.partition_point(|k| ((k >> 32) as usize) < c * CHUNK_ROWS)).collect();
        self.chunks.par_iter_mut().zip(self.ends.par_chunks_mut(CHUNK_ROWS)).enumerate().for_each_init(
            Vec::new,
            |scratch: &mut Vec<u32>, (c, (buf, ends))| {
                let add = &keys[bounds[c]..bounds[c + 1]];
                if !add.is_empty() {
                    merge_chunk(c * CHUNK_ROWS, buf, ends, add, scratch);
                }
            },
        );
        self.pairs = self.chunks.iter().map(Vec::len).sum();
    }
}

/// A uniform grid of cubic cells over the points' bounding box, the points sorted by cell (a
/// counting sort, stable, so the order inside a cell is ascending index) with their coordinates
/// copied in that order. Cells are numbered x fastest, so the cells `ix0..=ix1` of one `(iy, iz)`
/// row are one contiguous run of sorted points.
struct Grid {
    lo: Vec3,
    /// Cell edge (m).
    cell: Real,
    dims: [usize; 3],
    /// Start of each cell's points in the sorted order (`cells + 1` entries).
    start: Vec<u32>,
    /// Point indices in cell order.
    id: Vec<u32>,
    /// Their coordinates and squared search radii `[x, y, z, R^2]`, in cell order (one load per
    /// candidate).
    xs: Vec<[Real; 4]>,
}

/// Cells per smallest search radius: a finer grid scans less volume outside the search sphere,
/// at the price of more cell runs per query.
const CELLS_PER_RADIUS: Real = 2.0;

/// At most this many cells per point (a few far outliers must not make the grid huge).
const MAX_CELLS_PER_POINT: usize = 8;

impl Grid {
    fn new(x: &[Vec3], rad2: &[Real]) -> Grid {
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
    fn coord(&self, v: Real, d: usize) -> usize {
        let k = ((v - self.lo[d]) / self.cell).floor();
        if k <= 0.0 {
            0
        } else {
            (k as usize).min(self.dims[d] - 1)
        }
    }

    #[inline]
    fn cell_of(&self, p: &Vec3) -> usize {
        (self.coord(p.z, 2) * self.dims[1] + self.coord(p.y, 1)) * self.dims[0] + self.coord(p.x, 0)
    }
}

/// The candidate index of one build.
enum Index {
    Grid(Grid),
    Tree(kd_tree::Tree),
}

/// The index and the per-point data of one build.
struct Query<'a> {
    index: &'a Index,
    x: &'a [Vec3],
    rad2: &'a [Real],
    uniform: bool,
}

impl Query<'_> {
    /// Call `f(j, |x_ij|^2, R_j^2)` for every `j != i` with `|x_ij|^2 < R_i^2`, in the index's
    /// order (arbitrary: the callers sort).
    #[inline]
    fn for_each_candidate(&self, i: usize, mut f: impl FnMut(usize, Real, Real)) {
        match self.index {
            Index::Grid(g) => self.grid_candidates(g, i, f),
            Index::Tree(t) => t.for_each_candidate(self.x, i, self.rad2[i], |j, d2| f(j, d2, self.rad2[j])),
        }
    }

    /// [`Query::for_each_candidate`] on the cell grid.
    #[inline]
    fn grid_candidates(&self, g: &Grid, i: usize, mut f: impl FnMut(usize, Real, Real)) {
        let r2 = self.rad2[i];
        let xi = self.x[i];
        // The scanned box is widened a little so that rounding can never drop a point that the
        // exact test keeps.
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
                        let j = g.id[k] as usize;
                        if j != i {
                            f(j, d2, p[3]);
                        }
                    }
                }
            }
        }
    }

    /// Fill the rows `first..` of one chunk (at most `ends.len()` rows) into `buf` and `ends`, and
    /// push the one-sided pairs `(j, i)` with `j < rows` into `extra`.
    fn fill_rows(&self, first: usize, buf: &mut Vec<u32>, ends: &mut [u32], rows: usize, extra: &mut Vec<u64>) {
        buf.clear();
        let mut scratch = Vec::new();
        for (k, end) in ends.iter_mut().enumerate() {
            let i = first + k;
            let start = buf.len();
            self.for_each_candidate(i, |j, d2, r2j| {
                buf.push(j as u32);
                if !self.uniform && j < rows && d2 >= r2j {
                    extra.push(((j as u64) << 32) | i as u64);
                }
            });
            row_sort::sort_row(&mut buf[start..], &mut scratch);
            *end = u32::try_from(buf.len()).expect("chunk of the neighbour list exceeds u32");
        }
        trim(buf);
    }
}

/// Merge the sorted one-sided additions `add` (keys `(j << 32) | i`, all rows `j` in this chunk)
/// into the sorted rows of the chunk starting at row `first`. An addition is never already in its
/// row (it failed that row's own test), so this is a plain merge.
fn merge_chunk(first: usize, buf: &mut Vec<u32>, ends: &mut [u32], add: &[u64], scratch: &mut Vec<u32>) {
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
fn trim(buf: &mut Vec<u32>) {
    if buf.capacity() > buf.len() {
        buf.shrink_to_fit();
    }
}

/// Build the neighbour rows of points `0..rows` among all `x` (ghost rows included as candidates).
pub fn build(x: &[Vec3], h: &[Real], rows: usize, support: Real, skin: Real) -> NeighbourList {
    build_with(NeighbourSearch::CellGrid, x, h, rows, support, skin)
}

/// [`build`] with the given search.
pub fn build_with(
    search: NeighbourSearch,
    x: &[Vec3],
    h: &[Real],
    rows: usize,
    support: Real,
    skin: Real,
) -> NeighbourList {
    let mut nl = NeighbourList::default();
    nl.rebuild_with(search, x, h, rows, support, skin);
    nl
}

/// Search radius of each point.
fn radii(h: &[Real], support: Real, skin: Real) -> Vec<Real> {
    h.iter().map(|h| support * h + skin).collect()
}

/// Brute-force reference with the same pair rule (O(N^2); for tests).
pub fn brute_force(x: &[Vec3], h: &[Real], rows: usize, support: Real, skin: Real) -> NeighbourList {
    let rad = radii(h, support, skin);
    let out = (0..rows)
        .map(|i| {
            (0..x.len())
                .filter(|&j| {
                    j != i && {
                        let d = (x[i] - x[j]).norm_squared();
                        d < rad[i] * rad[i] || d < rad[j] * rad[j]
                    }
                })
                .map(|j| j as u32)
                .collect()
        })
        .collect();
    NeighbourList::from_rows(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    const SEARCHES: [NeighbourSearch; 2] = [NeighbourSearch::CellGrid, NeighbourSearch::KdTree];

    fn rng(seed: &mut u64) -> Real {
        *seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (*seed >> 11) as Real / (1u64 << 53) as Real
    }

    /// Compare with brute force on irregular, clustered point sets with duplicated coordinates,
    /// points on a line and non-uniform h (kiddo, the former search, once returned wrong indices
    /// for such inputs).
    #[test]
    fn kd_tree_equals_brute_force_on_irregular_points() {
        let mut seed = 7;
        for trial in 0..6 {
            let n = 300 + 250 * trial;
            let mut x: Vec<Vec3> = (0..n)
                .map(|k| {
                    let c = if k % 3 == 0 { 5.0 } else { 0.0 }; // two clusters
                    Vec3::new(rng(&mut seed) * 2.0 + c, rng(&mut seed) * 0.5, rng(&mut seed) * 3.0)
                })
                .collect();
            // Exact duplicates and points on a line stress the tree's splits.
            x[1] = x[0];
            for k in 0..20 {
                x[10 + k] = Vec3::new(0.01 * k as Real, 0.2, 0.2);
            }
            let h: Vec<Real> = (0..n)
                .map(|k| if trial % 2 == 0 { 0.15 } else { 0.08 + 0.1 * rng(&mut seed) + 0.0 * k as Real })
                .collect();
            let rows = n - n / 5; // the last fifth plays the ghosts
            let b = brute_force(&x, &h, rows, 2.0, 0.02).to_csr();
            for search in SEARCHES {
                let a = build_with(search, &x, &h, rows, 2.0, 0.02).to_csr();
                assert_eq!(a.0, b.0, "trial {trial}, {search:?}");
                assert_eq!(a.1, b.1, "trial {trial}, {search:?}");
            }
        }
    }

    /// Far outliers (which coarsen the grid to keep it small), points exactly on cell faces and a
    /// wide spread of h, across several storage chunks.
    #[test]
    fn grid_equals_brute_force_with_outliers_and_many_chunks() {
        let mut seed = 11;
        let side = 14;
        let mut x: Vec<Vec3> = (0..side * side * side)
            .map(|k| Vec3::new((k % side) as Real, ((k / side) % side) as Real, (k / (side * side)) as Real) * 0.1)
            .collect();
        x.push(Vec3::new(1e4, -3e3, 0.5));
        x.push(Vec3::new(-2e4, 0.0, 7e3));
        let n = x.len();
        let h: Vec<Real> = (0..n).map(|_| 0.05 + 0.2 * rng(&mut seed)).collect();
        let rows = n - 300;
        let (a, b) = (build(&x, &h, rows, 2.0, 0.01).to_csr(), brute_force(&x, &h, rows, 2.0, 0.01).to_csr());
        assert!(rows > 2 * CHUNK_ROWS);
        assert_eq!(a.0, b.0);
        assert_eq!(a.1, b.1);
        let k = build_with(NeighbourSearch::KdTree, &x, &h, rows, 2.0, 0.01).to_csr();
        assert_eq!(k.0, b.0);
        assert_eq!(k.1, b.1);
    }

    /// The kd-tree search on its own (kiddo once returned wrong indices): random uniform points,
    /// tight clusters with more identical points than a leaf bucket holds, far outliers, pairs at
    /// exactly the search radius on a lattice, unequal h (ghost rows with larger h than their
    /// real neighbours), several chunks; a non-finite point lists nothing and is listed nowhere.
    #[test]
    fn kd_tree_equals_brute_force_on_random_clustered_and_outlying_points() {
        let mut seed = 23;
        for trial in 0..5 {
            let n = 2600 + 150 * trial;
            let mut x: Vec<Vec3> = (0..n)
                .map(|k| match k % 4 {
                    // Uniform in a slab.
                    0 => Vec3::new(rng(&mut seed) * 3.0, rng(&mut seed) * 0.6, rng(&mut seed) * 1.5),
                    // A tight cluster.
                    1 => Vec3::new(1.0, 0.3, 0.7) + Vec3::new(rng(&mut seed), rng(&mut seed), rng(&mut seed)) * 0.02,
                    // A lattice of spacing 1/8 (exact in binary): many pairs at exactly the
                    // lattice distances.
                    2 => Vec3::new((k / 4 % 13) as Real, (k / 52 % 7) as Real, (k / 364) as Real) * 0.125,
                    // A second, loose cluster far away.
                    _ => Vec3::new(40.0, -7.0, 3.0) + Vec3::new(rng(&mut seed), rng(&mut seed), rng(&mut seed)),
                })
                .collect();
            // More identical points than a bucket, and far outliers.
            for k in 0..(3 * kd_tree::BUCKET) {
                x[100 + 4 * k] = Vec3::new(0.5, 0.25, 0.5);
            }
            x[7] = Vec3::new(1e5, 2e4, -3e4);
            x[n - 1] = Vec3::new(-8e3, 0.0, 1e6);
            x[n - 2] = x[n - 1] + Vec3::new(0.05, 0.0, 0.0);
            let h: Vec<Real> = (0..n)
                .map(|k| match trial {
                    0 => 0.05,
                    // Half a lattice step, no skin: the radius is exactly one lattice step.
                    1 => 0.0625,
                    _ => 0.02 + 0.08 * rng(&mut seed) + if k >= n - 400 { 0.05 } else { 0.0 },
                })
                .collect();
            let skin = if trial == 1 { 0.0 } else { 0.01 };
            let rows = n - 400;
            let b = brute_force(&x, &h, rows, 2.0, skin).to_csr();
            let k = build_with(NeighbourSearch::KdTree, &x, &h, rows, 2.0, skin).to_csr();
            assert!(b.1.len() > 10 * rows, "trial {trial}: too few pairs to mean anything");
            assert_eq!(k.0, b.0, "trial {trial}");
            assert_eq!(k.1, b.1, "trial {trial}");
        }
        // Non-finite points and reuse of a list built by the other search.
        let mut x: Vec<Vec3> = (0..500).map(|_| Vec3::new(rng(&mut seed), rng(&mut seed), rng(&mut seed))).collect();
        x[3] = Vec3::new(Real::NAN, 0.5, 0.5);
        x[499] = Vec3::new(0.5, Real::INFINITY, 0.5);
        let h: Vec<Real> = (0..500).map(|_| 0.05 + 0.05 * rng(&mut seed)).collect();
        let b = brute_force(&x, &h, 450, 2.0, 0.01).to_csr();
        let mut nl = build(&x[..300], &h[..300], 300, 2.0, 0.01);
        nl.rebuild_kd_tree(&x, &h, 450, 2.0, 0.01);
        let k = nl.to_csr();
        assert!(nl.row(3).is_empty());
        assert_eq!(nl.pairs(), b.1.len());
        assert_eq!(k.0, b.0);
        assert_eq!(k.1, b.1);
    }
}
