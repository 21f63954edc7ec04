//! Energy accounts (docs/physics.md#energy-accounts): the clock moves on by `dt`, and the viscous
//! dissipation and the ghost walls' work are integrated from the powers of the two evaluations
//! that bound the step by the trapezoid rule, `W += dt/2 (P^n + P^(n+1))`. The plastic work is
//! added by the radial return, the repulsive walls' potential is exact. The energy record stage
//! appends the accounts to the history (and records the probes) when a record is due.

use super::StepCtx;
use crate::math::Real;
use crate::solver::Solver;

impl Solver {
    /// The energy-accounts stage.
    pub(crate) fn energy_accounts(&mut self, ctx: &StepCtx) {
        self.clock.time += ctx.dt;
        self.clock.step += 1;
        let (old, half) = (ctx.old_power, ctx.half);
        self.accounts.viscous_dissipation += half * (old.0 + self.power.viscous);
        self.accounts.wall_work -= half * (old.1 + self.power.wall);
    }

    /// The energy-record stage: record when due (and at the end).
    pub(crate) fn energy_record(&mut self, dt: Real) {
        if self.clock.time + 1e-12 * dt >= self.records.next_record || self.clock.time >= self.scenario.end_time {
            self.record_energy();
        }
    }
}
