//! Artificial heat (docs/physics.md#artificial-heat; Monaghan 1995 as in Liu & Liu 2003; paper
//! Eq. 2b):
//!
//! `H_i = sum_j 2 m_j q_ij (e_i - e_j) x_ij . grad_i W_ij / (rho_ij (r^2 + 0.01 h_ij^2))`,
//! `q_ij = (q_i + q_j)/2`, `rho_ij = (rho_i + rho_j)/2`,
//!
//! with the diffusivity `q_i = g1 h_i c_i + g2 h_i^2 |div v_i|` in compression (`div v_i < 0`,
//! from the previous evaluation), else 0. This is the dimensionally consistent reading (`q` in
//! m^2/s makes `H` a rate of specific energy); the form `g1 h c |div v| + g2 h^2 (div v)^2` has
//! the units of a viscous pressure over density and, taken as a diffusivity, is unstable by
//! orders of magnitude (docs/physics.md#artificial-heat).

use crate::math::{Real, Vec3};

/// The diffusivity `q_i` (m^2/s) of a row with smoothing length `h`, sound speed `c` and the
/// previous `div v`.
#[inline]
pub fn diffusivity(g1: Real, g2: Real, h: Real, c: Real, divv: Real) -> Real {
    if divv < 0.0 {
        g1 * h * c + g2 * h * h * divv.abs()
    } else {
        0.0
    }
}

/// One pair's share of `H_i` (W/kg).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub fn pair(
    mj: Real,
    (qi, qj): (Real, Real),
    (ei, ej): (Real, Real),
    (rhoi, rhoj): (Real, Real),
    dx: Vec3,
    gw: Vec3,
    r2: Real,
    eta2: Real,
) -> Real {
    let qij = 0.5 * (qi + qj);
    let rhoij = 0.5 * (rhoi + rhoj);
    2.0 * mj * qij * (ei - ej) * dx.dot(&gw) / (rhoij * (r2 + eta2))
}
