//! Checkpoint and restart: the whole evolving state of a [`Solver`], so that a run resumed from a
//! checkpoint ends with the same bits as an uninterrupted one. Everything derived (plan, walls'
//! trees, neighbour lists) is rebuilt from the stored state exactly as the running solver had it.

use super::state::{Neighbours, Powers, Rates, Records};
use super::{Accounts, Solver, StageTimers};
use crate::boundary::WallState;
use crate::diagnostics::{EnergyRecord, ImpactFrame, TaylorExtent};
use crate::error::ConfigError;
use crate::math::{Mat3, Real, Sym3, Vec3};
use crate::neighbors::NeighbourList;
use crate::particles::Particles;
use crate::plan::Plan;
use crate::probe::ProbeState;
use crate::scenario::{parse_scenario, Scenario, Wall};
use serde::{Deserialize, Serialize};
use std::ops::Range;

mod encode;
mod header;
mod parts;
mod rows;

pub use header::{CheckpointHeader, PartHeader};
pub use parts::CheckpointPart;
use parts::{cut, particle_rows};
pub use rows::CheckpointRows;

/// Format version of [`Checkpoint`]; a mismatch is refused rather than misread. Format 2 dropped
/// the continuity rate (only its logarithmic form is used) and stores `divv` and `balsara` only
/// for scenes with artificial heat and the Balsara switch (empty otherwise). Format 3 added the
/// velocity probes (their particle sets and records). Format 4 added the smoothing tensors of
/// anisotropic smoothing (a column of the particles, empty otherwise) and their rate. Format 5
/// added the lagged velocity gradient of the viscosity's limited reconstruction (empty otherwise).
pub const CHECKPOINT_FORMAT: u32 = 5;

/// The serialisable state of a run.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Checkpoint {
    /// [`CHECKPOINT_FORMAT`].
    pub format: u32,
    /// Code version that wrote it.
    pub code_version: String,
    /// The scenario text.
    pub scenario_source: String,
    /// The scenario's file name.
    pub scenario_file: String,
    /// Simulated time (s).
    pub time: Real,
    /// Steps taken.
    pub step: u64,
    particles: Particles,
    walls: Vec<Wall>,
    x_build: Vec<Vec3>,
    h_build: Vec<Real>,
    h0: Vec<Real>,
    a: Vec<Vec3>,
    dlnrho: Vec<Real>,
    de: Vec<Real>,
    ds: Vec<Sym3>,
    edot_eff: Vec<Real>,
    divv: Vec<Real>,
    balsara: Vec<Real>,
    tensor_rate: Vec<Mat3>,
    grad_v: Vec<Mat3>,
    volume0_number0: Vec<Real>,
    viscous_power: Real,
    wall_power: Real,
    repulsive_potential: Real,
    dt: Real,
    dt_initial: Real,
    accounts: Accounts,
    history: Vec<EnergyRecord>,
    probes: Vec<ProbeState>,
    next_record: Real,
    pair_interactions: u64,
    rebuilds: u64,
    initial_taylor: Option<TaylorExtent>,
    impact_frame: Option<ImpactFrame>,
    timers: StageTimers,
}

impl Checkpoint {
    /// Encode (bincode).
    pub fn to_bytes(&self) -> Vec<u8> {
        bincode::serialize(self).expect("a checkpoint always serialises")
    }

    /// Encode into `w` as it goes, the bytes of [`Checkpoint::to_bytes`] without holding them
    /// all in memory (a whole checkpoint of the 1e6 cube is 294 MB).
    pub fn write_to(&self, w: &mut dyn std::io::Write) -> std::io::Result<()> {
        serialize_into(w, self)
    }

    /// Real particles of the run.
    pub fn n_particles(&self) -> usize {
        self.particles.n_real
    }

    /// Decode, refusing other formats. `origin` names the file in the error.
    pub fn from_bytes(bytes: &[u8], origin: &str) -> Result<Checkpoint, ConfigError> {
        let err = |message: String| ConfigError { file: origin.to_string(), line: None, key: None, message };
        let ck: Checkpoint =
            bincode::deserialize(bytes).map_err(|e| err(format!("not a readable sph checkpoint: {e}")))?;
        if ck.format != CHECKPOINT_FORMAT {
            return Err(err(format!("checkpoint format {} is not the supported {}", ck.format, CHECKPOINT_FORMAT)));
        }
        Ok(ck)
    }
}

