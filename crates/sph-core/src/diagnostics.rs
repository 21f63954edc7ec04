//! Energy accounts (paper Figs. 3 and 6) and scenario measures.
//!
//! Accounts: kinetic `sum 1/2 m v^2`, internal `sum m e`, plastic work (paper Eq. 4, accumulated),
//! artificial-viscosity dissipation (the viscous part of `de/dt`, accumulated), and wall work (the
//! energy handed to the rigid wall by the ghost and repulsive forces, accumulated). Plastic work and
//! viscous dissipation are shares of the internal energy, not additions to it; the conserved total
//! is `kinetic + internal + wall work`.

use crate::math::{Real, Vec3};
use serde::Serialize;

/// One row of the energy history (J, s).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct EnergyRecord {
    /// Simulated time (s).
    pub time: Real,
    /// Step count.
    pub step: u64,
    /// Kinetic energy (J).
    pub kinetic: Real,
    /// Internal energy (J).
    pub internal: Real,
    /// Accumulated plastic work (J).
    pub plastic_work: Real,
    /// Accumulated artificial-viscosity dissipation (J).
    pub viscous_dissipation: Real,
    /// Accumulated work done on the wall (J).
    pub wall_work: Real,
    /// `kinetic + internal + wall_work` (J).
    pub total: Real,
}

impl EnergyRecord {
    /// CSV header matching [`EnergyRecord::csv_row`].
    pub const CSV_HEADER: &'static str =
        "time_s,step,kinetic_J,internal_J,plastic_work_J,viscous_dissipation_J,wall_work_J,total_J";
    /// One CSV row (full precision).
    pub fn csv_row(&self) -> String {
        format!(
            "{:e},{},{:e},{:e},{:e},{:e},{:e},{:e}",
            self.time, self.step, self.kinetic, self.internal, self.plastic_work, self.viscous_dissipation, self.wall_work, self.total
        )
    }
}

/// Relative drift of the conserved total, `(E_final - E_initial) / |E_initial|` (0 if `E_initial = 0`).
pub fn relative_drift(initial: Real, last: Real) -> Real {
    if initial.abs() > 0.0 {
        (last - initial) / initial.abs()
    } else {
        0.0
    }
}

/// Taylor-bar extents measured against a wall.
///
/// Convention: heights `d` are distances of particle centres from the wall plane. The length is
/// `max d - min d + dx` (particle extents plus half a spacing at each end). The footprint is the set
/// of particles within one spacing of the lowest one; its radius is the largest distance of a
/// footprint particle from the bar axis (the wall normal through the body's centre of mass), plus
/// half a spacing. Ratios are taken against the same rule applied to the initial lattice, so an
/// undeformed bar measures exactly 1.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct TaylorExtent {
    /// Length (m).
    pub length: Real,
    /// Footprint radius (m).
    pub footprint_radius: Real,
}

/// Measure a Taylor bar.
pub fn taylor_extent(x: &[Vec3], m: &[Real], point: &Vec3, normal: &Vec3, dx: Real) -> TaylorExtent {
    let d: Vec<Real> = x.iter().map(|p| (p - point).dot(normal)).collect();
    let dmin = d.iter().cloned().fold(Real::INFINITY, Real::min);
    let dmax = d.iter().cloned().fold(Real::NEG_INFINITY, Real::max);
    let mtot: Real = m.iter().sum();
    let com = x.iter().zip(m).fold(Vec3::zeros(), |acc, (p, mi)| acc + p * *mi) / mtot;
    let radial = |p: &Vec3| {
        let q = p - com;
        (q - normal * q.dot(normal)).norm()
    };
    let r = x
        .iter()
        .zip(&d)
        .filter(|(_, di)| **di < dmin + dx)
        .map(|(p, _)| radial(p))
        .fold(0.0, Real::max);
    TaylorExtent { length: dmax - dmin + dx, footprint_radius: r + 0.5 * dx }
}
