//! Rigid plane walls (the paper's Taylor-bar boundary, section 3.1).
//!
//! - **Libersky mirror ghosts** (Libersky et al. 1993): every real particle within reach of the
//!   wall gets a ghost at its mirror position with the same `m, rho, p, e, h`, its velocity with the
//!   normal component reversed (free slip) and its deviatoric stress reflected, `S_g = R S R` with
//!   `R = I - 2 n n^T`. Ghosts take part in the sums of their real neighbours and are never
//!   integrated.
//! - **Monaghan repulsive particles** (Monaghan 1994; Liu & Liu 2003): fixed particles on the wall
//!   plane; a real particle at distance `r < r0` from one is accelerated by
//!   `D ((r0/r)^n1 - (r0/r)^n2) x/r^2`, a force derived from the potential
//!   `U(r) = D ((r0/r)^n1/n1 - (r0/r)^n2/n2 + 1/n2 - 1/n1)`.

use crate::math::{Mat3, Real, Vec3};
use crate::particles::Particles;
use crate::scenario::{Repulsive, Wall};
use kiddo::immutable::float::kdtree::ImmutableKdTree;
use kiddo::SquaredEuclidean;
use rayon::prelude::*;

/// A wall with its repulsive particles laid out.
pub struct WallState {
    /// The resolved wall.
    pub wall: Wall,
    /// Reflection `R = I - 2 n n^T`.
    pub reflection: Mat3,
    /// Repulsive particle positions.
    pub repulsive_points: Vec<Vec3>,
    tree: Option<ImmutableKdTree<Real, u32, 3, 32>>,
}

impl WallState {
    /// Lay out the repulsive particles on a square lattice of the plane. A zero `half_width`
    /// means "cover the bodies": twice the largest distance of a particle's projection from the
    /// wall point, plus two spacings.
    pub fn new(mut wall: Wall, real_x: &[Vec3]) -> Self {
        let n = wall.normal;
        let reflection = Mat3::identity() - 2.0 * n * n.transpose();
        let mut repulsive_points = Vec::new();
        if let Some(rep) = &mut wall.repulsive {
            if rep.half_width == 0.0 {
                let reach = real_x
                    .iter()
                    .map(|x| {
                        let d = x - wall.point;
                        (d - n * d.dot(&n)).norm()
                    })
                    .fold(0.0, Real::max);
                rep.half_width = 2.0 * reach + 2.0 * rep.spacing;
            }
            let trial = if n.x.abs() < 0.9 { Vec3::x() } else { Vec3::y() };
            let e1 = (trial - n * trial.dot(&n)).normalize();
            let e2 = n.cross(&e1);
            let k = (rep.half_width / rep.spacing).ceil() as i64;
            for i in -k..=k {
                for j in -k..=k {
                    repulsive_points.push(wall.point + e1 * (i as Real * rep.spacing) + e2 * (j as Real * rep.spacing));
                }
            }
        }
        let tree = (!repulsive_points.is_empty()).then(|| {
            let pts: Vec<[Real; 3]> = repulsive_points.iter().map(|p| [p.x, p.y, p.z]).collect();
            ImmutableKdTree::new_from_slice(&pts)
        });
        WallState { wall, reflection, repulsive_points, tree }
    }

    /// Signed distance of `x` from the plane (positive on the material side).
    #[inline]
    pub fn distance(&self, x: &Vec3) -> Real {
        (x - self.wall.point).dot(&self.wall.normal)
    }

    /// Repulsive acceleration on a particle at `x`, and the potential energy per unit mass.
    pub fn repulsive_acceleration(&self, x: &Vec3) -> (Vec3, Real) {
        let (Some(rep), Some(tree)) = (&self.wall.repulsive, &self.tree) else {
            return (Vec3::zeros(), 0.0);
        };
        if self.distance(x).abs() >= rep.r0 {
            return (Vec3::zeros(), 0.0);
        }
        let mut found = tree.within_unsorted::<SquaredEuclidean>(&[x.x, x.y, x.z], rep.r0 * rep.r0);
        found.sort_unstable_by_key(|nb| nb.item); // fixed summation order
        let mut a = Vec3::zeros();
        let mut u = 0.0;
        for nb in found {
            let d = x - self.repulsive_points[nb.item as usize];
            let r = d.norm();
            if r >= rep.r0 || r == 0.0 {
                continue;
            }
            let (f, pot) = repulsive_law(rep, r);
            a += d * (f / (r * r));
            u += pot;
        }
        (a, u)
    }
}

