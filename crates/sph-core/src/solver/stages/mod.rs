//! The particle stages of a step, one file each (docs/physics.md, "Stages"), and the dispatch
//! that runs the plan's stage list ([`crate::plan::Plan::stages`]) in its order: what `sph plan`
//! prints is what [`super::Solver::step`] executes, and [`super::Solver::executed_stages`] shows
//! it.

pub mod accounts;
pub mod eos;
pub mod force_pass;
pub mod health_check;
pub mod kernel_correction;
pub mod kick_drift;
pub mod neighbours;
pub mod radial_return;
pub mod repulsive_wall;
pub mod smoothing_length;
pub mod smoothing_tensor;
pub mod stress_rate;
pub mod summation_density;
pub mod time_step;
pub mod verlet_ranks;
pub mod verlet_skin;
pub mod viscosity_switch;
pub mod wall_friction;
pub mod xsph;

use super::Solver;
use crate::error::SimError;
use crate::math::Real;
use crate::plan::Stage;
use force_pass::pass::RowEnd;
use std::time::Instant;

/// What the stages of one step (or of the initial evaluation) share.
#[derive(Clone, Copy, Debug)]
pub(crate) struct StepCtx {
    /// The step (s); 0 in the initial evaluation.
    pub(crate) dt: Real,
    /// Half the step.
    pub(crate) half: Real,
    /// What the force pass does at the end of each row.
    pub(crate) end: RowEnd,
    /// The viscous and wall powers of the previous evaluation (W), for the trapezoid rule.
    pub(crate) old_power: (Real, Real),
    /// True once the force pass of this step has run (the stages that appear before and after it
    /// tell their two halves apart by it).
    pub(crate) evaluated: bool,
}

impl StepCtx {
    /// The context of the evaluation that starts a run (no step: the rates are stored at once).
    pub(crate) fn initial() -> StepCtx {
        StepCtx { dt: 0.0, half: 0.0, end: RowEnd::Rates, old_power: (0.0, 0.0), evaluated: false }
    }
}

impl Solver {
    /// The real rows whose sums over the neighbour lists this process evaluates: on several ranks
    /// the rows it lists, its own (`crate::ranks::Ranks::pass_rows`; the other rows' values come
    /// from their owners, `crate::ranks::share_rows`), else every real row.
    pub(crate) fn summed_rows(&self) -> std::ops::Range<usize> {
        match self.ranks.as_ref() {
            Some(rk) => rk.pass_rows(),
            None => 0..self.particles.n_real,
        }
    }

    /// Run one stage and record it in the trace of executed stages. The match is the whole
    /// dispatch: each arm calls the stage's own function in its file.
    pub(crate) fn run_stage(&mut self, stage: Stage, ctx: &mut StepCtx) -> Result<(), SimError> {
        let t0 = Instant::now();
        match stage {
            Stage::TimeStep => self.time_step(ctx),
            Stage::SmoothingLengthBenz => self.smoothing_length_benz(ctx),
            Stage::SmoothingTensor => self.smoothing_tensor_stage(ctx),
            Stage::HalfKick => self.half_kick(ctx.half),
            Stage::SmoothingLengthMl => self.smoothing_length_ml(),
            Stage::Xsph => self.xsph_stage(),
            Stage::Drift => self.drift(ctx.dt),
            Stage::Neighbours => self.neighbours_stage(),
            Stage::Ghosts => self.ghosts_stage(),
            Stage::SummationDensity => self.summation_density_stage(),
            Stage::Eos => self.eos_stage(),
            Stage::YieldProjection => self.radial_return(None),
            Stage::Damage => self.damage_stage(2.0 * ctx.half),
            Stage::KernelCorrection => self.kernel_correction_stage(),
            Stage::ArtificialStress => self.artificial_stress_stage(),
            Stage::ForcePass => self.force_pass_stage(ctx),
            Stage::SmoothingTensorRate => self.smoothing_tensor_rate_stage(),
            // Fused: the row ends of the force pass evaluate it (stress_rate.rs).
            Stage::StressRate => {}
            Stage::RepulsiveWall => self.repulsive_wall_stage(),
            Stage::WallFriction => self.wall_friction_stage(ctx.dt),
            Stage::FinalKick => self.final_kick(ctx.half),
            Stage::RadialReturn => self.radial_return_commit(),
            Stage::CommitRates => self.commit_rates(),
            Stage::ViscositySwitch => self.viscosity_switch_stage(ctx.dt),
            Stage::EnergyAccounts => self.energy_accounts(ctx),
            Stage::HealthCheck if self.holds_halo_only() => self.health_check_over_ranks()?,
            Stage::HealthCheck => self.health_check()?,
            Stage::EnergyRecord => self.energy_record(ctx.dt),
        }
        let elapsed = t0.elapsed().as_secs_f64();
        let t = &mut self.counters.timers;
        *match stage {
            Stage::Neighbours => &mut t.neighbours,
            Stage::Ghosts | Stage::Eos | Stage::YieldProjection | Stage::Damage => &mut t.eos_and_ghosts,
            Stage::SummationDensity
            | Stage::KernelCorrection
            | Stage::ArtificialStress
            | Stage::ForcePass
            | Stage::SmoothingTensorRate
            | Stage::StressRate => &mut t.force_pass,
            Stage::RepulsiveWall | Stage::WallFriction => &mut t.rates,
            _ => &mut t.integrate,
        } += elapsed;
        self.trace.push(stage);
        Ok(())
    }
}
