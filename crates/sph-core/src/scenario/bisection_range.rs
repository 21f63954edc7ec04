//! A range of a body's rows in recursive-bisection order ([`super::bisection`]), laid out without
//! the rest of the body: what a rank of a run holding halos generates at the setup, its share of
//! the rows, in memory proportional to that share (docs/parallel.md, "The setup").
//!
//! The bisection order is a function of the set of lattice indices: each box of points is split
//! at the point of rank `n/2` by a composite integer key, across the longest extent of the
//! points' own index box. Both can be found by counting: one pass over a node's points gives the
//! points per plane along each axis (so their number and index box), then the plane holding the
//! point of rank `n/2`, a pass over that plane the line, a pass over that line the point. A node
//! is the lattice's members in a box of indices that pass its ancestors' cuts, so nothing is
//! stored but counts; only the nodes that hold rows of the range are entered, and a node wholly
//! inside it is laid out and ordered in memory as the whole body would be. About three passes
//! over the lattice in all for a range inside one body; the rows themselves in `O(rows)`.

use super::bisection::{bisection_order, LEAF};
use super::lattice::Lattice;
use crate::math::Vec3;
use rayon::prelude::*;
use std::ops::Range;

/// The points of `lat` in bisection order, rows `rows` of them: `bisection_order(every
/// member)[rows]`, bit for bit, without laying out the other rows; `n` is the number of members
/// ([`count`]). Rows beyond the lattice's members are not there.
pub(crate) fn bisection_range(lat: &Lattice, n: usize, rows: Range<usize>) -> Vec<Vec3> {
    let root = Node { lo: lat.lo, hi: lat.hi, cuts: Vec::new() };
    let mut out = Vec::with_capacity(rows.len().min(n));
    if rows.start >= n || rows.is_empty() {
        return out;
    }
    descend(lat, root, 0..n, &rows, &mut out);
    out
}

/// The number of members of `lat`.
pub(crate) fn count(lat: &Lattice) -> usize {
    let root = Node { lo: lat.lo, hi: lat.hi, cuts: Vec::new() };
    histograms(lat, &root)[2].iter().sum()
}

/// One of an ancestor's splits: a member passes when its key from `axis` is below `pivot`
/// (`below`), or at or above it (the other half).
#[derive(Clone, Copy, Debug)]
struct Cut {
    axis: usize,
    pivot: [i64; 3],
    below: bool,
}

/// The index compared axis by axis from `axis`: the key of a split across `axis`.
fn key(q: [i64; 3], axis: usize) -> [i64; 3] {
    [q[axis], q[(axis + 1) % 3], q[(axis + 2) % 3]]
}

/// A node of the bisection: the members of the lattice with indices in `lo..=hi` that pass every
/// cut of its ancestors.
#[derive(Clone, Debug)]
struct Node {
    lo: [i64; 3],
    hi: [i64; 3],
    cuts: Vec<Cut>,
}

impl Node {
    /// The node's members in the plane `q[axis] = at`.
    fn plane(&self, axis: usize, at: i64) -> Node {
        let mut n = self.clone();
        (n.lo[axis], n.hi[axis]) = (at, at);
        n
    }

    /// The two halves of a split across `axis` at `pivot`: the members below it, and the others.
    fn split(self, axis: usize, pivot: [i64; 3]) -> [Node; 2] {
        let mut low = self.clone();
        low.hi[axis] = pivot[0];
        low.cuts.push(Cut { axis, pivot, below: true });
        let mut high = self;
        high.lo[axis] = pivot[0];
        high.cuts.push(Cut { axis, pivot, below: false });
        [low, high]
    }

    /// Visit every member: `visit(acc, index, point)` on accumulators made by `init` for the
    /// planes across axis 2, merged by `merge` (in any order: what is accumulated must not
    /// depend on it).
    fn fold<T: Send>(
        &self,
        lat: &Lattice,
        init: impl Fn() -> T + Sync + Send,
        visit: impl Fn(&mut T, [i64; 3], Vec3) + Sync + Send,
        merge: impl Fn(T, T) -> T + Sync + Send,
    ) -> T {
        let (lo, hi) = (self.lo, self.hi);
        let passes = |q: [i64; 3]| self.cuts.iter().all(|c| (key(q, c.axis) < c.pivot) == c.below);
        (lo[2]..=hi[2])
            .into_par_iter()
            .fold(&init, |mut acc, k| {
                for j in lo[1]..=hi[1] {
                    for i in lo[0]..=hi[0] {
                        let q = [i, j, k];
                        if let Some(p) = passes(q).then(|| lat.point(q)).flatten() {
                            visit(&mut acc, q, p);
                        }
                    }
                }
                acc
            })
            .reduce(&init, &merge)
    }
}

/// The node's members per plane along each axis (index `q[k] - lo[k]` of histogram `k`).
fn histograms(lat: &Lattice, node: &Node) -> [Vec<usize>; 3] {
    let (lo, hi) = (node.lo, node.hi);
    let init = || std::array::from_fn(|k| vec![0; (hi[k] - lo[k] + 1).max(0) as usize]);
    let visit = |h: &mut [Vec<usize>; 3], q: [i64; 3], _| (0..3).for_each(|k| h[k][(q[k] - lo[k]) as usize] += 1);
    let merge = |mut a: [Vec<usize>; 3], b: [Vec<usize>; 3]| {
        a.iter_mut().zip(&b).for_each(|(a, b)| a.iter_mut().zip(b).for_each(|(a, b)| *a += b));
        a
    };
    node.fold(lat, init, visit, merge)
}

