//! Kicks and drift (docs/physics.md#integrator): the kick-drift-kick leapfrog (velocity Verlet),
//! the form of the paper's central-difference scheme (paper Eq. 1d):
//!
//! 1. half kick `y^(n+1/2) = y^n + dt/2 f^n` for the velocity, the energy and the deviatoric
//!    stress; the continuity density in logarithmic form,
//!    `rho^(n+1/2) = rho^n exp(dt/2 (drho/dt)/rho)`, which agrees to second order and keeps it
//!    positive in violent expansion (the Benz `h` likewise, `smoothing_length.rs`);
//! 2. drift `x^(n+1) = x^n + dt v^(n+1/2)`;
//! 3. the fields other than `x` are predicted to `y^(n+1/2) + dt/2 f^n` for the evaluation;
//! 4. final kick `y^(n+1) = y^(n+1/2) + dt/2 f^(n+1)` (the deviatoric stress at the end of its row
//!    of the force pass), then the radial return.
//!
//! Step 1 uses up `f^n`, so each rate's slot keeps `y^(n+1/2)` until step 4
//! ([`crate::solver::state::Rates`]); the values and the order of every operation are those of a
//! loop with separate half-step copies.

use crate::math::Real;
use crate::par::{for_each_piece, GRAIN};
use crate::scenario::DensityKind;
use crate::solver::Solver;

/// Largest change of `ln(rho)` in half a step. A particle of vapour next to dense material gets a
/// continuity rate meant for its dense neighbours; divided by its own small density it would grow
/// or shrink by many orders of magnitude in one step. The limiter lets a density at most double or
/// halve per half step; ordinary particles change by a percent or less and never feel it.
pub const MAX_LOG_DENSITY_STEP: Real = std::f64::consts::LN_2;

/// `exp(x)` with `x` limited to `[-MAX_LOG_DENSITY_STEP, MAX_LOG_DENSITY_STEP]`.
#[inline]
pub(crate) fn density_growth(x: Real) -> Real {
    x.clamp(-MAX_LOG_DENSITY_STEP, MAX_LOG_DENSITY_STEP).exp()
}

impl Solver {
    /// Half kick and prediction: `a` <- v^(n+1/2), `v` <- v^(n+1/2) + dt/2 a^n; `de` <- e^(n+1/2),
    /// `e` predicted; `dlnrho` <- rho^(n+1/2), `rho` predicted (continuity only); `ds` <- S^(n+1/2),
    /// `S` predicted (strength only).
    pub(crate) fn half_kick(&mut self, half: Real) {
        let n = self.particles.n_real;
        let cont = self.scenario.density == DensityKind::Continuity;
        let p = &mut self.particles;
        let r = &mut self.rates;
        let (body, rho_floor) = (&p.body, &self.consts.rho_floor);
        let rows =
            ((&mut p.v[..n], &mut r.a[..n]), (&mut p.e[..n], &mut r.de[..n]), (&mut p.rho[..n], &mut r.dlnrho[..n]));
        for_each_piece(rows, n, GRAIN, &|start, ((v, a), (e, de), (rho, dlnrho))| {
            for k in 0..v.len() {
                let vh = v[k] + a[k] * half;
                v[k] = vh + a[k] * half;
                a[k] = vh;
                let eh = e[k] + de[k] * half;
                e[k] = eh + de[k] * half;
                de[k] = eh;
                // d ln(rho)/dt = drho/dt / rho: the same to second order, and never negative.
                let grow = density_growth(dlnrho[k] * half);
                let floor = rho_floor[body[start + k] as usize];
                let rh = if cont { (rho[k] * grow).max(floor) } else { rho[k] };
                if cont {
                    rho[k] = (rh * grow).max(floor);
                }
                dlnrho[k] = rh;
            }
        });
        if self.plan.strength {
            let s = p.s.as_mut().expect("strength scene allocates S");
            for_each_piece((&mut s[..n], &mut r.ds[..n]), n, GRAIN, &|_, (s, ds)| {
                for (s, ds) in s.iter_mut().zip(ds) {
                    let sh = *s + *ds * half;
                    *s = sh + *ds * half;
                    *ds = sh;
                }
            });
        }
    }

    /// Drift: `x += dt v^(n+1/2)`, the half-step velocity from the slot of `a`, or with XSPH
    /// `x += dt v_x`, the stage's drift velocity ([`super::xsph`]).
    pub(crate) fn drift(&mut self, dt: Real) {
        let n = self.particles.n_real;
        let vx = if self.plan.xsph.is_some() { &mut self.half_step.xsph } else { &mut self.rates.a };
        for_each_piece((&mut self.particles.x[..n], &mut vx[..n]), n, GRAIN, &|_, (x, vh)| {
            for k in 0..x.len() {
                x[k] += vh[k] * dt;
            }
        });
    }

    /// Final kick from the half-step state in the rate slots with the new rates of the pass:
    /// `v`, `e` and (continuity) `rho`. The deviatoric stress was kicked by the pass.
    pub(crate) fn final_kick(&mut self, half: Real) {
        let n = self.particles.n_real;
        let cont = self.scenario.density == DensityKind::Continuity;
        let p = &mut self.particles;
        let (out, v_half, e_half, rho_half) =
            (&self.half_step.new_rates, &self.rates.a, &self.rates.de, &self.rates.dlnrho);
        let (body, rho_floor) = (&p.body, &self.consts.rho_floor);
        let rows = (&mut p.v[..n], &mut p.e[..n], &mut p.rho[..n]);
        for_each_piece(rows, n, GRAIN, &|start, (v, e, rho)| {
            for k in 0..v.len() {
                let i = start + k;
                let o = &out[i];
                v[k] = v_half[i] + o.a * half;
                e[k] = e_half[i] + o.de * half;
                if cont {
                    let grow = density_growth(o.dlnrho * half);
                    rho[k] = (rho_half[i] * grow).max(rho_floor[body[i] as usize]);
                }
            }
        });
    }

    /// Make the new rates of the pass the current ones (after the stages that need the half-step
    /// state in the rate slots).
    pub(crate) fn commit_rates(&mut self) {
        let (out, n) = (&self.half_step.new_rates, self.half_step.new_rates.len());
        let r = &mut self.rates;
        for_each_piece((&mut r.a[..n], &mut r.de[..n], &mut r.dlnrho[..n]), n, GRAIN, &|start, (a, de, dlnrho)| {
            for k in 0..a.len() {
                let o = &out[start + k];
                (a[k], de[k], dlnrho[k]) = (o.a, o.de, o.dlnrho);
            }
        });
    }
}
