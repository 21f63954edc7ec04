//! Mie-Grueneisen EOS with a linear `Us = C0 + S up` Hugoniot reference (docs/physics.md#equations-of-state).
//!
//! With `eta = 1 - rho0/rho`:
//! - compression (`eta > 0`): `p_H = rho0 C0^2 eta / (1 - S eta)^2`, `p = p_H (1 - Gamma0 eta/2) + Gamma0 rho0 e`;
//! - tension: `p = rho0 C0^2 eta + Gamma0 rho0 e`.
//!
//! **Compression limiter.** `p_H` is singular at `eta = 1/S` (the linear `Us-up` fit has no state
//! there: `Us = up/eta` would need `up -> infinity`), and past its maximum the factor
//! `(1 - Gamma0 eta/2)` would make `p` fall with density. So beyond the cap
//! `eta_c = ETA_CAP_FRACTION / S` (density `rho_c = rho0/(1 - eta_c)`) the pressure is continued
//! linearly in density with the slope the formula has at the cap,
//!
//! `p(rho, e) = p(rho_c, e) + K_c (rho - rho_c)`,  `K_c = max(dp/drho|_e (rho_c), C0^2)`
//!
//! (`dp/drho|_e` does not depend on `e`), so that `c^2 = K_c + Gamma0 rho0 p/rho^2 >= K_c`. Then
//! for every `rho` and `e`: `p` is finite, continuous and strictly increasing in `rho`, and `c` is
//! finite, continuous and at least `sqrt(K_c) >= C0` (below the cap `p` and `c` are those of the
//! formula, increasing towards it). A state past the cap is out of the fit's range (at `S = 1.8`
//! the cap is a density of `2.0 rho0`, at `S = 1.338` of `3.05 rho0`); the run continues with a
//! stiff, finite material instead of an infinity or a collapse of the sound speed.

use super::{cut_off, Eos};
use crate::math::Real;

/// Fraction of the singular compression `1/S` beyond which the pressure is continued linearly in
/// density (module doc).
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
    /// The capped compression `eta_c = ETA_CAP_FRACTION / S`.
    #[inline]
    pub fn eta_cap(&self) -> Real {
        ETA_CAP_FRACTION / self.s.max(1e-12)
    }

    /// The density of the cap, `rho_c = rho0 / (1 - eta_c)`; infinite when `eta_c >= 1`
    /// (`S <= ETA_CAP_FRACTION`, e.g. the linear `S = 0` of an elastic solid): `1 - S eta` then
    /// stays at least `1 - S > 0` for every compression, there is no singularity and no cap.
    #[inline]
    pub fn rho_cap(&self) -> Real {
        let cap = self.eta_cap();
        if cap >= 1.0 {
            Real::INFINITY
        } else {
            self.rho0 / (1.0 - cap)
        }
    }

    /// Pressure and `dp/drho|_e` of the unlimited formula at `eta`.
    #[inline]
    fn formula(&self, rho: Real, e: Real) -> (Real, Real) {
        let eta = 1.0 - self.rho0 / rho;
        let g = self.gamma0;
        let k = self.rho0 * self.c0 * self.c0;
        let (p, dp_deta) = if eta > 0.0 {
            let d = 1.0 - self.s * eta;
            let ph = k * eta / (d * d);
            let dph = k * (1.0 + self.s * eta) / (d * d * d);
            (ph * (1.0 - 0.5 * g * eta) + g * self.rho0 * e, dph * (1.0 - 0.5 * g * eta) - 0.5 * g * ph)
        } else {
            (k * eta + g * self.rho0 * e, k)
        };
        // d eta / d rho = rho0 / rho^2.
        (p, dp_deta * self.rho0 / (rho * rho))
    }

    /// Pressure (before the tensile cut-off) and `dp/drho|_e`, limited past the cap (module doc).
    #[inline]
    pub fn pressure_and_slope(&self, rho: Real, e: Real) -> (Real, Real) {
        let rho_cap = self.rho_cap();
        if rho <= rho_cap {
            self.formula(rho, e)
        } else {
            let (pc, kc) = self.formula(rho_cap, e);
            let kc = kc.max(self.c0 * self.c0);
            (pc + kc * (rho - rho_cap), kc)
        }
    }
}

