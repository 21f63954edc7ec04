//! Scenarios: the TOML file ([`file`]), its strict parsing and checking into a resolved
//! [`Scenario`] whose names are resolved and whose values are physical ([`resolve`]), and the
//! geometry generators ([`geometry`]).
//!
//! Every error names the file, the line and the key (see [`crate::error::ConfigError`]).

pub mod file;
pub mod geometry;
pub mod locate;
mod resolve;

pub use file::{DensityKind, SmoothingScheme};
pub use geometry::Shape;
pub use resolve::{parse_scenario, parse_scenario_file};

use crate::kernel::KernelKind;
use crate::material::Material;
use crate::math::{Real, Vec3};
use nalgebra::Rotation3;

/// Smoothing-length control.
#[derive(Clone, Debug, PartialEq)]
pub struct Smoothing {
    /// Scheme.
    pub scheme: SmoothingScheme,
    /// `h0 = factor * spacing`; Monaghan-Lattanzio `kappa`.
    pub factor: Real,
    /// Largest `h / h0`.
    pub max_ratio: Real,
}

/// Monaghan artificial viscosity coefficients.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Viscosity {
    /// Linear coefficient.
    pub alpha: Real,
    /// Quadratic coefficient.
    pub beta: Real,
    /// Balsara (1995) shear limiter.
    pub balsara: bool,
}

/// Artificial heat coefficients.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Heat {
    /// Linear coefficient.
    pub g1: Real,
    /// Quadratic coefficient.
    pub g2: Real,
}

/// Time-step control.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TimeStep {
    /// Fixed `dt` (s).
    Constant(Real),
    /// `dt = courant * min h/(c + |v|)`.
    Cfl(Real),
}

/// A resolved body.
#[derive(Clone, Debug, PartialEq)]
pub struct Body {
    /// Name.
    pub name: String,
    /// Index into [`Scenario::materials`].
    pub material: usize,
    /// Shape.
    pub shape: Shape,
    /// Lattice spacing (m).
    pub spacing: Real,
    /// Initial velocity (m/s).
    pub velocity: Vec3,
    /// Initial specific internal energy (J/kg).
    pub internal_energy: Real,
    /// Rotation about the shape's reference point.
    pub rotation: Option<Rotation3<Real>>,
}

/// Monaghan repulsive wall particles.
#[derive(Clone, Debug, PartialEq)]
pub struct Repulsive {
    /// Cut-off (m).
    pub r0: Real,
    /// Repulsive exponent.
    pub n1: Real,
    /// Attractive exponent.
    pub n2: Real,
    /// `D` (m^2/s^2).
    pub strength: Real,
    /// Spacing of the wall particles (m).
    pub spacing: Real,
    /// Half-width of the patch (m).
    pub half_width: Real,
}

/// A rigid plane wall.
#[derive(Clone, Debug, PartialEq)]
pub struct Wall {
    /// A point of the plane.
    pub point: Vec3,
    /// Unit normal towards the material.
    pub normal: Vec3,
    /// Libersky mirror ghosts.
    pub ghosts: bool,
    /// Monaghan repulsive particles.
    pub repulsive: Option<Repulsive>,
}

/// Which measures to compute at the end of a run.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Measures {
    /// Taylor-bar ratios of this body (index) against wall 0.
    pub taylor_body: Option<usize>,
}

/// A scenario whose names are resolved and whose values have been checked.
#[derive(Clone, Debug, PartialEq)]
pub struct Scenario {
    /// Name.
    pub name: String,
    /// Free text.
    pub description: Option<String>,
    /// End time (s).
    pub end_time: Real,
    /// Kernel.
    pub kernel: KernelKind,
    /// Density approach.
    pub density: DensityKind,
    /// Smoothing-length control.
    pub smoothing: Smoothing,
    /// Artificial viscosity; `None` when absent or both coefficients are zero.
    pub viscosity: Option<Viscosity>,
    /// Time-step control.
    pub time_step: TimeStep,
    /// Artificial heat; `None` unless asked for.
    pub heat: Option<Heat>,
    /// Verlet skin as a fraction of the support radius.
    pub skin_fraction: Real,
    /// Step limit.
    pub max_steps: Option<u64>,
    /// Materials.
    pub materials: Vec<Material>,
    /// Bodies.
    pub bodies: Vec<Body>,
    /// Walls.
    pub walls: Vec<Wall>,
    /// Energy history interval (s).
    pub energy_every: Real,
    /// Measures.
    pub measures: Measures,
    /// The scenario text as given (kept for output metadata).
    pub source: String,
    /// Where it came from.
    pub file: String,
}
