//! What the pass adds up over its rows: the totals the energy accounts integrate and the pair
//! count, and one row's terms of them. The powers are exact sums rounded once
//! ([`crate::exact_sum`]), so they have the same bits whatever order or grouping of the rows
//! they are added in, on any thread or rank count.

use crate::exact_sum::ExactSum;
use crate::math::Real;

/// What the pass adds up over all particles.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PassTotals {
    /// Viscous heating `sum_i m_i (de_i/dt)_visc` (W).
    pub viscous_power: Real,
    /// Power of the ghost neighbours on the real particles, `sum_i m_i (v_i . a_i + de_i/dt)_ghosts` (W).
    pub wall_power: Real,
    /// Neighbour pairs inside the support.
    pub pairs: u64,
}

/// One row's terms of [`PassTotals`], kept for one block of rows (or for all the rows of a rank,
/// to be added once every rank's are gathered).
#[derive(Clone, Copy, Debug, Default)]
pub struct RowTerms {
    /// The row's viscous heating `m_i (de_i/dt)_visc` (W).
    pub viscous_power: Real,
    /// The ghost neighbours' power on the row (W).
    pub wall_power: Real,
    /// The row's neighbour pairs inside the support.
    pub pairs: u32,
}

/// The exact accumulators of [`PassTotals`].
#[derive(Clone, Debug, Default)]
pub struct PassSums {
    viscous_power: ExactSum,
    wall_power: ExactSum,
    pairs: u64,
}

impl PassSums {
    /// Add one row's terms, exactly.
    #[inline]
    pub fn add(&mut self, r: &RowTerms) {
        self.viscous_power.add(r.viscous_power);
        self.wall_power.add(r.wall_power);
        self.pairs += r.pairs as u64;
    }

    /// The accumulators of the two powers (viscous, wall) and the pair count, to be merged
    /// across ranks.
    pub fn into_parts(self) -> ([ExactSum; 2], u64) {
        ([self.viscous_power, self.wall_power], self.pairs)
    }

    /// The totals, each power rounded once.
    pub fn totals(&self) -> PassTotals {
        PassTotals { viscous_power: self.viscous_power.value(), wall_power: self.wall_power.value(), pairs: self.pairs }
    }
}
