//! Strength models with von Mises radial return (PHYSICS.md "Deviatoric stress and plasticity";
//! paper Eqs. 3-4).
//!
//! A material without strength has no model at all: the planner then allocates no deviatoric
//! stress and runs no strength stage.

mod elastic_plastic;
mod johnson_cook;

pub use elastic_plastic::ElasticPerfectlyPlastic;
pub use johnson_cook::JohnsonCook;

use crate::math::{Real, Sym3};

/// What a yield stress may depend on.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StrengthState {
    /// Effective plastic strain (dimensionless).
    pub plastic_strain: Real,
    /// Effective deviatoric strain rate `sqrt(2/3 edot':edot')` (1/s).
    pub strain_rate: Real,
    /// Temperature (K).
    pub temperature: Real,
}

/// A plasticity model: a shear modulus and a yield stress, with the Wilkins (1984) radial return.
///
/// # Example
/// ```
/// use sph_core::material::strength::{ElasticPerfectlyPlastic, StrengthModel, StrengthState};
/// use sph_core::math::Sym3;
/// let m = ElasticPerfectlyPlastic { shear_modulus: 80e9, yield_stress: 500e6 };
/// // A trial deviator at twice the yield stress is scaled back onto the yield surface.
/// let mut s = Sym3 { xx: 2.0 / 3.0 * 1e9, yy: -1.0 / 3.0 * 1e9, zz: -1.0 / 3.0 * 1e9, ..Sym3::ZERO };
/// let (d_eps, sigma_trial) = m.return_map(&mut s, &StrengthState::default());
/// assert!((s.von_mises() - 500e6).abs() < 1e-3);
/// assert!((sigma_trial - 1e9).abs() < 1e-3);
/// assert!((d_eps - (1e9 - 500e6) / (3.0 * 80e9)).abs() < 1e-15); // paper Eq. 3
/// ```
pub trait StrengthModel {
    /// Shear modulus `G` (Pa).
    fn shear_modulus(&self) -> Real;
    /// Yield stress `Y` (Pa) in the given state.
    fn yield_stress(&self, state: &StrengthState) -> Real;
    /// Whether the yield stress depends on temperature.
    fn needs_temperature(&self) -> bool;
    /// Radial return (Wilkins 1984): if the trial von Mises stress `sigma*` exceeds `Y`, scale
    /// `S <- S Y / sigma*`. Returns the effective plastic strain increment of paper Eq. 3,
    /// `(sigma* - Y)/(3 G)` (zero when elastic), and the trial stress `sigma*`.
    fn return_map(&self, s: &mut Sym3, state: &StrengthState) -> (Real, Real) {
        let trial = s.von_mises();
        let y = self.yield_stress(state).max(0.0);
        if trial > y {
            *s = if trial > 0.0 { *s * (y / trial) } else { Sym3::ZERO };
            ((trial - y) / (3.0 * self.shear_modulus()), trial)
        } else {
            (0.0, trial)
        }
    }
}

/// The strength models a scenario can name.
#[derive(Clone, Debug, PartialEq)]
pub enum StrengthKind {
    /// Linearly elastic, perfectly plastic: constant `Y0`.
    ElasticPerfectlyPlastic(ElasticPerfectlyPlastic),
    /// Johnson & Cook (1983).
    JohnsonCook(JohnsonCook),
}

impl StrengthKind {
    /// A short name for plans and metadata.
    pub fn name(&self) -> &'static str {
        match self {
            StrengthKind::ElasticPerfectlyPlastic(_) => "elastic_perfectly_plastic",
            StrengthKind::JohnsonCook(_) => "johnson_cook",
        }
    }
    /// Temperature from specific internal energy, `T = T_initial + e / C_v` (K); `None` for a model
    /// that does not use temperature.
    pub fn temperature(&self, e: Real) -> Option<Real> {
        match self {
            StrengthKind::JohnsonCook(jc) => Some(jc.t_initial + e / jc.cv),
            StrengthKind::ElasticPerfectlyPlastic(_) => None,
        }
    }
}

impl StrengthModel for StrengthKind {
    fn shear_modulus(&self) -> Real {
        match self {
            StrengthKind::ElasticPerfectlyPlastic(m) => m.shear_modulus(),
            StrengthKind::JohnsonCook(m) => m.shear_modulus(),
        }
    }
    fn yield_stress(&self, state: &StrengthState) -> Real {
        match self {
            StrengthKind::ElasticPerfectlyPlastic(m) => m.yield_stress(state),
            StrengthKind::JohnsonCook(m) => m.yield_stress(state),
        }
    }
    fn needs_temperature(&self) -> bool {
        match self {
            StrengthKind::ElasticPerfectlyPlastic(m) => m.needs_temperature(),
            StrengthKind::JohnsonCook(m) => m.needs_temperature(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Radial return lands exactly on the yield surface for arbitrary trial deviators, keeps the
    /// direction of the deviator, and leaves elastic states untouched.
    #[test]
    fn radial_return_lands_on_yield_surface() {
        let m = ElasticPerfectlyPlastic { shear_modulus: 46e9, yield_stress: 300e6 };
        let mut seed: u64 = 12345;
        let mut rnd = || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            ((seed >> 11) as Real / (1u64 << 53) as Real - 0.5) * 2.0e9
        };
        for _ in 0..1000 {
            let trial = Sym3 { xx: rnd(), yy: rnd(), zz: rnd(), xy: rnd(), xz: rnd(), yz: rnd() }.deviator();
            let mut s = trial;
            let (d_eps, sigma_trial) = m.return_map(&mut s, &StrengthState::default());
            if trial.von_mises() > 300e6 {
                assert!((s.von_mises() - 300e6).abs() < 1e-6 * 300e6);
                assert!((d_eps - (sigma_trial - 300e6) / (3.0 * 46e9)).abs() < 1e-15);
                // Same direction: S is a positive multiple of the trial deviator.
                let cos = s.ddot(&trial) / (s.ddot(&s).sqrt() * trial.ddot(&trial).sqrt());
                assert!((cos - 1.0).abs() < 1e-12);
            } else {
                assert_eq!(s, trial);
                assert_eq!(d_eps, 0.0);
            }
        }
    }
}
