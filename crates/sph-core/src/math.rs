//! Scalar, vector and tensor types shared by every module.
//!
//! One scalar type for the whole code (`Real = f64`): generic floats would leak into the bindings
//! and the output formats without a benchmark that asks for them. Symmetric tensors (stress,
//! strain rate) are stored as six components, which halves the memory traffic of the pair loop
//! compared with a full 3x3 matrix.

use std::ops::{Add, AddAssign, Mul, Sub};

/// The one floating-point type of the solver.
pub type Real = f64;
/// A 3-vector (positions in m, velocities in m/s, accelerations in m/s^2).
pub type Vec3 = nalgebra::Vector3<Real>;
/// A general 3x3 matrix (velocity gradient `L^ab = d v^a / d x^b`, in 1/s).
pub type Mat3 = nalgebra::Matrix3<Real>;

/// `L v` in a fixed order, `(L_r0 v_x + L_r1 v_y) + L_r2 v_z` for each row `r` (the packed
/// [`crate::lanes::Mat3s::mul_vec`] has the same arithmetic).
#[inline(always)]
pub fn mat_vec(l: &Mat3, v: &Vec3) -> Vec3 {
    let row = |r: usize| l[(r, 0)] * v.x + l[(r, 1)] * v.y + l[(r, 2)] * v.z;
    Vec3::new(row(0), row(1), row(2))
}

/// A symmetric 3x3 tensor stored as `(xx, yy, zz, xy, xz, yz)`.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Sym3 {
    /// Component `xx`.
    pub xx: Real,
    /// Component `yy`.
    pub yy: Real,
    /// Component `zz`.
    pub zz: Real,
    /// Component `xy`.
    pub xy: Real,
    /// Component `xz`.
    pub xz: Real,
    /// Component `yz`.
    pub yz: Real,
}

impl Sym3 {
    /// The zero tensor.
    pub const ZERO: Sym3 = Sym3 { xx: 0.0, yy: 0.0, zz: 0.0, xy: 0.0, xz: 0.0, yz: 0.0 };

    /// `s I`.
    #[inline]
    pub fn isotropic(s: Real) -> Sym3 {
        Sym3 { xx: s, yy: s, zz: s, ..Sym3::ZERO }
    }

    /// The symmetric part `(M + M^T)/2` of a general matrix.
    #[inline]
    pub fn sym_part(m: &Mat3) -> Sym3 {
        Sym3 {
            xx: m[(0, 0)],
            yy: m[(1, 1)],
            zz: m[(2, 2)],
            xy: 0.5 * (m[(0, 1)] + m[(1, 0)]),
            xz: 0.5 * (m[(0, 2)] + m[(2, 0)]),
            yz: 0.5 * (m[(1, 2)] + m[(2, 1)]),
        }
    }

    /// The full matrix.
    #[inline]
    pub fn to_mat(&self) -> Mat3 {
        Mat3::new(self.xx, self.xy, self.xz, self.xy, self.yy, self.yz, self.xz, self.yz, self.zz)
    }

    /// Trace `S^aa`.
    #[inline]
    pub fn trace(&self) -> Real {
        self.xx + self.yy + self.zz
    }

    /// Deviatoric part `S - tr(S)/3 I`.
    #[inline]
    pub fn deviator(&self) -> Sym3 {
        let m = self.trace() / 3.0;
        Sym3 { xx: self.xx - m, yy: self.yy - m, zz: self.zz - m, ..*self }
    }

    /// Double contraction `A : B = A^ab B^ab`.
    #[inline]
    pub fn ddot(&self, o: &Sym3) -> Real {
        self.xx * o.xx + self.yy * o.yy + self.zz * o.zz + 2.0 * (self.xy * o.xy + self.xz * o.xz + self.yz * o.yz)
    }

    /// Von Mises equivalent of a deviator, `sqrt(3/2 S:S)`.
    #[inline]
    pub fn von_mises(&self) -> Real {
        (1.5 * self.ddot(self)).sqrt()
    }

    /// Matrix-vector product `S v`.
    #[inline]
    pub fn mul_vec(&self, v: &Vec3) -> Vec3 {
        Vec3::new(
            self.xx * v.x + self.xy * v.y + self.xz * v.z,
            self.xy * v.x + self.yy * v.y + self.yz * v.z,
            self.xz * v.x + self.yz * v.y + self.zz * v.z,
        )
    }

    /// `R S R` for a symmetric reflection or rotation `R` given as a full matrix.
    #[inline]
    pub fn congruence(&self, r: &Mat3) -> Sym3 {
        Sym3::sym_part(&(r * self.to_mat() * r.transpose()))
    }

    /// The six components `[xx, yy, zz, xy, xz, yz]` (the order of the outputs and of the
    /// ranks' exchanges).
    #[inline]
    pub fn components(&self) -> [Real; 6] {
        [self.xx, self.yy, self.zz, self.xy, self.xz, self.yz]
    }

