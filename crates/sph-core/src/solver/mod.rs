//! The solver: the state of a run and the loop over its plan's stages.
//!
//! A step runs the [`Plan`]'s stage list ([`Plan::stages`]) in its order, each stage a function in
//! [`stages`] (the particle stages) or the fused pair pass of [`stages::force_pass`] composing the
//! pair terms of [`terms`]: the list that `sph plan` prints is the list that executes, and
//! [`Solver::executed_stages`] records it. The integrator is the kick-drift-kick leapfrog
//! ([`stages::kick_drift`]); the equations, with their sources, are in docs/physics.md.
//!
//! Every particle writes only its own slot and every reduction runs in a fixed order, so the
//! results are bit-identical whatever the number of threads.

pub mod checkpoint;
mod damage;
mod fragments;
mod halo;
mod last_good;
mod measures;
pub(crate) mod rows;
mod setup;
pub mod stages;
mod state;
pub mod terms;

/// The fused pair pass (the module's former home; see [`stages::force_pass::pass`]).
pub mod pass {
    pub use super::stages::force_pass::pass::*;
    pub use super::stages::summation_density::{number_density, summation_density};
    pub use super::terms::artificial_stress::artificial_stress_tensor;
}

pub use stages::health_check::{DT_COLLAPSE, MAX_ENERGY_GROWTH};
pub use stages::kick_drift::MAX_LOG_DENSITY_STEP;
pub use stages::neighbours::H_HEADROOM;

use crate::boundary::WallState;
use crate::diagnostics::EnergyRecord;
use crate::error::SimError;
use crate::material::StrengthModel;
use crate::math::Real;
use crate::neighbors::NeighbourList;
use crate::particles::Particles;
use crate::plan::{Plan, Stage};
use crate::scenario::Scenario;
use last_good::LastGood;
use stages::force_pass::pass::RowEnd;
use stages::StepCtx;
use state::{Constants, HalfStep, Neighbours, Powers, Rates, Records};

/// Cumulative accounts carried from step to step (J).
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Accounts {
    /// Plastic work (paper Eq. 4).
    pub plastic_work: Real,
    /// Viscous dissipation.
    pub viscous_dissipation: Real,
    /// Work done on the wall.
    pub wall_work: Real,
}

/// Wall-clock seconds spent in each part of the step (for performance reports; not part of the
/// physics, so not compared between runs).
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct StageTimers {
    /// Neighbour-list checks and rebuilds (cell-grid or kd-tree build and queries, ghost
    /// selection).
    pub neighbours: f64,
    /// EOS, predicted radial return, damage and ghost refresh.
    pub eos_and_ghosts: f64,
    /// The fused pair pass (with the artificial stress and the summation density).
    pub force_pass: f64,
    /// Repulsive walls.
    pub rates: f64,
    /// Time step, kicks, drift, smoothing length, radial return, health check and energy
    /// accounts.
    pub integrate: f64,
}

/// The run's clock: where it is in simulated time and steps.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Clock {
    /// Simulated time (s).
    pub time: Real,
    /// Steps taken.
    pub step: u64,
    /// The last time step (s).
    pub dt: Real,
    /// The first time step (s).
    pub dt_initial: Real,
    /// The particle that set the last CFL step.
    pub dt_particle: Option<usize>,
}

/// What the run has cost so far (for reports; not part of the physics).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Counters {
    /// Neighbour pairs evaluated in all passes.
    pub pair_interactions: u64,
    /// Neighbour-list rebuilds.
    pub rebuilds: u64,
    /// Time spent per stage.
    pub timers: StageTimers,
}