impl Solver {
    /// Capture the evolving state.
    pub fn checkpoint(&self) -> Checkpoint {
        self.checkpoint_rows(&(0..self.particles.n_real), true)
    }

    /// The evolving state with, of every per-particle column, only the real rows `rows` (and the
    /// ghost rows after them when `tail`), each column copied once: a rank's part costs a copy of
    /// its part's rows, not of every row it holds.
    fn checkpoint_rows(&self, rows: &Range<usize>, tail: bool) -> Checkpoint {
        let (nb, r, n) = (&self.neighbours, &self.rates, self.particles.n_real);
        let col = |v: &[Real]| cut(v, rows, n, tail);
        Checkpoint {
            format: CHECKPOINT_FORMAT,
            code_version: crate::VERSION.to_string(),
            scenario_source: self.scenario.source.clone(),
            scenario_file: self.scenario.file.clone(),
            time: self.clock.time,
            step: self.clock.step,
            particles: particle_rows(&self.particles, rows, tail),
            walls: self.walls.iter().map(|w| w.wall.clone()).collect(),
            x_build: cut(&nb.x_build, rows, n, tail),
            h_build: col(&nb.h_build),
            h0: col(&self.consts.h0),
            a: cut(&r.a, rows, n, tail),
            dlnrho: col(&r.dlnrho),
            de: col(&r.de),
            ds: cut(&r.ds, rows, n, tail),
            edot_eff: col(&r.edot_eff),
            divv: col(&r.divv),
            balsara: col(&r.balsara),
            tensor_rate: cut(&r.tensor_rate, rows, n, tail),
            grad_v: cut(&r.grad_v, rows, n, tail),
            volume0_number0: col(&self.consts.volume0_number0),
            viscous_power: self.power.viscous,
            wall_power: self.power.wall,
            repulsive_potential: self.power.repulsive_potential,
            dt: self.clock.dt,
            dt_initial: self.clock.dt_initial,
            accounts: self.accounts,
            history: self.history.clone(),
            probes: self.probes.clone(),
            next_record: self.records.next_record,
            pair_interactions: self.counters.pair_interactions,
            rebuilds: self.counters.rebuilds,
            initial_taylor: self.records.initial_taylor,
            impact_frame: self.records.impact_frame,
            timers: self.counters.timers,
        }
    }

    /// Continue a run from a checkpoint. The scenario is re-read from the text stored in it.
    pub fn from_checkpoint(ck: Checkpoint) -> Result<Solver, ConfigError> {
        let scenario: Scenario = parse_scenario(&ck.scenario_source, &ck.scenario_file)?;
        Ok(Self::restore(scenario, ck))
    }

    /// [`Solver::from_checkpoint`] for a run on several ranks: every rank restores the same
    /// checkpoint (which holds the whole state: the state is replicated, docs/parallel.md) and
    /// `exchange` connects it to the others, so that the resumed run has the bits of a serial
    /// resume on any number of ranks, whatever number wrote the checkpoint. With one rank this is
    /// [`Solver::from_checkpoint`].
    pub fn from_checkpoint_on_ranks(
        ck: Checkpoint,
        exchange: Box<dyn crate::ranks::Exchange>,
    ) -> Result<Solver, ConfigError> {
        let mut s = Self::from_checkpoint(ck)?;
        s.attach_ranks((exchange.size() > 1).then_some(exchange));
        Ok(s)
    }

    /// Continue a run from a checkpoint with an already resolved scenario (custom bodies).
    pub fn restore(scenario: Scenario, ck: Checkpoint) -> Solver {
        let skin = super::stages::verlet_skin::skin_length(&scenario, &ck.h0);
        let damage = super::damage::DamageState::new(&scenario, &ck.particles);
        let mut s = Self::restore_state(scenario, ck, skin, damage);
        s.select_ghosts_from_build_state();
        s.lists_from_build_state();
        s
    }

