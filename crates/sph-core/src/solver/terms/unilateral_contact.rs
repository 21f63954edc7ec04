//! Unilateral contact with a rigid wall (docs/physics.md#unilateral-contact).
//!
//! Mirror-ghost pairs of a wall with `unilateral = true` (`j` the ghost of a real `k`, unit normal
//! `n` pointing into the material) are a unilateral contact: the pair is left out of every sum of
//! the pass when it is in tension across the wall *and* pulls `i` towards it,
//! `n . (sigma_i/rho_i^2 + sigma_j/rho_j^2) . n > 0` and
//! `n . m_j (sigma_i/rho_i^2 + sigma_j/rho_j^2 - Pi_ij I) grad_i W_ij < 0`
//! (`sigma = -p I` without strength; the Colagrossi-Landrini weights with that form). The ghost's
//! normal stress `n . R sigma_k R . n` is its parent's, so the decision is the same for
//! `(i, ghost of k)` and `(k, ghost of i)`.
//!
//! A mirror image alone is a symmetry plane: it carries tension as well as compression and holds
//! a body that rebounds (the foot of an elastic column stays glued to the wall while the release
//! wave arrives, docs/verification.md). A rigid wall can only push: Signorini's contact condition,
//! normal traction `t_n = -n . sigma . n >= 0`, the gap opening where it would be negative (e.g.
//! Wriggers, *Computational Contact Mechanics*, 2nd ed. 2006, section 4.1). A released pair leaves
//! `i` a free surface there; a pair that is compressed normally, or pushed (the viscosity of an
//! approaching pair), stays. For fluids at positive pressure no pair is ever released. The wall's
//! energy account is the power of exactly the pairs that act. Without `unilateral` the wall is the
//! paper's mirror (a symmetry plane); a zero normal never releases a pair.

use crate::math::{Real, Sym3, Vec3};

/// The wall-normal component `n . (pair stress) . n` with strength.
#[inline(always)]
pub fn normal_stress(n: Vec3, pair_stress: &Sym3) -> Real {
    n.dot(&pair_stress.mul_vec(&n))
}

/// The wall-normal component without strength, `-(w_i p_i/rho_i^2 + w_j p_j/rho_j^2)`.
#[inline(always)]
pub fn normal_pressure(pri: Real, prj: Real, wi: Real, wj: Real) -> Real {
    -(pri * wi + prj * wj)
}

/// Whether the pair is let go of: tensile across the wall and pulling `i` into it.
#[inline(always)]
pub fn releases(normal_stress: Real, da: Vec3, n: Vec3) -> bool {
    normal_stress > 0.0 && da.dot(&n) < 0.0
}
