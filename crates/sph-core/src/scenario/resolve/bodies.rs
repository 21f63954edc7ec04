//! `[[body]]`: the material, the shape, the lattice spacing, the initial state, and the particle
//! budget, checked before any lattice is generated.

use super::errors::closest;
use super::{exceeds, Ctx, DEFAULT_MAX_PARTICLES, R};
use crate::material::Material;
use crate::math::{Real, Vec3};
use crate::scenario::file::{BodyFile, ShapeFile, SpacingFile};
use crate::scenario::geometry::{rotation, Shape};
use crate::scenario::locate::KeyPath;
use crate::scenario::Body;

/// The particle count allowed, and how much of it the bodies use.
pub(super) struct Budget {
    /// Most particles (the scenario's `sph.max_particles`, capped by the reader's ceiling).
    pub max_particles: u64,
    /// Appended to a "too many particles" message: how the limit may be raised, if it can.
    pub raise_hint: &'static str,
    /// Estimated particles of the bodies so far.
    pub total_estimate: Real,
}

impl Ctx<'_> {
    /// The particle budget of the scenario: `sph.max_particles` (default
    /// [`DEFAULT_MAX_PARTICLES`]), never above the reader's ceiling.
    pub(super) fn budget(&self, asked: Option<u64>) -> Budget {
        let asked = asked.unwrap_or(DEFAULT_MAX_PARTICLES);
        let max_particles = self.ceiling.map_or(asked, |c| asked.min(c));
        let raise_hint = if max_particles < asked {
            "; this reader caps the count and sph.max_particles cannot raise it"
        } else {
            "; raise sph.max_particles if you mean it"
        };
        Budget { max_particles, raise_hint, total_estimate: 0.0 }
    }

    /// The bodies (at least one when the reader requires bodies), each name once, each of a
    /// defined material; their particles counted into `budget`.
    pub(super) fn bodies(&self, raw: &[BodyFile], materials: &[Material], budget: &mut Budget) -> R<Vec<Body>> {
        let root = KeyPath::root();
        if raw.is_empty() && self.require_bodies {
            return Err(self.err(&root, "the scenario defines no [[body]]"));
        }
        let mut bodies = Vec::new();
        for (i, b) in raw.iter().enumerate() {
            let p = root.key("body").index(i);
            if bodies.iter().any(|x: &Body| x.name == b.name) {
                return Err(self.err(&p.key("name"), format!("body `{}` is defined twice", b.name)));
            }
            let Some(material) = materials.iter().position(|m| m.name == b.material) else {
                let names: Vec<String> = materials.iter().map(|m| m.name.clone()).collect();
                let hint = closest(&b.material, &names)
                    .map(|s| format!("; did you mean `{s}`?"))
                    .unwrap_or_else(|| format!("; defined materials: {}", names.join(", ")));
                return Err(self.err(&p.key("material"), format!("no material named `{}`{hint}", b.material)));
            };
            bodies.push(self.body(&p, b, material, budget)?);
        }
        Ok(bodies)
    }

    /// One body `p` of material index `material`.
    fn body(&self, p: &KeyPath, b: &BodyFile, material: usize, budget: &mut Budget) -> R<Body> {
        let shape = self.shape(&p.key("shape"), &b.shape)?;
        // The spacing per axis and the mean spacing, exactly the given one for a cubic lattice.
        let (lattice_spacing, spacing) = self.spacing(p, b.spacing, &shape)?;
        self.check_lattice_size(p, &shape, lattice_spacing, budget)?;
        let velocity = match b.velocity {
            Some(v) => self.vec3(&p.key("velocity"), v, "velocity (m/s)")?,
            None => Vec3::zeros(),
        };
        let internal_energy = match b.internal_energy {
            Some(e) => self.non_negative(&p.key("internal_energy"), e, "internal_energy (J/kg)")?,
            None => 0.0,
        };
        let rot = match &b.rotation {
            Some(r) => {
                let rp = p.key("rotation");
                let axis = self.direction(&rp.key("axis"), r.axis, "rotation axis")?;
                let deg = self.finite(&rp.key("degrees"), r.degrees, "rotation angle")?;
                Some(rotation(axis, deg))
            }
            None => None,
        };
        if shape.lattice_per_axis(lattice_spacing, rot.as_ref()).is_empty() {
            return Err(self.err(
                &p.key("shape"),
                format!(
                    "body `{}` holds no particle at spacing {spacing} m: the shape is smaller than one lattice cell",
                    b.name
                ),
            ));
        }
        Ok(Body {
            name: b.name.clone(),
            material,
            shape,
            spacing,
            lattice_spacing,
            velocity,
            internal_energy,
            rotation: rot,
            custom: None,
        })
    }

    /// A body's lattice spacing per axis and mean spacing: one positive number, or `[dx, dy, dz]`
    /// for a box.
    fn spacing(&self, p: &KeyPath, spacing: SpacingFile, shape: &Shape) -> R<(Vec3, Real)> {
        Ok(match spacing {
            SpacingFile::Cubic(s) => {
                let s = self.positive(&p.key("spacing"), s, "spacing (m)")?;
                (Vec3::repeat(s), s)
            }
            SpacingFile::PerAxis(d) => {
                if !matches!(shape, Shape::Box { .. }) {
                    return Err(self.err(
                        &p.key("spacing"),
                        "a spacing per axis [dx, dy, dz] needs a box shape; a cylinder or a sphere takes one spacing",
                    ));
                }
                let mut v = Vec3::zeros();
                for k in 0..3 {
                    v[k] = self.positive(&p.key("spacing"), d[k], "every spacing of [dx, dy, dz] (m)")?;
                }
                (v, v.product().cbrt())
            }
        })
    }

    /// Refuse a body before its lattice is generated: the particle estimate (NaN or infinite when
    /// the numbers overflow, hence `exceeds`) and the cells the generator visits, which a thin
    /// box, disc, needle or tiny sphere makes far more than its particles.
    fn check_lattice_size(&self, p: &KeyPath, shape: &Shape, lattice_spacing: Vec3, budget: &mut Budget) -> R<()> {
        let (max_particles, raise_hint) = (budget.max_particles, budget.raise_hint);
        let (estimate, cells) = shape.lattice_size_per_axis(lattice_spacing);
        budget.total_estimate += estimate;
        if exceeds(budget.total_estimate, max_particles as Real) {
            return Err(self.err(
                &p.key("spacing"),
                format!(
                    "this spacing would make about {estimate:.3e} particles (more than the limit of {max_particles}{raise_hint})"
                ),
            ));
        }
        if exceeds(cells, 4.0 * max_particles as Real + 4096.0) {
            return Err(self.err(
                &p.key("spacing"),
                format!(
                    "the shape is very thin for this spacing: filling it would visit about {cells:.3e} lattice cells (more than 4 times the particle limit of {max_particles}); choose a spacing closer to the shape's smallest size"
                ),
            ));
        }
        Ok(())
    }

    /// A shape with finite coordinates, positive sizes and a non-zero axis.
    pub(super) fn shape(&self, p: &KeyPath, s: &ShapeFile) -> R<Shape> {
        Ok(match s {
            ShapeFile::Cylinder(c) => Shape::Cylinder {
                base: self.vec3(&p.key("base"), c.base, "base (m)")?,
                axis: self.direction(&p.key("axis"), c.axis, "axis")?,
                radius: self.positive(&p.key("radius"), c.radius, "radius (m)")?,
                length: self.positive(&p.key("length"), c.length, "length (m)")?,
                inner_radius: match c.inner_radius {
                    None => 0.0,
                    Some(ri) => {
                        let ri = self.non_negative(&p.key("inner_radius"), ri, "inner_radius (m)")?;
                        if ri >= c.radius {
                            return Err(self.err(
                                &p.key("inner_radius"),
                                format!("inner_radius ({ri} m) must be smaller than radius ({} m)", c.radius),
                            ));
                        }
                        ri
                    }
                },
            },
            ShapeFile::Sphere(c) => Shape::Sphere {
                center: self.vec3(&p.key("center"), c.center, "center (m)")?,
                radius: self.positive(&p.key("radius"), c.radius, "radius (m)")?,
            },
            ShapeFile::Box(b) => {
                let min = self.vec3(&p.key("min"), b.min, "min (m)")?;
                let max = self.vec3(&p.key("max"), b.max, "max (m)")?;
                for k in 0..3 {
                    if max[k] <= min[k] {
                        return Err(self.err(
                            &p.key("max").index(k),
                            format!(
                                "the box must have max > min in every direction (axis {k}: {} <= {})",
                                max[k], min[k]
                            ),
                        ));
                    }
                }
                Shape::Box { min, max }
            }
        })
    }
}
