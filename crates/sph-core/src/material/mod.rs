//! Materials: an equation of state and, optionally, a strength model and damage models.

pub mod damage;
pub mod eos;
pub mod strength;

pub use damage::DamageModel;
pub use eos::{CustomEos, Eos, EosModel};
pub use strength::{CustomStrength, StrengthKind, StrengthModel, StrengthState};

/// A resolved material: its name, its equation of state, and its strength model if it has one
/// (a material without strength is a fluid: no deviatoric stress is allocated or evolved for it).
#[derive(Clone, Debug, PartialEq)]
pub struct Material {
    /// Name used by bodies in the scenario.
    pub name: String,
    /// Equation of state.
    pub eos: EosModel,
    /// Strength model, absent for a fluid.
    pub strength: Option<StrengthKind>,
    /// Damage models (empty: the material never fails); they drive one damage `D` per particle.
    pub damage: Vec<DamageModel>,
}

impl Material {
    /// Reference density `rho0` (kg/m^3).
    pub fn rho0(&self) -> crate::Real {
        self.eos.rho0()
    }
}
