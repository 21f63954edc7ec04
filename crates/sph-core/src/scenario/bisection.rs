//! The order in which a body's lattice points become rows: recursive coordinate bisection of the
//! lattice, so that any range of a body's rows is a compact piece of it.
//!
//! Ranks own ranges of rows (`crate::ranks::partition`), so this order is the domain
//! decomposition: with `2^k` ranks of equal weight the ranges are exactly the boxes of a
//! recursive coordinate bisection, and any other range is a few such boxes; its halo (the rows
//! of other ranks that its neighbour lists name) is a few layers over its surface, where a range
//! of a lattice in raster order is a thin band across a plate (docs/parallel.md, "Halo
//! fraction"). The split is always across the longest extent, so a thin plate is cut into
//! squares and a long bar into slabs (a Hilbert curve through the bounding cube, tried first,
//! cut the Taylor bar on 2 ranks into pieces of 2.5-2.9 times the halo of slabs). Rows keep this order as the
//! particles move (it is that of the initial lattice), so the pieces are pieces of the material:
//! they stay compact while the solid deforms and spread with debris.

use crate::math::Vec3;

/// Below this many points a box is ordered lexicographically instead of split further.
pub(super) const LEAF: usize = 8;

/// The points `pts` (each with its integer lattice index, distinct) in recursive-bisection
/// order: the box of the indices is split across its longest extent (the lowest axis of equal
/// ones) at the median point, the lower half first, each half ordered the same way. Integer keys
/// and a total order (the index compared axis by axis from the split's), so the order is a
/// function of the set of points alone.
pub fn bisection_order(pts: Vec<([i64; 3], Vec3)>) -> Vec<Vec3> {
    let mut pts = pts;
    split(&mut pts);
    pts.into_iter().map(|(_, p)| p).collect()
}

fn split(pts: &mut [([i64; 3], Vec3)]) {
    let n = pts.len();
    let key = |axis: usize| move |a: &([i64; 3], Vec3)| [a.0[axis], a.0[(axis + 1) % 3], a.0[(axis + 2) % 3]];
    if n <= LEAF {
        pts.sort_unstable_by_key(key(0));
        return;
    }
    let (lo, hi) = pts.iter().fold(([i64::MAX; 3], [i64::MIN; 3]), |(lo, hi), (q, _)| {
        (std::array::from_fn(|k| lo[k].min(q[k])), std::array::from_fn(|k| hi[k].max(q[k])))
    });
    let axis = (0..3).fold(0, |best, k| if hi[k] - lo[k] > hi[best] - lo[best] { k } else { best });
    pts.select_nth_unstable_by_key(n / 2, key(axis));
    let (low, high) = pts.split_at_mut(n / 2);
    if n > 4096 {
        rayon::join(|| split(low), || split(high));
    } else {
        split(low);
        split(high);
    }
}

#[cfg(test)]
mod tests {
    use super::bisection_order;
    use crate::math::Vec3;
    use std::collections::HashSet;

    /// The faces of the lattice cells `piece` that border a cell of `body` outside the piece.
    fn surface(piece: &[Vec3], body: &HashSet<[i64; 3]>) -> usize {
        let cell = |x: &Vec3| [x.x as i64, x.y as i64, x.z as i64];
        let inside: HashSet<[i64; 3]> = piece.iter().map(cell).collect();
        let mut faces = 0;
        for q in &inside {
            for (k, d) in [(0, 1), (0, -1), (1, 1), (1, -1), (2, 1), (2, -1)] {
                let mut n = *q;
                n[k] += d;
                faces += usize::from(body.contains(&n) && !inside.contains(&n));
            }
        }
        faces
    }

    /// The lattice `sides[0] x sides[1] x sides[2]` in raster order (x fastest, as the box
    /// generator makes it), with the indices.
    fn raster(sides: [i64; 3]) -> Vec<([i64; 3], Vec3)> {
        let mut pts = Vec::new();
        for k in 0..sides[2] {
            for j in 0..sides[1] {
                for i in 0..sides[0] {
                    pts.push(([i, j, k], Vec3::new(i as f64, j as f64, k as f64)));
                }
            }
        }
        pts
    }

    /// Every quarter of the bisection order of `sides` borders the rest of the body on at most
    /// `most` faces, and every point is there once; returns the raster quarters' largest border.
    fn quarters_border_at_most(sides: [i64; 3], most: usize) -> usize {
        let pts = raster(sides);
        let body: HashSet<[i64; 3]> = pts.iter().map(|(q, _)| *q).collect();
        let raster: Vec<Vec3> = pts.iter().map(|(_, p)| *p).collect();
        let order = bisection_order(pts);
        let cells: HashSet<[i64; 3]> = order.iter().map(|x| [x.x as i64, x.y as i64, x.z as i64]).collect();
        assert_eq!((order.len(), cells), (raster.len(), body.clone()), "every point once");
        let quarter = order.len() / 4;
        let mut raster_most = 0;
        for q in 0..4 {
            let rows = q * quarter..(q + 1) * quarter;
            let faces = surface(&order[rows.clone()], &body);
            raster_most = raster_most.max(surface(&raster[rows], &body));
            assert!(faces <= most, "{sides:?}, quarter {q}: {faces} faces");
        }
        raster_most
    }

    #[test]
    fn a_quarter_is_compact_whichever_axis_a_plate_or_a_bar_lies_along() {
        for thin in 0..3 {
            // A 32 x 32 x 4 plate, thin along each axis in turn. The best quarter is a 16 x 16 x 4
            // block, which borders the rest on two sides of 16 x 4 cells (128 faces); a middle
            // raster quarter is a band with two sides of 32 x 4 (256), and a whole layer (2048)
            // when the thin axis is the slowest.
            let plate = std::array::from_fn(|k| if k == thin { 4 } else { 32 });
            assert!(quarters_border_at_most(plate, 128) >= 256);
            // An 8 x 8 x 64 bar along each axis: the best quarters are slabs (64 faces a side,
            // 128 for a middle one); raster quarters are that only when the bar's axis is the
            // slowest, otherwise bands along the bar (a middle one 2 x 64 x 8 = 1024 faces).
            let bar = std::array::from_fn(|k| if k == thin { 64 } else { 8 });
            let raster_most = quarters_border_at_most(bar, 128);
            assert!(thin == 2 || raster_most >= 1024, "raster {raster_most}");
        }
    }
}
