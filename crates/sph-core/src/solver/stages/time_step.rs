//! Time step (docs/physics.md#time-step): constant, or the CFL condition of Libersky & Petschek
//! with the force criterion of Monaghan (1992),
//!
//! `dt = C min_i min(h_i / (c_i + |v_i|), sqrt(h_i / |a_i|))`,
//!
//! and, with `viscous = true`, the artificial viscosity's signal speed in the first denominator
//! (Monaghan 1992, in the form of Liu & Liu 2003, ch. 4, with `max_j mu_ij ~ h_i |div v_i|`):
//!
//! `h_i / (c_i + |v_i| + 1.2 (alpha c_s,i + beta h_i |div v_i|))`,
//!
//! `c_s,i` the EOS sound speed that [`crate::solver::terms::artificial_viscosity`] uses and
//! `div v_i = -(drho/dt)_i/rho_i` of the last evaluation.
//!
//! `c_i` the longitudinal wave speed `sqrt(c^2 + 4 G_i / (3 rho_i))` with strength, where the shear
//! stiffness left is `G_i = (1 - D_i) G`, and none for molten material (`T >= T_melt`, where the
//! Johnson-Cook yield stress is zero) or failed material: they take the bulk step. The last step
//! of a run is cut to land on `end_time`.

use super::smoothing_tensor::smallest_axis;
use super::StepCtx;
use crate::math::Real;
use crate::par::GRAIN;
use crate::scenario::TimeStep;
use crate::solver::Solver;
use rayon::prelude::*;

impl Solver {
    /// The time-step stage: choose `dt`, keep the particle that set it, and set up the step's
    /// context (`dt/2`, the pass's kick of `S`).
    pub(crate) fn time_step(&mut self, ctx: &mut StepCtx) {
        let (dt, who) = self.choose_dt();
        let (mut dt, who) = self.step_over_ranks(dt, who);
        self.clock.dt_particle = who;
        if self.clock.step == 0 {
            self.clock.dt_initial = dt;
        }
        let remaining = self.scenario.end_time - self.clock.time;
        if remaining > 0.0 && dt > remaining {
            dt = remaining;
        }
        self.clock.dt = dt;
        ctx.dt = dt;
        ctx.half = 0.5 * dt;
        ctx.end = super::force_pass::pass::RowEnd::Kick(ctx.half);
    }

    /// Time step for the current state, and the particle that sets it (CFL only).
    pub(crate) fn choose_dt(&self) -> (Real, Option<usize>) {
        match self.scenario.time_step {
            TimeStep::Constant(dt) => (dt, None),
            TimeStep::Cfl { courant, viscous } => {
                let p = &self.particles;
                let visc = self.scenario.viscosity.filter(|_| viscous).map(|v| (v.alpha, v.beta));
                let melt = &self.consts.t_melt;
                // The smallest step and the first particle that sets it: the reduction keeps the
                // lower index on ties and never takes a NaN, as a sequential scan with `<` does.
                let best = (0..p.n_real)
                    .into_par_iter()
                    .with_min_len(GRAIN)
                    .filter_map(|i| {
                        // Damaged material carries (1 - D) of its shear stiffness: failed
                        // material only its bulk sound speed.
                        let b = p.body[i] as usize;
                        let molten = melt[b].is_some_and(|tm| p.temperature.as_ref().is_some_and(|t| t[i] >= tm));
                        let intact = if molten { 0.0 } else { p.damage.as_ref().map_or(1.0, |d| 1.0 - d[i]) };
                        let g = intact * self.consts.body_shear[b];
                        let c = (p.c[i] * p.c[i] + 4.0 * g / (3.0 * p.rho[i])).sqrt();
                        // With anisotropic smoothing, the smallest semi-axis of the kernel.
                        let h = p.smoothing_tensor.as_ref().map_or(p.h[i], |a| smallest_axis(&a[i]));
                        let signal = visc.map_or(0.0, |(alpha, beta)| {
                            viscous_signal_speed(alpha, beta, p.c[i], h, self.rates.dlnrho[i])
                        });
                        let mut di = h / (c + p.v[i].norm() + signal);
                        // Force criterion (Monaghan 1992): dt <= C sqrt(h/|a|).
                        let a = self.rates.a[i].norm();
                        if a > 0.0 {
                            di = di.min((h / a).sqrt());
                        }
                        (di < Real::INFINITY).then_some((di, i))
                    })
                    .reduce_with(|a, b| if b.0 < a.0 { b } else { a });
                match best {
                    Some((dt, i)) => (courant * dt, Some(i)),
                    None => (courant * Real::INFINITY, None),
                }
            }
        }
    }
}

/// The artificial viscosity's signal speed of a particle (m/s), `1.2 (alpha c + beta h |div v|)`
/// (Monaghan 1992; Liu & Liu 2003, ch. 4), from `div v = -dlnrho`.
#[inline]
pub(crate) fn viscous_signal_speed(alpha: Real, beta: Real, c: Real, h: Real, dlnrho: Real) -> Real {
    1.2 * (alpha * c + beta * h * dlnrho.abs())
}

#[cfg(test)]
mod tests {
    use super::viscous_signal_speed;

    /// A hand computation: alpha = beta = 3, c = 4000 m/s, h = 1 mm, div v = -2e5 1/s:
    /// 1.2 (12000 + 600) = 15120 m/s.
    #[test]
    fn viscous_signal_speed_by_hand() {
        let s = viscous_signal_speed(3.0, 3.0, 4000.0, 1e-3, 2e5);
        assert!((s - 15120.0).abs() < 1e-9, "{s}");
        assert_eq!(viscous_signal_speed(3.0, 3.0, 4000.0, 1e-3, -2e5), s);
    }
}
