//! The Verlet skin (docs/physics.md#verlet-skin): the neighbour lists are built with a search
//! radius `SUPPORT (1 + headroom) h + skin`, and rebuilt only once a pair that can now interact may
//! be missing from them. The skin is a fraction (`skin_fraction`) of the support radius at the
//! smallest initial `h`.

use crate::math::{Real, Vec3};
use crate::par::GRAIN;
use crate::solver::Solver;
use rayon::prelude::*;
use std::ops::Range;

/// Per cell of [`Solver::skin_used_local`]: the displacement bounding box and the largest `h`
/// growth beyond the headroom.
#[derive(Clone, Copy)]
pub(crate) struct Cell {
    pub(crate) lo: Vec3,
    pub(crate) hi: Vec3,
    pub(crate) dh: Real,
    pub(crate) used: bool,
}

impl Cell {
    pub(crate) const EMPTY: Cell = Cell {
        lo: Vec3::new(Real::INFINITY, Real::INFINITY, Real::INFINITY),
        hi: Vec3::new(Real::NEG_INFINITY, Real::NEG_INFINITY, Real::NEG_INFINITY),
        dh: 0.0,
        used: false,
    };

    /// The cell of one particle displaced by `d` whose `h` grew by `dh` beyond the headroom: a
    /// growth below 0 counts as 0 (the cut-off never shrinks into the skin), so a cell's `dh` is
    /// `max(0, dh_i)` over its particles, in whatever order they are merged.
    pub(crate) fn of(d: Vec3, dh: Real) -> Cell {
        let mut c = Cell::EMPTY;
        c.merge(&Cell { lo: d, hi: d, dh, used: true });
        c
    }

    pub(crate) fn merge(&mut self, o: &Cell) {
        self.lo = self.lo.inf(&o.lo);
        self.hi = self.hi.sup(&o.hi);
        self.dh = self.dh.max(o.dh);
        self.used |= o.used;
    }
}

/// The binning grid of [`Solver::skin_used_local`].
pub(crate) struct Grid {
    pub(crate) lo: Vec3,
    pub(crate) cell: Real,
    pub(crate) dims: [usize; 3],
    /// `list_support / SUPPORT`: the headroom factor of `h`.
    pub(crate) widen: Real,
}

impl Grid {
    /// The grid of `n` particles with positions in `lo..hi` and the largest `h` `hmax`: cells of
    /// at least the interaction reach `support hmax`, and at most about one per particle; `None`
    /// when the bounds are not finite.
    pub(crate) fn new(lo: Vec3, hi: Vec3, hmax: Real, n: usize, support: Real, widen: Real) -> Option<Grid> {
        let ext = hi - lo;
        if !(ext.iter().all(|e| e.is_finite()) && hmax.is_finite()) {
            return None;
        }
        let mut cell = (support * hmax * (1.0 + 1e-9)).max(ext.max() * 1e-9).max(Real::MIN_POSITIVE);
        let dims_for = |c: Real| [(ext.x / c) as usize + 1, (ext.y / c) as usize + 1, (ext.z / c) as usize + 1];
        while dims_for(cell).iter().fold(1usize, |a, k| a.saturating_mul(*k)) > n.max(64) {
            cell *= 1.25;
        }
        Some(Grid { lo, cell, dims: dims_for(cell), widen })
    }

    /// The cell holding `x`.
    pub(crate) fn index(&self, x: &Vec3) -> usize {
        let dims = self.dims;
        let at = |v: Real, d: usize| (((v - self.lo[d]) / self.cell) as usize).min(dims[d] - 1);
        (at(x.z, 2) * dims[1] + at(x.y, 1)) * dims[0] + at(x.x, 0)
    }

    /// The largest bound of cell `k` (`a`) against itself and its neighbours (`cell(j)`, `None`
    /// where empty): the diameter of their displacements' box plus the cut-off's growth.
    pub(crate) fn used_at(&self, k: usize, a: &Cell, support: Real, cell: impl Fn(usize) -> Option<Cell>) -> Real {
        let dims = self.dims;
        let mut used: Real = 0.0;
        let (ix, iy, iz) = (k % dims[0], (k / dims[0]) % dims[1], k / (dims[0] * dims[1]));
        for jz in iz.saturating_sub(1)..=(iz + 1).min(dims[2] - 1) {
            for jy in iy.saturating_sub(1)..=(iy + 1).min(dims[1] - 1) {
                for jx in ix.saturating_sub(1)..=(ix + 1).min(dims[0] - 1) {
                    if let Some(b) = cell((jz * dims[1] + jy) * dims[0] + jx) {
                        let diam = (a.hi.sup(&b.hi) - a.lo.inf(&b.lo)).norm();
                        used = used.max(diam + support * a.dh.max(b.dh));
                    }
                }
            }
        }
        used
    }
}