/// `(D((r0/r)^n1 - (r0/r)^n2), U(r))` of the Monaghan repulsive law.
#[inline]
pub fn repulsive_law(rep: &Repulsive, r: Real) -> (Real, Real) {
    let q = rep.r0 / r;
    let a = q.powf(rep.n1);
    let b = q.powf(rep.n2);
    (rep.strength * (a - b), rep.strength * (a / rep.n1 - b / rep.n2 + 1.0 / rep.n2 - 1.0 / rep.n1))
}

/// Choose the ghost rows: every real particle whose distance from a ghost wall is below its search
/// radius `reach(i)` gets one ghost per such wall (so that a real particle at the wall sees the
/// complete mirrored layer).
pub fn select_ghosts(walls: &[WallState], p: &Particles, reach: impl Fn(usize) -> Real) -> Vec<(u32, u16)> {
    let mut out = Vec::new();
    for (w, wall) in walls.iter().enumerate() {
        if !wall.wall.ghosts {
            continue;
        }
        for i in 0..p.n_real {
            let d = wall.distance(&p.x[i]);
            // The ghost sits at 2d from its parent but only d + d' from a real particle at d' from
            // the wall; every real particle at the wall must see the whole ghost layer.
            if d >= 0.0 && d < reach(i) {
                out.push((i as u32, w as u16));
            }
        }
    }
    out
}

/// Refresh every ghost row from its parent: mirrored position and velocity (free slip), the same
/// scalars, the reflected deviatoric stress.
pub fn refresh_ghosts(walls: &[WallState], p: &mut Particles) {
    let n_real = p.n_real;
    let ghosts = std::mem::take(&mut p.ghost_of);
    for (k, &(parent, w)) in ghosts.iter().enumerate() {
        let g = n_real + k;
        let i = parent as usize;
        let wall = &walls[w as usize];
        let n = wall.wall.normal;
        let d = wall.distance(&p.x[i]);
        p.x[g] = p.x[i] - n * (2.0 * d);
        p.v[g] = p.v[i] - n * (2.0 * p.v[i].dot(&n));
        p.m[g] = p.m[i];
        p.rho[g] = p.rho[i];
        p.e[g] = p.e[i];
        p.h[g] = p.h[i];
        p.p[g] = p.p[i];
        p.c[g] = p.c[i];
        if let Some(s) = &mut p.s {
            s[g] = s[i].congruence(&wall.reflection);
        }
    }
    p.ghost_of = ghosts;
}

/// Repulsive acceleration and potential energy per unit mass of every real particle (zero where
/// no wall has repulsive particles within `r0`).
pub fn repulsive_pass(walls: &[WallState], x: &[Vec3]) -> Vec<(Vec3, Real)> {
    x.par_iter()
        .map(|xi| {
            let mut a = Vec3::zeros();
            let mut u = 0.0;
            for w in walls {
                let (aw, uw) = w.repulsive_acceleration(xi);
                a += aw;
                u += uw;
            }
            (a, u)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Sym3;

    #[test]
    fn repulsive_force_is_minus_gradient_of_potential() {
        let rep = Repulsive { r0: 1e-3, n1: 12.0, n2: 4.0, strength: 1e4, spacing: 1e-3, half_width: 0.0 };
        for r in [0.5e-3, 0.7e-3, 0.9e-3, 0.999e-3] {
            let dr = 1e-9;
            let du = (repulsive_law(&rep, r + dr).1 - repulsive_law(&rep, r - dr).1) / (2.0 * dr);
            let f = repulsive_law(&rep, r).0 / r; // radial acceleration magnitude
            assert!((f + du).abs() < 1e-5 * f.abs().max(1.0), "r {r}: {f} vs {}", -du);
        }
        assert!(repulsive_law(&rep, 1e-3).1.abs() < 1e-9);
    }

    #[test]
    fn reflection_of_stress_flips_shear_across_the_plane() {
        let n = Vec3::z();
        let r = Mat3::identity() - 2.0 * n * n.transpose();
        let s = Sym3 { xx: 1.0, yy: 2.0, zz: -3.0, xy: 0.5, xz: 0.7, yz: -0.2 };
        let g = s.congruence(&r);
        assert_eq!((g.xx, g.yy, g.zz, g.xy), (1.0, 2.0, -3.0, 0.5));
        assert_eq!((g.xz, g.yz), (-0.7, 0.2));
    }
}
