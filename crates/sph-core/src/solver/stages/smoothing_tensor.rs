//! Anisotropic smoothing (ASPH; `[sph] smoothing = { scheme = "anisotropic" }`,
//! docs/physics.md#anisotropic-smoothing): the smoothing tensor `A_i` of every real particle
//! follows the deformation of the material around it,
//!
//! `dA_i/dt = L_i A_i + A_i L_i^T`,  `L_i` the velocity gradient at particle `i`,
//!
//! the rate of `F F^T` for the deformation gradient `F` (`dF/dt = L F`): a kernel ellipsoid is
//! carried like a material ellipsoid, so that its axes stay in proportion to the particle spacing
//! along them as the lattice is stretched or squeezed (Shapiro et al. 1996, section 2.4; Owen et
//! al. 1998, section 3, the "Lagrangian" evolution of the smoothing tensor). Its volume follows
//! the density (`d ln det A / dt = 2 div v`), so the number of neighbours stays that of the start.
//! `L_i` is the normalised SPH estimate ([`velocity_gradients`]), exact for a linear velocity field.
//!
//! It is advanced as the Benz `h` is: each half step multiplies by the half-step deformation
//! `F = I + (dt/2) L`, `A <- F A F^T` (positive definite for any `dt` that keeps `F` regular),
//! with the rate of the previous evaluation before the pass and the new one after it, and every
//! semi-axis is kept within `[h0/max_ratio, h0 max_ratio]`. `h_i` is the largest semi-axis
//! (the search radius of the lists); the time step takes the smallest.

use super::StepCtx;
use crate::kernel::anisotropic::{self, Ellipsoid};
use crate::kernel::{CubicSpline, Kernel, KernelKind, WendlandC2};
use crate::math::{Mat3, Real, Sym3, Vec3};
use crate::neighbors::NeighbourList;
use crate::par::{map_rows, GRAIN};
use crate::ranks::share_rows;
use crate::solver::rows::Column;
use crate::solver::terms::velocity_gradient;
use crate::solver::Solver;
use rayon::prelude::*;
use std::ops::Range;

impl Solver {
    /// The smoothing tensor's half kick and prediction before the evaluation, its final kick with
    /// the new rate after it (the stage appears twice, told apart by `ctx.evaluated`).
    pub(crate) fn smoothing_tensor_stage(&mut self, ctx: &StepCtx) {
        let (n, half) = (self.particles.n_real, ctx.half);
        let r = self.scenario.smoothing.max_ratio;
        let (h0, l) = (&self.consts.h0, &self.rates.tensor_rate);
        let p = &mut self.particles;
        let a = &mut p.smoothing_tensor.as_mut().expect("anisotropic smoothing has its tensors")[..n];
        let a_half = &mut self.half_step.a_half;
        let kick = |l: &Mat3, a: &Sym3| {
            let f = Mat3::identity() + l * half;
            Sym3::sym_part(&(f * a.to_mat() * f.transpose()))
        };
        if ctx.evaluated {
            (a.par_iter_mut().zip(&mut p.h[..n]).enumerate().with_min_len(GRAIN)).for_each(|(i, (a, h))| {
                (*a, *h) = anisotropic::clamp_axes(&kick(&l[i], &a_half[i]), h0[i] / r, h0[i] * r);
            });
        } else {
            a_half.resize(n, Sym3::ZERO);
            (a.par_iter_mut().zip(&mut a_half[..n]).zip(&mut p.h[..n]).enumerate().with_min_len(GRAIN)).for_each(
                |(i, ((a, a_half), h))| {
                    *a_half = kick(&l[i], a);
                    (*a, *h) = anisotropic::clamp_axes(&kick(&l[i], a_half), h0[i] / r, h0[i] * r);
                },
            );
        }
    }

    /// The rate of the smoothing tensors: `L_i` of every real particle at the evaluated state,
    /// over the pass's pairs (mirror rows included) with the anisotropic kernels (of the rows
    /// this process sums, [`Solver::summed_rows`]; the others' from their owners).
    pub(crate) fn smoothing_tensor_rate_stage(&mut self) {
        let (p, rows) = (&self.particles, self.summed_rows());
        let e = ellipsoids(p.smoothing_tensor.as_deref().unwrap_or(&[]));
        let (nl, state) = (&self.neighbours.nl, (&p.x[..], &p.v[..], &p.m[..], &p.rho[..]));
        let mut rate = match self.scenario.kernel {
            KernelKind::CubicSpline => velocity_gradients::<CubicSpline>(nl, state, &e, (p.n_real, rows)),
            KernelKind::WendlandC2 => velocity_gradients::<WendlandC2>(nl, state, &e, (p.n_real, rows)),
        };
        share_rows(self.ranks.as_mut(), Column::Mat3(&mut rate));
        self.rates.tensor_rate = rate;
    }
}

/// The smallest semi-axis `sqrt(lambda_min)` (m): the time step's smoothing length.
pub(crate) fn smallest_axis(a: &Sym3) -> Real {
    anisotropic::eigenvalues(a)[0].max(0.0).sqrt()
}

/// The ellipsoids of every row's smoothing tensor.
pub(crate) fn ellipsoids(a: &[Sym3]) -> Vec<Ellipsoid> {
    a.par_iter().with_min_len(GRAIN).map(Ellipsoid::of).collect()
}

/// The velocity gradient of the real rows `rows.1` of `0..rows.0` (zero for the others), normalised so that it is exact for a
/// linear velocity field (Randles & Libersky 1996; Bonet & Lok 1999):
///
/// `L_i = [sum_j V_j (v_j - v_i) (x) grad_i W_ij] [sum_j V_j (x_j - x_i) (x) grad_i W_ij]^-1`,
///
/// `V_j = m_j/rho_j`, with the symmetrised anisotropic gradient ([`anisotropic::pair`]), added in
/// list order; the plain sum where the second matrix is singular (a particle with fewer than three
/// neighbours out of a plane). Without the normalisation the kernel sums of a lattice at
/// `h = 1.3 dx` underestimate a stretch rate by about 2.6 % (docs/physics.md#anisotropic-smoothing),
/// and the tensors would lag the lattice they are meant to follow.
pub(crate) fn velocity_gradients<K: Kernel>(
    nl: &NeighbourList,
    (x, v, m, rho): (&[Vec3], &[Vec3], &[Real], &[Real]),
    e: &[Ellipsoid],
    (n_real, rows): (usize, Range<usize>),
) -> Vec<Mat3> {
    map_rows(n_real, rows, Mat3::zeros(), |i| {
        let (mut l, mut b) = (Mat3::zeros(), Mat3::zeros());
        for &j in nl.row(i) {
            let j = j as usize;
            let dx = x[i] - x[j];
            if let Some((gw, _)) = anisotropic::pair::<K>(&e[i], &e[j], &dx, dx.norm()) {
                velocity_gradient::accumulate(&mut l, v[i] - v[j], gw, m[j], rho[j]);
                velocity_gradient::accumulate(&mut b, dx, gw, m[j], rho[j]);
            }
        }
        b.try_inverse().map_or(l, |bi| l * bi)
    })
}
