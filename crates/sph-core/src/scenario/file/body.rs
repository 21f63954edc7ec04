//! `[[body]]` and `[[wall]]` as written: shapes, lattice spacing, rotation, rigid walls.

use super::{opt_vec3, vec3, SpacingFile};
use crate::math::Real;
use serde::Deserialize;

/// `[[body]]`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BodyFile {
    /// Name.
    pub name: String,
    /// Material name.
    pub material: String,
    /// Geometry.
    pub shape: ShapeFile,
    /// Lattice spacing (m): one number, or `[dx, dy, dz]` for a box.
    pub spacing: SpacingFile,
    /// Initial velocity (m/s).
    #[serde(default, deserialize_with = "opt_vec3")]
    pub velocity: Option<[Real; 3]>,
    /// Initial specific internal energy (J/kg, default 0).
    #[serde(default)]
    pub internal_energy: Option<Real>,
    /// Rotation of the lattice about the shape's reference point.
    #[serde(default)]
    pub rotation: Option<RotationFile>,
}

/// A rotation by `degrees` about `axis`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RotationFile {
    /// Axis (need not be unit).
    #[serde(deserialize_with = "vec3")]
    pub axis: [Real; 3],
    /// Angle in degrees (right-handed).
    pub degrees: Real,
}

/// Shapes, tagged by `type`.
#[derive(Clone, Debug, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum ShapeFile {
    /// A circular cylinder.
    Cylinder(CylinderFile),
    /// A sphere.
    Sphere(SphereFile),
    /// An axis-aligned box (before rotation).
    Box(BoxFile),
}

/// Cylinder from `base` along `axis`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CylinderFile {
    /// Centre of the base face (m).
    #[serde(deserialize_with = "vec3")]
    pub base: [Real; 3],
    /// Axis direction (need not be unit).
    #[serde(deserialize_with = "vec3")]
    pub axis: [Real; 3],
    /// m.
    pub radius: Real,
    /// m.
    pub length: Real,
    /// Radius of a coaxial hole (m, default 0: a solid cylinder); makes a tube or an annular disc.
    #[serde(default)]
    pub inner_radius: Option<Real>,
}

/// Sphere.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SphereFile {
    /// m.
    #[serde(deserialize_with = "vec3")]
    pub center: [Real; 3],
    /// m.
    pub radius: Real,
}

/// Box from `min` to `max`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BoxFile {
    /// m.
    #[serde(deserialize_with = "vec3")]
    pub min: [Real; 3],
    /// m.
    #[serde(deserialize_with = "vec3")]
    pub max: [Real; 3],
}

/// `[[wall]]`: a rigid plane.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WallFile {
    /// Only `rigid_plane`.
    #[serde(rename = "type")]
    pub kind: WallKind,
    /// A point of the plane (m).
    #[serde(deserialize_with = "vec3")]
    pub point: [Real; 3],
    /// Normal pointing into the material side.
    #[serde(deserialize_with = "vec3")]
    pub normal: [Real; 3],
    /// Libersky mirror ghost particles (default true).
    #[serde(default)]
    pub ghosts: Option<bool>,
    /// The ghosts as a unilateral contact that can push but not pull (default false: the mirror
    /// is a symmetry plane, which also carries tension).
    #[serde(default)]
    pub unilateral: Option<bool>,
    /// Monaghan repulsive virtual particles; absent = none.
    #[serde(default)]
    pub repulsive: Option<RepulsiveFile>,
}

/// Wall kinds.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum WallKind {
    /// An infinite rigid plane.
    RigidPlane,
}

/// Monaghan repulsive wall particles.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RepulsiveFile {
    /// Cut-off distance (m).
    pub r0: Real,
    /// Repulsive exponent (default 12).
    #[serde(default)]
    pub n1: Option<Real>,
    /// Attractive exponent (default 4).
    #[serde(default)]
    pub n2: Option<Real>,
    /// `D` (m^2/s^2, default the largest initial speed squared).
    #[serde(default)]
    pub strength: Option<Real>,
    /// Spacing of the wall particles on the plane (m, default `r0`).
    #[serde(default)]
    pub spacing: Option<Real>,
    /// Half-width of the square patch of wall particles about `point` (m; default: covers the
    /// bodies' projection with a margin of half its size).
    #[serde(default)]
    pub half_width: Option<Real>,
}
