//! Tillotson (1962) equation of state for hypervelocity impact (docs/physics.md#equations-of-state, paper Table 6).
//!
//! With `eta = rho/rho0`, `mu = eta - 1`, `w = e/(e0 eta^2) + 1`, `z = 1/eta - 1`:
//! - compressed (`rho >= rho0`), or expanded with `e <= e_iv`:
//!   `p_c = (a + b/w) rho e + A mu + B mu^2`;
//! - expanded with `e >= e_cv`:
//!   `p_e = a rho e + (b rho e / w + A mu exp(-beta z)) exp(-alpha z^2)`;
//! - expanded with `e_iv < e < e_cv`: `p = ((e - e_iv) p_e + (e_cv - e) p_c) / (e_cv - e_iv)`.
//!
//! The sound speed `c^2 = dp/drho|_e + p/rho^2 dp/de|_rho` is computed from the analytic
//! derivatives of the same branch (interpolated in the same way in the mixed band), with a floor
//! of `C_FLOOR_FRACTION sqrt(A/rho0)` (the cold expanded branch can give `c^2 < 0`).
//!
//! **Hot-expansion limiter.** In the expanded branch `z = 1/eta - 1 = rho0/rho - 1` grows without
//! bound as a vapour particle thins out, and the derivatives carry `dz/drho = -(z + 1)/rho`: at a
//! vanishing density `exp(-alpha z^2) = 0` multiplies `(z + 1)/rho = inf`, a NaN, and the product
//! underflows long before that. The exponentials and their derivatives are therefore evaluated
//! on `z_l = min(z, Z_MAX)`, `Z_MAX = 1000` (`rho < rho0/1001`), where `exp(-alpha z_l^2)` is
//! already 0 to double precision for any `alpha >= 1e-3`; the pressure is then exactly its physical
//! limit, the ideal-gas-like `p -> a rho e` (finite, non-negative for `e >= 0`, falling with `rho`),
//! with `c^2 -> a e (1 + a)`. `w = e/(e0 eta^2) + 1` is kept at least 1, so a slightly negative
//! numerical energy cannot make `b/w` change sign or divide by zero. Unit test:
//! `hot_expansion_limiter_is_finite_monotone_and_tends_to_a_rho_e`.

use super::{cut_off, Eos};
use crate::math::Real;

/// The sound-speed floor as a fraction of `sqrt(A/rho0)`.
pub const C_FLOOR_FRACTION: Real = 0.01;
/// Largest `z = rho0/rho - 1` used in the exponentials of the expanded branch (module doc).
pub const Z_MAX: Real = 1.0e3;

/// Tillotson equation of state.
#[derive(Clone, Debug, PartialEq)]
pub struct Tillotson {
    /// Reference density (kg/m^3).
    pub rho0: Real,
    /// Dimensionless `a`.
    pub a: Real,
    /// Dimensionless `b`.
    pub b: Real,
    /// `A` (Pa).
    pub big_a: Real,
    /// `B` (Pa).
    pub big_b: Real,
    /// `alpha` (dimensionless).
    pub alpha: Real,
    /// `beta` (dimensionless).
    pub beta: Real,
    /// `e0` (J/kg).
    pub e0: Real,
    /// Energy of incipient vaporisation `e_iv` (J/kg).
    pub e_iv: Real,
    /// Energy of complete vaporisation `e_cv` (J/kg).
    pub e_cv: Real,
    /// Optional tensile cut-off `p >= min_pressure` (Pa).
    pub min_pressure: Option<Real>,
}

impl Tillotson {
    /// Compressed / cold branch: `(p, dp/drho, dp/de)`.
    #[inline]
    fn compressed(&self, rho: Real, e: Real) -> (Real, Real, Real) {
        let eta = rho / self.rho0;
        let mu = eta - 1.0;
        let w = (e / (self.e0 * eta * eta) + 1.0).max(1.0);
        let p = (self.a + self.b / w) * rho * e + self.big_a * mu + self.big_b * mu * mu;
        let dp_drho = (self.a + self.b / w) * e
            + 2.0 * self.b * e * (w - 1.0) / (w * w)
            + (self.big_a + 2.0 * self.big_b * mu) / self.rho0;
        let dp_de = self.a * rho + self.b * rho / (w * w);
        (p, dp_drho, dp_de)
    }

