//! `sph-core`: three-dimensional Smoothed Particle Hydrodynamics for solids under impact.
//!
//! Standard SPH with strength in the form of Libersky et al. (1993), as used by Zhou, Liu & Lou
//! (2006), "Three-dimensional penetration simulation using SPH": Johnson-Cook and
//! elastic-perfectly-plastic strength with radial return and plastic work, Mie-Grueneisen,
//! Tillotson and ideal-gas equations of state, Monaghan artificial viscosity and heat, continuity or
//! Shepard-normalised summation density, constant, Monaghan-Lattanzio or Benz smoothing length,
//! constant or CFL time steps, rigid walls of repulsive and mirror ghost particles, and a cell-grid
//! neighbour search (or kiddo kd-tree queries giving the same lists). The equations as implemented,
//! with their sources, are in docs/physics.md. SI units throughout (m, kg, s, Pa, J/kg, K).
//!
//! The flow: a TOML text is parsed strictly into a [`scenario::Scenario`]
//! ([`scenario::parse_scenario`]), the [`plan::Plan`] decides which stages and fields the scene
//! needs, and a [`solver::Solver`] runs it.
//!
//! ```
//! let text = r#"
//! name = "cube"
//! end_time = 1e-6
//! [[material]]
//! name = "al"
//! eos = { type = "mie_gruneisen", rho0 = 2700.0, c0 = 5330.0, s = 1.34, gamma0 = 2.0 }
//! [[body]]
//! name = "cube"
//! material = "al"
//! shape = { type = "box", min = [0.0, 0.0, 0.0], max = [4e-3, 4e-3, 4e-3] }
//! spacing = 1e-3
//! velocity = [10.0, 0.0, 0.0]
//! "#;
//! let scenario = sph_core::scenario::parse_scenario(text, "cube.toml").unwrap();
//! let mut solver = sph_core::solver::Solver::new(scenario);
//! solver.run(|_| true).unwrap();
//! assert_eq!(solver.n_particles(), 64);
//! assert!((solver.momentum().x - 64.0 * 2700.0 * 1e-9 * 10.0).abs() < 1e-12);
//! ```

#![warn(missing_docs)]

pub mod boundary;
pub mod diagnostics;
pub mod error;
pub mod exact_sum;
pub mod fields;
pub mod fragments;
pub mod kernel;
pub mod lanes;
pub mod material;
pub mod math;
pub mod neighbors;
pub mod output;
pub(crate) mod par;
pub mod particles;
pub mod plan;
pub mod probe;
pub mod ranks;
pub mod scenario;
pub mod solver;
pub mod taylor_foot;

pub use error::{ConfigError, Error, SimError};
pub use math::Real;

/// The crate version, recorded in output metadata.
pub const VERSION: &str = env!("CARGO_PKG_VERSION");
