//! Kernel-gradient correction (docs/physics.md#kernel-gradient-correction; `[sph] kernel_gradient =
//! "corrected"`): the normalisation of Randles & Libersky (1996), in the symmetrised form that
//! Bonet & Lok (1999) give for the conservation equations.
//!
//! Near a free surface the kernel's support is cut and `sum_j V_j (f_j - f_i) grad_i W_ij`
//! underestimates the gradient of even a linear field `f`. With `x_ij = x_i - x_j`, `V_j = m_j/rho_j`,
//!
//! `B_i = -sum_j V_j grad_i W_ij (x) x_ij`, `L_i = B_i^-1`
//!
//! makes `L_i sum_j V_j (f_j - f_i) grad_i W_ij` exact for every linear `f` (Randles & Libersky
//! 1996, Eq. 23); `B_i = I` in the bulk of a regular lattice. `B_i` is symmetric (`grad_i W_ij` is
//! parallel to `x_ij`). Its eigenvalues are floored at [`LAMBDA_MIN`] before the inversion, so that
//! a particle with a nearly one-sided or one-dimensional neighbourhood (a free corner, a lone
//! fragment) is amplified at most `1/LAMBDA_MIN` times along any direction.
//!
//! - The **velocity gradient** of the constitutive law takes `L_i grad_i W_ij` (exact for linear
//!   velocity fields, the Randles-Libersky strain rate).
//! - The **pair exchanges** (momentum, continuity, energy, viscosity, heat, artificial stress) take
//!   `G_ij = (L_i + L_j)/2 grad_i W_ij`, which is antisymmetric (`G_ji = -G_ij`): the pair forces
//!   stay equal and opposite, so linear momentum and total energy are conserved as without the
//!   correction (Bonet & Lok 1999, section 3.3), and `de = (p/rho^2) drho` still holds per pair.
//!
//! A mirror ghost takes its parent's matrix in its frame, `L_g = R L R^T`.

use crate::math::{Mat3, Real, Sym3, Vec3};

/// Floor of the eigenvalues of `B_i` before the inversion: the correction amplifies a gradient at
/// most four times along any direction. A half-space neighbourhood (a flat free surface) has
/// `B_nn` of about 1/2, well above it; fixed before any run, not tuned.
pub const LAMBDA_MIN: Real = 0.25;

/// Add the pair's share to `b`: `b -= V_j grad_i W_ij (x) x_ij`, with `grad_i W_ij = g x_ij`
/// (`g = (dW/dr)/r`), so the share is the symmetric `-V_j g x_ij (x) x_ij`.
#[inline]
pub fn accumulate(b: &mut Sym3, dx: Vec3, g: Real, vj: Real) {
    let w = -vj * g;
    b.xx += w * dx.x * dx.x;
    b.yy += w * dx.y * dx.y;
    b.zz += w * dx.z * dx.z;
    b.xy += w * dx.x * dx.y;
    b.xz += w * dx.x * dx.z;
    b.yz += w * dx.y * dx.z;
}

/// The gradients of one pair: `(G_ij, L_i grad_i W_ij)` for the exchanges and for the velocity
/// gradient, from `grad_i W_ij` and the two rows' matrices.
#[inline(always)]
pub fn pair_gradients(li: &Sym3, lj: &Sym3, gw: Vec3) -> (Vec3, Vec3) {
    let own = li.mul_vec(&gw);
    (0.5 * (own + lj.mul_vec(&gw)), own)
}

/// `L = B^-1` with the eigenvalues of `B` floored at [`LAMBDA_MIN`]: the plain inverse (by
/// cofactors) when the smallest eigenvalue is above the floor, which is every particle away from a
/// surface; otherwise from `B`'s eigen-decomposition. The identity for an empty neighbourhood.
pub fn inverse(b: &Sym3) -> Sym3 {
    if *b == Sym3::ZERO {
        return Sym3::isotropic(1.0);
    }
    if smallest_eigenvalue(b) >= LAMBDA_MIN {
        return cofactor_inverse(b);
    }
    let eig = nalgebra::SymmetricEigen::new(b.to_mat());
    let inv = Mat3::from_diagonal(&eig.eigenvalues.map(|l| 1.0 / l.max(LAMBDA_MIN)));
    Sym3::sym_part(&(eig.eigenvectors * inv * eig.eigenvectors.transpose()))
}