    /// Hot expanded branch: `(p, dp/drho, dp/de)`.
    #[inline]
    fn expanded(&self, rho: Real, e: Real) -> (Real, Real, Real) {
        let eta = rho / self.rho0;
        let mu = eta - 1.0;
        let z = (1.0 / eta - 1.0).min(Z_MAX);
        let w = (e / (self.e0 * eta * eta) + 1.0).max(1.0);
        let x = (-self.alpha * z * z).exp();
        let y = (-self.beta * z).exp();
        let bre_w = self.b * rho * e / w;
        let p = self.a * rho * e + (bre_w + self.big_a * mu * y) * x;
        // dz/drho = -(z + 1)/rho; dX/drho = X 2 alpha z (z+1)/rho; dY/drho = Y beta (z+1)/rho.
        let zr = (z + 1.0) / rho;
        let d_bre_w = self.b * e / w + 2.0 * self.b * e * (w - 1.0) / (w * w);
        let dp_drho = self.a * e
            + x * d_bre_w
            + bre_w * x * 2.0 * self.alpha * z * zr
            + self.big_a * x * y / self.rho0
            + self.big_a * mu * x * y * (2.0 * self.alpha * z + self.beta) * zr;
        let dp_de = self.a * rho + x * self.b * rho / (w * w);
        (p, dp_drho, dp_de)
    }

    /// Pressure with its partial derivatives `(p, dp/drho|_e, dp/de|_rho)`, by region.
    pub fn eval_with_derivatives(&self, rho: Real, e: Real) -> (Real, Real, Real) {
        if rho >= self.rho0 || e <= self.e_iv {
            self.compressed(rho, e)
        } else if e >= self.e_cv {
            self.expanded(rho, e)
        } else {
            let (pc, dpc_r, dpc_e) = self.compressed(rho, e);
            let (pe, dpe_r, dpe_e) = self.expanded(rho, e);
            let span = self.e_cv - self.e_iv;
            let we = (e - self.e_iv) / span;
            let wc = (self.e_cv - e) / span;
            (we * pe + wc * pc, we * dpe_r + wc * dpc_r, we * dpe_e + wc * dpc_e + (pe - pc) / span)
        }
    }
}

