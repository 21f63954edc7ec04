//! Kernel-correction stage (`[sph] kernel_gradient = "corrected"`;
//! docs/physics.md#kernel-gradient-correction): the Randles & Libersky (1996) matrix
//! `L_i = B_i^-1`, `B_i = -sum_j (m_j/rho_j) grad_i W_ij (x) x_ij`, of every row of the evaluation,
//! from the positions, masses and densities after the ghost refresh; the force pass reads it
//! ([`crate::solver::terms::kernel_correction`]). A ghost row gets its parent's matrix in its frame,
//! `R L R^T`. A transient of the evaluation: a function of the state, so nothing to checkpoint.

use crate::boundary;
use crate::kernel::{CubicSpline, Kernel, KernelKind, WendlandC2};
use crate::math::{Real, Sym3, Vec3};
use crate::neighbors::NeighbourList;
use crate::par::map_rows;
use crate::ranks::share_rows;
use crate::solver::rows::Column;
use crate::solver::terms::kernel_correction;
use crate::solver::Solver;
use std::ops::Range;

impl Solver {
    /// The kernel-correction stage: `L` of the real rows this process sums
    /// ([`Solver::summed_rows`]; the other real rows' from their owners), then of every ghost row.
    pub(crate) fn kernel_correction_stage(&mut self) {
        let (p, rows) = (&self.particles, self.summed_rows());
        let nl = &self.neighbours.nl;
        let mut l = match self.scenario.kernel {
            KernelKind::CubicSpline => matrices::<CubicSpline>(nl, &p.x, &p.m, &p.rho, &p.h, (p.n_real, rows)),
            KernelKind::WendlandC2 => matrices::<WendlandC2>(nl, &p.x, &p.m, &p.rho, &p.h, (p.n_real, rows)),
        };
        share_rows(self.ranks.as_mut(), Column::Sym3(&mut l));
        let p = &self.particles;
        let frames = boundary::ghost_frames(&self.walls);
        let ghosts: Vec<Sym3> =
            p.ghost_of.iter().map(|&(parent, f)| l[parent as usize].congruence(&frames[f as usize].linear)).collect();
        l.extend(ghosts);
        self.half_step.correction = l;
    }
}

/// `L_i` of the real rows `rows.1` of `0..rows.0` (zero for the others) over their neighbours
/// inside the support `K::SUPPORT h_ij` (the pass's pairs).
pub(crate) fn matrices<K: Kernel>(
    nl: &NeighbourList,
    x: &[Vec3],
    m: &[Real],
    rho: &[Real],
    h: &[Real],
    (n_real, rows): (usize, Range<usize>),
) -> Vec<Sym3> {
    map_rows(n_real, rows, Sym3::ZERO, |i| {
        let mut b = Sym3::ZERO;
        for &j in nl.row(i) {
            let j = j as usize;
            let dx = x[i] - x[j];
            let r2 = dx.norm_squared();
            let hij = 0.5 * (h[i] + h[j]);
            let rc = K::SUPPORT * hij;
            if r2 >= rc * rc || r2 == 0.0 {
                continue;
            }
            let r = r2.sqrt();
            kernel_correction::accumulate(&mut b, dx, K::dw_dr(r, hij) / r, m[j] / rho[j]);
        }
        kernel_correction::inverse(&b)
    })
}
