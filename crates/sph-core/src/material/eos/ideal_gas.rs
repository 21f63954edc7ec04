//! Ideal gas `p = (gamma - 1) rho e`, `c^2 = gamma (gamma - 1) e`, for verification problems
//! (Sod shock tube).

use super::{cut_off, Eos};
use crate::math::Real;

/// Ideal-gas equation of state.
#[derive(Clone, Debug, PartialEq)]
pub struct IdealGas {
    /// Ratio of specific heats.
    pub gamma: Real,
    /// Reference density (kg/m^3), used for lattice masses.
    pub rho0: Real,
    /// Optional pressure floor (Pa).
    pub min_pressure: Option<Real>,
}

impl Eos for IdealGas {
    #[inline]
    fn eval(&self, rho: Real, e: Real) -> (Real, Real) {
        let p = (self.gamma - 1.0) * rho * e;
        let c = (self.gamma * (self.gamma - 1.0) * e.max(0.0)).sqrt();
        (cut_off(p, self.min_pressure), c.max(1e-12))
    }
    fn rho0(&self) -> Real {
        self.rho0
    }
}
