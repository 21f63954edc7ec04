//! The columns of the pair pass that the vectorised steps ([`super::batch`]) gather their lanes
//! from, each cut to the same length.

use super::pass::PassInput;
use crate::math::{Mat3, Real, Sym3, Vec3};

/// The columns the steps gather from, each cut to the rows' count `n` (ghost rows included):
/// with every column of the same length, the compiler can let the first bounds check of a
/// lane's index stand for the others (the records this replaced cost 160 B per row).
/// Columns that the plan leaves out are empty and never read (the const parameters gate them).
pub(super) struct Cols<'a> {
    pub(super) x: &'a [Vec3],
    pub(super) v: &'a [Vec3],
    pub(super) h: &'a [Real],
    pub(super) m: &'a [Real],
    pub(super) rho: &'a [Real],
    pub(super) c: &'a [Real],
    pub(super) pr: &'a [Real],
    pub(super) sr: &'a [Sym3],
    pub(super) q: &'a [Real],
    pub(super) e: &'a [Real],
    pub(super) bal: &'a [Real],
    /// The lagged velocity gradients of the limited reconstruction (empty when off).
    pub(super) grad_v: &'a [Mat3],
}

impl<'a> Cols<'a> {
    /// The columns of `inp` that the plan reads (`STRENGTH`: `sigma/rho^2`; `HEAT`: `q`, `e`;
    /// `BALSARA`: the weights).
    #[inline(always)]
    pub(super) fn new<const STRENGTH: bool, const HEAT: bool, const BALSARA: bool>(inp: &PassInput<'a>) -> Cols<'a> {
        let n = inp.x.len();
        let cut = |on: bool, c: &'a [Real]| if on { &c[..n] } else { &[][..] };
        Cols {
            x: &inp.x[..n],
            v: &inp.v[..n],
            h: &inp.h[..n],
            m: &inp.m[..n],
            rho: &inp.rho[..n],
            c: &inp.c[..n],
            pr: &inp.p_rho2[..n],
            sr: if STRENGTH { &inp.sigma_rho2[..n] } else { &[] },
            q: cut(HEAT, inp.q),
            e: cut(HEAT, inp.e),
            bal: cut(BALSARA, inp.balsara),
            grad_v: if inp.grad_v.is_empty() { &[] } else { &inp.grad_v[..n] },
        }
    }
}