    /// The solver of the checkpoint's state, with the Verlet skin and the damage state given
    /// (which read every row's smoothing length and mass), without lists or ghost rows.
    fn restore_state(
        scenario: Scenario,
        ck: Checkpoint,
        skin: Real,
        damage: Option<super::damage::DamageState>,
    ) -> Solver {
        let plan = Plan::new(&scenario);
        let walls: Vec<WallState> = ck.walls.into_iter().map(|w| WallState::new(w, &[])).collect();
        let neighbours = Neighbours { nl: NeighbourList::default(), x_build: ck.x_build, h_build: ck.h_build, skin };
        let mut consts = super::constants(&scenario, ck.h0);
        consts.volume0_number0 = ck.volume0_number0;
        let rates = Rates {
            a: ck.a,
            de: ck.de,
            dlnrho: ck.dlnrho,
            ds: ck.ds,
            edot_eff: ck.edot_eff,
            divv: ck.divv,
            balsara: ck.balsara,
            balsara_next: Vec::new(),
            tensor_rate: ck.tensor_rate,
            grad_v: ck.grad_v,
            grad_v_next: Vec::new(),
        };
        let records =
            Records { initial_taylor: ck.initial_taylor, impact_frame: ck.impact_frame, next_record: ck.next_record };
        let mut s = Solver::assemble(scenario, plan, ck.particles, walls, neighbours, consts, rates, records, damage);
        s.power =
            Powers { viscous: ck.viscous_power, wall: ck.wall_power, repulsive_potential: ck.repulsive_potential };
        (s.clock.time, s.clock.step, s.clock.dt, s.clock.dt_initial) = (ck.time, ck.step, ck.dt, ck.dt_initial);
        (s.accounts, s.history, s.probes) = (ck.accounts, ck.history, ck.probes);
        (s.counters.pair_interactions, s.counters.rebuilds, s.counters.timers) =
            (ck.pair_interactions, ck.rebuilds, ck.timers);
        s
    }

    /// This rank's part of the checkpoint on several ranks (`None` in one process and before
    /// the first cut): cut from the whole state ([`Checkpoint::part`]), or, while the ranks hold
    /// halos, from this rank's own rows alone ([`Checkpoint::local_part`]), nothing gathered.
    pub fn checkpoint_part(&self) -> Option<CheckpointPart> {
        let (rank, bounds) = self.rank_rows()?;
        let rk = self.ranks.as_ref()?;
        Some(match rk.layout.as_ref() {
            None => self.checkpoint_rows(&(bounds[rank]..bounds[rank + 1]), rank == 0).into_part(bounds, rank),
            Some(l) => self.checkpoint_rows(&l.own, false).into_local_part(bounds, rank, rk.body_ranges.clone()),
        })
    }

    /// A checkpoint joined from the parts of ranks holding halos has no ghost rows: select them
    /// again from the build state, as the last rebuild did (the same rule,
    /// `boundary::select_ghosts_at`, on the same positions and smoothing lengths), and refresh
    /// them from their parents. No stage reads a ghost row before the next step's ghost stage
    /// refreshes it again, so the resumed run keeps the bits. A checkpoint with ghost rows, or of
    /// a scene without ghosts, is left as it is.
    fn select_ghosts_from_build_state(&mut self) {
        if !self.plan.ghosts || !self.particles.ghost_of.is_empty() {
            return;
        }
        let (support, skin) = (self.list_support(), self.neighbours.skin);
        let nb = &self.neighbours;
        let ghosts = crate::boundary::select_ghosts_at(&self.walls, &nb.x_build, |i| support * nb.h_build[i] + skin);
        self.particles.set_ghosts(ghosts);
        crate::boundary::refresh_ghosts(&self.walls, &mut self.particles);
    }
}

