//! XSPH (Monaghan 1989, "On the problem of penetration in particle methods", J. Comput. Phys. 82,
//! 1-15, Eq. 2.4; docs/physics.md#xsph): the particles move with their velocity corrected towards
//! the mean of their neighbours',
//!
//! ```text
//! dx_i/dt = v_i + epsilon sum_j (m_j / rho_ij) (v_j - v_i) W_ij,   rho_ij = (rho_i + rho_j) / 2,
//! ```
//!
//! while the momentum, energy and continuity equations keep `v_i`. The pair term is antisymmetric
//! in `i` and `j` once multiplied by `m_i` (`m_i m_j / rho_ij` is symmetric, `v_j - v_i` changes
//! sign), so `sum_i m_i dx_i/dt = sum_i m_i v_i`: the correction moves no centre of mass.

use crate::math::{Real, Vec3};

/// One neighbour's term of the sum, `(m_j / rho_ij) (v_j - v_i) W_ij` (without `epsilon`).
#[inline]
pub fn pair(m_j: Real, rho_i: Real, rho_j: Real, v_i: &Vec3, v_j: &Vec3, w: Real) -> Vec3 {
    (v_j - v_i) * (m_j / (0.5 * (rho_i + rho_j)) * w)
}

#[cfg(test)]
mod tests {
    use super::pair;
    use crate::math::Vec3;

    #[test]
    fn the_pair_term_is_antisymmetric_with_the_masses() {
        let (mi, mj, ri, rj, w) = (2.0e-3, 3.0e-3, 7800.0, 8100.0, 1.7e5);
        let (vi, vj) = (Vec3::new(10.0, -3.0, 2.0), Vec3::new(-4.0, 5.0, 1.0));
        let ij = pair(mj, ri, rj, &vi, &vj, w) * mi;
        let ji = pair(mi, rj, ri, &vj, &vi, w) * mj;
        assert!((ij + ji).norm() <= 1e-15 * ij.norm(), "{ij:?} {ji:?}");
        // By hand: m_j / rho_ij W = 3e-3 / 7950 * 1.7e5 = 0.0641509..., times (v_j - v_i).
        let k = 3.0e-3 / 7950.0 * 1.7e5;
        assert!((pair(mj, ri, rj, &vi, &vj, w) - Vec3::new(-14.0, 8.0, -1.0) * k).norm() < 1e-13);
        assert_eq!(pair(mj, ri, rj, &vi, &vi, w), Vec3::zeros());
    }
}
