//! Time step (docs/physics.md#time-step): constant, or the CFL condition of Libersky & Petschek
//! with the force criterion of Monaghan (1992),
//!
//! `dt = C min_i min(h_i / (c_i + |v_i|), sqrt(h_i / |a_i|))`,
//!
//! `c_i` the longitudinal wave speed `sqrt(c^2 + 4 G_i / (3 rho_i))` with strength, where the shear
//! stiffness left is `G_i = (1 - D_i) G`, and none for molten material (`T >= T_melt`, where the
//! Johnson-Cook yield stress is zero) or failed material: they take the bulk step. The last step
//! of a run is cut to land on `end_time`.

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
        let (mut dt, who) = self.choose_dt();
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
            TimeStep::Cfl(courant) => {
                let p = &self.particles;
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
                        let mut di = p.h[i] / (c + p.v[i].norm());
                        // Force criterion (Monaghan 1992): dt <= C sqrt(h/|a|).
                        let a = self.rates.a[i].norm();
                        if a > 0.0 {
                            di = di.min((p.h[i] / a).sqrt());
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