/// bincode's encoding of `value` into `w`, its errors as I/O errors (a checkpoint itself always
/// serialises; what can fail is the writer).
fn serialize_into(w: &mut dyn std::io::Write, value: &impl serde::Serialize) -> std::io::Result<()> {
    bincode::serialize_into(w, value).map_err(|e| match *e {
        bincode::ErrorKind::Io(e) => e,
        other => std::io::Error::other(other.to_string()),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The checkpoint as a copy of every per-particle column, whole (what `checkpoint` took
    /// before it copied rows).
    fn whole_copy(s: &Solver) -> Checkpoint {
        let (nb, r, c) = (&s.neighbours, &s.rates, &s.consts);
        Checkpoint {
            particles: s.particles.clone(),
            x_build: nb.x_build.clone(),
            h_build: nb.h_build.clone(),
            h0: c.h0.clone(),
            a: r.a.clone(),
            dlnrho: r.dlnrho.clone(),
            de: r.de.clone(),
            ds: r.ds.clone(),
            edot_eff: r.edot_eff.clone(),
            divv: r.divv.clone(),
            balsara: r.balsara.clone(),
            tensor_rate: r.tensor_rate.clone(),
            grad_v: r.grad_v.clone(),
            volume0_number0: c.volume0_number0.clone(),
            ..s.checkpoint()
        }
    }

    /// A rank's checkpoint part copied from its part's rows alone (`Solver::checkpoint_part`) has
    /// the bytes of the part cut from a copy of every row it holds (`Checkpoint::part`,
    /// `Checkpoint::local_part`), and the whole checkpoint is a copy of every column: the iron
    /// Taylor bar (strength, ghost rows at its foot) after a rebuild, on 2 thread ranks holding
    /// every row and holding halos.
    #[test]
    fn a_part_copied_from_its_rows_is_the_part_cut_from_a_whole_copy() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios/taylor/case07_iron.toml");
        let mut sc = parse_scenario(&std::fs::read_to_string(path).expect("scenario"), path).expect("scenario");
        sc.max_steps = Some(25);
        for halos in [false, true] {
            let same = std::thread::scope(|scope| {
                let ranks = crate::ranks::Threads::group(2).into_iter().map(|ex| {
                    let sc = sc.clone();
                    scope.spawn(move || {
                        let mut s = if halos {
                            Solver::new_on_ranks_with_halos(sc, Box::new(ex))
                        } else {
                            Solver::new_on_ranks(sc, Box::new(ex))
                        };
                        s.run(|_| true).expect("run on ranks");
                        let (rank, bounds) = s.rank_rows().expect("two ranks");
                        let bounds = bounds.to_vec();
                        let cut = match s.ranks.as_ref().and_then(|rk| rk.layout.as_ref().map(|l| (l.own.clone(), rk)))
                        {
                            Some((own, rk)) => s.checkpoint().local_part(&own, &bounds, rank, rk.body_ranges.clone()),
                            None => s.checkpoint().part(&bounds, rank),
                        };
                        let copied = s.checkpoint_part().expect("two ranks").to_bytes();
                        let whole = s.checkpoint().to_bytes();
                        let mut encoded = Vec::new();
                        let piece = s.write_checkpoint_part_to(&mut encoded).expect("a part").expect("written");
                        let mut encoded_whole = Vec::new();
                        s.write_checkpoint_to(&mut encoded_whole).expect("written");
                        let whole_ok = whole == whole_copy(&s).to_bytes() && encoded_whole == whole;
                        (
                            s.holds_halo_only() == halos && whole_ok,
                            s.particles.n_ghost(),
                            copied == cut.to_bytes() && encoded == copied && piece == rank,
                        )
                    })
                });
                ranks.collect::<Vec<_>>().into_iter().map(|r| r.join().expect("rank thread")).collect::<Vec<_>>()
            });
            assert!(same.iter().any(|r| r.1 > 0), "halos {halos}: no ghost rows on any rank");
            for (rank, (mode, _, bytes)) in same.iter().enumerate() {
                assert!(
                    mode,
                    "halos {halos}, rank {rank}: not the mode asked, or the checkpoint is not a copy of every column \
                     (or its encoding in place differs)"
                );
                assert!(
                    bytes,
                    "halos {halos}, rank {rank}: the part copied from its rows, or encoded in place, differs from the part cut"
                );
            }
        }
    }
}
