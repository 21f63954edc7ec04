//! The Colagrossi-Landrini form (docs/physics.md#colagrossi-landrini; Colagrossi & Landrini 2003,
//! J. Comput. Phys. 191, 448, eqs. 10-11), `[sph] form = "colagrossi_landrini"`: the form for
//! interfaces with a density jump.
//!
//! The pair factors `sigma_i/rho_i^2 + sigma_j/rho_j^2` become `(sigma_i + sigma_j)/(rho_i rho_j)`,
//! `dv_i/dt = sum_j m_j ((sigma_i + sigma_j)/(rho_i rho_j) - Pi_ij I) grad_i W_ij`, the continuity
//! equation `drho_i/dt = rho_i sum_j (m_j/rho_j) v_ij . grad_i W_ij`, and the energy equation
//! `de_i/dt = sum_j (m_j/(rho_i rho_j)) (p_i v_ij - S_i v_ij) . grad_i W_ij +
//! 1/2 sum_j m_j Pi_ij v_ij . grad_i W_ij`, i.e. `(1/rho_i) sigma_i : L_i` with the velocity
//! gradient of `m_j/rho_j` weights. Momentum and total energy are conserved pair by pair as in the
//! standard form (swap `i, j`). In a uniform pressure the standard form leaves
//! `-p sum_j m_j (1/rho_i^2 + 1/rho_j^2) grad_i W_ij`, which is not zero where the density jumps
//! (it blows the light side of a contact apart); this form leaves
//! `-(2p/rho_i) sum_j (m_j/rho_j) grad_i W_ij`, the gradient of the kernel sum of unity, zero to
//! the order of the interpolation whatever the densities.
//!
//! In compact notation, with `w_ij = rho_i/rho_j`: `sigma_i/(rho_i rho_j) = (sigma_i/rho_i^2) w_ij`
//! and `sigma_j/(rho_i rho_j) = (sigma_j/rho_j^2)/w_ij`, which is how the pass evaluates it: the
//! other terms take the weights `(w_i, w_j)` this function returns. A run-time switch of the
//! scenario; the pass branches on it once per row and runs a pair loop specialised for the form,
//! so that no pair picks its weights at run time.

use crate::math::Real;

/// The weights `(w_i, w_j)` on the two rows' stress quotients: `(rho_i/rho_j, rho_j/rho_i)` in the
/// Colagrossi-Landrini form, `(1, 1)` in the standard one.
#[inline(always)]
pub fn weights(colagrossi_landrini: bool, rhoi: Real, rhoj: Real) -> (Real, Real) {
    if colagrossi_landrini {
        (rhoi / rhoj, rhoj / rhoi)
    } else {
        (1.0, 1.0)
    }
}
