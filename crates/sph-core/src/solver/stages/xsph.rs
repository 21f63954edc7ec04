//! XSPH stage (`[sph] xsph`; [`crate::solver::terms::xsph`], docs/physics.md#xsph): before the
//! drift, the XSPH velocity of every real particle from the state the drift starts from: the
//! positions `x^n`, the half-step velocities `v^(n+1/2)` and densities `rho^(n+1/2)` (in the rate
//! slots after the half kick), over the neighbour lists of the last evaluation (built at `x^n` or
//! earlier within the Verlet skin) and the mirror rows (a ghost takes its parent's half-step
//! velocity in its frame, free slip). A function of the state: nothing to checkpoint.

use crate::boundary;
use crate::kernel::{CubicSpline, Kernel, KernelKind, WendlandC2};
use crate::math::{Real, Vec3};
use crate::neighbors::NeighbourList;
use crate::par::map_rows;
use crate::ranks::share_rows;
use crate::solver::rows::Column;
use crate::solver::terms::xsph;
use crate::solver::Solver;
use std::ops::Range;

/// What the XSPH sum reads of every row (real rows and mirror rows): positions, masses and
/// smoothing lengths of all rows; half-step velocities and densities of the real rows (the rate
/// slots) and, for the mirror rows only, their parents' in their frames.
pub(crate) struct XsphInput<'a> {
    pub(crate) x: &'a [Vec3],
    pub(crate) m: &'a [Real],
    pub(crate) h: &'a [Real],
    pub(crate) v_real: &'a [Vec3],
    pub(crate) rho_real: &'a [Real],
    pub(crate) v_ghost: &'a [Vec3],
    pub(crate) rho_ghost: &'a [Real],
}

impl XsphInput<'_> {
    /// Half-step velocity and density of row `j`.
    #[inline]
    fn state(&self, j: usize) -> (&Vec3, Real) {
        let n = self.v_real.len();
        if j < n {
            (&self.v_real[j], self.rho_real[j])
        } else {
            (&self.v_ghost[j - n], self.rho_ghost[j - n])
        }
    }
}

impl Solver {
    /// The XSPH stage: `half_step.xsph` <- the drift velocity of every real row (of the rows
    /// this process sums, [`Solver::summed_rows`]; the others' from their owners).
    pub(crate) fn xsph_stage(&mut self) {
        let eps = self.plan.xsph.expect("the plan runs XSPH only with an epsilon");
        let p = &self.particles;
        let n = p.n_real;
        let (v_half, rho_half) = (&self.rates.a, &self.rates.dlnrho);
        let frames = boundary::ghost_frames(&self.walls);
        // A ghost's half-step velocity and density are its parent's, in its frame.
        let (v_ghost, rho_ghost): (Vec<Vec3>, Vec<Real>) = (p.ghost_of.iter())
            .map(|&(parent, f)| {
                let parent = parent as usize;
                (frames[f as usize].image_velocity(&self.walls, &v_half[parent]), rho_half[parent])
            })
            .unzip();
        let inp = XsphInput {
            x: &p.x,
            m: &p.m,
            h: &p.h,
            v_real: &v_half[..n],
            rho_real: &rho_half[..n],
            v_ghost: &v_ghost,
            rho_ghost: &rho_ghost,
        };
        let (nl, rows) = (&self.neighbours.nl, self.summed_rows());
        let mut xsph = match self.scenario.kernel {
            KernelKind::CubicSpline => drift_velocities::<CubicSpline>(nl, &inp, (n, rows), eps),
            KernelKind::WendlandC2 => drift_velocities::<WendlandC2>(nl, &inp, (n, rows), eps),
        };
        share_rows(self.ranks.as_mut(), Column::Vec3(&mut xsph));
        self.half_step.xsph = xsph;
    }
}

/// `v_i + epsilon sum_j (m_j/rho_ij) (v_j - v_i) W_ij` of the real rows `rows.1` of `0..rows.0`
/// (zero for the others), over their neighbours inside the support `K::SUPPORT h_ij` (the pass's
/// pairs), added in list order.
pub(crate) fn drift_velocities<K: Kernel>(
    nl: &NeighbourList,
    inp: &XsphInput,
    (n_real, rows): (usize, Range<usize>),
    eps: Real,
) -> Vec<Vec3> {
    map_rows(n_real, rows, Vec3::zeros(), |i| {
        let mut sum = Vec3::zeros();
        let (vi, rhoi) = inp.state(i);
        for &j in nl.row(i) {
            let j = j as usize;
            let r2 = (inp.x[i] - inp.x[j]).norm_squared();
            let hij = 0.5 * (inp.h[i] + inp.h[j]);
            let rc = K::SUPPORT * hij;
            if r2 >= rc * rc {
                continue;
            }
            let w = K::w(r2.sqrt(), hij);
            let (vj, rhoj) = inp.state(j);
            sum += xsph::pair(inp.m[j], rhoi, rhoj, vi, vj, w);
        }
        vi + sum * eps
    })
}
