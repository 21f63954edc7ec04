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

mod grid;
pub mod kd_tree;
mod own_rows;
mod query;
pub mod row_sort;

use crate::math::{Real, Vec3};
use grid::Grid;
use query::{merge_chunk, Index, Query};
use rayon::prelude::*;
use serde::Deserialize;
use std::ops::Range;

/// Which index finds the neighbour candidates (`[sph] neighbour_search`). The lists are the same
/// with either.
#[derive(Clone, Copy, Debug, Deserialize, Default, PartialEq, Eq, serde::Serialize, schemars::JsonSchema)]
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
    /// A list of `rows` rows whose rows `start..start + own.len()` are the rows `own` of this
    /// one with every entry mapped by `map` (an increasing map, so the rows stay ascending), the
    /// other rows empty: a rank's own rows, listed among all the points, in its local numbering
    /// (`crate::solver::Solver::set_halo_decomposition`). Each chunk of this list is freed once
    /// its rows are copied, so the two lists are never both whole in memory.
    pub(crate) fn into_translated(
        mut self,
        rows: usize,
        start: usize,
        own: Range<usize>,
        map: impl Fn(u32) -> u32,
    ) -> Self {
        let mut chunks = vec![Vec::new(); rows.div_ceil(CHUNK_ROWS)];
        let mut ends = vec![0u32; rows];
        let mut pairs = 0;
        for (i, end) in ends.iter_mut().enumerate() {
            let chunk: &mut Vec<u32> = &mut chunks[i / CHUNK_ROWS];
            if (start..start + own.len()).contains(&i) {
                let g = own.start + i - start;
                let row = self.row(g);
                chunk.extend(row.iter().map(|&j| map(j)));
                pairs += row.len();
                if g % CHUNK_ROWS == CHUNK_ROWS - 1 {
                    self.chunks[g / CHUNK_ROWS] = Vec::new();
                }
            }
            *end = chunk.len() as u32;
        }
        NeighbourList { ends, chunks, pairs }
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
        self.rebuild_rows(search, x, h, (rows, 0..rows), support, skin)
    }

    /// [`NeighbourList::rebuild_with`] for the rows `own` of `0..rows` only (`rows_own =
    /// (rows, own)`; a rank's own rows, `crate::ranks`): those rows are exactly the full list's,
    /// every other row is empty. The one-sided pairs that points outside `own` contribute to its
    /// rows are found from a grid of the points `own` ([`own_rows::outside_pairs`]), so the work
    /// is that of the rows `own` plus one cheap test per other point.
    pub fn rebuild_rows(
        &mut self,
        search: NeighbourSearch,
        x: &[Vec3],
        h: &[Real],
        rows_own: (usize, std::ops::Range<usize>),
        support: Real,
        skin: Real,
    ) {
        let (rows, own) = rows_own;
        let n = x.len();
        assert!(rows <= n && h.len() == n, "neighbour search: {rows} rows of {n} points, {} h", h.len());
        assert!(own.start <= own.end && own.end <= rows, "neighbour search: own rows {own:?} of {rows}");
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
        let one_sided = self.fill_own_rows(&q, &own);
        if !uniform {
            let outside =
                if own == (0..rows) { ghost_sided_pairs(&q, rows) } else { own_rows::outside_pairs(&q, &own) };
            let keys: Vec<u64> = one_sided.into_iter().chain(outside).flatten().collect();
            self.merge_one_sided(keys);
        }
        self.pairs = self.chunks.iter().map(Vec::len).sum();
    }

    /// Own-radius rows of the real points `own` (the other rows empty), chunk by chunk; with
    /// unequal radii also the one-sided pairs of each chunk into the rows `own`, as
    /// `(j << 32) | i` keys.
    fn fill_own_rows(&mut self, q: &Query, own: &std::ops::Range<usize>) -> Vec<Vec<u64>> {
        self.chunks
            .par_iter_mut()
            .zip(self.ends.par_chunks_mut(CHUNK_ROWS))
            .enumerate()
            .map(|(c, (buf, ends))| {
                let mut extra = Vec::new();
                q.fill_rows(c * CHUNK_ROWS, buf, ends, own, &mut extra);
                extra
            })
            .collect()
    }

    /// Merge the one-sided pairs `keys` (`(j << 32) | i`) into the rows `j`, chunk by chunk.
    fn merge_one_sided(&mut self, mut keys: Vec<u64>) {
        if keys.is_empty() {
            return;
        }
        // Unique keys: the sorted order does not depend on the number of threads.
        keys.par_sort_unstable();
        let n_chunks = self.chunks.len();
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
    }
}

/// Ghost points `rows..` with a larger radius than a real neighbour list themselves in its row:
/// those pairs as `(j << 32) | g` keys, per chunk of ghosts.
fn ghost_sided_pairs(q: &Query, rows: usize) -> Vec<Vec<u64>> {
    (rows..q.x.len())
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
        .collect()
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
mod tests;
