//! Johnson & Cook (1983) flow stress (docs/physics.md#strength-models; paper Tables
//! 1 and 5):
//! `Y = (A + B eps_p^n)(1 + C ln(edot*))(1 - T*^m)`, with `edot* = max(edot_eff, edot_min)/edot_0`,
//! `T* = (T - T_room)/(T_melt - T_room)` clamped to `[0, 1]`; at `T* >= 1` the material is melted
//! and `Y = 0`. The rate factor is clamped at zero so that `Y` is never negative.

use super::{StrengthModel, StrengthState};
use crate::math::Real;

/// Johnson-Cook strength.
#[derive(Clone, Debug, PartialEq)]
pub struct JohnsonCook {
    /// Shear modulus `G` (Pa).
    pub shear_modulus: Real,
    /// `A` (Pa).
    pub a: Real,
    /// `B` (Pa).
    pub b: Real,
    /// Hardening exponent `n`.
    pub n: Real,
    /// Strain-rate coefficient `C`.
    pub c: Real,
    /// Thermal-softening exponent `m`.
    pub m: Real,
    /// Melting temperature (K).
    pub t_melt: Real,
    /// Room (reference) temperature (K).
    pub t_room: Real,
    /// Initial temperature (K).
    pub t_initial: Real,
    /// Specific heat `C_v` (J/(kg K)), for `T = T_initial + e / C_v`.
    pub cv: Real,
    /// Reference strain rate `edot_0` (1/s).
    pub rate_ref: Real,
    /// Lower bound of the strain rate `edot_min` (1/s).
    pub rate_min: Real,
}

impl JohnsonCook {
    /// Homologous temperature `T*`, clamped to `[0, 1]`.
    pub fn homologous_temperature(&self, t: Real) -> Real {
        ((t - self.t_room) / (self.t_melt - self.t_room)).clamp(0.0, 1.0)
    }
}

impl StrengthModel for JohnsonCook {
    fn shear_modulus(&self) -> Real {
        self.shear_modulus
    }
    fn yield_stress(&self, s: &StrengthState) -> Real {
        let ts = self.homologous_temperature(s.temperature);
        if ts >= 1.0 {
            return 0.0;
        }
        let hardening = self.a + self.b * s.plastic_strain.max(0.0).powf(self.n);
        let rate = s.strain_rate.max(self.rate_min) / self.rate_ref;
        let rate_factor = (1.0 + self.c * rate.ln()).max(0.0);
        let thermal = if ts > 0.0 { 1.0 - ts.powf(self.m) } else { 1.0 };
        hardening * rate_factor * thermal
    }
    fn needs_temperature(&self) -> bool {
        true
    }
    /// `T = T_initial + e / C_v`.
    fn temperature(&self, e: Real) -> Option<Real> {
        Some(self.t_initial + e / self.cv)
    }
    fn melt_temperature(&self) -> Option<Real> {
        Some(self.t_melt)
    }
    fn homologous_range(&self) -> Option<(Real, Real)> {
        Some((self.t_room, self.t_melt))
    }
    fn name(&self) -> &'static str {
        "johnson_cook"
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn iron() -> JohnsonCook {
        JohnsonCook {
            shear_modulus: 80e9,
            a: 175e6,
            b: 380e6,
            n: 0.32,
            c: 0.06,
            m: 0.55,
            t_melt: 1811.15,
            t_room: 293.15,
            t_initial: 293.15,
            cv: 452.0,
            rate_ref: 1.0,
            rate_min: 0.002,
        }
    }

    /// Hand computation: eps_p = 0.1, rate 1000/s, T = 600 K:
    /// (175 + 380 * 0.1^0.32)(1 + 0.06 ln 1000)(1 - ((600-293.15)/1518)^0.55) MPa.
    #[test]
    fn flow_stress_matches_hand_computation() {
        let jc = iron();
        let y = jc.yield_stress(&StrengthState { plastic_strain: 0.1, strain_rate: 1000.0, temperature: 600.0 });
        let ts: Real = (600.0 - 293.15) / (1811.15 - 293.15);
        let expected = (175e6 + 380e6 * 0.1_f64.powf(0.32)) * (1.0 + 0.06 * 1000.0_f64.ln()) * (1.0 - ts.powf(0.55));
        assert!((y - expected).abs() / expected < 1e-12);
    }

    #[test]
    fn melted_material_has_no_strength_and_cold_clamps() {
        let jc = iron();
        let hot = StrengthState { plastic_strain: 0.5, strain_rate: 1e4, temperature: 1900.0 };
        assert_eq!(jc.yield_stress(&hot), 0.0);
        // Below room temperature T* clamps to 0: no thermal factor above 1.
        let cold = StrengthState { plastic_strain: 0.0, strain_rate: 1.0, temperature: 100.0 };
        assert!((jc.yield_stress(&cold) - 175e6).abs() < 1e-6);
        // Below the minimum rate the rate is clamped to edot_min.
        let slow = StrengthState { plastic_strain: 0.0, strain_rate: 0.0, temperature: 293.15 };
        let expected = 175e6 * (1.0 + 0.06 * 0.002_f64.ln());
        assert!((jc.yield_stress(&slow) - expected).abs() < 1e-6);
    }
}
