//! What the pass adds up over its rows: the totals the energy accounts integrate and the pair
//! count, and one row's terms of them, added in row order (so the sum has the same bits on any
//! thread or rank count).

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

/// One row's terms of [`PassTotals`], kept for one block of rows and added in row order (or kept
/// for all the rows of a rank, to be added in row order once every rank's are gathered).
#[derive(Clone, Copy, Debug, Default)]
pub struct RowTerms {
    /// The row's viscous heating `m_i (de_i/dt)_visc` (W).
    pub viscous_power: Real,
    /// The ghost neighbours' power on the row (W).
    pub wall_power: Real,
    /// The row's neighbour pairs inside the support.
    pub pairs: u32,
}

impl PassTotals {
    /// Add one row's terms (the totals are these additions in row order).
    #[inline]
    pub fn add(&mut self, r: &RowTerms) {
        self.viscous_power += r.viscous_power;
        self.wall_power += r.wall_power;
        self.pairs += r.pairs as u64;
    }
}
