//! Energy (docs/physics.md#energy; paper Eqs. 1c, 2b):
//!
//! `de_i/dt = 1/2 sum_j m_j (p_i/rho_i^2 + p_j/rho_j^2 + Pi_ij) v_ij . grad_i W_ij
//!           + (1/rho_i) S_i : edot_i`,
//!
//! the deviatoric power evaluated as `sum_j m_j (S_i/rho_i^2) : (v_j - v_i) (x) grad_i W_ij`: the
//! strain rate with `m_j/rho_i` weights, the form that pairs exactly with the momentum term so
//! that the total energy is conserved also where materials of different density meet (with
//! `m_j/rho_j` weights it is not). In the Colagrossi-Landrini form the pressure work is
//! `m_j (w_i p_i/rho_i^2 + Pi_ij/2) v_ij . grad_i W_ij` and the deviatoric power takes the weight
//! `w_ij` ([`super::colagrossi_landrini`]). The viscous share `1/2 m_j Pi_ij v_ij . grad W` is
//! also kept apart for the viscous-dissipation account ([`super::artificial_viscosity::heating`]).

use crate::math::{Real, Sym3, Vec3};

/// The pair's pressure and viscous work on `i` (W/kg).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub fn pressure_work(cl: bool, mj: Real, pri: Real, prj: Real, wi: Real, pi_ij: Real, vdotg: Real) -> Real {
    if cl {
        mj * (pri * wi + 0.5 * pi_ij) * vdotg
    } else {
        0.5 * mj * (pri + prj + pi_ij) * vdotg
    }
}

/// The pair's deviatoric power on `i` (W/kg): `-m_j w_i v_ij . (S_i grad W) / rho_i^2`, with `S_i`
/// the row's (damaged) deviatoric stress.
#[inline(always)]
pub fn deviatoric_power(mj: Real, wi: Real, dv: Vec3, si: &Sym3, gw: Vec3, rhoi: Real) -> Real {
    -mj * wi * dv.dot(&si.mul_vec(&gw)) / (rhoi * rhoi)
}
