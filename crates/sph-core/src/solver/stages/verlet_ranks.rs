//! The Verlet check of [`super::verlet_skin`] on ranks that hold halos: the same cells as one
//! process's (one grid from every rank's bounds), each rank binning its own rows, the occupied
//! cells merged across the ranks (bounds and maxima, exact in any order), so every rank finds the
//! serial run's value and rebuilds at the serial run's steps (each particle's cell made by
//! [`Cell::of`], as in one process: docs/parallel.md, "Halo fraction", for the bug it fixed).

use super::verlet_skin::{Cell, Grid};
use crate::math::{Real, Vec3};
use crate::ranks::gather_lists;
use crate::solver::Solver;

impl Solver {
    /// The skin used up, bounded per neighbourhood, over the rows of every rank: the value of
    /// `skin_used_local` in one process. A collective.
    pub(crate) fn skin_used_local_over_ranks(&self) -> Real {
        let (p, nb) = (&self.particles, &self.neighbours);
        let rk = self.ranks.as_ref().expect("ranks");
        let own = self.own_rows();
        let support = self.scenario.kernel.support();
        let widen = self.list_support() / support;
        let (mut lo, mut hi, mut hmax) = (Vec3::repeat(Real::INFINITY), Vec3::repeat(Real::NEG_INFINITY), 0.0);
        for i in own.clone() {
            (lo, hi, hmax) = (lo.inf(&p.x[i]), hi.sup(&p.x[i]), Real::max(hmax, p.h[i]));
        }
        let size = rk.exchange.size();
        let mut all = vec![0.0; 7 * size];
        rk.exchange.all_gather(&[lo.x, lo.y, lo.z, hi.x, hi.y, hi.z, hmax], &vec![7; size], &mut all);
        for v in all.chunks_exact(7) {
            lo = lo.inf(&Vec3::new(v[0], v[1], v[2]));
            hi = hi.sup(&Vec3::new(v[3], v[4], v[5]));
            hmax = hmax.max(v[6]);
        }
        let n = self.n_particles();
        let Some(grid) = Grid::new(lo, hi, hmax, n, support, widen) else { return Real::NAN };
        // This rank's occupied cells, then every rank's, merged.
        let mut nan = false;
        let mine: Vec<(usize, Cell)> = merged(own.map(|i| {
            let d = p.x[i] - nb.x_build[i];
            let dh = p.h[i] - widen * nb.h_build[i];
            nan |= d.iter().any(|v| v.is_nan()) || dh.is_nan();
            (grid.index(&p.x[i]), Cell::of(d, dh))
        }));
        let mut local = vec![f64::from(u8::from(nan))];
        for (k, c) in &mine {
            local.extend_from_slice(&[*k as f64, c.lo.x, c.lo.y, c.lo.z, c.hi.x, c.hi.y, c.hi.z, c.dh]);
        }
        let lists = gather_lists(&*rk.exchange, &local);
        if lists.iter().any(|l| l[0] != 0.0) {
            return Real::NAN;
        }
        let cells = merged(lists.iter().flat_map(|l| {
            l[1..].chunks_exact(8).map(|v| {
                let c = Cell { lo: Vec3::new(v[1], v[2], v[3]), hi: Vec3::new(v[4], v[5], v[6]), dh: v[7], used: true };
                (v[0] as usize, c)
            })
        }));
        let find = |j: usize| cells.binary_search_by_key(&j, |c| c.0).ok().map(|at| cells[at].1);
        cells.iter().map(|(k, a)| grid.used_at(*k, a, support, find)).fold(0.0, Real::max)
    }
}

/// The cells of `keyed` sorted by index, those of one index merged into one.
fn merged(keyed: impl Iterator<Item = (usize, Cell)>) -> Vec<(usize, Cell)> {
    let mut keyed: Vec<(usize, Cell)> = keyed.collect();
    keyed.sort_by_key(|c| c.0);
    let mut out: Vec<(usize, Cell)> = Vec::with_capacity(keyed.len());
    for (k, c) in keyed {
        match out.last_mut() {
            Some(last) if last.0 == k => last.1.merge(&c),
            _ => out.push((k, c)),
        }
    }
    out
}
