//! Stress rate (docs/physics.md#stress-rate; Libersky et al. 1993), strength only:
//! the Jaumann rate of the deviatoric stress,
//!
//! `dS/dt = 2G edot' + S Omega^T + Omega S`, `edot = (L + L^T)/2`, `Omega = (L - L^T)/2`,
//!
//! from the row's velocity gradient `L` ([`crate::solver::terms::velocity_gradient`]), with the
//! effective strain rate `sqrt(2/3 edot' : edot')` of the rate-dependent strength. The row's
//! velocity gradient is never stored, so this stage runs fused at the end of each row of the
//! force pass ([`super::force_pass::pass`]); its plan entry ([`crate::plan::Stage::StressRate`])
//! is present exactly when the pass computes it.

use crate::math::{jaumann_rate, Mat3, Real, Sym3};

/// The row's `(dS/dt, effective strain rate, deviatoric power)` for shear modulus `g`; a fluid
/// (`g = 0`) has none of them. `de_dev` is the row's summed deviatoric power
/// ([`crate::solver::terms::energy::deviatoric_power`]).
#[inline(always)]
pub fn row_rates(si: &Sym3, l: &Mat3, g: Real, de_dev: Real) -> (Sym3, Real, Real) {
    if g == 0.0 {
        (Sym3::ZERO, 0.0, 0.0)
    } else {
        let edot = Sym3::sym_part(l);
        let dev = edot.deviator();
        (jaumann_rate(si, l, g), (2.0 / 3.0 * dev.ddot(&dev)).sqrt(), de_dev)
    }
}
