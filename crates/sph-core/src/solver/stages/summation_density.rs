//! Summation density (docs/physics.md#summation-density; paper section 3.2), Shepard-normalised,
//! over neighbours of the same material:
//!
//! `rho_i = sum_j m_j W_ij / sum_j V_j W_ij`, `V_j = V0_j n0_j / n_j`, `n_j = sum_k W_jk`,
//!
//! `V0 n0` the initial volume times the initial number density of each particle.

use super::smoothing_tensor::ellipsoids;
use crate::kernel::anisotropic::{self, Ellipsoid};
use crate::kernel::{CubicSpline, Kernel, KernelKind, WendlandC2};
use crate::math::{Real, Vec3};
use crate::neighbors::NeighbourList;
use crate::par::map_rows;
use crate::ranks::share_rows;
use crate::solver::rows::Column;
use crate::solver::Solver;
use std::ops::Range;

impl Solver {
    /// The summation-density stage (with mirror ghosts, the ghost stage before it has refreshed
    /// their positions): the number density of the rows this process sums ([`Solver::summed_rows`]),
    /// the other rows' from their owners, the initial `V0 n0` at the first call, then the
    /// density, likewise.
    pub(crate) fn summation_density_stage(&mut self) {
        let rows = self.summed_rows();
        let mat = self.point_materials();
        let p = &self.particles;
        let e = p.smoothing_tensor.as_deref().map(ellipsoids).unwrap_or_default();
        let g = Geometry { x: &p.x, h: &p.h, ellipsoids: &e, n_real: p.n_real, ghost_of: &p.ghost_of };
        let nl = &self.neighbours.nl;
        let mut number = match self.scenario.kernel {
            KernelKind::CubicSpline => number_density::<CubicSpline>(&g, &mat, nl, rows.clone()),
            KernelKind::WendlandC2 => number_density::<WendlandC2>(&g, &mat, nl, rows.clone()),
        };
        share_rows(self.ranks.as_mut(), Column::Real(&mut number));
        let (p, c) = (&self.particles, &mut self.consts);
        if c.volume0_number0.is_empty() {
            // `V0 n0` of every real particle at the start: lattice volume times number density.
            c.volume0_number0 = (0..p.n_real).map(|i| p.m[i] / p.rho[i] * number[i]).collect();
        }
        let g = Geometry { x: &p.x, h: &p.h, ellipsoids: &e, n_real: p.n_real, ghost_of: &p.ghost_of };
        let d = Densities { m: &p.m, material: &mat, volume0_number0: &c.volume0_number0, number: &number };
        let mut rho = match self.scenario.kernel {
            KernelKind::CubicSpline => summation_density::<CubicSpline>(&g, &d, nl, rows.clone()),
            KernelKind::WendlandC2 => summation_density::<WendlandC2>(&g, &d, nl, rows.clone()),
        };
        share_rows(self.ranks.as_mut(), Column::Real(&mut rho));
        self.particles.rho[..rho.len()].copy_from_slice(&rho);
    }

    /// Material index of each real row.
    fn point_materials(&self) -> Vec<u32> {
        let p = &self.particles;
        p.body[..p.n_real].iter().map(|&b| self.scenario.bodies[b as usize].material as u32).collect()
    }
}

/// The kernel geometry of every row (ghost rows included): positions, smoothing lengths and,
/// with anisotropic smoothing, the ellipsoids of the smoothing tensors (else empty).
pub struct Geometry<'a> {
    /// Positions (m).
    pub x: &'a [Vec3],
    /// Smoothing lengths (m).
    pub h: &'a [Real],
    /// Ellipsoids ([`crate::kernel::anisotropic`]), or empty for spherical kernels.
    pub ellipsoids: &'a [Ellipsoid],
    /// Number of real rows.
    pub n_real: usize,
    /// Parent and frame of every ghost row.
    pub ghost_of: &'a [(u32, u16)],
}

