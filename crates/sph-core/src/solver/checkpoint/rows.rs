//! A rank's rows of a checkpoint, and a run on ranks holding halos resumed from them, so that no
//! rank reads or holds the whole checkpoint (docs/parallel.md, "Checkpoints"). Rank `r` of `R`
//! takes the rows `even_bounds(n, R)[r]..[r + 1]` of the `n` real rows ([`CheckpointRows::share`]),
//! joined from the parts that hold them or cut from a whole checkpoint, and the first rebuild of
//! the halo decomposition moves the rows to the cut and brings every rank its halo, as the
//! rebuilds of a run do (`crate::solver::halo`). The resumed run has the serial resume's bits:
//! that rebuild is the one the ranks made before when they restored the whole checkpoint and
//! switched halos on, only its candidates come from the ranks instead of from the whole state.

use super::{Checkpoint, CheckpointPart};
use crate::error::ConfigError;
use crate::ranks::{even_bounds, max_over_ranks, Exchange, Ranks};
use crate::scenario::parse_scenario;
use crate::solver::halo::setup::{damage_over_ranks, skin_over_ranks};
use crate::solver::{rows, Solver};
use std::ops::Range;

/// The real rows `rows` (global ids) of a checkpoint of `n_global` real rows, without its ghost
/// rows, and its global state (clock, accounts, history, probes, walls) whole.
#[derive(Clone, Debug)]
pub struct CheckpointRows {
    ck: Checkpoint,
    rows: Range<usize>,
    n_global: usize,
}

impl CheckpointRows {
    /// The rows that rank `rank` of `ranks` takes of a checkpoint of `n_global` real rows.
    pub fn share(n_global: usize, ranks: usize, rank: usize) -> Range<usize> {
        let b = even_bounds(n_global, ranks);
        b[rank]..b[rank + 1]
    }

    /// The parts to read for the rows `rows`, as a range of indices into `parts_rows` (every
    /// part's rows in rank order, as their headers give them): those holding any of the rows.
    pub fn parts_holding(parts_rows: &[Range<usize>], rows: &Range<usize>) -> Range<usize> {
        let first = parts_rows.partition_point(|p| p.end <= rows.start);
        let last = parts_rows.partition_point(|p| p.start < rows.end);
        first..last.max(first)
    }

    /// The rows `rows` of a whole checkpoint (the others dropped as they are cut).
    pub fn of_whole(ck: Checkpoint, rows: Range<usize>) -> CheckpointRows {
        let n_global = ck.particles.n_real;
        let mut ck = ck.keep_rows(&rows, false);
        ck.particles.n_real = rows.len();
        ck.particles.ghost_of = Vec::new();
        CheckpointRows { ck, rows, n_global }
    }

    /// The rows `rows` joined from consecutive parts of one checkpoint that hold them (any other
    /// part need not be read); `origin` names the files in the error.
    pub fn join(parts: Vec<CheckpointPart>, rows: Range<usize>, origin: &str) -> Result<CheckpointRows, ConfigError> {
        let n_global = parts.first().map_or(0, |p| p.n_real);
        let ck = Checkpoint::join_rows(parts, rows.clone(), origin)?;
        Ok(CheckpointRows { ck, rows, n_global })
    }

    /// The rows held (global ids).
    pub fn rows(&self) -> Range<usize> {
        self.rows.clone()
    }

    /// Real rows of the whole checkpoint.
    pub fn n_global(&self) -> usize {
        self.n_global
    }

    /// The step of the checkpoint.
    pub fn step(&self) -> u64 {
        self.ck.step
    }
}

impl Solver {
    /// Continue a run on several ranks from this rank's rows of a checkpoint (those of
    /// [`CheckpointRows::share`]), each rank holding only its own rows and their halo from the
    /// start, as [`Solver::new_on_ranks_with_halos`] does for a new run: no rank holds the
    /// checkpoint's other rows. The same bits as a serial resume on any number of ranks,
    /// whatever number wrote the checkpoint. A collective: every rank calls it with its share
    /// (a rank given other rows fails, and so then does every rank). With one rank this is
    /// [`Solver::from_checkpoint`].
    pub fn from_checkpoint_rows_on_ranks(
        ckr: CheckpointRows,
        exchange: Box<dyn Exchange>,
    ) -> Result<Solver, ConfigError> {
        let CheckpointRows { mut ck, rows, n_global } = ckr;
        let size = exchange.size();
        let bounds = even_bounds(n_global, size);
        let scenario = agree_on_share(&*exchange, &ck, &rows, &bounds)?;
        if size == 1 {
            return Ok(Self::restore(scenario, ck));
        }
        let body_ranges = ck.particles.body_ranges.clone();
        let n = rows.len();
        rows::finish_rows(&mut ck.particles, n);
        let skin = skin_over_ranks(&*exchange, &scenario, &ck.h0);
        let damage = damage_over_ranks(&*exchange, &scenario, &body_ranges, &ck.particles.m[..n]);
        let mut s = Self::restore_state(scenario, ck, skin, damage);
        s.ranks = Some(Ranks::holding_share(exchange, rows, bounds, body_ranges));
        s.rebuild_neighbours();
        Ok(s)
    }
}

/// The scenario of the checkpoint, once every rank found its rows to be its share of the even
/// cut `bounds` and the scenario readable (a collective on several ranks: if any rank fails,
/// every rank does, each with its own message or, where it was fine, one naming the others).
fn agree_on_share(
    ex: &dyn Exchange,
    ck: &Checkpoint,
    rows: &Range<usize>,
    bounds: &[usize],
) -> Result<crate::scenario::Scenario, ConfigError> {
    let (size, rank, n_global) = (ex.size(), ex.rank(), bounds[bounds.len() - 1]);
    let refuse = |message: String| ConfigError { file: ck.scenario_file.clone(), line: None, key: None, message };
    let scenario = parse_scenario(&ck.scenario_source, &ck.scenario_file);
    let share = bounds[rank]..bounds[rank + 1];
    let ok = scenario.is_ok() && *rows == share && n_global >= size;
    if size == 1 || max_over_ranks(ex, f64::from(u8::from(!ok))) == 0.0 {
        return scenario;
    }
    Err(match scenario {
        Err(e) => e,
        Ok(_) if n_global < size => refuse(format!("{n_global} particles cannot be shared among {size} ranks")),
        Ok(_) if *rows != share => refuse(format!(
            "rank {rank} of {size} holds rows {}..{} of the checkpoint, not its share {}..{}",
            rows.start, rows.end, share.start, share.end
        )),
        Ok(_) => refuse("another rank could not restore its rows of the checkpoint".into()),
    })
}
