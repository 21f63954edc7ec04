//! The neighbour records of the vectorised pass: everything a pair reads of its neighbour `j`,
//! packed into one 160-byte record per row (ghost rows included), built once per pass.
//!
//! The pass reads about twenty numbers of every neighbour from a dozen per-particle columns; a
//! step's neighbours (one per lane) is gathered from those records instead, so that a
//! neighbour costs two or three cache lines (not one per column) and one bounds check (not one
//! per column and lane).

use super::pass::PassInput;
use crate::math::Real;
use crate::par::GRAIN;
use rayon::prelude::*;

/// What a pair reads of one row (ghost rows included). Columns that the plan leaves empty
/// (`sigma_rho2` without strength, `q` and `e` without heat, `balsara` without the weight) are 0.
#[derive(Clone, Copy, Debug, Default)]
#[repr(C)]
pub struct NeighbourRecord {
    /// Position.
    pub x: [Real; 3],
    /// Smoothing length.
    pub h: Real,
    /// Velocity.
    pub v: [Real; 3],
    /// Mass.
    pub m: Real,
    /// Density.
    pub rho: Real,
    /// Sound speed.
    pub c: Real,
    /// `p/rho^2`.
    pub p_rho2: Real,
    /// The Balsara/multiplier weight `f_j`.
    pub balsara: Real,
    /// `(S - p I)/rho^2` as `(xx, yy, zz, xy, xz, yz)`.
    pub sigma_rho2: [Real; 6],
    /// Artificial heat diffusivity `q_j`.
    pub q: Real,
    /// Specific internal energy.
    pub e: Real,
}

/// Fill `out` with the records of every row of `inp` (in parallel; reuses `out`'s allocation).
pub fn build(inp: &PassInput<'_>, out: &mut Vec<NeighbourRecord>) {
    let n_all = inp.x.len();
    out.resize(n_all, NeighbourRecord::default());
    let or0 = |s: &[Real], j: usize| if s.is_empty() { 0.0 } else { s[j] };
    out.par_iter_mut().with_min_len(GRAIN).enumerate().for_each(|(j, r)| {
        let sr = inp.sigma_rho2.get(j).map_or([0.0; 6], |s| [s.xx, s.yy, s.zz, s.xy, s.xz, s.yz]);
        *r = NeighbourRecord {
            x: [inp.x[j].x, inp.x[j].y, inp.x[j].z],
            h: inp.h[j],
            v: [inp.v[j].x, inp.v[j].y, inp.v[j].z],
            m: inp.m[j],
            rho: inp.rho[j],
            c: inp.c[j],
            p_rho2: inp.p_rho2[j],
            balsara: or0(inp.balsara, j),
            sigma_rho2: sr,
            q: or0(inp.q, j),
            e: or0(inp.e, j),
        };
    });
}
