//! Particle state as structure-of-arrays columns.
//!
//! Bodies are contiguous ranges of the real particles. Mirror ghost particles, when a wall asks for
//! them, are extra rows after the real ones (`n_real..len`), refreshed from their parents every
//! evaluation and never integrated. Columns that a scene does not need are `None` and never
//! allocated: no deviatoric stress, plastic strain or temperature without a strength model.

use crate::math::{Real, Sym3, Vec3};
use std::ops::Range;

/// Which optional columns exist.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Fields {
    /// Deviatoric stress `S`, effective plastic strain, von Mises stress.
    pub strength: bool,
    /// Temperature (a strength model that needs it).
    pub temperature: bool,
    /// Scalar damage (a material with a damage model).
    pub damage: bool,
    /// Viscosity multiplier (the Morris-Monaghan switch).
    pub viscosity_switch: bool,
    /// Smoothing tensor (anisotropic smoothing).
    pub anisotropic: bool,
}

/// The particle columns (SI units).
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Particles {
    /// Number of real (integrated) particles; rows beyond are ghosts.
    pub n_real: usize,
    /// Position (m).
    pub x: Vec<Vec3>,
    /// Velocity (m/s).
    pub v: Vec<Vec3>,
    /// Mass (kg).
    pub m: Vec<Real>,
    /// Density (kg/m^3).
    pub rho: Vec<Real>,
    /// Specific internal energy (J/kg).
    pub e: Vec<Real>,
    /// Smoothing length (m).
    pub h: Vec<Real>,
    /// Pressure (Pa).
    pub p: Vec<Real>,
    /// Sound speed used for viscosity and the time step (m/s).
    pub c: Vec<Real>,
    /// Deviatoric stress (Pa), strength scenes only.
    pub s: Option<Vec<Sym3>>,
    /// Effective plastic strain, strength scenes only (real rows only).
    pub eps_p: Option<Vec<Real>>,
    /// Von Mises stress after the return map (Pa), strength scenes only (real rows only).
    pub sigma_eff: Option<Vec<Real>>,
    /// Scalar damage `D` (0 intact .. 1 failed; never heals), when a material has a damage
    /// model (real rows only; docs/damage.md).
    pub damage: Option<Vec<Real>>,
    /// Temperature (K), when a strength model needs it (real rows only).
    pub temperature: Option<Vec<Real>>,
    /// Multiplier `m_i` of the viscosity coefficients, with the Morris-Monaghan switch (real rows
    /// only; docs/physics.md#viscosity-switch).
    #[serde(default)]
    pub viscosity_multiplier: Option<Vec<Real>>,
    /// Smoothing tensor `A` (m^2) of every row, ghost rows included (`R A R` of their parent), with
    /// `[sph] smoothing = { scheme = "anisotropic" }` (docs/physics.md#anisotropic-smoothing); `h`
    /// is then its largest semi-axis `sqrt(lambda_max)`.
    #[serde(default)]
    pub smoothing_tensor: Option<Vec<Sym3>>,
    /// Body index of each real particle.
    pub body: Vec<u32>,
    /// For ghost row `n_real + k`: its parent (real row) and ghost frame (the wall index, or a
    /// corner frame of [`crate::boundary::ghost_frames`] numbered after the walls).
    pub ghost_of: Vec<(u32, u16)>,
    /// Row range of each body.
    pub body_ranges: Vec<Range<usize>>,
}

impl Particles {
    /// Total rows, ghosts included.
    pub fn len(&self) -> usize {
        self.x.len()
    }
    /// True when there is no particle.
    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }
    /// Number of ghost rows.
    pub fn n_ghost(&self) -> usize {
        self.len() - self.n_real
    }

    /// Give back the capacity of every column beyond its length (after the rows held became
    /// fewer: the halo decomposition's rebuilds).
    pub fn shrink_to_fit(&mut self) {
        fn opt<T>(v: &mut Option<Vec<T>>) {
            if let Some(v) = v {
                v.shrink_to_fit();
            }
        }
        for v in [&mut self.m, &mut self.rho, &mut self.e, &mut self.h, &mut self.p, &mut self.c] {
            v.shrink_to_fit();
        }
        self.x.shrink_to_fit();
        self.v.shrink_to_fit();
        for v in [&mut self.eps_p, &mut self.sigma_eff, &mut self.damage, &mut self.temperature] {
            opt(v);
        }
        opt(&mut self.viscosity_multiplier);
        opt(&mut self.s);
        opt(&mut self.smoothing_tensor);
        self.body.shrink_to_fit();
        self.ghost_of.shrink_to_fit();
    }

    /// Make `self` a copy of `other`, reusing `self`'s allocations: once the capacities suffice,
    /// no memory is allocated. The columns are copied in parallel.
    pub fn copy_from(&mut self, other: &Particles) {
        use crate::par::{copy_into, copy_option_into};
        self.n_real = other.n_real;
        copy_into(&mut self.x, &other.x);
        copy_into(&mut self.v, &other.v);
        copy_into(&mut self.m, &other.m);
        copy_into(&mut self.rho, &other.rho);
        copy_into(&mut self.e, &other.e);
        copy_into(&mut self.h, &other.h);
        copy_into(&mut self.p, &other.p);
        copy_into(&mut self.c, &other.c);
        copy_option_into(&mut self.s, &other.s);
        copy_option_into(&mut self.eps_p, &other.eps_p);
        copy_option_into(&mut self.sigma_eff, &other.sigma_eff);
        copy_option_into(&mut self.damage, &other.damage);
        copy_option_into(&mut self.temperature, &other.temperature);
        copy_option_into(&mut self.viscosity_multiplier, &other.viscosity_multiplier);
        copy_option_into(&mut self.smoothing_tensor, &other.smoothing_tensor);
        copy_into(&mut self.body, &other.body);
        copy_into(&mut self.ghost_of, &other.ghost_of);
        self.body_ranges.clone_from(&other.body_ranges);
    }

    /// Resize the ghost rows to `ghosts` (parent, wall) pairs; the states are filled later.
    pub fn set_ghosts(&mut self, ghosts: Vec<(u32, u16)>) {
        let n = self.n_real + ghosts.len();
        self.x.resize(n, Vec3::zeros());
        self.v.resize(n, Vec3::zeros());
        self.m.resize(n, 0.0);
        self.rho.resize(n, 0.0);
        self.e.resize(n, 0.0);
        self.h.resize(n, 0.0);
        self.p.resize(n, 0.0);
        self.c.resize(n, 0.0);
        if let Some(s) = &mut self.s {
            s.resize(n, Sym3::ZERO);
        }
        if let Some(a) = &mut self.smoothing_tensor {
            a.resize(n, Sym3::ZERO);
        }
        self.ghost_of = ghosts;
    }
}
