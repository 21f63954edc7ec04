//! A one-dimensional Lagrangian reference for flyer-plate scenes in uniaxial strain: the same
//! continuum model as the SPH scene (the scene's own equation of state, elastic-perfectly-plastic
//! strength, the pressure cut-off damage model), solved on a fine staggered grid, so that an SPH
//! result can be compared with the continuum solution of its own equations where the acoustic
//! wave picture (one wave speed for every front) is too coarse (docs/verification.md, "Spall").
//!
//! Scheme: von Neumann & Richtmyer (1950), "A method for the numerical calculation of
//! hydrodynamic shocks", J. Appl. Phys. 21, 232, in the staggered leapfrog form of Wilkins (1964),
//! "Calculation of elastic-plastic flow", Methods Comput. Phys. 3, 211:
//! - nodes `j` carry position `x_j` and velocity `u_j` (at half steps); zones `i` between nodes
//!   `i` and `i + 1` carry the mass `m_i` (fixed), density `rho_i = m_i / (x_{i+1} - x_i)`,
//!   specific internal energy `e_i`, the deviatoric stress `S_i` along the strain axis and a
//!   failed flag;
//! - the axial stress `sigma_i = -(p_i + q_i) + S_i` (failed zones: `-(max(p_i, 0) + q_i)`, no
//!   tension and no deviatoric stress, as the SPH cut-off model leaves failed material);
//! - momentum `m_j du_j/dt = sigma_j - sigma_{j-1}` with `m_j` half of each adjacent zone's mass
//!   and `sigma = 0` outside the free faces;
//! - uniaxial strain rate `eps_dot_i = (u_{i+1} - u_i) / (x_{i+1} - x_i)`; the deviator along the
//!   axis `dS/dt = (4/3) G eps_dot`, returned radially to `|S| <= 2Y/3` (von Mises in uniaxial
//!   strain: `sigma_eq = (3/2)|S|`);
//! - energy `de/dt = sigma eps_dot / rho`;
//! - artificial viscosity `q = rho (c_2 dx eps_dot)^2 - c_1 rho c dx eps_dot` in compression
//!   (`eps_dot < 0`), `c_2 = 2`, `c_1 = 0.1`;
//! - failure (the pressure cut-off): a zone fails for good when its raw EOS pressure
//!   `p < -sigma_sp`;
//! - or Grady-Kipp damage ([`GkSections`], docs/damage.md): a zone is a cross-section of the SPH
//!   body and carries the flaw rows of that section's particles; each row's damage follows the
//!   model's law (`GradyKipp::update`) under the zone's strain `eps = sigma_t / E`, `sigma_t` the
//!   largest principal value of the undamaged stress (`-p + S` along the axis, `-p - S/2` across
//!   it), and the zone carries the mean `(1 - D)` of its rows in tension and in its deviator, as
//!   the section of the SPH body carries the mean of its particles' damaged stresses.
//!
//! The zones are much finer than the SPH spacing (the caller chooses), so that the reference's
//! own error is small beside the SPH tolerance.

use sph_core::material::damage::GradyKipp;
use sph_core::material::{Eos, EosModel};

/// One slab of material at a uniform initial velocity.
#[derive(Clone, Copy)]
pub struct Slab {
    /// Initial lower and upper face (m).
    pub z: (f64, f64),
    /// Initial velocity along the axis (m/s).
    pub velocity: f64,
}

/// The material of every slab: the scene's EOS, elastic-perfectly-plastic strength and the
/// pressure cut-off.
#[derive(Clone)]
pub struct Material {
    pub eos: EosModel,
    /// Shear modulus `G` (Pa).
    pub shear_modulus: f64,
    /// Yield stress `Y` (Pa).
    pub yield_stress: f64,
    /// Spall strength `sigma_sp` of the cut-off (Pa); `None`: no cut-off.
    pub spall_strength: Option<f64>,
    /// Grady-Kipp damage of the sections; `None`: none.
    pub grady_kipp: Option<GkSections>,
}

