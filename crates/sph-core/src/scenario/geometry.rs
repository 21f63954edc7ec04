//! Geometry generators: cylinder (optionally with a coaxial hole: tube, annular disc), sphere and box filled with a cubic lattice of spacing `dx`.
//!
//! The lattice is offset by half a spacing from the shape's reference point (points at
//! `(i + 1/2) dx`), so a box whose sides are multiples of `dx` is filled exactly and a cylinder or
//! sphere is symmetric about its axis or centre. Each particle stands for a cube of volume `dx^3`.
//! A box can also take a spacing per axis `(dx, dy, dz)` ([`Shape::lattice_per_axis`]): a
//! rectangular lattice whose particles stand for cells of volume `dx dy dz`.
//! An optional rotation turns the lattice about the shape's reference point (cylinder base centre,
//! sphere centre, box centre).

use crate::math::{Real, Vec3};
use nalgebra::{Rotation3, Unit};

/// A resolved shape in global coordinates (before the optional rotation).
#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    /// Cylinder from `base` along unit `axis`.
    Cylinder {
        /// Centre of the base face.
        base: Vec3,
        /// Unit axis.
        axis: Vec3,
        /// Radius (m).
        radius: Real,
        /// Length (m).
        length: Real,
        /// Radius of a coaxial hole (m); 0 for a solid cylinder, else a tube or annular disc.
        inner_radius: Real,
    },
    /// Sphere.
    Sphere {
        /// Centre.
        center: Vec3,
        /// Radius (m).
        radius: Real,
    },
    /// Axis-aligned box.
    Box {
        /// Lower corner.
        min: Vec3,
        /// Upper corner.
        max: Vec3,
    },
}

impl Shape {
    /// Geometric volume (m^3).
    pub fn volume(&self) -> Real {
        use std::f64::consts::PI;
        match self {
            Shape::Cylinder { radius, length, inner_radius, .. } => {
                PI * (radius * radius - inner_radius * inner_radius) * length
            }
            Shape::Sphere { radius, .. } => 4.0 / 3.0 * PI * radius.powi(3),
            Shape::Box { min, max } => (max - min).iter().product(),
        }
    }

    /// The size of [`Shape::lattice`] at spacing `dx`, worked out without generating it:
    /// `(particles, cells)`, an estimate of the particle count (exact for a box, which counts at
    /// least one layer in each direction however thin) and the number of lattice cells the
    /// generator visits (the bounding lattice of a cylinder or sphere). Floats that saturate to
    /// infinity instead of overflowing, so a caller can refuse a huge lattice before allocating it
    /// or looping over it.
    pub fn lattice_size(&self, dx: Real) -> (Real, Real) {
        self.lattice_size_per_axis(Vec3::repeat(dx))
    }

    /// [`Shape::lattice_size`] with a spacing per axis (a box uses all three; a cylinder or a
    /// sphere, which take one spacing, uses `d.x`).
    pub fn lattice_size_per_axis(&self, d: Vec3) -> (Real, Real) {
        use std::f64::consts::PI;
        let dx = d.x;
        // `(x / dx).round().max(1)`, as in `lattice`.
        let layers = |x: Real| (x / dx).round().max(1.0);
        match self {
            Shape::Cylinder { radius, length, .. } => {
                let q = radius / dx;
                let nz = layers(*length);
                let side = 2.0 * (q.ceil() + 1.0);
                (nz * PI * q * q, nz * side * side)
            }
            Shape::Sphere { radius, .. } => {
                let q = radius / dx;
                let side = 2.0 * (q.ceil() + 1.0);
                (4.0 / 3.0 * PI * q * q * q, side * side * side)
            }
            Shape::Box { min, max } => {
                let n: Real = (0..3).map(|k| ((max[k] - min[k]) / d[k]).round().max(1.0)).product();
                (n, n)
            }
        }
    }

