//! The one-sided pairs of a list built for some rows only ([`super::NeighbourList::rebuild_rows`],
//! a rank's own rows): the points outside those rows whose search radius reaches a row that does
//! not reach them back (`R_j <= |x_ij| < R_i`, the pair rule's second half), found against a grid
//! of the own points so that a far point costs one box test.

use super::grid::Grid;
use super::query::{scan_grid, Query};
use super::{CHUNK_ROWS, QUERY_MARGIN};
use crate::math::{Real, Vec3};
use rayon::prelude::*;
use std::ops::Range;

/// The pairs `(j, i)`, `j` in `own` and `i` any other point (real or ghost), with
/// `R_j^2 <= |x_ij|^2 < R_i^2`, as `(j << 32) | i` keys, per chunk of points.
pub(super) fn outside_pairs(q: &Query, own: &Range<usize>) -> Vec<Vec<u64>> {
    if own.is_empty() {
        return Vec::new();
    }
    let (xs, r2s) = (&q.x[own.clone()], &q.rad2[own.clone()]);
    let grid = Grid::new(xs, r2s);
    let (lo, hi) = bounds(xs);
    // A point reaches a row that does not reach it back only if its radius exceeds that row's.
    let r2_min = r2s.iter().cloned().fold(Real::INFINITY, Real::min);
    let others: Vec<usize> = (0..own.start).chain(own.end..q.x.len()).collect();
    others
        .par_chunks(CHUNK_ROWS)
        .map(|points| {
            let mut extra = Vec::new();
            for &i in points {
                let (xi, r2) = (q.x[i], q.rad2[i]);
                if r2 <= r2_min {
                    continue;
                }
                // Out of reach of the own points' bounding box: one test (the usual case: a
                // rank's rows are a compact piece of each body, `crate::scenario::bisection`).
                let d = (lo - xi).sup(&(xi - hi)).sup(&Vec3::zeros());
                if d.norm_squared() > r2 * (1.0 + QUERY_MARGIN).powi(2) {
                    continue;
                }
                scan_grid(&grid, xi, r2, |k, d2, r2j| {
                    if d2 >= r2j {
                        extra.push((((own.start + k) as u64) << 32) | i as u64);
                    }
                });
            }
            extra
        })
        .collect()
}

/// The bounding box of `x` (lowest and highest corner).
fn bounds(x: &[Vec3]) -> (Vec3, Vec3) {
    x.iter()
        .fold((Vec3::repeat(Real::INFINITY), Vec3::repeat(Real::NEG_INFINITY)), |(lo, hi), p| (lo.inf(p), hi.sup(p)))
}