/// The Verlet skin: a fraction of the support radius at the smallest initial `h`.
pub(crate) fn skin_length(sc: &crate::scenario::Scenario, h0: &[Real]) -> Real {
    let h_min = h0.iter().cloned().fold(Real::INFINITY, Real::min);
    sc.skin_fraction * sc.kernel.support() * h_min
}

impl Solver {
    /// Whether a pair that can now interact may be missing from the lists. A pair missing at the
    /// build was at least `R + skin` apart (`R = (1 + headroom) SUPPORT h_build`); it can interact
    /// now only if it has come closer by more than the skin left over by the growth of `h`, that is
    /// if `|d_i - d_j| + SUPPORT max(h - (1 + headroom) h_build) > skin` for the displacements `d`
    /// since the build. With walls the ghosts' mirrored motion is bounded by the global test
    /// ([`Solver::skin_used_global`]); without, only pairs that are close now can matter, and
    /// [`Solver::skin_used_local`] bounds `|d_i - d_j|` over neighbouring cells only.
    pub(crate) fn neighbours_stale(&self) -> bool {
        let walls = self.plan.ghosts || self.plan.repulsive;
        // On ranks holding halos the same values, over every rank's rows.
        let used = if self.holds_halo_only() && walls {
            self.skin_used_over_ranks()
        } else if self.holds_halo_only() {
            self.skin_used_local_over_ranks()
        } else if walls {
            self.skin_used_global()
        } else {
            self.skin_used_local()
        };
        // A NaN displacement counts as stale, so the health check sees the bad state.
        used.is_nan() || used > self.neighbours.skin
    }

    /// The skin used up, bounded globally: `|d_i - d_j| <= 2 max_k |d_k - u|` for any common
    /// translation `u` (taken as the centre of the displacements' bounding box, so a body in
    /// uniform motion costs nothing; zero with walls, which do not move).
    fn skin_used_global(&self) -> Real {
        let p = &self.particles;
        let n = p.n_real;
        let widen = self.list_support() / self.scenario.kernel.support();
        let (lo, hi, dhmax) =
            par_bounds(n, |i| (p.x[i] - self.neighbours.x_build[i], p.h[i] - widen * self.neighbours.h_build[i]));
        let u = if self.plan.ghosts || self.plan.repulsive {
            // Walls do not move: displacements count in absolute terms.
            Vec3::zeros()
        } else {
            0.5 * (lo + hi)
        };
        let rmax2 = (0..n)
            .into_par_iter()
            .with_min_len(GRAIN)
            .map(|i| (p.x[i] - self.neighbours.x_build[i] - u).norm_squared())
            .reduce(|| 0.0, Real::max);
        2.0 * rmax2.sqrt() + self.scenario.kernel.support() * dhmax
    }

    /// The skin used up, bounded per neighbourhood: the particles are binned at their current
    /// positions into cells no smaller than the largest interaction distance `SUPPORT max h`, so
    /// that any pair that can interact now lies in one cell or in two adjacent ones; for every such
    /// cell pair the diameter of the bounding box of all their displacements bounds `|d_i - d_j|`,
    /// and the largest `h` growth of the two cells bounds the cut-off's. Bodies that move as a
    /// whole, or expand smoothly, use up the skin far more slowly than the global bound says (the
    /// debris of an impact: km/s across the cloud, a few hundred m/s between neighbours).
    fn skin_used_local(&self) -> Real {
        let p = &self.particles;
        let n = p.n_real;
        if n == 0 {
            return 0.0;
        }
        let support = self.scenario.kernel.support();
        let widen = self.list_support() / support;
        let (lo, hi, hmax) = par_bounds(n, |i| (p.x[i], p.h[i]));
        let Some(grid) = Grid::new(lo, hi, hmax, n, support, widen) else { return Real::NAN };
        let Some(cells) = self.bin_displacements(&grid) else { return Real::NAN };
        let n_cells = grid.dims[0] * grid.dims[1] * grid.dims[2];
        // The largest bound over every cell and its neighbours (each unordered pair seen from
        // both sides); a maximum, so the order of the parallel reduction does not matter.
        (0..n_cells)
            .into_par_iter()
            .with_min_len(GRAIN)
            .map(|k| {
                let a = cells[k];
                if !a.used {
                    return 0.0;
                }
                grid.used_at(k, &a, support, |j| cells[j].used.then_some(cells[j]))
            })
            .reduce(|| 0.0, Real::max)
    }