/// Grady-Kipp damage on cross-sections (module doc).
#[derive(Clone)]
pub struct GkSections {
    /// The model (its growth law).
    pub law: GradyKipp,
    /// Young's modulus `E` (Pa), crack speed `c_g` (m/s) and crack radius `R_s` (m).
    pub young: f64,
    pub crack_speed: f64,
    pub r_s: f64,
    /// The sections: initial centre `z0` (m) and the sorted flaw rows of its particles. A zone
    /// takes the rows of the nearest section within `half_width` of its centre, else none.
    pub sections: Vec<(f64, Vec<Vec<f64>>)>,
    pub half_width: f64,
}

/// What the reference records.
pub struct Solution {
    /// Time of the first failure and the initial centres (m) of the zones that failed then.
    pub first_failure: Option<(f64, Vec<f64>)>,
    /// `(t, u)`: the mean velocity of the nodes whose initial position is within `probe_depth` of
    /// the upper free face, every `record_every` seconds.
    pub probe: Vec<(f64, f64)>,
    /// Initial centres of every zone failed at the end (m).
    pub failed_at_end: Vec<f64>,
    /// At the first failure: the lowest and highest initial zone centre (m) where the raw
    /// pressure is within 5 % of the cut-off, `p < -0.95 sigma_sp` (how sharply the continuum
    /// picks its first failure point).
    pub band_at_first_failure: Option<(f64, f64)>,
}

/// Viscosity coefficients of the reference (module doc).
const C_QUAD: f64 = 2.0;
const C_LIN: f64 = 0.1;
/// Courant number on the longitudinal sound speed.
const COURANT: f64 = 0.3;

struct Grid<'a> {
    mat: &'a Material,
    x0: Vec<f64>,
    x: Vec<f64>,
    u: Vec<f64>,
    m: Vec<f64>,
    rho: Vec<f64>,
    e: Vec<f64>,
    s: Vec<f64>,
    p: Vec<f64>,
    q: Vec<f64>,
    c: Vec<f64>,
    failed: Vec<bool>,
    /// Grady-Kipp: every zone's flaw rows, its weakest flaw, their damage, and the zone's mean
    /// damage.
    flaws: Vec<Vec<Vec<f64>>>,
    weakest: Vec<f64>,
    damage: Vec<Vec<f64>>,
    d_mean: Vec<f64>,
}

