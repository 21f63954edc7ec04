//! The points a rank lists its own rows among at a rebuild of the halo decomposition, without
//! any rank holding every row's position: the ranks share the bounding box of every rank's new
//! own rows and the largest search radius in it (`7 R` values a rank), then every rank sends
//! each of its old own rows to the ranks that own it now or that may list it, the rows within
//! reach of their box (or whose wall images are). A pair `(i, j)` is listed when
//! `|x_i - x_j| < max(r_i, r_j)`, `r = SUPPORT h + skin` (`crate::neighbors`), and the distance
//! from `x_j` to the box of `i` is at most `|x_i - x_j|`, so every neighbour of an own row is
//! among the points a rank receives; the lists are then those of one process.

use crate::boundary::{self, WallState};
use crate::math::{Real, Vec3};
use crate::ranks::layout::{owner, Layout};
use crate::ranks::{exchange_lists, Exchange};
use std::ops::Range;

/// Points of the run in ascending global id: the rows a rank may list among.
#[derive(Debug, Default)]
pub(super) struct Candidates {
    pub gids: Vec<usize>,
    pub x: Vec<Vec3>,
    pub h: Vec<Real>,
}

impl Candidates {
    /// Every real row (a rank that holds the whole state).
    pub(super) fn every_row(x: &[Vec3], h: &[Real]) -> Candidates {
        Candidates { gids: (0..x.len()).collect(), x: x.to_vec(), h: h.to_vec() }
    }
}

/// The indices in `gids` (ascending) of the global rows `rows`, every one of which is there (so
/// consecutive).
pub(super) fn range_of(gids: &[usize], rows: &Range<usize>) -> Range<usize> {
    let start = gids.partition_point(|&g| g < rows.start);
    assert!(
        gids[start..].iter().take(rows.len()).copied().eq(rows.clone()),
        "a rank's own rows are missing from its candidates"
    );
    start..start + rows.len()
}

/// An axis-aligned box of rows and the largest search radius among them.
#[derive(Clone, Copy, Debug)]
struct Reach {
    lo: Vec3,
    hi: Vec3,
    radius: Real,
}

impl Reach {
    const VALUES: usize = 7;

    fn empty() -> Reach {
        Reach { lo: Vec3::repeat(Real::INFINITY), hi: Vec3::repeat(Real::NEG_INFINITY), radius: Real::NEG_INFINITY }
    }

    fn add(&mut self, x: &Vec3, radius: Real) {
        self.lo = self.lo.inf(x);
        self.hi = self.hi.sup(x);
        self.radius = self.radius.max(radius);
    }

    fn merge(&mut self, o: &Reach) {
        (self.lo, self.hi, self.radius) = (self.lo.inf(&o.lo), self.hi.sup(&o.hi), self.radius.max(o.radius));
    }

    fn values(&self) -> [f64; Reach::VALUES] {
        [self.lo.x, self.lo.y, self.lo.z, self.hi.x, self.hi.y, self.hi.z, self.radius]
    }

    fn from_values(v: &[f64]) -> Reach {
        Reach { lo: Vec3::new(v[0], v[1], v[2]), hi: Vec3::new(v[3], v[4], v[5]), radius: v[6] }
    }

    /// True when a point at `x` with search radius `radius` may pair with a row of the box: its
    /// distance from the box is at most the larger radius (with a margin of one part in 1e9: a
    /// point too many is harmless, one too few is not).
    fn near(&self, x: &Vec3, radius: Real) -> bool {
        if self.lo.x > self.hi.x {
            return false;
        }
        let gap = (self.lo - x).sup(&(x - self.hi)).sup(&Vec3::zeros());
        let reach = self.radius.max(radius) * (1.0 + 1e-9);
        gap.norm_squared() <= reach * reach
    }
}

/// The candidates of this rank's new own rows `bounds[rank]..bounds[rank + 1]`: every rank
/// sends, from its old own rows (`old`, positions `x` and smoothing lengths `h` in its local
/// numbering), the rows of each rank's new range and those near its box. `radius(h)` is a
/// row's search radius. A collective.
pub(super) fn exchange_candidates(
    ex: &dyn Exchange,
    old: &Layout,
    (x, h): (&[Vec3], &[Real]),
    bounds: &[usize],
    radius: impl Fn(Real) -> Real,
    walls: &[WallState],
) -> Candidates {
    let size = ex.size();
    let mut mine = vec![Reach::empty(); size];
    for i in old.own.clone() {
        mine[owner(bounds, old.gids[i])].add(&x[i], radius(h[i]));
    }
    let local: Vec<f64> = mine.iter().flat_map(Reach::values).collect();
    let mut all = vec![0.0; local.len() * size];
    ex.all_gather(&local, &vec![local.len(); size], &mut all);
    let mut boxes = vec![Reach::empty(); size];
    for (k, v) in all.chunks_exact(Reach::VALUES).enumerate() {
        boxes[k % size].merge(&Reach::from_values(v));
    }
    let frames = boundary::ghost_frames(walls);
    let mut lists = vec![Vec::new(); size];
    for i in old.own.clone() {
        let (g, r) = (old.gids[i], radius(h[i]));
        let new_owner = owner(bounds, g);
        let images: Vec<Vec3> = (frames.iter().enumerate())
            .filter(|(f, frame)| boundary::makes_ghost(walls, *f, frame, &x[i], r))
            .map(|(_, frame)| frame.image(walls, &x[i]))
            .collect();
        for (q, b) in boxes.iter().enumerate() {
            if q == new_owner || b.near(&x[i], r) || images.iter().any(|y| b.near(y, r)) {
                lists[q].extend([g as f64, x[i].x, x[i].y, x[i].z, h[i]]);
            }
        }
    }
    let mut got: Vec<(usize, Vec3, Real)> = exchange_lists(ex, &lists)
        .iter()
        .flat_map(|l| l.chunks_exact(5).map(|v| (v[0] as usize, Vec3::new(v[1], v[2], v[3]), v[4])))
        .collect();
    got.sort_unstable_by_key(|c| c.0);
    let mut c = Candidates::default();
    for (g, x, h) in got {
        c.gids.push(g);
        c.x.push(x);
        c.h.push(h);
    }
    c
}