impl Eos for MieGruneisen {
    #[inline]
    fn eval(&self, rho: Real, e: Real) -> (Real, Real) {
        let (p, dp_drho) = self.pressure_and_slope(rho, e);
        // dp/de|_rho = Gamma0 rho0.
        let c2 = dp_drho + p / (rho * rho) * self.gamma0 * self.rho0;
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

    /// Approaching the limit `eta -> 1/S`, then at it and far beyond (up to `rho = 1000 rho0`,
    /// `eta -> 1`): pressure strictly increasing and finite, sound speed finite and increasing up to
    /// the cap and never below `C0` past it; continuous at the cap. For iron (`S = 1.8`) and
    /// aluminium 2024 (`S = 1.338`), cold and hot.
    #[test]
    fn limiter_at_and_beyond_the_singular_compression() {
        let al = MieGruneisen { rho0: 2785.0, c0: 5328.0, s: 1.338, gamma0: 2.0, min_pressure: None };
        for m in [iron(), al] {
            let eta_sing = 1.0 / m.s;
            let cap = m.eta_cap();
            let rho_of = |eta: Real| m.rho0 / (1.0 - eta);
            for e in [0.0, 1e6, 1e8] {
                // Up to the cap: the formula itself, p increasing, c increasing over the approach
                // (the second half, for e up to 10 MJ/kg; a hotter state's c can dip on the way: its
                // thermal term p/rho^2 falls).
                let (mut lp, mut lc) = m.eval(m.rho0, e);
                for k in 1..=200 {
                    let eta = cap * k as Real / 200.0;
                    let (p, c) = m.eval(rho_of(eta), e);
                    assert!(p > lp, "S {}: p not increasing at eta {eta}: p {p}", m.s);
                    assert!(c > lc || k <= 100 || e > 1e7, "S {}: c not increasing at eta {eta}: c {c}", m.s);
                    (lp, lc) = (p, c);
                }
                // Continuity at the cap.
                let (p_lo, c_lo) = m.eval(rho_of(cap) * (1.0 - 1e-12), e);
                let (p_hi, c_hi) = m.eval(rho_of(cap) * (1.0 + 1e-12), e);
                assert!((p_hi - p_lo).abs() < 1e-9 * p_lo && (c_hi - c_lo).abs() < 1e-6 * c_lo);
                // Exactly at eta = 1/S, where the formula divides by zero.
                let (p, c) = m.eval(rho_of(eta_sing), e);
                assert!(p.is_finite() && c.is_finite() && p > lp && c >= m.c0, "at 1/S: p {p}, c {c}");
                // Beyond, up to eta = 1 - 1e-3 (1000 rho0): increasing p, c finite and >= C0.
                for k in 0..=400 {
                    let rho = rho_of(cap) * (1000.0 * (1.0 - cap)).powf(k as Real / 400.0);
                    let (p, c) = m.eval(rho, e);
                    assert!(p.is_finite() && c.is_finite() && c >= m.c0, "S {}: rho {rho}: p {p}, c {c}", m.s);
                    assert!(p > lp || k == 0, "S {}: pressure falls at rho/rho0 {}", m.s, rho / m.rho0);
                    lp = p;
                }
            }
        }
    }

    /// Past the cap the sound speed is still `c^2 = dp/drho|_e + p/rho^2 dp/de|_rho` of the limited
    /// pressure.
    #[test]
    fn sound_speed_past_the_cap_matches_finite_difference() {
        let m = iron();
        for (rho, e) in [(2.2 * 7890.0, 1e5), (5.0 * 7890.0, 1e7)] {
            let d = 1e-3;
            let dp_drho = (m.eval(rho + d, e).0 - m.eval(rho - d, e).0) / (2.0 * d);
            let dp_de = (m.eval(rho, e + 1.0).0 - m.eval(rho, e - 1.0).0) / 2.0;
            let (p, c) = m.eval(rho, e);
            let c2 = dp_drho + p / (rho * rho) * dp_de;
            assert!((c * c - c2).abs() / c2 < 1e-5, "rho {rho}: {} vs {c2}", c * c);
        }
    }

    /// With `S <= 0.9` there is no singular compression and no cap: the linear `S = 0` solid
    /// (the rubber rings) keeps `p = rho0 C0^2 eta` and `c = C0` at any compression.
    #[test]
    fn no_cap_without_a_singularity() {
        let m = MieGruneisen { rho0: 1010.0, c0: 128.46, s: 0.0, gamma0: 0.0, min_pressure: None };
        assert!(m.rho_cap().is_infinite());
        for rho in [1010.0, 1111.0, 2020.0, 1e5] {
            let (p, k) = m.pressure_and_slope(rho, 0.0);
            let eta = 1.0 - 1010.0 / rho;
            assert!((p - 1010.0 * 128.46 * 128.46 * eta).abs() <= 1e-9 * p.abs(), "{rho}: {p}");
            assert!(k.is_finite() && k > 0.0);
        }
        let m = MieGruneisen { rho0: 7890.0, c0: 3630.0, s: 1.8, gamma0: 1.81, min_pressure: None };
        assert!((m.rho_cap() - 7890.0 / (1.0 - 0.5)).abs() < 1e-9);
    }
}