impl Eos for Tillotson {
    #[inline]
    fn eval(&self, rho: Real, e: Real) -> (Real, Real) {
        let (p, dp_drho, dp_de) = self.eval_with_derivatives(rho, e);
        let c2 = dp_drho + p / (rho * rho) * dp_de;
        let floor = C_FLOOR_FRACTION * (self.big_a / self.rho0).sqrt();
        (cut_off(p, self.min_pressure), c2.max(floor * floor).sqrt())
    }
    fn rho0(&self) -> Real {
        self.rho0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Aluminium, paper Table 6.
    pub(crate) fn aluminium() -> Tillotson {
        Tillotson {
            rho0: 2790.0,
            a: 0.5,
            b: 1.63,
            big_a: 75e9,
            big_b: 65e9,
            alpha: 5.0,
            beta: 5.0,
            e0: 5e6,
            e_iv: 3e6,
            e_cv: 15e6,
            min_pressure: None,
        }
    }

    #[test]
    fn reference_state() {
        let t = aluminium();
        let (p, c) = t.eval(2790.0, 0.0);
        assert!(p.abs() < 1e-6);
        // c^2 = A / rho0 at the reference state.
        assert!((c - (75e9_f64 / 2790.0).sqrt()).abs() < 1e-9);
    }

    /// Hand computation in the compressed branch: rho = 1.2 rho0, e = 1 MJ/kg:
    /// eta = 1.2, mu = 0.2, w = 1e6/(5e6 * 1.44) + 1 = 1.138889;
    /// p = (0.5 + 1.63/w) * 3348 * 1e6 + 75e9 * 0.2 + 65e9 * 0.04.
    #[test]
    fn compressed_hand_value() {
        let t = aluminium();
        let w = 1e6 / (5e6 * 1.44) + 1.0;
        let expected = (0.5 + 1.63 / w) * 3348.0 * 1e6 + 15e9 + 2.6e9;
        let (p, _) = t.eval(3348.0, 1e6);
        assert!((p - expected).abs() / expected < 1e-12, "{p} vs {expected}");
    }

    #[test]
    fn sound_speed_matches_finite_difference_in_every_region() {
        let t = aluminium();
        for (rho, e) in [(3300.0, 2e6), (2500.0, 1e6), (2000.0, 20e6), (2200.0, 8e6), (1500.0, 40e6)] {
            let (p, c) = t.eval(rho, e);
            let dr = 1e-4 * rho;
            let de = 1e-4 * e;
            let dpdr = (t.eval(rho + dr, e).0 - t.eval(rho - dr, e).0) / (2.0 * dr);
            let dpde = (t.eval(rho, e + de).0 - t.eval(rho, e - de).0) / (2.0 * de);
            let c2 = dpdr + p / (rho * rho) * dpde;
            let floor = C_FLOOR_FRACTION * (75e9_f64 / 2790.0).sqrt();
            let c2 = c2.max(floor * floor);
            assert!((c * c - c2).abs() / c2 < 1e-5, "rho {rho} e {e}: {} vs {c2}", c * c);
        }
    }

    #[test]
    fn pressure_is_continuous_across_region_boundaries() {
        let t = aluminium();
        let rel = |a: Real, b: Real| (a - b).abs() / (a.abs() + b.abs()).max(1e3);
        for rho in [1000.0, 2000.0, 2700.0] {
            for e in [t.e_iv, t.e_cv] {
                let lo = t.eval(rho, e * (1.0 - 1e-9)).0;
                let hi = t.eval(rho, e * (1.0 + 1e-9)).0;
                assert!(rel(lo, hi) < 1e-6, "jump at rho {rho}, e {e}: {lo} vs {hi}");
            }
        }
        // Across rho = rho0 at energies in the mixed band and above e_cv.
        for e in [5e6, 20e6] {
            let lo = t.eval(2790.0 * (1.0 - 1e-9), e).0;
            let hi = t.eval(2790.0, e).0;
            assert!(rel(lo, hi) < 1e-6, "jump at rho0, e {e}: {lo} vs {hi}");
        }
    }

    /// First contact of the paper's impact (Al on Al at 6.18 km/s, symmetric: particle velocity
    /// up = 3.09 km/s). The Rankine-Hugoniot jump from rest, p = rho0 Us up,
    /// rho = rho0 Us/(Us - up), e = up^2/2, closed by the Tillotson EOS, gives about 82 GPa.
    #[test]
    fn first_contact_hugoniot_state_is_about_82_gpa() {
        let t = aluminium();
        let up: Real = 3090.0;
        let residual = |us: Real| {
            let rho = t.rho0 * us / (us - up);
            t.eval(rho, 0.5 * up * up).0 - t.rho0 * us * up
        };
        // Bisection on the shock speed between the acoustic speed and a generous bound.
        let (mut lo, mut hi) = (up * 1.05, 20_000.0);
        assert!(residual(lo) > 0.0 && residual(hi) < 0.0);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if residual(mid) > 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let p = t.rho0 * lo * up;
        assert!((p - 82e9).abs() / 82e9 < 0.03, "Hugoniot pressure {p:e} Pa, Us = {lo} m/s");
    }

    #[test]
    fn vanishing_density_stays_finite() {
        let t = aluminium();
        for rho in [1e-3, 1e-8, 1e-20] {
            let (p, c) = t.eval(rho, 50e6);
            assert!(p.is_finite() && c.is_finite() && c > 0.0, "rho {rho}: {p} {c}");
        }
    }

    /// Hot expansion towards vanishing density (`e >= e_cv`, `rho` from `rho0` down to
    /// `1e-12 rho0`, past the `Z_MAX` clamp at `rho0/1001`): pressure finite, non-negative and
    /// falling with the density, tending to the limit `a rho e` exactly; sound speed finite and
    /// positive; continuous across the clamp.
    #[test]
    fn hot_expansion_limiter_is_finite_monotone_and_tends_to_a_rho_e() {
        let t = aluminium();
        for e in [t.e_cv, 50e6, 1e9] {
            let mut last = Real::INFINITY;
            for k in 0..=600 {
                let rho = t.rho0 * 10.0_f64.powf(-12.0 * k as Real / 600.0);
                let (p, c) = t.eval(rho, e);
                assert!(p.is_finite() && c.is_finite() && c > 0.0, "rho {rho}, e {e}: p {p}, c {c}");
                assert!(p >= 0.0, "rho {rho}, e {e}: negative pressure {p} in the hot expanded branch");
                assert!(p < last, "rho {rho}, e {e}: pressure {p} does not fall with density");
                last = p;
                if rho < 1e-2 * t.rho0 {
                    let limit = t.a * rho * e;
                    assert!((p - limit).abs() <= 1e-12 * limit, "rho {rho}: p {p} vs a rho e {limit}");
                }
            }
            let rz = t.rho0 / (1.0 + Z_MAX);
            let (lo, hi) = (t.eval(rz * (1.0 - 1e-9), e), t.eval(rz * (1.0 + 1e-9), e));
            assert!((lo.0 - hi.0).abs() <= 1e-6 * hi.0 && (lo.1 - hi.1).abs() <= 1e-6 * hi.1);
        }
    }
}
