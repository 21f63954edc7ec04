//! What the end of each row of the pass does and writes besides the row's rates: the
//! deviatoric state and rates, and the values lagged to the next evaluation.

use crate::math::{Mat3, Real, Sym3};

/// What the end of each row does with the row's sums besides writing its
/// [`PassOut`](super::pass::PassOut).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum RowEnd {
    /// Store the deviatoric rates (`dS/dt`, the effective strain rate) and the new Balsara
    /// factors: the evaluation of the initial state.
    Rates,
    /// The same, and complete the leapfrog's final kick of the deviatoric stress,
    /// `S^(n+1) = S^(n+1/2) + (dt/2) (dS/dt)^(n+1)`, with `dt/2` the argument and `S^(n+1/2)` read
    /// from the slot of `dS/dt` (where the half kick left it): the evaluation inside a step.
    /// A row's `S` is read by no other row, so it is updated in place as soon as its row is done.
    Kick(Real),
    /// Only the sums, the [`PassOut`](super::pass::PassOut) and the totals (for benchmarks: the state is unchanged).
    SumsOnly,
}

/// The deviatoric state of the real rows, read and written by the end of each row (strength
/// only).
pub struct StrengthRows<'a> {
    /// Deviatoric stress `S_i` of the real rows: the predicted `S` at the start of the row, `S^(n+1)`
    /// after it with [`RowEnd::Kick`].
    pub s: &'a mut [Sym3],
    /// The slot of `dS/dt`: `S^(n+1/2)` before the row with [`RowEnd::Kick`], `dS/dt` after it.
    pub ds: &'a mut [Sym3],
    /// Effective strain rate `sqrt(2/3 edot' : edot')` (1/s) for the rate-dependent strength.
    pub edot: &'a mut [Real],
    /// Shear modulus of each body (Pa; 0 for a fluid, which has no deviatoric rate).
    pub shear: &'a [Real],
    /// Body of each real row.
    pub body: &'a [u32],
}

/// What the end of each row stores for the next evaluation, each when on: the Balsara factor and
/// the velocity gradient of the limited reconstruction.
#[derive(Default)]
pub struct Lagged<'a> {
    /// The new Balsara factors.
    pub balsara: Option<&'a mut [Real]>,
    /// The new velocity gradients `L_i`.
    pub grad_v: Option<&'a mut [Mat3]>,
}
