//! Artificial viscosity (docs/physics.md#artificial-viscosity; Monaghan & Gingold 1983), for
//! approaching pairs only (`v_ij . x_ij < 0`), with the Balsara (1995) shear limiter:
//!
//! `phi_ij = h_ij v_ij . x_ij / (r^2 + 0.01 h_ij^2)`,
//! `Pi_ij = (-alpha c_ij phi_ij + beta phi_ij^2) / rho_ij`,
//! `c_ij = (c_i + c_j)/2`, `rho_ij = (rho_i + rho_j)/2`;
//!
//! with the limiter `Pi_ij <- Pi_ij (f_i + f_j)/2`,
//! `f_i = |div v_i| / (|div v_i| + |curl v_i| + 1e-4 c_i/h_i)` from the velocity gradient of the
//! previous evaluation (the pass writes the new factors and reads the old ones).

use crate::math::{Mat3, Real, Vec3};

/// `Pi_ij` of an approaching pair (`vx = v_ij . x_ij < 0`; the caller tests it) (m^5/(kg s^2)),
/// before the Balsara weight.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub fn monaghan_gingold(
    vx: Real,
    r2: Real,
    eta2: Real,
    hij: Real,
    (alpha, beta): (Real, Real),
    (ci, cj): (Real, Real),
    (rhoi, rhoj): (Real, Real),
) -> Real {
    let phi = hij * vx / (r2 + eta2);
    (-alpha * 0.5 * (ci + cj) * phi + beta * phi * phi) / (0.5 * (rhoi + rhoj))
}

/// The Balsara weight of a pair, `(f_i + f_j)/2`.
#[inline(always)]
pub fn balsara_weight(fi: Real, fj: Real) -> Real {
    0.5 * (fi + fj)
}

/// The Balsara factor of a row from its velocity gradient `l`, sound speed and smoothing length:
/// `|div v| / (|div v| + |curl v| + 1e-4 c/h)`.
#[inline(always)]
pub fn balsara_factor(l: &Mat3, c: Real, h: Real) -> Real {
    let div = l.trace().abs();
    let curl = Vec3::new(l[(2, 1)] - l[(1, 2)], l[(0, 2)] - l[(2, 0)], l[(1, 0)] - l[(0, 1)]).norm();
    div / (div + curl + 1e-4 * c / h)
}

/// The viscous heating share of the pair's `de_i/dt` (W/kg), `1/2 m_j Pi_ij v_ij . grad W`.
#[inline(always)]
pub fn heating(mj: Real, pi_ij: Real, vdotg: Real) -> Real {
    0.5 * mj * pi_ij * vdotg
}
