//! The lattice filling a shape as a set of integer indices: a box of indices, a membership test
//! and each member's point, so that a piece of it can be enumerated without the rest
//! ([`super::bisection_range`]: a rank lays out only its own rows of a body).
//!
//! The points are those of [`super::Shape::lattice_per_axis`], bit for bit: the lattice is offset
//! by half a spacing from the shape's reference point, `(i + 1/2) dx` along each lattice axis,
//! and a member is a point inside the shape by the same floating-point test.

use super::geometry::Shape;
use crate::math::{Real, Vec3};

/// One shape's lattice before the optional rotation (which turns every point alike).
pub(crate) struct Lattice {
    kind: Kind,
    /// Lowest index of each axis.
    pub lo: [i64; 3],
    /// Highest index of each axis (inclusive).
    pub hi: [i64; 3],
    /// The axes from the outermost loop to the innermost of the raster order
    /// ([`Shape::lattice_per_axis`] keeps each shape's own).
    raster: [usize; 3],
}

enum Kind {
    /// Layers `k` along `e3`, points `(i, j)` in the plane of `e1`, `e2` with
    /// `ri^2 <= a^2 + b^2 <= r^2`.
    Cylinder { base: Vec3, e: [Vec3; 3], dx: Real, r2: Real, ri2: Real },
    /// Points with `|p|^2 <= r^2` about the centre.
    Sphere { center: Vec3, dx: Real, r2: Real },
    /// Every point of the box of cells.
    Box { min: Vec3, d: Vec3 },
}

impl Lattice {
    /// The lattice of `shape` at the spacing `d` (a cylinder or a sphere uses `d.x`).
    pub fn new(shape: &Shape, d: Vec3) -> Lattice {
        let dx = d.x;
        match *shape {
            Shape::Cylinder { base, axis, radius, length, inner_radius } => {
                let e3 = axis;
                let trial = if e3.x.abs() < 0.9 { Vec3::x() } else { Vec3::y() };
                let e1 = (trial - e3 * trial.dot(&e3)).normalize();
                let e2 = e3.cross(&e1);
                let nr = (radius / dx).ceil() as i64 + 1;
                let nz = ((length / dx).round() as i64).max(1);
                let (r2, ri2) = (radius * radius, inner_radius * inner_radius);
                let kind = Kind::Cylinder { base, e: [e1, e2, e3], dx, r2, ri2 };
                Lattice { kind, lo: [-nr, -nr, 0], hi: [nr - 1, nr - 1, nz - 1], raster: [2, 0, 1] }
            }
            Shape::Sphere { center, radius } => {
                let n = (radius / dx).ceil() as i64 + 1;
                let kind = Kind::Sphere { center, dx, r2: radius * radius };
                Lattice { kind, lo: [-n; 3], hi: [n - 1; 3], raster: [0, 1, 2] }
            }
            Shape::Box { min, max } => {
                let ext = max - min;
                let n: [i64; 3] = std::array::from_fn(|k| ((ext[k] / d[k]).round() as i64).max(1));
                Lattice { kind: Kind::Box { min, d }, lo: [0; 3], hi: n.map(|n| n - 1), raster: [2, 1, 0] }
            }
        }
    }

    /// The point of index `q` if it is a member of the lattice (inside the shape).
    pub fn point(&self, q: [i64; 3]) -> Option<Vec3> {
        let half = |i: i64| i as Real + 0.5;
        match &self.kind {
            Kind::Cylinder { base, e, dx, r2, ri2 } => {
                let (a, b, c) = (half(q[0]) * dx, half(q[1]) * dx, half(q[2]) * dx);
                let rr = a * a + b * b;
                (rr <= *r2 && rr >= *ri2).then(|| base + e[0] * a + e[1] * b + e[2] * c)
            }
            Kind::Sphere { center, dx, r2 } => {
                let p = Vec3::new(half(q[0]), half(q[1]), half(q[2])) * *dx;
                (p.norm_squared() <= *r2).then(|| center + p)
            }
            Kind::Box { min, d } => Some(min + Vec3::new(half(q[0]), half(q[1]), half(q[2])).component_mul(d)),
        }
    }

    /// Every member with its index, in the shape's raster order.
    pub fn indexed(&self) -> Vec<([i64; 3], Vec3)> {
        let [a, b, c] = self.raster;
        let mut out = Vec::new();
        let mut q = [0; 3];
        for i in self.lo[a]..=self.hi[a] {
            q[a] = i;
            for j in self.lo[b]..=self.hi[b] {
                q[b] = j;
                for k in self.lo[c]..=self.hi[c] {
                    q[c] = k;
                    out.extend(self.point(q).map(|p| (q, p)));
                }
            }
        }
        out
    }
}
