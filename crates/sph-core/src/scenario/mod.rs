//! Scenarios: the TOML file ([`file`](mod@file)), its strict parsing and checking into a resolved
//! [`Scenario`] whose names are resolved and whose values are physical (`resolve`), the
//! geometry generators ([`geometry`]), and the format's JSON Schema, derived from the same serde
//! types ([`schema`]).
//!
//! Every error names the file, the line and the key (see [`crate::error::ConfigError`]).

pub mod bisection;
mod bisection_range;
pub mod file;
pub mod geometry;
mod lattice;
pub mod locate;
mod resolve;
pub mod schema;

pub use crate::neighbors::NeighbourSearch;
pub use file::{DensityKind, FormKind, KernelGradient, SmoothingScheme};
pub use geometry::Shape;
pub use resolve::{
    deserialize_located, parse_scenario, parse_scenario_file, parse_scenario_with_ceiling,
    parse_scenario_without_bodies,
};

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
    /// Morris & Monaghan (1997) shock switch, when on.
    pub switch: Option<ViscositySwitch>,
    /// `Pi_ij` from the limited linear reconstruction of the velocities at the pair's midpoint
    /// (`reconstruction = "van_leer"`; Frontiere, Raskin & Owen 2017).
    pub reconstruction: bool,
}

impl Viscosity {
    /// Alpha and beta with neither limiter nor switch.
    pub const fn plain(alpha: Real, beta: Real) -> Viscosity {
        Viscosity { alpha, beta, balsara: false, switch: None, reconstruction: false }
    }
}

/// The Morris & Monaghan (1997) switch: a per-particle multiplier `m_i` in `[min, 1]` of both
/// coefficients (docs/physics.md#viscosity-switch).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ViscositySwitch {
    /// Smallest multiplier, also the initial one.
    pub min: Real,
    /// Decay constant `l`: the multiplier relaxes to `min` over `h/(l c)`.
    pub decay: Real,
}

/// Artificial heat coefficients.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Heat {
    /// Linear coefficient.
    pub g1: Real,
    /// Quadratic coefficient.
    pub g2: Real,
}

/// Monaghan (2000) / Gray, Monaghan & Swift (2001) artificial stress coefficients.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ArtificialStress {
    /// Fraction of the tensile principal stress, `epsilon > 0` (typical 0.3).
    pub epsilon: Real,
    /// Exponent `n >= 1` of `f_ij = W(r_ij, h_ij)/W(dp, h_ij)` (typical 4).
    pub exponent: Real,
}

/// Time-step control.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TimeStep {
    /// Fixed `dt` (s).
    Constant(Real),
    /// `dt = courant * min h/(c + |v|)`, with the viscosity's signal speed when `viscous`
    /// (docs/physics.md#time-step).
    Cfl {
        /// Courant number in (0, 1).
        courant: Real,
        /// Add the artificial viscosity's signal speed `1.2 (alpha c + beta h |div v|)` to the
        /// denominator (Monaghan 1992).
        viscous: bool,
    },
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
    /// Mean lattice spacing (m): the cube root of a particle's cell volume, `(dx dy dz)^(1/3)`
    /// (the spacing itself for a cubic lattice). The initial `h` is `factor * spacing`.
    pub spacing: Real,
    /// Lattice spacing along x, y and z (m): all equal for a cubic lattice; a box may have one
    /// per axis.
    pub lattice_spacing: Vec3,
    /// Initial velocity (m/s).
    pub velocity: Vec3,
    /// Initial specific internal energy (J/kg).
    pub internal_energy: Real,
    /// Rotation about the shape's reference point.
    pub rotation: Option<Rotation3<Real>>,
    /// Particles given one by one instead of a lattice (built from arrays, e.g. from Python).
    pub custom: Option<CustomParticles>,
}

impl Body {
    /// The lattice points of the shape, in raster order (before any custom particles are
    /// considered).
    pub fn lattice(&self) -> Vec<Vec3> {
        self.shape.lattice_per_axis(self.lattice_spacing, self.rotation.as_ref())
    }

    /// [`Body::lattice`] in the order of the body's rows (recursive bisection,
    /// [`crate::scenario::bisection`]).
    pub fn lattice_rows(&self) -> Vec<Vec3> {
        self.shape.lattice_rows(self.lattice_spacing, self.rotation.as_ref())
    }

    /// The rows `rows` of [`Body::lattice_rows`], laid out without the others; `count` is the
    /// body's number of particles ([`Body::row_count`]).
    pub fn lattice_rows_in(&self, count: usize, rows: std::ops::Range<usize>) -> Vec<Vec3> {
        self.shape.lattice_rows_in(self.lattice_spacing, self.rotation.as_ref(), count, rows)
    }

    /// The body's number of particles: its custom particles, or its lattice's points (counted,
    /// not laid out).
    pub fn row_count(&self) -> usize {
        match &self.custom {
            Some(c) => c.x.len(),
            None => self.shape.lattice_count(self.lattice_spacing),
        }
    }

    /// Volume of one lattice cell, `dx dy dz` (m^3).
    pub fn cell_volume(&self) -> Real {
        self.lattice_spacing.product()
    }
}

/// Particles given explicitly: positions, velocities and volumes (mass = `rho0 * volume`,
/// `h0 = factor * volume^(1/3)`).
#[derive(Clone, Debug, PartialEq)]
pub struct CustomParticles {
    /// Positions (m).
    pub x: Vec<Vec3>,
    /// Velocities (m/s).
    pub v: Vec<Vec3>,
    /// Volumes (m^3).
    pub volume: Vec<Real>,
}

