//! Health check (docs/physics.md#health-check) of the state after a step. The run stops with a
//! [`SimError`] naming the step, the particle, its body and the quantity, on the first of:
//!
//! 1. a position that is not finite;
//! 2. a velocity that is not finite;
//! 3. a density that is not finite and positive;
//! 4. a specific internal energy that is not finite;
//! 5. a pressure that is not finite;
//! 6. a sound speed that is not finite and positive;
//! 7. a smoothing length that is not finite and positive;
//! 8. a deviatoric stress that is not finite (strength only; reported only when no particle fails
//!    one of the scalar checks above);
//! 9. a time step collapsed below [`DT_COLLAPSE`] of the first one (before the end time);
//! 10. a conserved total energy grown by more than [`MAX_ENERGY_GROWTH`] of the initial one (the
//!     particle named is the one of the largest specific energy).

use crate::error::SimError;
use crate::math::Real;
use crate::par::GRAIN;
use crate::solver::Solver;
use rayon::prelude::*;

/// A time step below this fraction of the first one stops the run.
pub const DT_COLLAPSE: Real = 1e-6;

/// Relative growth of the conserved total energy that stops the run (energy can only be lost to
/// round-off or time-integration error, never gained by this much in a sound run).
pub const MAX_ENERGY_GROWTH: Real = 0.1;

/// The first failing scalar check of a particle: `(particle, quantity, value, reason)`.
type Failure = (usize, &'static str, Real, &'static str);

impl Solver {
    /// The first particle that fails a scalar check, with its first failing quantity.
    fn scalar_failure(&self, i: usize) -> Option<Failure> {
        let p = &self.particles;
        let x = &p.x[i];
        if !(x.x.is_finite() && x.y.is_finite() && x.z.is_finite()) {
            return Some((i, "position", x.norm(), "not finite"));
        }
        if !p.v[i].norm().is_finite() {
            return Some((i, "velocity", p.v[i].norm(), "not finite"));
        }
        if !(p.rho[i].is_finite() && p.rho[i] > 0.0) {
            return Some((i, "density", p.rho[i], "must be finite and positive"));
        }
        if !p.e[i].is_finite() {
            return Some((i, "internal_energy", p.e[i], "not finite"));
        }
        if !p.p[i].is_finite() {
            return Some((i, "pressure", p.p[i], "not finite"));
        }
        if !(p.c[i].is_finite() && p.c[i] > 0.0) {
            return Some((i, "sound_speed", p.c[i], "must be finite and positive"));
        }
        if !(p.h[i].is_finite() && p.h[i] > 0.0) {
            return Some((i, "smoothing_length", p.h[i], "must be finite and positive"));
        }
        None
    }

    fn failure(&self, i: usize, quantity: &str, value: Real, reason: &str) -> SimError {
        SimError {
            step: self.clock.step,
            time: self.clock.time,
            particle: i,
            body: self.scenario.bodies[self.particles.body[i] as usize].name.clone(),
            quantity: quantity.to_string(),
            value,
            reason: reason.to_string(),
        }
    }

    /// The health-check stage.
    pub(crate) fn health_check(&self) -> Result<(), SimError> {
        let p = &self.particles;
        // One scan for the first particle that fails a scalar check (with its first failing
        // quantity) and the first with a non-finite S, reported only when no particle fails a
        // scalar check: what the sequential checks found. Each piece keeps its first failures and
        // the lower piece wins, so the particle does not depend on the number of threads.
        let s_bad = |i: usize| p.s.as_ref().is_some_and(|s| !s[i].is_finite()).then_some(i);
        let (bad, bad_s) = (0..p.n_real)
            .into_par_iter()
            .with_min_len(GRAIN)
            .fold(|| (None, None), |(a, b), i| (a.or_else(|| self.scalar_failure(i)), b.or_else(|| s_bad(i))))
            .reduce(|| (None, None), |(a, b), (c, d)| (a.or(c), b.or(d)));
        if let Some((i, quantity, value, reason)) = bad {
            return Err(self.failure(i, quantity, value, reason));
        }
        if let (Some(i), Some(s)) = (bad_s, &p.s) {
            return Err(self.failure(i, "deviatoric_stress", s[i].von_mises(), "not finite"));
        }
        if self.clock.dt_initial > 0.0
            && self.clock.dt < DT_COLLAPSE * self.clock.dt_initial
            && self.clock.time < self.scenario.end_time * (1.0 - 1e-9)
        {
            let i = self.clock.dt_particle.unwrap_or(0);
            return Err(self.failure(i, "time_step", self.clock.dt, "collapsed below 1e-6 of the initial step"));
        }
        let first = self.history.first().map_or(0.0, |r| r.total);
        let total = self.energy().total;
        let scale = first.abs().max(Real::MIN_POSITIVE);
        if (total - first) > MAX_ENERGY_GROWTH * scale {
            // Name the particle with the largest specific energy (kinetic plus internal).
            let i = (0..p.n_real)
                .max_by(|&a, &b| {
                    (0.5 * p.v[a].norm_squared() + p.e[a]).total_cmp(&(0.5 * p.v[b].norm_squared() + p.e[b]))
                })
                .unwrap_or(0);
            let reason = format!("grew by more than {} of the initial {first:e} J", MAX_ENERGY_GROWTH);
            return Err(self.failure(i, "total_energy", total, &reason));
        }
        Ok(())
    }
}