    /// The tensor of the first six values of `v`, in the order of [`Sym3::components`].
    #[inline]
    pub fn from_components(v: &[Real]) -> Sym3 {
        Sym3 { xx: v[0], yy: v[1], zz: v[2], xy: v[3], xz: v[4], yz: v[5] }
    }

    /// True when every component is finite.
    #[inline]
    pub fn is_finite(&self) -> bool {
        self.xx.is_finite()
            && self.yy.is_finite()
            && self.zz.is_finite()
            && self.xy.is_finite()
            && self.xz.is_finite()
            && self.yz.is_finite()
    }
}

impl Add for Sym3 {
    type Output = Sym3;
    #[inline]
    fn add(self, o: Sym3) -> Sym3 {
        Sym3 {
            xx: self.xx + o.xx,
            yy: self.yy + o.yy,
            zz: self.zz + o.zz,
            xy: self.xy + o.xy,
            xz: self.xz + o.xz,
            yz: self.yz + o.yz,
        }
    }
}

impl Sub for Sym3 {
    type Output = Sym3;
    #[inline]
    fn sub(self, o: Sym3) -> Sym3 {
        self + o * -1.0
    }
}

impl AddAssign for Sym3 {
    #[inline]
    fn add_assign(&mut self, o: Sym3) {
        *self = *self + o;
    }
}

impl Mul<Real> for Sym3 {
    type Output = Sym3;
    #[inline]
    fn mul(self, s: Real) -> Sym3 {
        Sym3 { xx: self.xx * s, yy: self.yy * s, zz: self.zz * s, xy: self.xy * s, xz: self.xz * s, yz: self.yz * s }
    }
}

/// The Jaumann rate of a deviatoric stress (Libersky et al. 1993; docs/physics.md#stress-rate):
/// `dS/dt = 2 G (edot - tr(edot)/3 I) + S Omega^T + Omega S`, with `edot = (L + L^T)/2` and
/// `Omega = (L - L^T)/2` from the velocity gradient `L`.
#[inline]
pub fn jaumann_rate(s: &Sym3, l: &Mat3, shear_modulus: Real) -> Sym3 {
    let edot = Sym3::sym_part(l);
    let omega = 0.5 * (l - l.transpose());
    let sm = s.to_mat();
    let rot = sm * omega.transpose() + omega * sm;
    edot.deviator() * (2.0 * shear_modulus) + Sym3::sym_part(&rot)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ddot_matches_matrix_product() {
        let a = Sym3 { xx: 1.0, yy: 2.0, zz: 3.0, xy: 0.5, xz: -0.25, yz: 0.75 };
        let b = Sym3 { xx: -1.0, yy: 0.5, zz: 2.0, xy: 1.5, xz: 0.25, yz: -0.5 };
        let full = (a.to_mat() * b.to_mat()).trace();
        assert!((a.ddot(&b) - full).abs() < 1e-14);
    }

    #[test]
    fn deviator_is_traceless() {
        let a = Sym3 { xx: 1.0, yy: 2.0, zz: 7.0, xy: 0.5, xz: -0.25, yz: 0.75 };
        assert!(a.deviator().trace().abs() < 1e-14);
    }

    /// Under a rigid rotation (`L` antisymmetric) the Jaumann update must carry `S` along with the
    /// body: integrated with small steps, `S(t)` equals `R(t) S0 R(t)^T`.
    #[test]
    fn jaumann_update_is_objective_under_rigid_rotation() {
        let w = 2.0e4; // rad/s about z
        let l = Mat3::new(0.0, -w, 0.0, w, 0.0, 0.0, 0.0, 0.0, 0.0);
        let s0 = Sym3 { xx: 1.0e8, yy: -0.6e8, zz: -0.4e8, xy: 0.3e8, xz: 0.2e8, yz: -0.1e8 };
        let t_end = 1.0e-4; // about a third of a turn
        let n = 20_000;
        let dt = t_end / n as Real;
        let mut s = s0;
        for _ in 0..n {
            // Midpoint (RK2) so the check measures objectivity, not the integrator's error.
            let k1 = jaumann_rate(&s, &l, 80e9);
            let k2 = jaumann_rate(&(s + k1 * (0.5 * dt)), &l, 80e9);
            s += k2 * dt;
        }
        let th = w * t_end;
        let r = Mat3::new(th.cos(), -th.sin(), 0.0, th.sin(), th.cos(), 0.0, 0.0, 0.0, 1.0);
        let exact = s0.congruence(&r);
        let err = (s - exact).von_mises() / s0.von_mises();
        assert!(err < 1e-6, "relative error {err}");
        // The invariant is unchanged by a rotation.
        assert!((s.von_mises() - s0.von_mises()).abs() / s0.von_mises() < 1e-6);
    }
}