/// The node's members with their indices (in no particular order).
fn members(lat: &Lattice, node: &Node) -> Vec<([i64; 3], Vec3)> {
    let merge = |mut a: Vec<_>, mut b: Vec<_>| {
        a.append(&mut b);
        a
    };
    node.fold(lat, Vec::new, |v, q, p| v.push((q, p)), merge)
}

/// The plane along which `hist` (members per plane) reaches the member of rank `m` (from 0),
/// and that member's rank within the plane.
fn plane_of_rank(hist: &[usize], m: usize) -> (usize, usize) {
    let mut before = 0;
    for (i, &c) in hist.iter().enumerate() {
        if m < before + c {
            return (i, m - before);
        }
        before += c;
    }
    unreachable!("rank {m} of {before} members")
}

/// The key from `axis` of the node's member of rank `m` by that key, `hist` the members per plane
/// across `axis`: the plane, then the line in it, then the point on it.
fn key_of_rank(lat: &Lattice, node: &Node, axis: usize, hist: &[usize], m: usize) -> [i64; 3] {
    let (b, c) = ((axis + 1) % 3, (axis + 2) % 3);
    let (plane, m) = plane_of_rank(hist, m);
    let v = node.lo[axis] + plane as i64;
    let in_plane = node.plane(axis, v);
    let (line, m) = plane_of_rank(&histograms(lat, &in_plane)[b], m);
    let w = node.lo[b] + line as i64;
    let on_line = in_plane.plane(b, w);
    let (point, _) = plane_of_rank(&histograms(lat, &on_line)[c], m);
    [v, w, node.lo[c] + point as i64]
}

/// Append to `out` the rows `rows` that lie in `node`, whose members are the rows `span`.
fn descend(lat: &Lattice, mut node: Node, span: Range<usize>, rows: &Range<usize>, out: &mut Vec<Vec3>) {
    let n = span.len();
    if n <= LEAF || (rows.start <= span.start && span.end <= rows.end) {
        // The node's order is that of its members alone, as in the whole body's.
        let ordered = bisection_order(members(lat, &node));
        let clamp = |i: usize| i.clamp(span.start, span.end) - span.start;
        let (a, b) = (clamp(rows.start), clamp(rows.end).max(clamp(rows.start)));
        out.extend_from_slice(&ordered[a..b]);
        return;
    }
    let h = histograms(lat, &node);
    // The members' own index box (as the bisection takes it), and its longest extent.
    let mut hist: [&[usize]; 3] = [&[]; 3];
    for k in 0..3 {
        let first = h[k].iter().position(|&c| c > 0).expect("a node with members");
        let last = h[k].iter().rposition(|&c| c > 0).expect("a node with members");
        (node.lo[k], node.hi[k]) = (node.lo[k] + first as i64, node.lo[k] + last as i64);
        hist[k] = &h[k][first..=last];
    }
    let (lo, hi) = (node.lo, node.hi);
    let axis = (0..3).fold(0, |best, k| if hi[k] - lo[k] > hi[best] - lo[best] { k } else { best });
    let pivot = key_of_rank(lat, &node, axis, hist[axis], n / 2);
    let mid = span.start + n / 2;
    let [low, high] = node.split(axis, pivot);
    for (child, s) in [(low, span.start..mid), (high, mid..span.end)] {
        if s.start < rows.end && rows.start < s.end {
            descend(lat, child, s, rows, out);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::{bisection_range, count};
    use crate::math::Vec3;
    use crate::ranks::even_bounds;
    use crate::scenario::bisection::bisection_order;
    use crate::scenario::geometry::Shape;
    use crate::scenario::lattice::Lattice;

    /// Shapes of every kind: a box with a spacing per axis, a sphere, a tube off the axes.
    fn shapes() -> Vec<(Shape, Vec3)> {
        let tube = Shape::Cylinder {
            base: Vec3::new(0.1, -0.2, 0.3),
            axis: Vec3::new(1.0, 2.0, 2.0) / 3.0,
            radius: 0.9,
            length: 2.3,
            inner_radius: 0.35,
        };
        vec![
            (Shape::Box { min: Vec3::new(-1.0, 0.0, 0.5), max: Vec3::new(2.0, 1.0, 1.2) }, Vec3::new(0.1, 0.07, 0.05)),
            (Shape::Sphere { center: Vec3::new(0.5, 0.5, -0.25), radius: 1.0 }, Vec3::repeat(0.09)),
            (tube, Vec3::repeat(0.1)),
        ]
    }

    /// Any range of a body's rows is the slice of the whole body's bisection order, bit for bit:
    /// the even shares of 1 to 7 ranks, ranges across a few nodes, single rows, and none.
    #[test]
    fn a_range_of_rows_is_the_slice_of_the_whole_bisection_order() {
        for (shape, d) in shapes() {
            let lat = Lattice::new(&shape, d);
            let whole = bisection_order(lat.indexed());
            let n = whole.len();
            assert!(n > 3000, "{n} points");
            assert_eq!(count(&lat), n);
            let mut ranges: Vec<_> =
                (1..=7).flat_map(|r| even_bounds(n, r).windows(2).map(|b| b[0]..b[1]).collect::<Vec<_>>()).collect();
            ranges.extend([0..0, 5..5, 7..8, n / 3..n / 3 + 1, 13..n - 17, n / 2 - 9..n / 2 + 9, n - 1..n, 0..n + 10]);
            for rows in ranges {
                let want = &whole[rows.start.min(n)..rows.end.min(n)];
                let got = bisection_range(&lat, n, rows.clone());
                assert!(
                    got == want,
                    "{shape:?}: rows {rows:?} differ from the whole order's ({} of {})",
                    got.len(),
                    want.len()
                );
            }
        }
    }
}
