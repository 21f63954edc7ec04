//! Reference solutions that the verification tests compare the SPH runs with, computed here from
//! the scene's own constants.

pub mod lagrangian_1d;
pub mod riemann;
