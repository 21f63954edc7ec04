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

//!
//! With `reconstruction = "van_leer"` the velocity jump is taken at the pair's midpoint
//! (Frontiere, Raskin & Owen 2017, sec. 2.3, after Christensen 1990): each velocity is
//! extrapolated there along its row's velocity gradient `L` of the previous evaluation,
//! `v_i' = v_i - (phi/2) L_i x_ij`, `v_j' = v_j + (phi/2) L_j x_ij`, so that
//! `v_ij' = v_ij - (phi/2) (L_i + L_j) x_ij`, with van Leer's limiter of the two rows' slopes along
//! the pair, `g_i = x_ij . L_i x_ij`, `g_j = x_ij . L_j x_ij`:
//! `phi = 4 g_i g_j / (g_i + g_j)^2` when `g_i g_j > 0`, else 0 (`4r/(1+r)^2`, `r = g_i/g_j`,
//! symmetric in `i` and `j`, at most 1). In a linear velocity field `phi = 1` and `v_ij' = 0`: no
//! viscosity where the flow is smooth, the whole jump where the slopes disagree (a front, an
//! extremum). `Pi_ij` stays symmetric, so momentum and energy are conserved as without it.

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

/// Van Leer's limiter of a pair's slopes `g_i`, `g_j` (see the module documentation):
/// `4 g_i g_j / (g_i + g_j)^2` when they have one sign, else 0.
#[inline(always)]
pub fn van_leer(gi: Real, gj: Real) -> Real {
    let prod = gi * gj;
    if prod > 0.0 {
        let sum = gi + gj;
        4.0 * prod / (sum * sum)
    } else {
        0.0
    }
}

/// The reconstructed velocity jump of a pair (m/s), `v_ij - (phi/2) (L_i + L_j) x_ij` with
/// `L_i x_ij = di`, `L_j x_ij = dj` (see the module documentation).
#[inline(always)]
pub fn reconstructed_jump(dv: Vec3, dx: Vec3, di: Vec3, dj: Vec3) -> Vec3 {
    let half_phi = 0.5 * van_leer(dx.dot(&di), dx.dot(&dj));
    dv - (di + dj) * half_phi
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

#[cfg(test)]
mod tests {
    use super::*;

    /// Van Leer's limiter by hand: `4 r/(1 + r)^2` of the slopes' ratio, symmetric, zero for
    /// slopes of opposite signs or a zero slope.
    #[test]
    fn van_leer_limiter_by_hand() {
        assert_eq!(van_leer(2.0, 2.0), 1.0);
        assert_eq!(van_leer(1.0, 3.0), 0.75); // r = 1/3: (4/3)/(16/9)
        assert_eq!(van_leer(3.0, 1.0), 0.75);
        assert_eq!(van_leer(-1.0, -3.0), 0.75);
        assert_eq!(van_leer(1.0, -3.0), 0.0);
        assert_eq!(van_leer(0.0, 3.0), 0.0);
    }

    /// The reconstructed jump by hand: `x_ij = (1, 0, 0)`, `v_ij = (-2, 0, 0)`, slopes along the
    /// pair `g_i = 1`, `g_j = 3` (limiter 0.75): `v_ij' = v_ij - 0.375 (L_i + L_j) x_ij`.
    #[test]
    fn reconstructed_jump_by_hand() {
        let (dx, dv) = (Vec3::new(1.0, 0.0, 0.0), Vec3::new(-2.0, 0.0, 0.0));
        let (di, dj) = (Vec3::new(1.0, 0.5, 0.0), Vec3::new(3.0, 0.0, -1.0));
        let j = reconstructed_jump(dv, dx, di, dj);
        assert_eq!(j, Vec3::new(-2.0 - 0.375 * 4.0, -0.375 * 0.5, 0.375));
    }
}