    /// The point rotations turn about.
    pub fn reference_point(&self) -> Vec3 {
        match self {
            Shape::Cylinder { base, .. } => *base,
            Shape::Sphere { center, .. } => *center,
            Shape::Box { min, max } => 0.5 * (min + max),
        }
    }

    /// Lattice points filling the shape, rotated by `rotation` about the reference point, in
    /// raster order (the set of points; the rows of a body take [`Shape::lattice_rows`]).
    pub fn lattice(&self, dx: Real, rotation: Option<&Rotation3<Real>>) -> Vec<Vec3> {
        self.lattice_per_axis(Vec3::repeat(dx), rotation)
    }

    /// [`Shape::lattice`] with a spacing per axis `d = (dx, dy, dz)`: a box gets `n_k =
    /// round(extent_k / d_k)` layers along axis `k` at `min_k + (i + 1/2) d_k`; a cylinder or a
    /// sphere, which take one spacing, uses `d.x` (the scenario reader refuses a spacing per axis
    /// for them).
    pub fn lattice_per_axis(&self, d: Vec3, rotation: Option<&Rotation3<Real>>) -> Vec<Vec3> {
        self.rotated(self.indexed_lattice(d).into_iter().map(|(_, p)| p).collect(), rotation)
    }

    /// The points of [`Shape::lattice_per_axis`] in the order in which they become a body's rows:
    /// recursive-bisection order ([`super::bisection`]: a range of them is a compact piece of the
    /// shape).
    pub fn lattice_rows(&self, d: Vec3, rotation: Option<&Rotation3<Real>>) -> Vec<Vec3> {
        self.rotated(super::bisection::bisection_order(self.indexed_lattice(d)), rotation)
    }

    /// The rows `rows` of [`Shape::lattice_rows`], laid out without the others (a rank's share
    /// of a body: [`super::bisection_range`]); the same points, bit for bit. `count` is the
    /// lattice's number of points ([`Shape::lattice_count`]).
    pub fn lattice_rows_in(
        &self,
        d: Vec3,
        rotation: Option<&Rotation3<Real>>,
        count: usize,
        rows: std::ops::Range<usize>,
    ) -> Vec<Vec3> {
        let lat = super::lattice::Lattice::new(self, d);
        self.rotated(super::bisection_range::bisection_range(&lat, count, rows), rotation)
    }

    /// The number of points of [`Shape::lattice_per_axis`], counted without laying them out.
    pub fn lattice_count(&self, d: Vec3) -> usize {
        super::bisection_range::count(&super::lattice::Lattice::new(self, d))
    }

    /// The unrotated lattice points with their integer lattice indices, in raster order.
    fn indexed_lattice(&self, d: Vec3) -> Vec<([i64; 3], Vec3)> {
        super::lattice::Lattice::new(self, d).indexed()
    }

    /// `pts` turned by `rotation` about the reference point.
    fn rotated(&self, pts: Vec<Vec3>, rotation: Option<&Rotation3<Real>>) -> Vec<Vec3> {
        match rotation {
            Some(r) => {
                let o = self.reference_point();
                pts.into_iter().map(|p| o + r * (p - o)).collect()
            }
            None => pts,
        }
    }
}