/// The inverse of a symmetric matrix by its cofactors over its determinant (the caller ensures
/// that it is positive definite).
fn cofactor_inverse(b: &Sym3) -> Sym3 {
    let c_xx = b.yy * b.zz - b.yz * b.yz;
    let c_xy = b.xz * b.yz - b.xy * b.zz;
    let c_xz = b.xy * b.yz - b.xz * b.yy;
    let det = b.xx * c_xx + b.xy * c_xy + b.xz * c_xz;
    let k = 1.0 / det;
    Sym3 {
        xx: c_xx * k,
        yy: (b.xx * b.zz - b.xz * b.xz) * k,
        zz: (b.xx * b.yy - b.xy * b.xy) * k,
        xy: c_xy * k,
        xz: c_xz * k,
        yz: (b.xy * b.xz - b.xx * b.yz) * k,
    }
}

/// The smallest eigenvalue of a symmetric 3x3 matrix in closed form (Smith 1961: the eigenvalues
/// of `A = q I + p C` are `q + 2 p cos(phi + 2 pi k/3)`, `phi = acos(det(C)/2)/3`).
pub fn smallest_eigenvalue(a: &Sym3) -> Real {
    let p1 = a.xy * a.xy + a.xz * a.xz + a.yz * a.yz;
    let q = a.trace() / 3.0;
    let (dx, dy, dz) = (a.xx - q, a.yy - q, a.zz - q);
    let p2 = dx * dx + dy * dy + dz * dz + 2.0 * p1;
    if p2 <= 0.0 {
        return q;
    }
    let p = (p2 / 6.0).sqrt();
    let c = Sym3 { xx: dx / p, yy: dy / p, zz: dz / p, xy: a.xy / p, xz: a.xz / p, yz: a.yz / p };
    let det =
        c.xx * (c.yy * c.zz - c.yz * c.yz) - c.xy * (c.xy * c.zz - c.yz * c.xz) + c.xz * (c.xy * c.yz - c.yy * c.xz);
    let phi = (0.5 * det).clamp(-1.0, 1.0).acos() / 3.0;
    q + 2.0 * p * (phi + 2.0 * std::f64::consts::FRAC_PI_3).cos()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sym(xx: Real, yy: Real, zz: Real, xy: Real, xz: Real, yz: Real) -> Sym3 {
        Sym3 { xx, yy, zz, xy, xz, yz }
    }

    /// The closed-form smallest eigenvalue agrees with nalgebra's decomposition.
    #[test]
    fn smallest_eigenvalue_by_hand_and_by_decomposition() {
        assert!((smallest_eigenvalue(&sym(2.0, 3.0, 0.5, 0.0, 0.0, 0.0)) - 0.5).abs() < 1e-14);
        assert!((smallest_eigenvalue(&Sym3::isotropic(0.7)) - 0.7).abs() < 1e-15);
        let b = sym(1.1, 0.9, 0.6, 0.2, -0.1, 0.15);
        let eig = nalgebra::SymmetricEigen::new(b.to_mat()).eigenvalues.min();
        assert!((smallest_eigenvalue(&b) - eig).abs() < 1e-12, "{} {eig}", smallest_eigenvalue(&b));
    }

    /// A well-conditioned `B` is inverted exactly; a `B` with an eigenvalue below the floor has it
    /// raised to the floor: `diag(2, 1, 0.1)` gives `diag(1/2, 1, 1/0.25)`.
    #[test]
    fn inverse_exact_above_the_floor_and_floored_below() {
        let b = sym(1.1, 0.9, 0.6, 0.2, -0.1, 0.15);
        let prod = b.to_mat() * inverse(&b).to_mat();
        assert!((prod - Mat3::identity()).abs().max() < 1e-14, "{prod}");
        let l = inverse(&sym(2.0, 1.0, 0.1, 0.0, 0.0, 0.0));
        let want = sym(0.5, 1.0, 4.0, 0.0, 0.0, 0.0);
        assert!((l.to_mat() - want.to_mat()).abs().max() < 1e-13, "{l:?}");
        assert_eq!(inverse(&Sym3::ZERO), Sym3::isotropic(1.0));
    }

    /// The exchange gradient is antisymmetric in the pair, the own gradient is `L_i grad W`.
    #[test]
    fn pair_gradient_is_antisymmetric() {
        let (li, lj) = (sym(1.2, 0.8, 1.0, 0.1, 0.0, -0.2), sym(0.9, 1.1, 1.3, 0.0, 0.3, 0.1));
        let gw = Vec3::new(0.3, -1.2, 0.7);
        let (g_ij, own) = pair_gradients(&li, &lj, gw);
        let (g_ji, _) = pair_gradients(&lj, &li, -gw);
        assert!((g_ij + g_ji).norm() < 1e-15);
        assert!((own - li.to_mat() * gw).norm() < 1e-15);
    }
}
