//! Strength models with von Mises radial return (docs/physics.md#strength-models and
//! #radial-return; paper Eqs. 3-4).
//!
//! [`StrengthModel`] is a plug-in: a type defined outside `sph-core` enters a scenario as
//! [`StrengthKind::Custom`] (see `examples/custom_eos.rs`); the built-ins are selected by name from
//! the TOML. The strength stages call the model once per particle through the enum (a dynamic call
//! only for a custom model); the pair loop never sees it.
//!
//! A material without strength has no model at all: the planner then allocates no deviatoric
//! stress and runs no strength stage.

mod elastic_plastic;
mod johnson_cook;

pub use elastic_plastic::ElasticPerfectlyPlastic;
pub use johnson_cook::JohnsonCook;

use crate::math::{Real, Sym3};
use std::sync::Arc;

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
    /// Temperature from specific internal energy (K), for a model that uses one (`None`
    /// otherwise); the radial return passes it to [`StrengthModel::yield_stress`] and the damage
    /// models.
    fn temperature(&self, _e: Real) -> Option<Real> {
        None
    }
    /// Melting temperature (K), when the model has one: molten material (`T >= T_melt`) has no
    /// shear stiffness, and the CFL step takes its bulk sound speed.
    fn melt_temperature(&self) -> Option<Real> {
        None
    }
    /// `(T_room, T_melt)` of the homologous temperature `T* = (T - T_room)/(T_melt - T_room)`
    /// that Johnson-Cook fracture reads, when the model defines one.
    fn homologous_range(&self) -> Option<(Real, Real)> {
        None
    }
    /// A short name for plans and metadata.
    fn name(&self) -> &'static str {
        "custom"
    }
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

/// A user's strength model, shared (cloning a scenario shares the model).
#[derive(Clone)]
pub struct CustomStrength(pub Arc<dyn StrengthModel + Send + Sync>);

impl CustomStrength {
    /// Wrap a model.
    pub fn new(model: impl StrengthModel + Send + Sync + 'static) -> CustomStrength {
        CustomStrength(Arc::new(model))
    }
}

impl std::fmt::Debug for CustomStrength {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "CustomStrength({})", self.0.name())
    }
}

/// Two custom models are equal when they are the same model.
impl PartialEq for CustomStrength {
    fn eq(&self, other: &Self) -> bool {
        Arc::ptr_eq(&self.0, &other.0)
    }
}

/// The strength models a scenario can name, and a user's.
#[derive(Clone, Debug, PartialEq)]
pub enum StrengthKind {
    /// Linearly elastic, perfectly plastic: constant `Y0`.
    ElasticPerfectlyPlastic(ElasticPerfectlyPlastic),
    /// Johnson & Cook (1983).
    JohnsonCook(JohnsonCook),
    /// A model defined outside `sph-core`.
    Custom(CustomStrength),
}

impl StrengthKind {
    /// A short name for plans and metadata.
    pub fn name(&self) -> &'static str {
        match self {
            StrengthKind::ElasticPerfectlyPlastic(_) => "elastic_perfectly_plastic",
            StrengthKind::JohnsonCook(_) => "johnson_cook",
            StrengthKind::Custom(m) => m.0.name(),
        }
    }
}

/// Forward a method to the variant's model.
macro_rules! strength_forward {
    ($self:ident, $m:ident => $e:expr) => {
        match $self {
            StrengthKind::ElasticPerfectlyPlastic($m) => $e,
            StrengthKind::JohnsonCook($m) => $e,
            StrengthKind::Custom(c) => {
                let $m = &*c.0;
                $e
            }
        }
    };
}

impl StrengthModel for StrengthKind {
    #[inline]
    fn shear_modulus(&self) -> Real {
        strength_forward!(self, m => m.shear_modulus())
    }
    #[inline]
    fn yield_stress(&self, state: &StrengthState) -> Real {
        strength_forward!(self, m => m.yield_stress(state))
    }
    fn needs_temperature(&self) -> bool {
        strength_forward!(self, m => m.needs_temperature())
    }
    #[inline]
    fn temperature(&self, e: Real) -> Option<Real> {
        strength_forward!(self, m => m.temperature(e))
    }
    fn melt_temperature(&self) -> Option<Real> {
        strength_forward!(self, m => m.melt_temperature())
    }
    fn homologous_range(&self) -> Option<(Real, Real)> {
        strength_forward!(self, m => m.homologous_range())
    }
    #[inline]
    fn return_map(&self, s: &mut Sym3, state: &StrengthState) -> (Real, Real) {
        strength_forward!(self, m => m.return_map(s, state))
    }
    fn name(&self) -> &'static str {
        StrengthKind::name(self)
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
