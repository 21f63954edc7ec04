//! Equations of state (docs/physics.md#equations-of-state).
//!
//! Each EOS returns pressure and sound speed `c^2 = dp/drho|_e + (p/rho^2) dp/de|_rho`, with a
//! positive floor on `c`. EOS are evaluated per body over contiguous slices, once per step, so they
//! are dispatched through the [`EosModel`] enum rather than being type parameters of the pair loop.
//!
//! [`Eos`] is a plug-in: a type defined outside `sph-core` enters a scenario as
//! [`EosModel::Custom`] (see `examples/custom_eos.rs`), one dynamic call per body slice; the
//! built-ins are selected by name from the TOML.

mod ideal_gas;
mod mie_gruneisen;
mod tillotson;

pub use ideal_gas::IdealGas;
pub use mie_gruneisen::{MieGruneisen, ETA_CAP_FRACTION};
pub use tillotson::{Tillotson, C_FLOOR_FRACTION, Z_MAX};

use crate::math::Real;
use std::sync::Arc;

/// An equation of state `p(rho, e)` with its sound speed.
///
/// # Example
/// ```
/// use sph_core::material::eos::{Eos, IdealGas};
/// let gas = IdealGas { gamma: 1.4, rho0: 1.0, min_pressure: None };
/// let (p, c) = gas.eval(1.0, 2.5);
/// assert!((p - 1.0).abs() < 1e-12);          // p = (gamma - 1) rho e
/// assert!((c - 1.4_f64.sqrt()).abs() < 1e-12); // c^2 = gamma p / rho
/// ```
pub trait Eos {
    /// Pressure (Pa) and sound speed (m/s) at density `rho` (kg/m^3) and specific internal
    /// energy `e` (J/kg).
    fn eval(&self, rho: Real, e: Real) -> (Real, Real);
    /// Reference density (kg/m^3).
    fn rho0(&self) -> Real;
    /// The tensile cut-off `p >= min_pressure`, when the model has one.
    fn min_pressure(&self) -> Option<Real> {
        None
    }
    /// A short name for plans and metadata.
    fn name(&self) -> &'static str {
        "custom"
    }
    /// Evaluate over slices: `p[k], c[k] = eval(rho[k], e[k])`.
    fn eval_slice(&self, rho: &[Real], e: &[Real], p: &mut [Real], c: &mut [Real]) {
        for k in 0..rho.len() {
            let (pk, ck) = self.eval(rho[k], e[k]);
            p[k] = pk;
            c[k] = ck;
        }
    }
}

/// A user's equation of state, shared (cloning a scenario shares the model).
#[derive(Clone)]
pub struct CustomEos(pub Arc<dyn Eos + Send + Sync>);

impl CustomEos {
    /// Wrap a model.
    pub fn new(model: impl Eos + Send + Sync + 'static) -> CustomEos {
        CustomEos(Arc::new(model))
    }
}

impl std::fmt::Debug for CustomEos {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "CustomEos({})", self.0.name())
    }
}

/// Two custom models are equal when they are the same model.
impl PartialEq for CustomEos {
    fn eq(&self, other: &Self) -> bool {
        Arc::ptr_eq(&self.0, &other.0)
    }
}

/// The equations of state a scenario can name, and a user's.
#[derive(Clone, Debug, PartialEq)]
pub enum EosModel {
    /// Mie-Grueneisen with a linear `Us-up` Hugoniot.
    MieGruneisen(MieGruneisen),
    /// Tillotson (1962), for hypervelocity impact.
    Tillotson(Tillotson),
    /// Ideal gas, for verification problems.
    IdealGas(IdealGas),
    /// A model defined outside `sph-core`.
    Custom(CustomEos),
}

impl EosModel {
    /// A short name for plans and metadata.
    pub fn name(&self) -> &'static str {
        match self {
            EosModel::MieGruneisen(_) => "mie_gruneisen",
            EosModel::Tillotson(_) => "tillotson",
            EosModel::IdealGas(_) => "ideal_gas",
            EosModel::Custom(c) => c.0.name(),
        }
    }
    /// The tensile cut-off, when the material has one.
    pub fn min_pressure(&self) -> Option<Real> {
        match self {
            EosModel::MieGruneisen(m) => m.min_pressure,
            EosModel::Tillotson(t) => t.min_pressure,
            EosModel::IdealGas(g) => g.min_pressure,
            EosModel::Custom(c) => c.0.min_pressure(),
        }
    }
}

impl Eos for EosModel {
    fn min_pressure(&self) -> Option<Real> {
        EosModel::min_pressure(self)
    }
    fn name(&self) -> &'static str {
        EosModel::name(self)
    }
    #[inline]
    fn eval(&self, rho: Real, e: Real) -> (Real, Real) {
        match self {
            EosModel::MieGruneisen(m) => m.eval(rho, e),
            EosModel::Tillotson(t) => t.eval(rho, e),
            EosModel::IdealGas(g) => g.eval(rho, e),
            EosModel::Custom(c) => c.0.eval(rho, e),
        }
    }
    fn rho0(&self) -> Real {
        match self {
            EosModel::MieGruneisen(m) => m.rho0,
            EosModel::Tillotson(t) => t.rho0,
            EosModel::IdealGas(g) => g.rho0,
            EosModel::Custom(c) => c.0.rho0(),
        }
    }
    fn eval_slice(&self, rho: &[Real], e: &[Real], p: &mut [Real], c: &mut [Real]) {
        match self {
            EosModel::MieGruneisen(m) => m.eval_slice(rho, e, p, c),
            EosModel::Tillotson(t) => t.eval_slice(rho, e, p, c),
            EosModel::IdealGas(g) => g.eval_slice(rho, e, p, c),
            EosModel::Custom(m) => m.0.eval_slice(rho, e, p, c),
        }
    }
}

/// Apply an optional tensile cut-off `p >= min_pressure` (the paper's `J0`, read as a spall
/// strength: docs/physics.md#equations-of-state).
#[inline]
pub(crate) fn cut_off(p: Real, min_pressure: Option<Real>) -> Real {
    match min_pressure {
        Some(pm) if p < pm => pm,
        _ => p,
    }
}
