//! Continuity (docs/physics.md#continuity; paper Eq. 1a, Libersky et al. 1993):
//!
//! `drho_i/dt = sum_j m_j w_ij v_ij . grad_i W_ij`,
//!
//! with `w_ij = 1` in the standard form and `w_ij = rho_i/rho_j` in the Colagrossi-Landrini form,
//! `drho_i/dt = rho_i sum_j (m_j/rho_j) v_ij . grad_i W_ij` ([`super::colagrossi_landrini`]).
//! The pass divides the sum by `rho_i` at the end of the row: the logarithmic rate
//! `d ln rho_i/dt = -div v_i` that the kicks, the Benz `h` and the artificial heat use.

use crate::math::Real;

/// One pair's share of `drho_i/dt` (kg/m^3/s): `m_j w_ij v_ij . grad_i W_ij`.
#[inline(always)]
pub fn pair(mj: Real, wi: Real, vdotg: Real) -> Real {
    mj * wi * vdotg
}
