//! Rigid plane walls (the paper's Taylor-bar boundary, section 3.1).
//!
//! - **Libersky mirror ghosts** (Libersky et al. 1993): every real particle within reach of the
//!   wall gets a ghost at its mirror position with the same `m, rho, p, e, h`, its velocity with the
//!   normal component reversed (free slip) and its deviatoric stress reflected, `S_g = R S R` with
//!   `R = I - 2 n n^T`. Ghosts take part in the sums of their real neighbours and are never
//!   integrated.
//! - **Corner ghosts.** Where two or three ghost walls are mutually perpendicular (a corner line or
//!   a box corner), a real particle within reach of all of them also gets the image through every
//!   one of them in turn: `x_g = R_b R_a x` about the planes, `v_g = R v`, `S_g = R S R^T` with
//!   `R = R_b R_a` (the reflections commute because the normals are perpendicular). Without these
//!   "ghosts of ghosts" a particle near the corner misses the quadrant (octant) of images that two
//!   (three) reflections give, and a uniform pressure pulls it into the corner and out through the
//!   walls (docs/verification.md). Walls at other angles get no corner images: their reflections
//!   do not commute, so no mirror field is consistent there. A corner of two unilateral walls gets
//!   none either (one pair cannot carry two release conditions); a corner of a unilateral wall and
//!   symmetry planes is released by the unilateral wall's rule.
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
    pub fn new(wall: Wall, real_x: &[Vec3]) -> Self {
        let reach = WallState::reach(&wall, real_x);
        WallState::reaching(wall, reach)
    }

    /// The largest distance of a particle of `real_x` from the wall point along the plane:
    /// what a repulsive wall of zero `half_width` covers ([`WallState::new`]).
    pub fn reach(wall: &Wall, real_x: &[Vec3]) -> Real {
        let n = wall.normal;
        real_x
            .iter()
            .map(|x| {
                let d = x - wall.point;
                (d - n * d.dot(&n)).norm()
            })
            .fold(0.0, Real::max)
    }

    /// [`WallState::new`] for bodies whose particles reach `reach` from the wall point along the
    /// plane ([`WallState::reach`]; on ranks, the largest of the ranks' reaches).
    pub fn reaching(mut wall: Wall, reach: Real) -> Self {
        let n = wall.normal;
        let reflection = Mat3::identity() - 2.0 * n * n.transpose();
        let mut repulsive_points = Vec::new();
        if let Some(rep) = &mut wall.repulsive {
            if rep.half_width == 0.0 {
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

/// How a ghost row is made from its parent: one wall's reflection (frame `w` for wall `w`), or
/// the composition of the reflections of two or three mutually perpendicular ghost walls (the
/// corner frames, numbered after the walls).
#[derive(Clone, Debug)]
pub struct GhostFrame {
    /// The walls reflected through, in order.
    pub walls: Vec<u16>,
    /// The linear part `R` of the map (the product of the walls' reflections): `v_g = R v`,
    /// `S_g = R S R^T`.
    pub linear: Mat3,
    /// The normal of the frame's unilateral wall, zero when none of its walls is unilateral.
    pub unilateral_normal: Vec3,
}

impl GhostFrame {
    /// The image of position `x`: `x - 2 (n . (x - x_w)) n` for every wall in turn.
    #[inline]
    pub fn image(&self, walls: &[WallState], x: &Vec3) -> Vec3 {
        self.walls.iter().fold(*x, |y, &w| {
            let wall = &walls[w as usize];
            y - wall.wall.normal * (2.0 * wall.distance(&y))
        })
    }

    /// The image of velocity `v`: the normal component reversed for every wall in turn (free slip).
    #[inline]
    pub fn image_velocity(&self, walls: &[WallState], v: &Vec3) -> Vec3 {
        self.walls.iter().fold(*v, |u, &w| {
            let n = walls[w as usize].wall.normal;
            u - n * (2.0 * u.dot(&n))
        })
    }
}

/// Normals closer to perpendicular than this (`|n_a . n_b|`) make a corner.
const PERPENDICULAR: Real = 1e-9;

/// The ghost frames of a set of walls: frame `w` is wall `w`'s reflection (whether or not it makes
/// ghosts, so that frame and wall numbers agree), then one frame for every pair and every triple of
/// mutually perpendicular ghost walls with at most one unilateral wall among them.
pub fn ghost_frames(walls: &[WallState]) -> Vec<GhostFrame> {
    let unilateral = |w: usize| if walls[w].wall.unilateral { walls[w].wall.normal } else { Vec3::zeros() };
    let mut frames: Vec<GhostFrame> = (0..walls.len())
        .map(|w| GhostFrame { walls: vec![w as u16], linear: walls[w].reflection, unilateral_normal: unilateral(w) })
        .collect();
    let ghost: Vec<usize> = (0..walls.len()).filter(|&w| walls[w].wall.ghosts).collect();
    let perp = |a: usize, b: usize| walls[a].wall.normal.dot(&walls[b].wall.normal).abs() < PERPENDICULAR;
    let mut combos: Vec<Vec<usize>> = Vec::new();
    for (ia, &a) in ghost.iter().enumerate() {
        for (ib, &b) in ghost.iter().enumerate().skip(ia + 1) {
            if !perp(a, b) {
                continue;
            }
            combos.push(vec![a, b]);
            for &c in ghost.iter().skip(ib + 1) {
                if perp(a, c) && perp(b, c) {
                    combos.push(vec![a, b, c]);
                }
            }
        }
    }
    combos.sort_by_key(|c| c.len()); // pairs first, then triples
    for c in combos {
        let released: Vec<usize> = c.iter().copied().filter(|&w| walls[w].wall.unilateral).collect();
        if released.len() > 1 {
            continue;
        }
        let linear = c.iter().fold(Mat3::identity(), |r, &w| walls[w].reflection * r);
        let unilateral_normal = released.first().map_or(Vec3::zeros(), |&w| walls[w].wall.normal);
        frames.push(GhostFrame { walls: c.iter().map(|&w| w as u16).collect(), linear, unilateral_normal });
    }
    frames
}

/// Choose the ghost rows: every real particle whose distance from a ghost wall is below its search
/// radius `reach(i)` gets one ghost per such wall (so that a real particle at the wall sees the
/// complete mirrored layer), and one per corner frame whose walls' distances `d_a` have
/// `sum d_a^2 < reach^2` (the corner image is at least that far from every real particle).
/// Returned as (parent row, frame of [`ghost_frames`]).
pub fn select_ghosts(walls: &[WallState], p: &Particles, reach: impl Fn(usize) -> Real) -> Vec<(u32, u16)> {
    select_ghosts_at(walls, &p.x[..p.n_real], reach)
}

/// [`select_ghosts`] for the real particles at positions `x` (by frame, then by particle).
pub fn select_ghosts_at(walls: &[WallState], x: &[Vec3], reach: impl Fn(usize) -> Real) -> Vec<(u32, u16)> {
    let frames = ghost_frames(walls);
    let mut out = Vec::new();
    for (f, frame) in frames.iter().enumerate() {
        for (i, xi) in x.iter().enumerate() {
            if makes_ghost(walls, f, frame, xi, reach(i)) {
                out.push((i as u32, f as u16));
            }
        }
    }
    out
}

/// True when a real particle at `x` with search radius `reach` gets a ghost in frame `f` (the
/// rule of [`select_ghosts_at`]).
pub fn makes_ghost(walls: &[WallState], f: usize, frame: &GhostFrame, x: &Vec3, reach: Real) -> bool {
    if frame.walls.len() == 1 && !walls[f].wall.ghosts {
        return false;
    }
    if let [w] = frame.walls[..] {
        // The ghost sits at 2d from its parent but only d + d' from a real particle at d'
        // from the wall; every real particle at the wall must see the whole ghost layer.
        let d = walls[w as usize].distance(x);
        return d >= 0.0 && d < reach;
    }
    let mut d2 = 0.0;
    let mut inside = true;
    for &w in &frame.walls {
        let d = walls[w as usize].distance(x);
        inside &= d >= 0.0;
        d2 += d * d;
    }
    inside && d2 < reach * reach
}

/// Refresh every ghost row from its parent: the imaged position and velocity (free slip), the
/// same scalars, the reflected deviatoric stress.
pub fn refresh_ghosts(walls: &[WallState], p: &mut Particles) {
    let n_real = p.n_real;
    let frames = ghost_frames(walls);
    let ghosts = std::mem::take(&mut p.ghost_of);
    for (k, &(parent, f)) in ghosts.iter().enumerate() {
        let g = n_real + k;
        let i = parent as usize;
        let frame = &frames[f as usize];
        p.x[g] = frame.image(walls, &p.x[i]);
        p.v[g] = frame.image_velocity(walls, &p.v[i]);
        p.m[g] = p.m[i];
        p.rho[g] = p.rho[i];
        p.e[g] = p.e[i];
        p.h[g] = p.h[i];
        p.p[g] = p.p[i];
        p.c[g] = p.c[i];
        if let Some(s) = &mut p.s {
            s[g] = s[i].congruence(&frame.linear);
        }
        if let Some(a) = &mut p.smoothing_tensor {
            a[g] = a[i].congruence(&frame.linear);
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

    fn plane(point: [Real; 3], normal: [Real; 3], unilateral: bool) -> WallState {
        let wall = Wall {
            point: Vec3::from(point),
            normal: Vec3::from(normal),
            ghosts: true,
            unilateral,
            repulsive: None,
            friction: 0.0,
        };
        WallState::new(wall, &[])
    }

    #[test]
    fn a_box_has_twelve_edge_and_eight_corner_frames() {
        let walls: Vec<WallState> = [
            ([0.0, 0.0, 0.0], [1.0, 0.0, 0.0]),
            ([2.0, 0.0, 0.0], [-1.0, 0.0, 0.0]),
            ([0.0, 0.0, 0.0], [0.0, 1.0, 0.0]),
            ([0.0, 3.0, 0.0], [0.0, -1.0, 0.0]),
            ([0.0, 0.0, 0.0], [0.0, 0.0, 1.0]),
            ([0.0, 0.0, 4.0], [0.0, 0.0, -1.0]),
        ]
        .into_iter()
        .map(|(p, n)| plane(p, n, false))
        .collect();
        let frames = ghost_frames(&walls);
        let count = |k: usize| frames.iter().filter(|f| f.walls.len() == k).count();
        assert_eq!((count(1), count(2), count(3)), (6, 12, 8));
        // Single-wall frames keep the wall numbers; parallel walls never pair.
        assert!(frames.iter().take(6).enumerate().all(|(w, f)| f.walls == [w as u16]));
        assert!(frames.iter().all(|f| !(f.walls.contains(&0) && f.walls.contains(&1))));
    }

    #[test]
    fn corner_image_is_the_half_turn_about_the_corner_line() {
        // Walls x = 1 (normal +x) and y = 2 (normal -y): their corner line is x = 1, y = 2.
        let walls =
            vec![plane([1.0, 0.0, 0.0], [1.0, 0.0, 0.0], false), plane([0.0, 2.0, 0.0], [0.0, -1.0, 0.0], false)];
        let frames = ghost_frames(&walls);
        assert_eq!(frames.len(), 3);
        let corner = &frames[2];
        let x = Vec3::new(1.3, 1.6, 0.7);
        let g = corner.image(&walls, &x);
        assert!((g - Vec3::new(0.7, 2.4, 0.7)).norm() < 1e-15, "{g:?}");
        // Either order of the two reflections gives the same image (they commute).
        let swapped = GhostFrame { walls: vec![1, 0], ..corner.clone() };
        assert!((swapped.image(&walls, &x) - g).norm() < 1e-15);
        let v = Vec3::new(1.0, -2.0, 3.0);
        assert_eq!(corner.image_velocity(&walls, &v), Vec3::new(-1.0, 2.0, 3.0));
        assert_eq!(corner.linear * v, Vec3::new(-1.0, 2.0, 3.0));
        // The mirrored stress: shear xz and yz flip, xy does not.
        let s = crate::math::Sym3 { xx: 1.0, yy: 2.0, zz: -3.0, xy: 0.5, xz: 0.7, yz: -0.2 };
        let sg = s.congruence(&corner.linear);
        assert_eq!((sg.xy, sg.xz, sg.yz), (0.5, -0.7, 0.2));
    }

    #[test]
    fn corner_frames_skip_oblique_walls_and_double_unilateral_corners() {
        let oblique = vec![
            plane([0.0; 3], [1.0, 0.0, 0.0], false),
            plane([0.0; 3], [Real::sqrt(0.5), Real::sqrt(0.5), 0.0], false),
        ];
        assert_eq!(ghost_frames(&oblique).len(), 2);
        let two_unilateral = vec![plane([0.0; 3], [1.0, 0.0, 0.0], true), plane([0.0; 3], [0.0, 0.0, 1.0], true)];
        assert_eq!(ghost_frames(&two_unilateral).len(), 2);
        let one_unilateral = vec![plane([0.0; 3], [1.0, 0.0, 0.0], false), plane([0.0; 3], [0.0, 0.0, 1.0], true)];
        let frames = ghost_frames(&one_unilateral);
        assert_eq!(frames.len(), 3);
        assert_eq!(frames[2].unilateral_normal, Vec3::z());
        assert_eq!(frames[0].unilateral_normal, Vec3::zeros());
    }
}
