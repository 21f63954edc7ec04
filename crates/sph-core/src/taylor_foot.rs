//! Resolution-independent measures of a Taylor bar's deformed shape: mass quantiles of the
//! radius, height band by height band, which converge to the continuum's as the spacing shrinks
//! (docs/studies/taylor-foot.md). They are reported beside the footprint rule of
//! [`crate::diagnostics::taylor_extent`] (outermost particle within one spacing of the lowest
//! one, plus half a spacing), which depends on single particles and on the spacing.
//!
//! Definition (fixed before it was computed on any run):
//! - Every particle `i` of the bar stands for a cube of its own volume, side
//!   `l_i = (m_i / rho_i)^(1/3)`, centred on it: its mass is spread uniformly over heights
//!   `[d_i - l_i/2, d_i + l_i/2]` (`d_i` the distance of its centre from the wall plane) and over
//!   radii `[max(0, r_i - l_i/2), r_i + l_i/2]` (`r_i` its distance from the bar axis, the wall
//!   normal through the bar's centre of mass).
//! - The heights are cut into bands of `BAND` (0.5 mm) from the wall plane: `[k BAND, (k+1) BAND)`,
//!   the first reaching down to `-infinity` (material pressed into the wall counts in the lowest
//!   band).
//! - In each band, `r_q` is the radius within which the fraction `QUANTILE` (99 %) of the band's
//!   mass lies: the root of `F(r) = q W` of the piecewise-linear cumulative mass `F`.
//! - The **foot radius** is `r_q` of the lowest band (the radius that holds 99 % of the mass of the
//!   lowest 0.5 mm of the bar); the **outline** is `(band centre, r_q, r_m)` for every band holding
//!   mass.
//! - Beside the quantile, each band's **moment radius** `r_m = sqrt(2 J / W)`, the radius of the
//!   uniform disc with the band's polar moment of inertia per mass, `J = sum w_i (r_i^2 + l_i^2/6)`
//!   (`l_i^2/6` the polar moment of a square cell of side `l_i` about its centre).
//!
//! The two answer different questions. The quantile leaves the outermost 1 % of a band's mass
//! out: a uniform disc of radius `R` measures `R sqrt(0.99) = 0.995 R`, and a thin sheet
//! squeezed out along the wall hardly moves it; but the cubes blur the edge over one spacing and
//! the last 1 % of the mass lies in that blur, so it converges at first order in the spacing
//! (+3.8 % at 6 particles per radius, +2.0 % at 12, +0.8 % at 24). The moment radius of a lattice
//! disc is exact to second order (the cells tile the disc's area), but every particle counts with
//! its `r^2`: a sheet of 0.5 % of the band's mass at twice the radius raises it by 1 %.

use crate::math::{Real, Vec3};

/// Height of a band (m).
pub const BAND: Real = 0.5e-3;
/// Mass fraction a band's radius holds.
pub const QUANTILE: Real = 0.99;

/// The foot radius and the outline of a bar.
#[derive(Clone, Debug, PartialEq)]
pub struct Foot {
    /// `r_q` of the lowest band (m).
    pub radius: Real,
    /// The moment radius `r_m` of the lowest band (m).
    pub moment_radius: Real,
    /// `(z, r_q, r_m)` per band holding mass, from the wall up: band centre height above the wall
    /// plane, quantile radius and moment radius (m).
    pub outline: Vec<(Real, Real, Real)>,
}

/// One particle's share of a band: its mass there spread over a radius interval, and its
/// polar moment per mass `r^2 + l^2/6`.
#[derive(Clone, Copy)]
struct Segment {
    lo: Real,
    hi: Real,
    w: Real,
    r2: Real,
}

/// The moment radius `sqrt(2 J / W)` of a band (module doc).
fn moment_radius(segs: &[Segment]) -> Real {
    let w: Real = segs.iter().map(|s| s.w).sum();
    let j: Real = segs.iter().map(|s| s.w * s.r2).sum();
    (2.0 * j / w).sqrt()
}

/// The radius at which the cumulative mass of `segs` reaches `q` of their total, by bisection on
/// the monotone piecewise-linear cumulative mass (60 halvings: to round-off).
fn quantile_radius(segs: &[Segment], q: Real) -> Real {
    let total: Real = segs.iter().map(|s| s.w).sum();
    let cum = |r: Real| -> Real {
        segs.iter()
            .map(|s| {
                if r >= s.hi {
                    s.w
                } else if r <= s.lo {
                    0.0
                } else {
                    s.w * (r - s.lo) / (s.hi - s.lo)
                }
            })
            .sum()
    };
    let (mut a, mut b) = (0.0, segs.iter().map(|s| s.hi).fold(0.0, Real::max));
    for _ in 0..60 {
        let mid = 0.5 * (a + b);
        if cum(mid) < q * total {
            a = mid;
        } else {
            b = mid;
        }
    }
    0.5 * (a + b)
}