/// A running simulation: its state, grouped into named parts, and the loop over its plan.
///
/// The public fields are the run's identity (`scenario`, `plan`), its particle fields
/// (`particles`), its [`Clock`], its accounts and records (`accounts`, `history`, `probes`) and
/// its [`Counters`] (pairs, rebuilds, stage timers), read
/// by the writers, the command line and the Python bindings. The rest is private, in parts:
/// the rates (which hold the half-step state during a step), what lives only inside a step, the
/// neighbour lists, the run's constants, the powers of the last evaluation, the measures'
/// reference states.
pub struct Solver {
    /// The scenario.
    pub scenario: Scenario,
    /// Its plan: the stages a step runs, in order.
    pub plan: Plan,
    /// Particle fields.
    pub particles: Particles,
    /// Simulated time, steps and time step.
    pub clock: Clock,
    /// Cumulative accounts.
    pub accounts: Accounts,
    /// Energy history.
    pub history: Vec<EnergyRecord>,
    /// Velocity probes, recorded with the energy history (`crate::probe`).
    pub probes: Vec<crate::probe::ProbeState>,
    /// Pairs evaluated, rebuilds and time per stage.
    pub counters: Counters,
    walls: Vec<WallState>,
    neighbours: Neighbours,
    consts: Constants,
    rates: Rates,
    half_step: HalfStep,
    power: Powers,
    records: Records,
    /// The state at the start of the step being taken, for [`Solver::restore_last_good`]
    /// (`None` when switched off with [`Solver::set_keep_last_good`]).
    last_good: Option<Box<LastGood>>,
    /// Damage constants, flaws and the undamaged pressure (scenes with a damage model only).
    damage: Option<damage::DamageState>,
    /// The stages the last step (or the initial evaluation) executed, in order.
    trace: Vec<Stage>,
    /// The other ranks of a run on several processes (`None`: one process; `crate::ranks`).
    ranks: Option<crate::ranks::Ranks>,
}

impl Solver {
    /// Build the particles, walls and neighbour lists, and evaluate the initial rates.
    pub fn new(scenario: Scenario) -> Solver {
        Solver::new_with(scenario, None, false)
    }

    /// [`Solver::new`] for a run on several ranks: `exchange` connects this process to the
    /// others, each of which builds its solver from the same scenario (docs/parallel.md). Every
    /// rank then holds the same state, bit for bit, after every step. With one rank this is
    /// [`Solver::new`].
    pub fn new_on_ranks(scenario: Scenario, exchange: Box<dyn crate::ranks::Exchange>) -> Solver {
        let exchange = (exchange.size() > 1).then_some(exchange);
        Solver::new_with(scenario, exchange, false)
    }

    /// [`Solver::new_on_ranks`] with the halo decomposition from the start
    /// ([`Solver::set_halo_decomposition`]): each rank lays out only its share of the rows (the
    /// even cut; every row when the run has fewer rows than ranks), and the first neighbour
    /// lists, the initial evaluation and everything after hold only this rank's own rows and
    /// their halo, so that no rank holds the whole run's state (docs/parallel.md, "The halo
    /// decomposition", item 5). The same bits as [`Solver::new_on_ranks`] followed by
    /// `set_halo_decomposition(true)`, and as one process.
    pub fn new_on_ranks_with_halos(scenario: Scenario, exchange: Box<dyn crate::ranks::Exchange>) -> Solver {
        let exchange = (exchange.size() > 1).then_some(exchange);
        Solver::new_with(scenario, exchange, true)
    }

    fn new_with(scenario: Scenario, exchange: Option<Box<dyn crate::ranks::Exchange>>, halo: bool) -> Solver {
        // With halos from the setup each rank lays out only its share of the rows, when every
        // rank has one.
        let counts = setup::row_counts(&scenario);
        match exchange {
            Some(ex) if halo && counts.iter().sum::<usize>() >= ex.size() => {
                Solver::holding_share(scenario, ex, &counts)
            }
            ex => Solver::new_with_whole(scenario, ex, halo, &counts),
        }
    }

    /// [`Solver::new_with`] laying out every row on this process (the halos, if asked for, taken
    /// at the first rebuild from the whole state); `counts` are the bodies' numbers of particles.
    fn new_with_whole(
        scenario: Scenario,
        exchange: Option<Box<dyn crate::ranks::Exchange>>,
        halo: bool,
        counts: &[usize],
    ) -> Solver {
        let plan = Plan::new(&scenario);
        let (p, h0, _) = setup::build_rows(&scenario, &plan, counts, 0..usize::MAX);
        let damage = damage::DamageState::new(&scenario, &p);
        let walls: Vec<WallState> = scenario.walls.iter().map(|w| WallState::new(w.clone(), &p.x)).collect();
        let records = setup::records_at_start(&scenario, |b| setup::BodyRows::of(&p, p.body_ranges[b].clone()));
        let probes = crate::probe::start(&scenario.probes, &p);
        let neighbours = Neighbours { skin: stages::verlet_skin::skin_length(&scenario, &h0), ..Default::default() };
        let consts = constants(&scenario, h0);
        let rates = Rates::default();
        let mut s = Solver::assemble(scenario, plan, p, walls, neighbours, consts, rates, records, damage);
        s.probes = probes;
        s.attach_ranks(exchange);
        if let Some(rk) = s.ranks.as_mut().filter(|_| halo) {
            rk.halo = true;
        }
        s.start()
    }