    /// Bin the particles at their current positions into the cells of `grid`, each cell keeping
    /// the bounding box of its displacements since the build and its largest `h` growth; `None` if
    /// a displacement is NaN. Each thread bins a share of the particles into its own grid and the
    /// grids are merged (bounds, so the result is the sequential one), when the grids are small
    /// next to the particle columns; a scattered cloud with about a cell per particle is binned in
    /// one.
    fn bin_displacements(&self, grid: &Grid) -> Option<Vec<Cell>> {
        let p = &self.particles;
        let n = p.n_real;
        let (dims, empty) = (grid.dims, Cell::EMPTY);
        let n_cells = dims[0] * dims[1] * dims[2];
        // Bin the particles `range` into `cells`; false if a displacement is NaN.
        let bin = |range: Range<usize>, cells: &mut [Cell]| {
            for i in range {
                let x = &p.x[i];
                let k = grid.index(x);
                let d = x - self.neighbours.x_build[i];
                let dh = p.h[i] - grid.widen * self.neighbours.h_build[i];
                if d.iter().any(|v| v.is_nan()) || dh.is_nan() {
                    return false;
                }
                cells[k].merge(&Cell::of(d, dh));
            }
            true
        };
        let shares = rayon::current_num_threads().min(n.div_ceil(BIN_SHARE_MIN)).max(1);
        if shares > 1 && shares * n_cells * std::mem::size_of::<Cell>() <= n * BIN_BYTES_PER_PARTICLE {
            let share = n.div_ceil(shares);
            let grids: Option<Vec<Vec<Cell>>> = (0..shares)
                .into_par_iter()
                .map(|t| {
                    let mut cells = vec![empty; n_cells];
                    bin(t * share..((t + 1) * share).min(n), &mut cells).then_some(cells)
                })
                .collect();
            let mut grids = grids?;
            let mut cells = grids.swap_remove(0);
            cells.par_chunks_mut(GRAIN).enumerate().for_each(|(c, chunk)| {
                for g in &grids {
                    for (a, b) in chunk.iter_mut().zip(&g[c * GRAIN..]) {
                        a.merge(b);
                    }
                }
            });
            Some(cells)
        } else {
            let mut cells = vec![empty; n_cells];
            bin(0..n, &mut cells).then_some(cells)
        }
    }
}

/// The componentwise bounds `(min, max)` of `f(i).0` and the largest `f(i).1` (never below 0)
/// over `0..n`, in parallel. Minima and maxima do not depend on the order they are taken in
/// (NaN is ignored by `min`/`max` either way), so the result is that of a sequential loop.
pub(crate) fn par_bounds(n: usize, f: impl Fn(usize) -> (Vec3, Real) + Sync) -> (Vec3, Vec3, Real) {
    let empty = (Vec3::repeat(Real::INFINITY), Vec3::repeat(Real::NEG_INFINITY), 0.0);
    (0..n)
        .into_par_iter()
        .with_min_len(GRAIN)
        .fold(
            || empty,
            |(lo, hi, m): (Vec3, Vec3, Real), i| {
                let (v, s) = f(i);
                (lo.inf(&v), hi.sup(&v), m.max(s))
            },
        )
        .reduce(|| empty, |a, b| (a.0.inf(&b.0), a.1.sup(&b.1), a.2.max(b.2)))
}

/// Fewest particles per thread's share of the binning in [`Solver::skin_used_local`].
const BIN_SHARE_MIN: usize = 16 * 1024;

/// Most bytes per particle that the per-thread grids of [`Solver::skin_used_local`] may take
/// (beyond them the particles are binned in one grid). The check runs before the pass, whose
/// temporaries are larger, so the grids do not raise the step's memory peak.
const BIN_BYTES_PER_PARTICLE: usize = 16;
