//! The kd-tree candidate index (`[sph] neighbour_search = "kd_tree"`): kiddo's immutable kd-tree
//! over all points (ghosts included), one `within_unsorted` radius query per row.
//!
//! kiddo's own distance test (inclusive, in its own summation order) only selects candidates: the
//! query radius is widened by `QUERY_MARGIN` and every candidate then passes the exact
//! test `|x_ij|^2 < R_i^2` in the brute force's arithmetic, so the rows are those of the cell grid
//! and of [`super::brute_force`], whatever rounding kiddo does. Points with a non-finite
//! coordinate are left out of the tree (the exact test can never keep them, and kiddo's build
//! would have to order NaNs), and a non-finite query point gets no candidates for the same reason.

use super::QUERY_MARGIN;
use crate::math::{Real, Vec3};
use kiddo::immutable::float::kdtree::ImmutableKdTree;
use kiddo::SquaredEuclidean;
use rayon::prelude::*;

/// Points per leaf bucket.
pub(super) const BUCKET: usize = 32;

/// kiddo's immutable kd-tree over the finite points, with their indices.
pub(super) struct Tree {
    /// `None` when no point is finite.
    tree: Option<ImmutableKdTree<Real, u32, 3, BUCKET>>,
    /// Index of each tree item among all points; `None` when every point is finite (items are
    /// then the indices themselves).
    ids: Option<Vec<u32>>,
}

fn finite(p: &Vec3) -> bool {
    p.x.is_finite() && p.y.is_finite() && p.z.is_finite()
}

impl Tree {
    pub(super) fn new(x: &[Vec3]) -> Tree {
        assert!(u32::try_from(x.len()).is_ok(), "neighbour search: {} points exceed u32 indices", x.len());
        let all_finite = x.par_iter().all(finite);
        let (pts, ids): (Vec<[Real; 3]>, Option<Vec<u32>>) = if all_finite {
            (x.par_iter().map(|p| [p.x, p.y, p.z]).collect(), None)
        } else {
            let ids: Vec<u32> = (0..x.len() as u32).filter(|&i| finite(&x[i as usize])).collect();
            (ids.iter().map(|&i| [x[i as usize].x, x[i as usize].y, x[i as usize].z]).collect(), Some(ids))
        };
        let tree = (!pts.is_empty()).then(|| ImmutableKdTree::new_from_slice(&pts));
        Tree { tree, ids }
    }

    /// Call `f(j, |x_ij|^2)` for every `j != i` with `|x_ij|^2 < r2` (`r2 = R_i^2`), in kiddo's
    /// order.
    #[inline]
    pub(super) fn for_each_candidate(&self, x: &[Vec3], i: usize, r2: Real, mut f: impl FnMut(usize, Real)) {
        let Some(tree) = &self.tree else { return };
        let xi = x[i];
        if !finite(&xi) {
            return;
        }
        let reach = r2.sqrt() * (1.0 + QUERY_MARGIN);
        for nb in tree.within_unsorted::<SquaredEuclidean>(&[xi.x, xi.y, xi.z], reach * reach) {
            let j = match &self.ids {
                None => nb.item as usize,
                Some(ids) => ids[nb.item as usize] as usize,
            };
            // The brute force's distance, exactly, and symmetric in i and j.
            let d2 = (xi - x[j]).norm_squared();
            if d2 < r2 && j != i {
                f(j, d2);
            }
        }
    }
}
