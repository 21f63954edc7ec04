//! Wendland (1995) C2 kernel in 3D with support `2h` (Dehnen & Aly 2012 normalisation):
//! `W = 21/(16 pi h^3) (1 - q/2)^4 (2 q + 1)` for `q < 2`, with `q = r/h`.
//! Free of the pairing instability; the second kernel of the accuracy-versus-cost study.

use super::Kernel;
use crate::lanes::F64s;
use crate::math::Real;
use pulp::Simd;
use std::f64::consts::PI;

/// The Wendland C2 kernel, support `2h`.
#[derive(Clone, Copy, Debug, Default)]
pub struct WendlandC2;

impl Kernel for WendlandC2 {
    const NAME: &'static str = "wendland_c2";
    const SUPPORT: Real = 2.0;

    #[inline(always)]
    fn w(r: Real, h: Real) -> Real {
        let q = r / h;
        if q >= 2.0 {
            return 0.0;
        }
        let t = 1.0 - 0.5 * q;
        let t2 = t * t;
        21.0 / (16.0 * PI * h * h * h) * t2 * t2 * (2.0 * q + 1.0)
    }

    /// `dW/dr = 21/(16 pi h^4) (-5 q) (1 - q/2)^3`.
    #[inline(always)]
    fn dw_dr(r: Real, h: Real) -> Real {
        let q = r / h;
        if q >= 2.0 {
            return 0.0;
        }
        let t = 1.0 - 0.5 * q;
        -21.0 / (16.0 * PI * h * h * h * h) * 5.0 * q * t * t * t
    }

    /// [`WendlandC2::dw_dr`] in its arithmetic, zero where `q >= 2`.
    #[inline(always)]
    fn dw_dr_lanes<S: Simd>(r: F64s<S>, h: F64s<S>) -> F64s<S> {
        let q = r / h;
        let t = 1.0 - 0.5 * q;
        let d = -21.0 / (16.0 * PI * h * h * h * h) * 5.0 * q * t * t * t;
        (!q.ge(q.with(2.0))).keep(d)
    }
}
