//! Velocity gradient (docs/physics.md#velocity-gradient; Libersky et al. 1993), strength or the
//! Balsara switch only:
//!
//! `L_i = sum_j (m_j/rho_j) (v_j - v_i) (x) grad_i W_ij`.
//!
//! It lives only until the end of its row, which turns it into the Jaumann stress rate
//! ([`crate::solver::stages::stress_rate`]) and the Balsara factor
//! ([`super::artificial_viscosity::balsara_factor`]): it is never stored per particle.

use crate::math::{Mat3, Real, Vec3};

/// Add the pair's share to `l`: `l -= (v_ij m_j/rho_j) (x) grad_i W_ij`.
#[inline(always)]
pub fn accumulate(l: &mut Mat3, dv: Vec3, gw: Vec3, mj: Real, rhoj: Real) {
    let w = mj / rhoj;
    *l -= (dv * w) * gw.transpose();
}