/// Measure the bar `x`, `m`, `rho` standing on the wall plane through `point` with unit
/// `normal` (pointing into the bar).
pub fn foot(x: &[Vec3], m: &[Real], rho: &[Real], point: &Vec3, normal: &Vec3) -> Foot {
    let mtot: Real = m.iter().sum();
    let com = x.iter().zip(m).fold(Vec3::zeros(), |acc, (p, mi)| acc + p * *mi) / mtot;
    let mut bands: Vec<Vec<Segment>> = Vec::new();
    for ((p, &mi), &ri) in x.iter().zip(m).zip(rho) {
        let l = (mi / ri).cbrt();
        let d = (p - point).dot(normal);
        let q = p - com;
        let r = (q - normal * q.dot(normal)).norm();
        let (lo, hi) = ((r - 0.5 * l).max(0.0), r + 0.5 * l);
        let (d0, d1) = (d - 0.5 * l, d + 0.5 * l);
        let k_hi = (d1 / BAND).floor().max(0.0) as usize;
        let k_lo = (d0 / BAND).floor().max(0.0) as usize;
        if bands.len() <= k_hi {
            bands.resize(k_hi + 1, Vec::new());
        }
        for (k, band) in bands.iter_mut().enumerate().take(k_hi + 1).skip(k_lo) {
            let bottom = if k == 0 { Real::NEG_INFINITY } else { k as Real * BAND };
            let overlap = d1.min((k + 1) as Real * BAND) - d0.max(bottom);
            if overlap > 0.0 {
                band.push(Segment { lo, hi, w: mi * overlap / l, r2: r * r + l * l / 6.0 });
            }
        }
    }
    let outline: Vec<(Real, Real, Real)> = bands
        .iter()
        .enumerate()
        .filter(|(_, b)| !b.is_empty())
        .map(|(k, b)| ((k as Real + 0.5) * BAND, quantile_radius(b, QUANTILE), moment_radius(b)))
        .collect();
    let lowest = bands.first().filter(|b| !b.is_empty());
    Foot {
        radius: lowest.map_or(0.0, |b| quantile_radius(b, QUANTILE)),
        moment_radius: lowest.map_or(0.0, |b| moment_radius(b)),
        outline,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A cubic lattice filling a cylinder of radius `r` (lattice centres inside, as the body
    /// filler does) and height `len`, standing on the plane z = 0, with density `rho`; or, with
    /// `cone`, a truncated cone whose radius falls linearly from `r` at the wall to `r/2` at `len`.
    fn lattice(r: Real, len: Real, dx: Real, cone: bool) -> (Vec<Vec3>, Vec<Real>, Vec<Real>) {
        let rho = 8930.0;
        let n = (r / dx).ceil() as i64 + 1;
        let mut x = Vec::new();
        for k in 0..(len / dx).round() as i64 {
            let z = (k as Real + 0.5) * dx;
            let rz = if cone { r * (1.0 - 0.5 * z / len) } else { r };
            for i in -n..=n {
                for j in -n..=n {
                    let p = Vec3::new((i as Real + 0.5) * dx, (j as Real + 0.5) * dx, z);
                    if p.x.hypot(p.y) <= rz {
                        x.push(p);
                    }
                }
            }
        }
        let m = vec![rho * dx * dx * dx; x.len()];
        let rho = vec![rho; x.len()];
        (x, m, rho)
    }

    fn measure(r: Real, len: Real, dx: Real, cone: bool) -> Foot {
        let (x, m, rho) = lattice(r, len, dx, cone);
        foot(&x, &m, &rho, &Vec3::zeros(), &Vec3::new(0.0, 0.0, 1.0))
    }

    /// A cylinder of radius 5 mm measures `R sqrt(0.99)` within 1.5 % (the cubes blur the edge over a spacing, see the convergence test).
    #[test]
    fn a_cylinder_measures_its_radius_times_the_root_of_the_quantile() {
        let r = 5.0e-3;
        let f = measure(r, 2.0e-3, 0.25e-3, false);
        let exact = r * QUANTILE.sqrt();
        assert!((f.radius - exact).abs() < 0.015 * exact, "{} against {exact}", f.radius);
        assert_eq!(f.outline.len(), 4);
        for (_, rq, rm) in &f.outline {
            assert!((rq - f.radius).abs() < 1e-12 * r, "every band of a cylinder is the same");
            assert!((rm - f.moment_radius).abs() < 1e-12 * r);
        }
    }

    /// The foot radius converges with the spacing to the disc's `R sqrt(0.99)`: its error falls
    /// by more than 1.5 at each halving of dx (first order: the cubes' spread blurs the disc's
    /// edge over one spacing, and the last 1 % of the mass lies in that blur; measured 143, 76,
    /// 30 um at dx = 0.64, 0.32, 0.16 mm for R = 3.8 mm) and is within 1 % at dx = R/24, where
    /// the footprint rule's outermost particle moves by up to half a spacing at random.
    #[test]
    fn the_foot_radius_converges_with_the_spacing() {
        let r = 3.8e-3;
        let exact = r * QUANTILE.sqrt();
        let err = |dx: Real| (measure(r, 1.0e-3, dx, false).radius - exact).abs();
        let (a, b, c) = (err(0.64e-3), err(0.32e-3), err(0.16e-3));
        println!("foot radius error at dx = 0.64, 0.32, 0.16 mm: {a:e} {b:e} {c:e} m");
        assert!(a > 1.5 * b && b > 1.5 * c, "{a} {b} {c}: no convergence");
        assert!(c < 0.01 * exact, "{c} of {exact}");
    }

    /// The outline of a truncated cone follows its radius `r (1 - z/(2 len))` band by band,
    /// within 3 % (each band's radius is the 99 % quantile over a band that narrows by 2.5 % of r
    /// across its height).
    #[test]
    fn the_outline_follows_a_cone() {
        let (r, len) = (5.0e-3, 10.0e-3);
        let f = measure(r, len, 0.125e-3, true);
        assert_eq!(f.outline.len(), 20);
        for &(z, rq, rm) in &f.outline {
            let exact = r * (1.0 - 0.5 * z / len);
            assert!((rq - exact * QUANTILE.sqrt()).abs() < 0.03 * exact, "z {z}: {rq} against {exact}");
            assert!((rm - exact).abs() < 0.03 * exact, "z {z}: {rm} against {exact}");
        }
    }

    /// The foot of a lattice cylinder of radius `r` and two layers (all in the lowest band), and
    /// of the same with a thin ring along the wall at `2r` holding 0.5 % of the band's mass.
    fn with_and_without_sheet(r: Real, dx: Real) -> (Foot, Foot) {
        let (mut x, mut m, mut rho) = lattice(r, 0.4e-3, dx, false);
        let base = foot(&x, &m, &rho, &Vec3::zeros(), &Vec3::new(0.0, 0.0, 1.0));
        let band_mass: Real = m.iter().sum();
        let sheet = 40;
        for k in 0..sheet {
            let a = k as Real / sheet as Real * std::f64::consts::TAU;
            x.push(Vec3::new(2.0 * r * a.cos(), 2.0 * r * a.sin(), 0.5 * dx));
            m.push(0.005 * band_mass / sheet as Real);
            rho.push(rho[0]);
        }
        (base, foot(&x, &m, &rho, &Vec3::zeros(), &Vec3::new(0.0, 0.0, 1.0)))
    }

    /// A thin sheet squeezed out along the wall (0.5 % of the lowest band's mass, out to twice
    /// the radius) leaves the foot radius within 1 %.
    #[test]
    fn a_thin_sheet_along_the_wall_does_not_move_the_foot_radius() {
        let (base, sheet) = with_and_without_sheet(4.0e-3, 0.2e-3);
        assert!((sheet.radius - base.radius).abs() < 0.01 * base.radius, "{} against {}", sheet.radius, base.radius);
    }

    /// The moment radius of a lattice cylinder is its radius within 1 % from 6 particles per
    /// radius on (measured +0.92, +0.67, +0.25 % at dx = 0.64, 0.32, 0.16 mm for R = 3.8 mm,
    /// against +3.8, +2.0, +0.8 % for the quantile radius).
    #[test]
    fn the_moment_radius_is_the_radius_from_coarse_lattices_on() {
        let r = 3.8e-3;
        for dx in [0.64e-3, 0.32e-3, 0.16e-3] {
            let f = measure(r, 1.0e-3, dx, false);
            println!(
                "dx {dx:e}: moment radius error {:+.3e}, quantile radius error {:+.3e}",
                f.moment_radius / r - 1.0,
                f.radius / (r * QUANTILE.sqrt()) - 1.0
            );
            assert!((f.moment_radius - r).abs() < 0.01 * r, "dx {dx}: {} against {r}", f.moment_radius);
        }
    }

    /// The moment radius weighs a thin sheet along the wall with its `r^2`: 0.5 % of the band's
    /// mass at twice the radius raises it by about 1.7 % (`sqrt((1 + 0.005 * 8) / 1.005)`).
    #[test]
    fn a_thin_sheet_moves_the_moment_radius_by_its_polar_moment() {
        let (base, sheet) = with_and_without_sheet(4.0e-3, 0.2e-3);
        let expected = ((1.0 + 0.005 * 8.0) / 1.005 as Real).sqrt();
        let ratio = sheet.moment_radius / base.moment_radius;
        assert!((ratio - expected).abs() < 2e-3, "{ratio} against {expected}");
    }
}