    /// The start of a run laid out: the first neighbour lists, the initial rates and the first
    /// energy record.
    fn start(mut self) -> Solver {
        self.rebuild_neighbours();
        // The rates of the rows held (with halos, this rank's rows only: never the whole run's).
        self.rates = Rates::at_rest(self.particles.n_real, &self.plan);
        self.initial_evaluation();
        self.record_energy();
        self
    }

    /// A solver of the given state with a fresh clock, accounts and records.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn assemble(
        scenario: Scenario,
        plan: Plan,
        particles: Particles,
        walls: Vec<WallState>,
        neighbours: Neighbours,
        consts: Constants,
        rates: Rates,
        records: Records,
        damage: Option<damage::DamageState>,
    ) -> Solver {
        Solver {
            consts,
            scenario,
            plan,
            particles,
            clock: Clock::default(),
            accounts: Accounts::default(),
            history: Vec::new(),
            probes: Vec::new(),
            counters: Counters::default(),
            walls,
            neighbours,
            rates,
            half_step: HalfStep::default(),
            power: Powers::default(),
            records,
            last_good: Some(Box::default()),
            damage,
            trace: Vec::new(),
            ranks: None,
        }
    }

    /// Connect this solver to the other ranks of a run (`None`: one process). Each rank lists
    /// only its own rows (the rebuild's queries are shared among the ranks instead of repeated on
    /// each); the lists, if already built (a resumed run), are rebuilt on the ranks, which cuts
    /// the rows among them.
    pub(crate) fn attach_ranks(&mut self, exchange: Option<Box<dyn crate::ranks::Exchange>>) {
        self.ranks = exchange.map(crate::ranks::Ranks::new);
        let Some(rk) = self.ranks.as_mut() else { return };
        rk.body_ranges.clone_from(&self.particles.body_ranges);
        rk.laid_out = self.particles.n_real;
        if !self.neighbours.x_build.is_empty() {
            self.lists_from_build_state();
        }
    }

    /// On several ranks: this rank and the row bounds of every rank (`R + 1` of them, rank `r`
    /// owning rows `bounds[r]..bounds[r + 1]` of the real particles), as the last partition cut
    /// them; the same on every rank. `None` in one process (a run on one rank is one process:
    /// [`Solver::new_on_ranks`] keeps no ranks then) and before the first partition.
    /// The outputs that every rank writes for its own rows (snapshot pieces) use these bounds;
    /// they index the rows by global id, so while the ranks hold halos
    /// ([`Solver::holds_halo_only`]) gather the rows first ([`Solver::replicate`]).
    pub fn rank_rows(&self) -> Option<(usize, &[usize])> {
        let r = self.ranks.as_ref()?;
        let n = self.n_particles();
        (r.bounds.len() == r.exchange.size() + 1 && r.bounds.last() == Some(&n))
            .then(|| (r.exchange.rank(), r.bounds.as_slice()))
    }

    /// The communication of a run on several ranks so far (`None` in one process).
    pub fn exchange_stats(&self) -> Option<crate::ranks::ExchangeStats> {
        self.ranks.as_ref().map(|r| r.stats())
    }

    /// The evaluation that starts a run: the plan's evaluation stages
    /// ([`Plan::evaluation_range`]), their rates stored at once.
    fn initial_evaluation(&mut self) {
        self.trace.clear();
        let mut ctx = StepCtx::initial();
        for k in self.plan.evaluation_range() {
            let stage = self.plan.stages[k];
            self.run_stage(stage, &mut ctx).expect("the evaluation stages do not fail");
        }
        self.commit_rates();
    }

    /// Advance one step: run the plan's stages in order. On error the state is that of the failed
    /// step; the state before it can be restored with [`Solver::restore_last_good`].
    pub fn step(&mut self) -> Result<(), SimError> {
        let ended = self.ranks.as_ref().is_some_and(|rk| rk.ended);
        assert!(!ended, "no step after the end of a run on ranks (Solver::end_steps, Solver::gather_on_first_rank)");
        self.save_last_good();
        self.trace.clear();
        let mut ctx = StepCtx::initial();
        ctx.old_power = (self.power.viscous, self.power.wall);
        for k in 0..self.plan.stages.len() {
            let stage = self.plan.stages[k];
            self.run_stage(stage, &mut ctx)?;
        }
        Ok(())
    }

    /// The stages the last step executed, in order (after [`Solver::new`], those of the initial
    /// evaluation). A step that failed shows the stages up to the one that failed.
    pub fn executed_stages(&self) -> &[Stage] {
        &self.trace
    }

    /// Run until `end_time` (or `max_steps`), calling `progress` after every step; `progress`
    /// returns `false` to stop early.
    pub fn run(&mut self, mut progress: impl FnMut(&Solver) -> bool) -> Result<(), SimError> {
        while !self.finished() {
            self.step()?;
            if !progress(self) {
                break;
            }
        }
        Ok(())
    }

    /// True once the end time or the step limit is reached.
    pub fn finished(&self) -> bool {
        self.clock.time >= self.scenario.end_time * (1.0 - 1e-12)
            || self.scenario.max_steps.is_some_and(|m| self.clock.step >= m)
    }

    /// Number of real particles.
    pub fn n_particles(&self) -> usize {
        match self.ranks.as_ref().and_then(|rk| rk.layout.as_ref()) {
            Some(l) => l.n_global,
            None => self.particles.n_real,
        }
    }

    /// Repulsive wall particles, all walls together.
    pub fn n_repulsive_particles(&self) -> usize {
        self.walls.iter().map(|w| w.repulsive_points.len()).sum()
    }

    /// The current neighbour lists.
    pub fn neighbour_list(&self) -> &NeighbourList {
        &self.neighbours.nl
    }

    /// Run the fused pair pass alone on the current state and return the number of pair
    /// interactions it evaluated (for benchmarks; the rates it leaves are not assembled). The
    /// artificial stress it reads, when on, is built first, as in a step.
    pub fn pair_pass(&mut self) -> u64 {
        if self.plan.artificial_stress.is_some() {
            self.artificial_stress_stage();
        }
        self.force_pass(RowEnd::SumsOnly).pairs
    }

    /// Rebuild the neighbour lists now (ghost selection included), whether stale or not (for
    /// benchmarks; a run rebuilds only when the Verlet skin is used up).
    pub fn force_rebuild(&mut self) {
        self.rebuild_neighbours();
    }
}

/// Continuity densities are kept above this fraction of the material's reference density (a
/// particle that has flown apart from its neighbours would otherwise thin out without bound).
pub const DENSITY_FLOOR_FRACTION: Real = 1e-4;

/// The run's constants from the scenario and the initial smoothing lengths.
pub(crate) fn constants(sc: &Scenario, h0: Vec<Real>) -> Constants {
    let strength = |b: &crate::scenario::Body| sc.materials[b.material].strength.as_ref();
    Constants {
        h0,
        // Shear modulus of each body's material (0 for a fluid).
        body_shear: sc.bodies.iter().map(|b| strength(b).map_or(0.0, |s| s.shear_modulus())).collect(),
        // Density floor of each body (`DENSITY_FLOOR_FRACTION rho0`).
        rho_floor: sc.bodies.iter().map(|b| DENSITY_FLOOR_FRACTION * sc.materials[b.material].rho0()).collect(),
        // Melting temperature of each body's strength model: molten material has no shear
        // stiffness, and its longitudinal wave speed is the bulk one (time_step.rs).
        t_melt: sc.bodies.iter().map(|b| strength(b).and_then(|s| s.melt_temperature())).collect(),
        volume0_number0: Vec::new(),
    }
}

#[cfg(test)]
mod tests;
