//! The pair terms of the fused neighbour pass, one file each (docs/physics.md, "Pair terms").
//!
//! Each term is a small `#[inline]` function of the pair geometry that the pass computes once per
//! pair (`x_ij`, `r`, `h_ij`, `grad_i W_ij`, `v_ij . grad_i W_ij`) and of the two rows'
//! per-particle quotients (`p/rho^2`, `sigma/rho^2`). The pass
//! ([`super::stages::force_pass::pass`]) composes them in a fixed order; each function holds the
//! arithmetic of its term exactly as written here, so that the order of the floating-point
//! operations, and so the bits of every result, are those of the single loop they came from.
//!
//! Paper: Zhou, Liu & Lou (2006), "Three-dimensional penetration simulation using SPH", Eqs. 1-2
//! (the text is in the repository's reference shelf); the strength form of Libersky et al. (1993).

pub mod artificial_heat;
pub mod artificial_stress;
pub mod artificial_viscosity;
pub mod colagrossi_landrini;
pub mod continuity;
pub mod energy;
pub mod kernel_correction;
pub mod momentum;
pub mod unilateral_contact;
pub mod velocity_gradient;
pub mod xsph;