impl<'a> Grid<'a> {
    fn new(mat: &'a Material, slabs: &[Slab], dz: f64) -> Grid<'a> {
        let rho0 = mat.eos.rho0();
        let (mut x, mut u) = (Vec::new(), Vec::new());
        for (k, slab) in slabs.iter().enumerate() {
            assert!(k == 0 || (slabs[k - 1].z.1 - slab.z.0).abs() < 1e-12, "slabs touch");
            let n = ((slab.z.1 - slab.z.0) / dz).round() as usize;
            let start = if k == 0 { 0 } else { 1 };
            for j in start..=n {
                x.push(slab.z.0 + (slab.z.1 - slab.z.0) * j as f64 / n as f64);
                u.push(slab.velocity);
            }
            if k > 0 {
                // The shared node moves at the momentum-weighted mean of both slabs' velocities.
                let j = x.len() - n - 1;
                u[j] = 0.5 * (slabs[k - 1].velocity + slab.velocity);
            }
        }
        let nz = x.len() - 1;
        let m: Vec<f64> = (0..nz).map(|i| rho0 * (x[i + 1] - x[i])).collect();
        let (p, c) = mat.eos.eval(rho0, 0.0);
        let flaws: Vec<Vec<Vec<f64>>> = match &mat.grady_kipp {
            Some(gk) => (0..nz)
                .map(|i| {
                    let z = 0.5 * (x[i] + x[i + 1]);
                    let near = gk.sections.iter().min_by(|a, b| (a.0 - z).abs().total_cmp(&(b.0 - z).abs()));
                    near.filter(|s| (s.0 - z).abs() <= gk.half_width).map_or(Vec::new(), |s| s.1.clone())
                })
                .collect(),
            None => vec![Vec::new(); nz],
        };
        let damage = flaws.iter().map(|rows| vec![0.0; rows.len()]).collect();
        let weakest = flaws
            .iter()
            .map(|rows| rows.iter().filter_map(|r| r.first()).fold(f64::INFINITY, |a, &b| a.min(b)))
            .collect();
        Grid {
            mat,
            x0: x.clone(),
            x,
            u,
            m,
            rho: vec![rho0; nz],
            e: vec![0.0; nz],
            s: vec![0.0; nz],
            p: vec![p; nz],
            q: vec![0.0; nz],
            c: vec![c; nz],
            failed: vec![false; nz],
            flaws,
            weakest,
            damage,
            d_mean: vec![0.0; nz],
        }
    }

    fn sigma(&self, i: usize) -> f64 {
        if self.failed[i] {
            -(self.p[i].max(0.0) + self.q[i])
        } else {
            // Grady-Kipp: tension and deviator carried in proportion to the intact share.
            let intact = 1.0 - self.d_mean[i];
            let p = if self.p[i] < 0.0 { intact * self.p[i] } else { self.p[i] };
            -(p + self.q[i]) + intact * self.s[i]
        }
    }

    /// Grady-Kipp: every flaw row of zone `i` under the zone's undamaged stress for `dt`; the
    /// zone's mean damage; true when a row of the zone fails (`D = 1`) in this update.
    fn grady_kipp(&mut self, i: usize, dt: f64) -> bool {
        let Some(gk) = &self.mat.grady_kipp else { return false };
        let sigma_t = (-self.p[i] + self.s[i]).max(-self.p[i] - 0.5 * self.s[i]);
        let eps = sigma_t / gk.young;
        // No flaw of the zone active (or none at all): nothing changes.
        if eps < self.weakest[i] {
            return false;
        }
        let mut newly = false;
        for (d, row) in self.damage[i].iter_mut().zip(&self.flaws[i]) {
            if *d < 1.0 && row.first().is_some_and(|&e| e <= eps) {
                *d = gk.law.update(*d, eps, row, dt, gk.crack_speed, gk.r_s);
                newly |= *d >= 1.0;
            }
        }
        self.d_mean[i] = self.damage[i].iter().sum::<f64>() / self.damage[i].len() as f64;
        newly
    }

    /// The stable step: `COURANT dx / (c_L + |u_rel|)` over the zones.
    fn time_step(&self) -> f64 {
        let g = self.mat.shear_modulus;
        (0..self.m.len())
            .map(|i| {
                let dx = self.x[i + 1] - self.x[i];
                let cl = (self.c[i] * self.c[i] + 4.0 * g / (3.0 * self.rho[i])).sqrt();
                COURANT * dx / (cl + (self.u[i + 1] - self.u[i]).abs())
            })
            .fold(f64::INFINITY, f64::min)
    }

    /// Node accelerations from the zone stresses (free faces at both ends).
    fn kick(&mut self, dt: f64) {
        let nz = self.m.len();
        for j in 0..=nz {
            let above = if j < nz { self.sigma(j) } else { 0.0 };
            let below = if j > 0 { self.sigma(j - 1) } else { 0.0 };
            let mass = 0.5 * (if j < nz { self.m[j] } else { 0.0 } + if j > 0 { self.m[j - 1] } else { 0.0 });
            self.u[j] += dt * (above - below) / mass;
        }
    }

    /// Move the nodes and update every zone's density, viscosity, deviator, energy, pressure and
    /// failure; returns the indices of the zones that failed in this step.
    fn drift_and_update(&mut self, dt: f64) -> Vec<usize> {
        for j in 0..self.x.len() {
            self.x[j] += dt * self.u[j];
        }
        let (g, y) = (self.mat.shear_modulus, self.mat.yield_stress);
        let mut newly = Vec::new();
        for i in 0..self.m.len() {
            let dx = self.x[i + 1] - self.x[i];
            let rho = self.m[i] / dx;
            let rate = (self.u[i + 1] - self.u[i]) / dx;
            let rho_mid = 0.5 * (rho + self.rho[i]);
            self.q[i] = if rate < 0.0 {
                let l = dx * rate;
                rho_mid * (C_QUAD * C_QUAD * l * l - C_LIN * self.c[i] * l)
            } else {
                0.0
            };
            if self.failed[i] {
                self.s[i] = 0.0;
            } else {
                let cap = 2.0 * y / 3.0;
                self.s[i] = (self.s[i] + dt * 4.0 / 3.0 * g * rate).clamp(-cap, cap);
            }
            self.e[i] += dt * self.sigma(i) * rate / rho_mid;
            self.rho[i] = rho;
            let (p, c) = self.mat.eos.eval(rho, self.e[i]);
            self.p[i] = p;
            self.c[i] = c;
            if let Some(sp) = self.mat.spall_strength {
                if !self.failed[i] && p < -sp {
                    self.failed[i] = true;
                    self.s[i] = 0.0;
                    newly.push(i);
                }
            }
            if self.grady_kipp(i, dt) {
                newly.push(i);
            }
        }
        newly
    }

    /// One leapfrog step `dt` (the velocities half a step ahead): drift and update the zones, then
    /// kick the nodes by the mean of `dt` and the next stable step. Returns the zones that failed
    /// in the step and that next step.
    fn advance(&mut self, dt: f64) -> (Vec<usize>, f64) {
        let newly = self.drift_and_update(dt);
        let dt_new = self.time_step();
        self.kick(0.5 * (dt + dt_new));
        (newly, dt_new)
    }

    fn zone_centre0(&self, i: usize) -> f64 {
        0.5 * (self.x0[i] + self.x0[i + 1])
    }
}

/// Solve the slabs to `end_time` on zones of initial width about `dz`, recording the mean
/// velocity of the nodes within `probe_depth` of the upper free face every `record_every`.
pub fn solve(mat: &Material, slabs: &[Slab], dz: f64, end_time: f64, probe_depth: f64, record_every: f64) -> Solution {
    let mut g = Grid::new(mat, slabs, dz);
    let top = g.x0[g.x0.len() - 1];
    let probe: Vec<usize> = (0..g.x0.len()).filter(|&j| g.x0[j] >= top - probe_depth - 1e-12).collect();
    let mut out =
        Solution { first_failure: None, probe: Vec::new(), failed_at_end: Vec::new(), band_at_first_failure: None };
    let (mut t, mut next_record) = (0.0, 0.0);
    // Leapfrog: the velocities start half a step ahead.
    let mut dt = g.time_step();
    g.kick(0.5 * dt);
    while t < end_time {
        if t >= next_record {
            let u = probe.iter().map(|&j| g.u[j]).sum::<f64>() / probe.len() as f64;
            out.probe.push((t, u));
            next_record += record_every;
        }
        let (newly, dt_new) = g.advance(dt);
        t += dt;
        if out.first_failure.is_none() && !newly.is_empty() {
            out.first_failure = Some((t, newly.iter().map(|&i| g.zone_centre0(i)).collect()));
            if let Some(sp) = mat.spall_strength {
                let band: Vec<f64> =
                    (0..g.m.len()).filter(|&i| g.p[i] < -0.95 * sp).map(|i| g.zone_centre0(i)).collect();
                out.band_at_first_failure = band.first().zip(band.last()).map(|(a, b)| (*a, *b));
            }
        }
        dt = dt_new;
    }
    out.failed_at_end = (0..g.m.len())
        .filter(|&i| g.failed[i] || g.damage[i].iter().any(|&d| d >= 1.0))
        .map(|i| g.zone_centre0(i))
        .collect();
    out
}

/// One zone of a recorded profile: initial centre (m), raw EOS pressure and axial stress
/// `sigma = -(p + q) + S` (Pa, tension positive).
#[derive(Clone, Copy, Debug)]
pub struct ZoneState {
    pub z0: f64,
    pub p: f64,
    pub sigma: f64,
}

/// The profiles of every zone at the first step at or after each of `times` (increasing), on
/// zones of initial width about `dz` (a diagnostic beside [`solve`], same scheme).
pub fn profiles(mat: &Material, slabs: &[Slab], dz: f64, times: &[f64]) -> Vec<(f64, Vec<ZoneState>)> {
    let mut g = Grid::new(mat, slabs, dz);
    let mut out = Vec::new();
    let mut t = 0.0;
    let mut dt = g.time_step();
    g.kick(0.5 * dt);
    for &at in times {
        while t < at {
            let (_, dt_new) = g.advance(dt);
            t += dt;
            dt = dt_new;
        }
        let zones = (0..g.m.len()).map(|i| ZoneState { z0: g.zone_centre0(i), p: g.p[i], sigma: g.sigma(i) }).collect();
        out.push((t, zones));
    }
    out
}
