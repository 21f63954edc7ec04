//! Momentum (docs/physics.md#momentum; paper Eqs. 1b, 2a, Libersky et al. 1993):
//!
//! `dv_i/dt = sum_j m_j (sigma_i/rho_i^2 + sigma_j/rho_j^2 - Pi_ij I) grad_i W_ij`,
//! `sigma = -p I + S`,
//!
//! with the stress quotients weighted `(w_i, w_j)` ([`super::colagrossi_landrini`]) and `Pi_ij`
//! the artificial viscosity ([`super::artificial_viscosity`]). Without strength `sigma = -p I`
//! and the pair force is `-m_j (p_i/rho_i^2 + p_j/rho_j^2 + Pi_ij) grad_i W_ij`.

use crate::math::{Real, Sym3, Vec3};

/// The weighted pair stress `w_i sigma_i/rho_i^2 + w_j sigma_j/rho_j^2` (m^5/(kg s^2)).
#[inline(always)]
pub fn pair_stress(sri: Sym3, srj: Sym3, wi: Real, wj: Real) -> Sym3 {
    sri * wi + srj * wj
}

/// The pair's acceleration of `i` with strength: `(pair stress) grad W m_j - grad W (m_j Pi_ij)`.
#[inline(always)]
pub fn with_stress(pair_stress: Sym3, gw: Vec3, mj: Real, pi_ij: Real) -> Vec3 {
    pair_stress.mul_vec(&gw) * mj - gw * (mj * pi_ij)
}

/// The pair's acceleration of `i` without strength: `-m_j (w_i p_i/rho_i^2 + w_j p_j/rho_j^2 +
/// Pi_ij) grad W`.
#[inline(always)]
pub fn pressure_only(pri: Real, prj: Real, wi: Real, wj: Real, gw: Vec3, mj: Real, pi_ij: Real) -> Vec3 {
    gw * (-mj * (pri * wi + prj * wj + pi_ij))
}
