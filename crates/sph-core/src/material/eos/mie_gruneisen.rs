//! Mie-Grueneisen EOS with a linear `Us = C0 + S up` Hugoniot reference (PHYSICS.md).
//!
//! With `eta = 1 - rho0/rho`:
//! - compression (`eta > 0`): `p_H = rho0 C0^2 eta / (1 - S eta)^2`, `p = p_H (1 - Gamma0 eta/2) + Gamma0 rho0 e`;
//! - tension: `p = rho0 C0^2 eta + Gamma0 rho0 e`.
//!
//! **Compression limiter.** `p_H` is singular at `eta = 1/S`. Beyond `eta_cap = ETA_CAP_FRACTION / S`
//! the Hugoniot pressure is continued linearly with its slope at `eta_cap`, so pressure and sound
//! speed stay finite and monotone; a run that reaches the cap is physically out of the fit's range
//! (at `S = 1.8` the cap is a density of `2.0 rho0`).

use super::{cut_off, Eos};
use crate::math::Real;

/// Fraction of the singular compression `1/S` beyond which the Hugoniot is continued linearly.
pub const ETA_CAP_FRACTION: Real = 0.9;

/// Mie-Grueneisen equation of state.
#[derive(Clone, Debug, PartialEq)]
pub struct MieGruneisen {
    /// Reference density (kg/m^3).
    pub rho0: Real,
    /// Bulk sound speed `C0` (m/s).
    pub c0: Real,
    /// Slope `S` of the `Us-up` Hugoniot.
    pub s: Real,
    /// Grueneisen coefficient `Gamma0`.
    pub gamma0: Real,
    /// Optional tensile cut-off: `p >= min_pressure` (Pa, negative).
    pub min_pressure: Option<Real>,
}

impl MieGruneisen {
    /// Hugoniot pressure and its derivative `dp_H/deta`, with the linear continuation past the cap.
    #[inline]
    fn hugoniot(&self, eta: Real) -> (Real, Real) {
        let k = self.rho0 * self.c0 * self.c0;
        let f = |eta: Real| {
            let d = 1.0 - self.s * eta;
            (k * eta / (d * d), k * (1.0 + self.s * eta) / (d * d * d))
        };
        let cap = ETA_CAP_FRACTION / self.s.max(1e-12);
        if eta <= cap {
            f(eta)
        } else {
            let (pc, dc) = f(cap);
            (pc + dc * (eta - cap), dc)
        }
    }
}

impl Eos for MieGruneisen {
    #[inline]
    fn eval(&self, rho: Real, e: Real) -> (Real, Real) {
        let eta = 1.0 - self.rho0 / rho;
        let g = self.gamma0;
        let (p, dp_deta) = if eta > 0.0 {
            let (ph, dph) = self.hugoniot(eta);
            (ph * (1.0 - 0.5 * g * eta) + g * self.rho0 * e, dph * (1.0 - 0.5 * g * eta) - 0.5 * g * ph)
        } else {
            let k = self.rho0 * self.c0 * self.c0;
            (k * eta + g * self.rho0 * e, k)
        };
        // d eta / d rho = rho0 / rho^2; dp/de = Gamma0 rho0.
        let dp_drho = dp_deta * self.rho0 / (rho * rho);
        let c2 = dp_drho + p / (rho * rho) * g * self.rho0;
        let floor = 0.01 * self.c0;
        (cut_off(p, self.min_pressure), c2.max(floor * floor).sqrt())
    }
    fn rho0(&self) -> Real {
        self.rho0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn iron() -> MieGruneisen {
        MieGruneisen { rho0: 7890.0, c0: 3630.0, s: 1.8, gamma0: 1.81, min_pressure: None }
    }

    #[test]
    fn reference_state_is_stress_free_with_bulk_sound_speed() {
        let (p, c) = iron().eval(7890.0, 0.0);
        assert!(p.abs() < 1e-6);
        assert!((c - 3630.0).abs() < 1e-9);
    }

    /// Hand computation: rho = 1.1 rho0 -> eta = 1/11; p_H = 7890 * 3630^2 * (1/11) / (1 - 1.8/11)^2;
    /// p = p_H (1 - 1.81/22) + 1.81 * 7890 * 1e5.
    #[test]
    fn compressed_pressure_matches_hand_computation() {
        let eta: Real = 1.0 / 11.0;
        let ph = 7890.0 * 3630.0_f64.powi(2) * eta / (1.0 - 1.8 * eta).powi(2);
        let expected = ph * (1.0 - 1.81 * eta / 2.0) + 1.81 * 7890.0 * 1.0e5;
        let (p, _) = iron().eval(1.1 * 7890.0, 1.0e5);
        assert!((p - expected).abs() / expected < 1e-12);
    }

    #[test]
    fn tension_is_linear_and_cut_off_applies() {
        let mut m = iron();
        let (p, _) = m.eval(0.99 * 7890.0, 0.0);
        let expected = 7890.0 * 3630.0_f64.powi(2) * (1.0 - 1.0 / 0.99);
        assert!((p - expected).abs() / expected.abs() < 1e-12);
        m.min_pressure = Some(-600e6);
        let (p, _) = m.eval(0.9 * 7890.0, 0.0);
        assert_eq!(p, -600e6);
    }

    #[test]
    fn sound_speed_matches_finite_difference() {
        let m = iron();
        for (rho, e) in [(8200.0, 2e4), (9500.0, 3e5), (7600.0, 1e4)] {
            let d = 1e-3;
            let dp_drho = (m.eval(rho + d, e).0 - m.eval(rho - d, e).0) / (2.0 * d);
            let dp_de = (m.eval(rho, e + 1.0).0 - m.eval(rho, e - 1.0).0) / 2.0;
            let (p, c) = m.eval(rho, e);
            let c2 = dp_drho + p / (rho * rho) * dp_de;
            assert!((c * c - c2).abs() / c2 < 1e-5, "rho {rho}: {} vs {c2}", c * c);
        }
    }

    #[test]
    fn limiter_keeps_extreme_compression_finite_and_monotone() {
        let m = iron();
        let mut last = 0.0;
        for k in 1..=150 {
            let rho = 7890.0 * (1.0 + 0.01 * k as Real); // up to 2.5 rho0, past the cap at 2 rho0
            let (p, c) = m.eval(rho, 0.0);
            assert!(p.is_finite() && c.is_finite() && c > 0.0);
            assert!(p > last, "not monotone at rho {rho}");
            last = p;
        }
    }
}
