//! Cubic B-spline kernel of Monaghan & Lattanzio (1985), the paper's kernel (section 4.2).
//!
//! With `q = r/h` and `s = 1/(pi h^3)`:
//! `W = s (1 - 1.5 q^2 + 0.75 q^3)` for `q < 1`, `W = s 0.25 (2 - q)^3` for `1 <= q < 2`, else 0.

use super::Kernel;
use crate::lanes::F64s;
use crate::math::Real;
use pulp::Simd;
use std::f64::consts::PI;

/// The cubic spline kernel, support `2h`.
#[derive(Clone, Copy, Debug, Default)]
pub struct CubicSpline;

impl Kernel for CubicSpline {
    const NAME: &'static str = "cubic_spline";
    const SUPPORT: Real = 2.0;

    #[inline(always)]
    fn w(r: Real, h: Real) -> Real {
        let q = r / h;
        let s = 1.0 / (PI * h * h * h);
        if q < 1.0 {
            s * (1.0 - 1.5 * q * q + 0.75 * q * q * q)
        } else if q < 2.0 {
            let t = 2.0 - q;
            s * 0.25 * t * t * t
        } else {
            0.0
        }
    }

    /// `dW/dr = (s/h)(-3 q + 2.25 q^2)` for `q < 1`, `(s/h)(-0.75 (2 - q)^2)` for `1 <= q < 2`.
    #[inline(always)]
    fn dw_dr(r: Real, h: Real) -> Real {
        let q = r / h;
        let s = 1.0 / (PI * h * h * h * h);
        if q < 1.0 {
            s * (-3.0 * q + 2.25 * q * q)
        } else if q < 2.0 {
            let t = 2.0 - q;
            -s * 0.75 * t * t
        } else {
            0.0
        }
    }

    /// Both pieces of [`CubicSpline::dw_dr`] in its arithmetic, then the one of each lane's `q`.
    #[inline(always)]
    fn dw_dr_lanes<S: Simd>(r: F64s<S>, h: F64s<S>) -> F64s<S> {
        let q = r / h;
        let s = 1.0 / (PI * h * h * h * h);
        let inner = s * (-3.0 * q + 2.25 * q * q);
        let t = 2.0 - q;
        let outer = -s * 0.75 * t * t;
        q.lt(q.with(1.0)).select(inner, q.lt(q.with(2.0)).keep(outer))
    }
}
