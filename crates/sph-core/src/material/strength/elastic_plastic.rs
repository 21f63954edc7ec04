//! Linearly elastic, perfectly plastic: `Y = Y0` (paper Table 3 footnote b).

use super::{StrengthModel, StrengthState};
use crate::math::Real;

/// Elastic-perfectly-plastic strength.
#[derive(Clone, Debug, PartialEq)]
pub struct ElasticPerfectlyPlastic {
    /// Shear modulus `G` (Pa).
    pub shear_modulus: Real,
    /// Constant yield stress `Y0` (Pa).
    pub yield_stress: Real,
}

impl StrengthModel for ElasticPerfectlyPlastic {
    fn shear_modulus(&self) -> Real {
        self.shear_modulus
    }
    fn yield_stress(&self, _state: &StrengthState) -> Real {
        self.yield_stress
    }
    fn needs_temperature(&self) -> bool {
        false
    }
}
