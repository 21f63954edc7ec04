//! The last state that passed the health check, kept so that a failed run can write out the state
//! before the failure ([`Solver::restore_last_good`]).

use super::{Accounts, Solver};
use crate::math::Real;
use crate::particles::Particles;

/// The last state that passed the health check: the particle columns (preallocated, copied in
/// place at the start of every step, so no allocation per step) and the scalars a run summary
/// reports. Rates, neighbour lists and walls are not kept: a restored state is for output, not
/// for stepping on.
#[derive(Debug, Default)]
pub(crate) struct LastGood {
    pub(crate) particles: Particles,
    time: Real,
    step: u64,
    dt: Real,
    dt_particle: Option<usize>,
    accounts: Accounts,
    repulsive_potential: Real,
    /// True once a state has been copied in.
    pub(crate) valid: bool,
    /// The rows the particles were saved in when the ranks hold halos (`crate::ranks::layout`).
    pub(crate) layout: Option<crate::ranks::layout::Layout>,
}

impl Solver {
    /// Keep (the default) or drop the copy of the last good state. Keeping it costs one more set
    /// of particle columns (about 170 bytes per particle with strength, 100 without) and one copy
    /// of them per step; without it a failed run can only report the failed state.
    pub fn set_keep_last_good(&mut self, keep: bool) {
        match (keep, self.last_good.is_some()) {
            (true, false) => self.last_good = Some(Box::default()),
            (false, true) => self.last_good = None,
            _ => {}
        }
    }

    /// Step number of the kept last good state (the start of the step last taken), if any.
    pub fn last_good_step(&self) -> Option<u64> {
        self.last_good.as_ref().filter(|l| l.valid).map(|l| l.step)
    }

    /// After a failed [`Solver::step`], go back to the state at the start of that step (the last
    /// one that passed the health check): the particles, time, step count, time step and energy
    /// accounts; the failed particle state is kept and readable with
    /// [`Solver::failed_particles`]. Returns `false` (and changes nothing) when no state was kept.
    /// Only the state is restored, not the rates or neighbour lists: the result is for writing
    /// out, and stepping on from it is not meaningful.
    pub fn restore_last_good(&mut self) -> bool {
        let Some(lg) = self.last_good.as_mut().filter(|l| l.valid) else { return false };
        std::mem::swap(&mut self.particles, &mut lg.particles);
        std::mem::swap(&mut self.clock.time, &mut lg.time);
        std::mem::swap(&mut self.clock.step, &mut lg.step);
        std::mem::swap(&mut self.clock.dt, &mut lg.dt);
        std::mem::swap(&mut self.clock.dt_particle, &mut lg.dt_particle);
        std::mem::swap(&mut self.accounts, &mut lg.accounts);
        std::mem::swap(&mut self.power.repulsive_potential, &mut lg.repulsive_potential);
        lg.valid = false;
        true
    }

    /// The failed state's particles and step after [`Solver::restore_last_good`].
    pub fn failed_particles(&self) -> Option<(&Particles, u64, Real)> {
        self.last_good.as_ref().filter(|l| !l.valid && !l.particles.is_empty()).map(|l| (&l.particles, l.step, l.time))
    }

    /// Copy the current state into the last-good buffers (in place: no allocation once their
    /// capacity is reached).
    pub(crate) fn save_last_good(&mut self) {
        if let Some(lg) = self.last_good.as_mut() {
            lg.particles.copy_from(&self.particles);
            lg.time = self.clock.time;
            lg.step = self.clock.step;
            lg.dt = self.clock.dt;
            lg.dt_particle = self.clock.dt_particle;
            lg.accounts = self.accounts;
            lg.repulsive_potential = self.power.repulsive_potential;
            lg.valid = true;
            lg.layout = self.ranks.as_ref().and_then(|r| r.layout.clone());
        }
    }
}