impl Scenario {
    /// Add a body made of explicit particles (custom geometry). Checks the material name, the
    /// array lengths and that every value is finite and every volume positive.
    pub fn add_custom_body(
        &mut self,
        name: &str,
        material: &str,
        custom: CustomParticles,
    ) -> Result<(), crate::ConfigError> {
        let err = |message: String| crate::ConfigError {
            file: self.file.clone(),
            line: None,
            key: Some(format!("body `{name}`")),
            message,
        };
        if self.bodies.iter().any(|b| b.name == name) {
            return Err(err(format!("body `{name}` is defined twice")));
        }
        let Some(mat) = self.materials.iter().position(|m| m.name == material) else {
            return Err(err(format!("no material named `{material}`")));
        };
        let n = custom.x.len();
        if n == 0 {
            return Err(err("a custom body needs at least one particle".into()));
        }
        if custom.v.len() != n || custom.volume.len() != n {
            return Err(err(format!(
                "positions, velocities and volumes must have the same length ({n}, {}, {})",
                custom.v.len(),
                custom.volume.len()
            )));
        }
        for k in 0..n {
            if !(custom.x[k].iter().all(|c| c.is_finite()) && custom.v[k].iter().all(|c| c.is_finite())) {
                return Err(err(format!("particle {k}: position and velocity must be finite")));
            }
            if !(custom.volume[k].is_finite() && custom.volume[k] > 0.0) {
                return Err(err(format!("particle {k}: volume must be positive, got {}", custom.volume[k])));
            }
        }
        let spacing = (custom.volume.iter().sum::<Real>() / n as Real).cbrt();
        let lo = custom.x.iter().fold(Vec3::repeat(Real::INFINITY), |a, p| a.inf(p));
        let hi = custom.x.iter().fold(Vec3::repeat(Real::NEG_INFINITY), |a, p| a.sup(p));
        self.bodies.push(Body {
            name: name.to_string(),
            material: mat,
            shape: Shape::Box { min: lo, max: hi + Vec3::repeat(spacing) },
            spacing,
            lattice_spacing: Vec3::repeat(spacing),
            velocity: Vec3::zeros(),
            internal_energy: 0.0,
            rotation: None,
            custom: Some(custom),
        });
        Ok(())
    }
}

/// Monaghan repulsive wall particles.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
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
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Wall {
    /// A point of the plane.
    pub point: Vec3,
    /// Unit normal towards the material.
    pub normal: Vec3,
    /// Libersky mirror ghosts.
    pub ghosts: bool,
    /// Ghosts as a unilateral contact (push only, `solver::pass`); `false`: a symmetry plane.
    #[serde(default)]
    pub unilateral: bool,
    /// Monaghan repulsive particles.
    pub repulsive: Option<Repulsive>,
    /// Coulomb friction coefficient of the contact layer (`solver::stages::wall_friction`); 0:
    /// frictionless.
    #[serde(default)]
    pub friction: Real,
}

/// Which measures to compute at the end of a run.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Measures {
    /// Taylor-bar ratios of this body (index) against wall 0.
    pub taylor_body: Option<usize>,
    /// Impact measures: `(plate, projectile)` body indices.
    pub impact: Option<(usize, usize)>,
    /// Fragment analysis of some bodies at the end of the run.
    pub fragments: Option<FragmentsMeasure>,
}

/// Fragment analysis, resolved (`crate::fragments`): which bodies, and the link factor.
#[derive(Clone, Debug, PartialEq)]
pub struct FragmentsMeasure {
    /// Body indices analysed together, increasing; `None`: every body (custom bodies added
    /// after parsing included).
    pub bodies: Option<Vec<usize>>,
    /// `link_factor` (1): the link length over the largest initial spacing of the bodies.
    pub link_factor: Real,
}

impl FragmentsMeasure {
    /// The body indices analysed, increasing, for a scenario with `bodies` bodies.
    pub fn body_indices(&self, n_bodies: usize) -> Vec<usize> {
        match &self.bodies {
            Some(b) => b.iter().copied().filter(|&k| k < n_bodies).collect(),
            None => (0..n_bodies).collect(),
        }
    }

    /// The link length (m): `link_factor` times the largest initial lattice spacing of the
    /// bodies analysed (the largest of `dx, dy, dz` for a box with a spacing per axis).
    pub fn link_length(&self, bodies: &[Body]) -> Real {
        let spacing =
            self.body_indices(bodies.len()).iter().map(|&b| bodies[b].lattice_spacing.max()).fold(0.0, Real::max);
        self.link_factor * spacing
    }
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
    /// Form of the pair terms.
    pub form: FormKind,
    /// Kernel gradient of the pair terms.
    pub kernel_gradient: KernelGradient,
    /// Smoothing-length control.
    pub smoothing: Smoothing,
    /// Artificial viscosity; `None` when absent or both coefficients are zero.
    pub viscosity: Option<Viscosity>,
    /// Time-step control.
    pub time_step: TimeStep,
    /// Artificial heat; `None` unless asked for.
    pub heat: Option<Heat>,
    /// Artificial stress; `None` unless asked for.
    pub artificial_stress: Option<ArtificialStress>,
    /// XSPH `epsilon` (Monaghan 1989); `None` unless asked for.
    pub xsph: Option<Real>,
    /// Verlet skin as a fraction of the support radius.
    pub skin_fraction: Real,
    /// Neighbour search (the lists, and so the run, do not depend on it).
    pub neighbour_search: NeighbourSearch,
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
    /// Snapshot interval (s), `[output] every`; `None`: only the final state is written.
    pub snapshot_every: Option<Real>,
    /// Measures.
    pub measures: Measures,
    /// Velocity probes (`[[probe]]`), in file order.
    pub probes: Vec<crate::probe::Probe>,
    /// The scenario text as given (kept for output metadata).
    pub source: String,
    /// Where it came from.
    pub file: String,
}