impl Geometry<'_> {
    /// `W_ij`: `W(r, h_ij)`, or the mean of the two ellipsoidal kernels.
    #[inline]
    fn w<K: Kernel>(&self, i: usize, j: usize) -> Real {
        let x = self.x[i] - self.x[j];
        match self.ellipsoids.get(i) {
            None => K::w(x.norm(), 0.5 * (self.h[i] + self.h[j])),
            Some(ei) => anisotropic::pair_w::<K>(ei, &self.ellipsoids[j], &x),
        }
    }

    /// The self term `W_ii`.
    #[inline]
    fn w_self<K: Kernel>(&self, i: usize) -> Real {
        match self.ellipsoids.get(i) {
            None => K::w(0.0, self.h[i]),
            Some(ei) => anisotropic::w::<K>(ei, &Vec3::zeros()),
        }
    }
}

/// Number density `n_i = sum_j W_ij` (self term included) of the real rows `rows` (0 for the
/// other real rows), over neighbours of the same material.
pub fn number_density<K: Kernel>(g: &Geometry, material: &[u32], nl: &NeighbourList, rows: Range<usize>) -> Vec<Real> {
    map_rows(g.n_real, rows, 0.0, |i| same_material_sum::<K>(g, material, nl, i, &|_| 1.0))
}

/// What the summation density reads of every real row besides its geometry.
pub struct Densities<'a> {
    /// Masses (kg).
    pub m: &'a [Real],
    /// Material index.
    pub material: &'a [u32],
    /// `V0 n0`: initial volume (m^3) times initial number density (m^-3).
    pub volume0_number0: &'a [Real],
    /// Number density now, [`number_density`] (m^-3).
    pub number: &'a [Real],
}

#[inline]
fn same_material_sum<K: Kernel>(
    g: &Geometry,
    material: &[u32],
    nl: &NeighbourList,
    i: usize,
    f: &dyn Fn(usize) -> Real,
) -> Real {
    let mut acc = f(i) * g.w_self::<K>(i);
    for &j in nl.row(i) {
        let j = j as usize;
        let pj = if j < g.n_real { j } else { g.ghost_of[j - g.n_real].0 as usize };
        if material[pj] == material[i] {
            acc += f(j) * g.w::<K>(i, j);
        }
    }
    acc
}

/// Shepard-normalised summation density (paper section 3.2) of the real rows `rows` (0 for the
/// other real rows):
/// `rho_i = sum_j m_j W_ij / sum_j V_j W_ij` over neighbours of the same material (self terms
/// included, `W_ij = W(r, h_ij)`), with the particle volume `V_j = V0_j n0_j / n_j` from the number
/// density `n_j = sum_k W_jk` now (`d.number`) and at the start (`d.volume0_number0`). At the start
/// `V = V0` and the density is exactly `rho0`; under a compression by a factor `c` the volumes
/// shrink by `1/c` and the density grows by `c`; the normalisation corrects the kernel deficiency at
/// free surfaces.
///
/// With `V_j = m_j/rho_j` of the previous densities (the form of the paper, section 3.2) numerator and
/// denominator grow together under compression, and a body of uniform particle mass keeps its
/// initial density whatever the motion. Only neighbours of the same material count: across an
/// interface of materials of different density a mixed sum would smear the density jump into a
/// spurious pressure. `g.ghost_of` maps ghost rows (`n_real..`) to their parents.
pub fn summation_density<K: Kernel>(g: &Geometry, d: &Densities, nl: &NeighbourList, rows: Range<usize>) -> Vec<Real> {
    let (n_real, ghost_of) = (g.n_real, g.ghost_of);
    let parent = |j: usize| if j < n_real { j } else { ghost_of[j - n_real].0 as usize };
    let volume = |j: usize| d.volume0_number0[parent(j)] / d.number[parent(j)];
    map_rows(n_real, rows, 0.0, |i| {
        let mass = same_material_sum::<K>(g, d.material, nl, i, &|j| d.m[j]);
        mass / same_material_sum::<K>(g, d.material, nl, i, &volume)
    })
}