/// A rotation of `degrees` about `axis` (right-handed).
pub fn rotation(axis: Vec3, degrees: Real) -> Rotation3<Real> {
    Rotation3::from_axis_angle(&Unit::new_normalize(axis), degrees.to_radians())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A spacing per axis: the box is filled exactly, the layers are `d_k` apart, the cells add
    /// up to the box's volume, the first point is the lowest corner's, and the rows are the same
    /// points in another order.
    #[test]
    fn box_with_a_spacing_per_axis_is_filled_exactly() {
        let s = Shape::Box { min: Vec3::new(0.0, 0.0, -1.0), max: Vec3::new(4.0, 2.0, 0.0) };
        let d = Vec3::new(0.5, 0.25, 0.125);
        let p = s.lattice_per_axis(d, None);
        assert_eq!(p.len(), 8 * 8 * 8);
        assert_eq!(s.lattice_size_per_axis(d).0, 512.0);
        assert!((p.len() as Real * d.product() - s.volume()).abs() < 1e-12);
        assert_eq!(p[0], Vec3::new(0.25, 0.125, -1.0 + 0.0625));
        // The layers along each axis: 8, `d_k` apart.
        for k in 0..3 {
            let mut c: Vec<Real> = p.iter().map(|x| x[k]).collect();
            c.sort_by(Real::total_cmp);
            c.dedup();
            assert_eq!(c.len(), 8, "axis {k}");
            assert!(c.windows(2).all(|w| (w[1] - w[0] - d[k]).abs() < 1e-12), "axis {k}: {c:?}");
        }
        let mut rows = s.lattice_rows(d, None);
        assert_ne!(rows, p, "the rows are not in raster order");
        let key = |a: &Vec3, b: &Vec3| a.as_slice().partial_cmp(b.as_slice()).unwrap();
        let mut sorted = p.clone();
        sorted.sort_by(key);
        rows.sort_by(key);
        assert_eq!(rows, sorted);
        // The cubic lattice is the special case of equal spacings.
        assert_eq!(s.lattice(0.5, None), s.lattice_per_axis(Vec3::repeat(0.5), None));
    }

    #[test]
    fn box_is_filled_exactly() {
        let s = Shape::Box { min: Vec3::zeros(), max: Vec3::new(4.0, 2.0, 1.0) };
        let p = s.lattice(0.5, None);
        assert_eq!(p.len(), 8 * 4 * 2);
        let vol = p.len() as Real * 0.125;
        assert!((vol - s.volume()).abs() < 1e-12);
    }

    #[test]
    fn taylor_bar_has_about_4400_particles() {
        let s = Shape::Cylinder {
            base: Vec3::zeros(),
            axis: Vec3::z(),
            radius: 3.8e-3,
            length: 25.46e-3,
            inner_radius: 0.0,
        };
        let n = s.lattice(0.64e-3, None).len();
        let expected = s.volume() / 0.64e-3_f64.powi(3);
        assert!((n as Real - expected).abs() / expected < 0.05, "{n} vs {expected}");
    }

    #[test]
    fn annulus_has_its_hole_and_its_volume() {
        let (ri, ro, dx) = (0.03, 0.04, 1e-3);
        let s =
            Shape::Cylinder { base: Vec3::zeros(), axis: Vec3::z(), radius: ro, length: 3.0 * dx, inner_radius: ri };
        let p = s.lattice(dx, None);
        for q in &p {
            let r = (q.x * q.x + q.y * q.y).sqrt();
            assert!(r >= ri && r <= ro, "point at radius {r} outside the annulus");
        }
        let expected = s.volume() / dx.powi(3);
        assert!((p.len() as Real - expected).abs() / expected < 0.02, "{} vs {expected}", p.len());
        let solid =
            Shape::Cylinder { base: Vec3::zeros(), axis: Vec3::z(), radius: ro, length: 3.0 * dx, inner_radius: 0.0 };
        assert!(solid.lattice(dx, None).len() > p.len());
    }

    #[test]
    fn rotation_keeps_distances_to_reference_point() {
        let s = Shape::Cylinder {
            base: Vec3::new(1.0, 2.0, 3.0),
            axis: Vec3::z(),
            radius: 0.5,
            length: 2.0,
            inner_radius: 0.0,
        };
        let r = rotation(Vec3::new(1.0, 1.0, 0.0), 37.0);
        let a = s.lattice(0.1, None);
        let b = s.lattice(0.1, Some(&r));
        for (p, q) in a.iter().zip(&b) {
            let o = s.reference_point();
            assert!(((p - o).norm() - (q - o).norm()).abs() < 1e-12);
        }
    }
}
