//! Artificial stress against the tensile instability (docs/physics.md#artificial-stress;
//! Monaghan 2000, J. Comput. Phys. 159, 290; Gray, Monaghan & Swift 2001, Comput. Methods Appl.
//! Mech. Engrg. 190, 6641, the form for solids), opt-in:
//!
//! `dv_i/dt += sum_j m_j f_ij^n (R_i + R_j) grad_i W_ij`, `f_ij = W(r_ij, h_ij) / W(dp_ij, h_ij)`,
//!
//! `dp_ij` the mean initial particle spacing of the pair and `R_i` the artificial stress of
//! [`artificial_stress_tensor`]. `R` is a negative (compressive) correction where the material is
//! in tension, and `f^n` makes it strongest for pairs closer than the initial spacing: it opposes
//! the clumping of particles under tension. Its work is put into the energy equation,
//! `de_i/dt += -1/2 sum_j m_j f_ij^n v_ij . (R_i + R_j) grad_i W_ij`, the same symmetric form as
//! the pressure work, so `sum m_i (v_i . dv_i/dt + de_i/dt)` cancels pair by pair and the total
//! `KE + IE` stays conserved to time-integration error: the energy-drift health check measures
//! the same quantity with the term as without it, and no separate account is needed (the work
//! done by the artificial stress ends up in the internal energy, as the viscous heating does).
//! A separate account integrated from the power of the term would add a field to the energy
//! record and a trapezoid-rule error to the balance (the repulsive-wall account had that trouble,
//! docs/verification.md issue 5).

use crate::kernel::Kernel;
use crate::math::{Mat3, Real, Sym3, Vec3};

/// The pair's artificial-stress acceleration of `i`, `m_j f_ij^n (R_i + R_j) grad_i W_ij`, with
/// `f^n` by `powi` when the exponent is a small integer (`n_int`).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub fn force<K: Kernel>(
    r: Real,
    hij: Real,
    (dpi, dpj): (Real, Real),
    (n_int, exponent): (bool, Real),
    ri: Sym3,
    rj: Sym3,
    gw: Vec3,
    mj: Real,
) -> Vec3 {
    let f = K::w(r, hij) / K::w(0.5 * (dpi + dpj), hij);
    let fn_ = if n_int { f.powi(exponent as i32) } else { f.powf(exponent) };
    (ri + rj).mul_vec(&gw) * (mj * fn_)
}

/// The work of the pair's artificial-stress force `t` taken out of `de_i/dt`: `1/2 v_ij . t`.
#[inline(always)]
pub fn work(dv: Vec3, t: Vec3) -> Real {
    0.5 * dv.dot(&t)
}

/// Whether `f^n` may be taken by `powi` (an integer exponent up to 16).
#[inline]
pub fn integer_exponent(exponent: Real) -> bool {
    exponent.fract() == 0.0 && exponent <= 16.0
}

/// The artificial stress tensor of one particle (Gray, Monaghan & Swift 2001;
/// Monaghan 2000): in the principal frame of the total stress `sigma = -p I + S`,
/// `R'_aa = -epsilon sigma'_aa / rho^2` for a tensile principal stress (`sigma'_aa > 0`) and 0
/// otherwise, rotated back to the global frame, `R = Q R' Q^T`. The result is in units of
/// `sigma/rho^2`. A stress whose Gershgorin bound shows no positive eigenvalue (every compressed
/// particle) returns zero without the eigen-decomposition. Pure function of its inputs, so the
/// result does not depend on the thread that computes it.
pub fn artificial_stress_tensor(sigma: &Sym3, rho: Real, epsilon: Real) -> Sym3 {
    let bound = (sigma.xx + sigma.xy.abs() + sigma.xz.abs())
        .max(sigma.yy + sigma.xy.abs() + sigma.yz.abs())
        .max(sigma.zz + sigma.xz.abs() + sigma.yz.abs());
    if bound <= 0.0 {
        return Sym3::ZERO;
    }
    let eig = nalgebra::SymmetricEigen::new(sigma.to_mat());
    let scale = -epsilon / (rho * rho);
    let mut r = Mat3::zeros();
    for k in 0..3 {
        let lam = eig.eigenvalues[k];
        if lam > 0.0 {
            let q = eig.eigenvectors.column(k);
            r += (q * q.transpose()) * (scale * lam);
        }
    }
    Sym3::sym_part(&r)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::geometry::rotation;

    /// Uniaxial tension along any direction `n` gives `R = -eps sigma n n^T / rho^2`; a
    /// compressed state and a hydrostatic compression give zero; mixed states keep only the
    /// tensile principal part.
    #[test]
    fn artificial_stress_keeps_only_the_tensile_principal_part() {
        let (eps, rho) = (0.3, 1000.0);
        let rot = rotation(Vec3::new(1.0, 2.0, -0.5), 33.0);
        let m = rot.matrix();
        let n = m.column(0).into_owned();
        let sigma = Sym3::sym_part(&(n * n.transpose() * 2e6));
        let r = artificial_stress_tensor(&sigma, rho, eps);
        let expect = sigma * (-eps / (rho * rho));
        for (a, b) in [
            (r.xx, expect.xx),
            (r.yy, expect.yy),
            (r.zz, expect.zz),
            (r.xy, expect.xy),
            (r.xz, expect.xz),
            (r.yz, expect.yz),
        ] {
            assert!((a - b).abs() < 1e-9 * expect.xx.abs().max(1e-12), "{r:?} vs {expect:?}");
        }
        assert_eq!(artificial_stress_tensor(&Sym3::isotropic(-1e6), rho, eps), Sym3::ZERO);
        // Principal stresses (+3, -1, -5) MPa in a rotated frame: R = -eps 3e6 n0 n0^T / rho^2.
        let d = Mat3::from_diagonal(&Vec3::new(3e6, -1e6, -5e6));
        let sigma = Sym3::sym_part(&(m * d * m.transpose()));
        let r = artificial_stress_tensor(&sigma, rho, eps);
        let expect = Sym3::sym_part(&(n * n.transpose() * (-eps * 3e6 / (rho * rho))));
        assert!((r - expect).ddot(&(r - expect)).sqrt() < 1e-9 * expect.ddot(&expect).sqrt(), "{r:?} vs {expect:?}");
    }
}
