//! Neighbour search with kiddo's immutable kd-tree, into a compressed-sparse-row list with a Verlet
//! skin (the list is rebuilt only when particles have moved or `h` has grown by more than the skin
//! allows). A brute-force search is kept for tests.
//!
//! Pair rule: `j` is a neighbour of `i` when `|x_ij| < R_i` or `|x_ij| < R_j`, with
//! `R_k = SUPPORT h_k + skin`: symmetric, so every pair that can interact (`|x_ij| < SUPPORT h_ij`
//! with `h_ij = (h_i + h_j)/2`) is listed on both sides. Each row is sorted, which makes every sum
//! over neighbours independent of the number of threads.

use crate::math::{Real, Vec3};
use kiddo::immutable::float::kdtree::ImmutableKdTree;
use kiddo::SquaredEuclidean;
use rayon::prelude::*;

/// Neighbour rows for the first `rows` points, in CSR form.
#[derive(Clone, Debug, Default)]
pub struct NeighbourList {
    /// Row `i` is `indices[offsets[i]..offsets[i + 1]]`.
    pub offsets: Vec<usize>,
    /// Neighbour indices (never `i` itself), ascending within a row.
    pub indices: Vec<u32>,
}

impl NeighbourList {
    /// The neighbours of `i`.
    #[inline]
    pub fn row(&self, i: usize) -> &[u32] {
        &self.indices[self.offsets[i]..self.offsets[i + 1]]
    }
    /// Number of rows.
    pub fn rows(&self) -> usize {
        self.offsets.len().saturating_sub(1)
    }
    /// Total directed pairs listed.
    pub fn pairs(&self) -> usize {
        self.indices.len()
    }
    fn from_rows(rows: Vec<Vec<u32>>) -> Self {
        let mut offsets = Vec::with_capacity(rows.len() + 1);
        offsets.push(0);
        let mut total = 0;
        for r in &rows {
            total += r.len();
            offsets.push(total);
        }
        let mut indices = Vec::with_capacity(total);
        for r in rows {
            indices.extend_from_slice(&r);
        }
        NeighbourList { offsets, indices }
    }
}

/// Search radius of each point.
fn radii(h: &[Real], support: Real, skin: Real) -> Vec<Real> {
    h.iter().map(|h| support * h + skin).collect()
}

/// Build the neighbour rows of points `0..rows` among all `x` (ghost rows included as candidates).
pub fn build(x: &[Vec3], h: &[Real], rows: usize, support: Real, skin: Real) -> NeighbourList {
    build_with_hint(x, h, rows, support, skin, 0)
}

/// Rows queried at a time when all radii are equal: the rows of a block are copied into the CSR
/// arrays before the next block is queried, so the lists are never held twice.
const BLOCK_ROWS: usize = 1 << 14;

/// [`build`], with the expected number of listed pairs (say, that of the previous lists) to size
/// the index array once.
pub fn build_with_hint(
    x: &[Vec3],
    h: &[Real],
    rows: usize,
    support: Real,
    skin: Real,
    pairs_hint: usize,
) -> NeighbourList {
    let n = x.len();
    if n == 0 {
        return NeighbourList { offsets: vec![0; rows + 1], indices: Vec::new() };
    }
    let pts: Vec<[Real; 3]> = x.iter().map(|p| [p.x, p.y, p.z]).collect();
    let tree: ImmutableKdTree<Real, u32, 3, 32> = ImmutableKdTree::new_from_slice(&pts);
    let rad = radii(h, support, skin);
    let uniform = rad.iter().all(|r| *r == rad[0]);
    let query = |i: usize| {
        let r = rad[i];
        let mut row: Vec<u32> = tree
            .within_unsorted::<SquaredEuclidean>(&pts[i], r * r)
            .into_iter()
            .filter(|nb| nb.item as usize != i && nb.distance < r * r)
            .map(|nb| nb.item)
            .collect();
        row.sort_unstable();
        row
    };
    if uniform {
        // The rows are symmetric already: append them block by block (same order, same result).
        let mut offsets = Vec::with_capacity(rows + 1);
        offsets.push(0);
        let mut indices: Vec<u32> = Vec::with_capacity(pairs_hint + pairs_hint / 16);
        for start in (0..rows).step_by(BLOCK_ROWS) {
            let block: Vec<Vec<u32>> = (start..(start + BLOCK_ROWS).min(rows)).into_par_iter().map(query).collect();
            for row in block {
                indices.extend_from_slice(&row);
                offsets.push(indices.len());
            }
        }
        return NeighbourList { offsets, indices };
    }
    // Own-radius rows for every point (ghost points too, so a ghost with a larger h finds its reals).
    let mut own: Vec<Vec<u32>> = (0..n).into_par_iter().map(query).collect();
    // Symmetrise: add i to row j whenever j is in row i (a counting pass, then a merge per row).
    let mut count = vec![0usize; rows + 1];
    for row in &own {
        for &j in row {
            if (j as usize) < rows {
                count[j as usize + 1] += 1;
            }
        }
    }
    for k in 0..rows {
        count[k + 1] += count[k];
    }
    let mut rev = vec![0u32; count[rows]];
    let mut fill = count.clone();
    for (i, row) in own.iter().enumerate() {
        for &j in row {
            let j = j as usize;
            if j < rows {
                rev[fill[j]] = i as u32;
                fill[j] += 1;
            }
        }
    }
    own.truncate(rows);
    let merged: Vec<Vec<u32>> = own
        .into_par_iter()
        .enumerate()
        .map(|(i, a)| {
            let b = &rev[count[i]..count[i + 1]];
            let mut out = Vec::with_capacity(a.len() + b.len());
            let (mut p, mut q) = (0, 0);
            while p < a.len() || q < b.len() {
                let next = match (a.get(p), b.get(q)) {
                    (Some(&u), Some(&w)) if u == w => {
                        p += 1;
                        q += 1;
                        u
                    }
                    (Some(&u), Some(&w)) if u < w => {
                        p += 1;
                        u
                    }
                    (Some(_), Some(&w)) | (None, Some(&w)) => {
                        q += 1;
                        w
                    }
                    (Some(&u), None) => {
                        p += 1;
                        u
                    }
                    (None, None) => unreachable!(),
                };
                out.push(next);
            }
            out
        })
        .collect();
    NeighbourList::from_rows(merged)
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

    fn rng(seed: &mut u64) -> Real {
        *seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (*seed >> 11) as Real / (1u64 << 53) as Real
    }

    /// kiddo once returned wrong indices for some inputs: compare with brute force on irregular,
    /// clustered point sets with duplicated coordinates and non-uniform h.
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
            let a = build(&x, &h, rows, 2.0, 0.02);
            let b = brute_force(&x, &h, rows, 2.0, 0.02);
            assert_eq!(a.offsets, b.offsets, "trial {trial}");
            assert_eq!(a.indices, b.indices, "trial {trial}");
        }
    }
}
