//! The checkpoints of a run directory: `checkpoint.bin` written by one process, or on several
//! ranks one part per rank (`checkpoint_rRRRR.bin`, each rank's own rows, docs/parallel.md),
//! from which `sph run --resume` continues on any number of ranks.
//!
//! Every file is written under a temporary name and renamed when complete. A rank's new part
//! first moves its previous one aside (`checkpoint_rRRRR.previous.bin`), so that a run killed
//! while the ranks write their parts still leaves one complete set: resuming takes the newest
//! step for which every part is there (and `checkpoint.bin`, if newer).

use anyhow::Context;
use sph_core::output;
use sph_core::solver::checkpoint::{Checkpoint, CheckpointPart};
use sph_core::solver::Solver;
use sph_core::Real;
use std::collections::BTreeMap;
use std::path::Path;

/// Name of the checkpoint file of a run in one process.
pub const CHECKPOINT: &str = "checkpoint.bin";

/// Name of rank `rank`'s checkpoint part (`previous`: the one before the newest).
pub fn part_name(rank: usize, previous: bool) -> String {
    format!("checkpoint_r{rank:04}{}.bin", if previous { ".previous" } else { "" })
}

/// The rank of a checkpoint part's file name, if it is one.
fn part_rank(name: &str) -> Option<usize> {
    let stem = name.strip_prefix("checkpoint_r")?.strip_suffix(".bin")?;
    let digits = stem.strip_suffix(".previous").unwrap_or(stem);
    (digits.len() == 4 && digits.bytes().all(|b| b.is_ascii_digit())).then(|| digits.parse().ok()).flatten()
}

/// True when `dir` holds a checkpoint (whole or in parts).
pub fn holds_checkpoint(dir: &Path) -> bool {
    dir.join(CHECKPOINT).exists() || part_files(dir).is_ok_and(|p| !p.is_empty())
}

fn part_files(dir: &Path) -> std::io::Result<Vec<String>> {
    let mut names = Vec::new();
    for entry in std::fs::read_dir(dir)? {
        if let Some(name) = entry?.file_name().to_str().filter(|n| part_rank(n).is_some()) {
            names.push(name.to_string());
        }
    }
    names.sort();
    Ok(names)
}

/// Write `s`'s checkpoint into `dir`: `checkpoint.bin` in one process; on several ranks this
/// rank's part (its previous part kept aside until the new one is complete).
pub fn write_checkpoint(dir: &Path, s: &Solver) -> anyhow::Result<()> {
    let context = || format!("writing the checkpoint into {}", dir.display());
    match s.checkpoint_part() {
        Some(part) => {
            let rank = part.piece;
            let (path, previous) = (dir.join(part_name(rank, false)), dir.join(part_name(rank, true)));
            if path.exists() {
                std::fs::rename(&path, &previous).with_context(context)?;
            }
            output::write_atomic_with(&path, |w| part.write_to(w)).with_context(context)
        }
        None => output::write_atomic_with(&dir.join(CHECKPOINT), |w| s.checkpoint().write_to(w)).with_context(context),
    }
}

/// The checkpoint of the run directory `dir` that `--resume` continues (the newest of
/// `checkpoint.bin` and the newest complete set of parts), or the message that says why it
/// cannot be read, naming the file.
pub fn read_checkpoint(dir: &Path) -> Result<Checkpoint, String> {
    let path = dir.join(CHECKPOINT);
    let whole = match std::fs::read(&path) {
        Ok(bytes) => Some(Checkpoint::from_bytes(&bytes, &path.display().to_string()).map_err(|e| e.to_string())?),
        Err(e) if path.exists() || part_files(dir).map_or(true, |p| p.is_empty()) => {
            return Err(format!("{}: cannot read the checkpoint: {e}", path.display()))
        }
        Err(_) => None,
    };
    let parts = newest_parts(dir)?;
    match (whole, parts) {
        (Some(w), Some(p)) if w.step >= p.step() => Ok(w),
        (_, Some(p)) => Checkpoint::join(p.parts, &p.origin).map_err(|e| e.to_string()),
        (Some(w), None) => Ok(w),
        (None, None) => Err(format!(
            "{}: no complete set of checkpoint parts ({})",
            dir.display(),
            part_files(dir).unwrap_or_default().join(", ")
        )),
    }
}

/// A complete set of checkpoint parts and the files it came from (for messages).
struct Parts {
    parts: Vec<CheckpointPart>,
    origin: String,
}

impl Parts {
    fn step(&self) -> u64 {
        self.parts[0].step()
    }
}

/// The newest step at which every rank's part is in `dir` (newest or previous file).
fn newest_parts(dir: &Path) -> Result<Option<Parts>, String> {
    let names = part_files(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let mut by_step: BTreeMap<u64, BTreeMap<usize, (CheckpointPart, String)>> = BTreeMap::new();
    for name in names {
        let path = dir.join(&name);
        let origin = path.display().to_string();
        let bytes = std::fs::read(&path).map_err(|e| format!("{origin}: cannot read the checkpoint part: {e}"))?;
        let part = CheckpointPart::from_bytes(&bytes, &origin).map_err(|e| e.to_string())?;
        by_step.entry(part.step()).or_default().insert(part.piece, (part, name));
    }
    for (_, set) in by_step.into_iter().rev() {
        let pieces = set.values().next().map_or(0, |p| p.0.pieces);
        if set.len() == pieces && set.keys().copied().eq(0..pieces) {
            let origin =
                format!("{} ({})", dir.display(), set.values().map(|p| p.1.as_str()).collect::<Vec<_>>().join(", "));
            return Ok(Some(Parts { parts: set.into_values().map(|p| p.0).collect(), origin }));
        }
    }
    Ok(None)
}

/// When checkpoints are due: every `every` seconds of simulated time from the solver's time
/// (`None`: a tenth of the end time). The same on every rank.
#[derive(Debug)]
pub struct Schedule {
    every: Real,
    next: Real,
}

impl Schedule {
    /// The schedule of a run starting (or resuming) from `solver`'s time; `every` must be
    /// positive (checked by the callers, whose messages name their option).
    pub fn new(solver: &Solver, every: Option<Real>) -> Schedule {
        let every = every.unwrap_or(solver.scenario.end_time / 10.0);
        Schedule { every, next: (solver.clock.time / every).floor() * every + every }
    }

    /// True when [`Schedule::due`] would be, without moving on.
    pub fn is_due(&self, s: &Solver) -> bool {
        s.clock.time >= self.next && !s.finished()
    }

    /// True when a checkpoint is due after this step (the schedule then moves on); never at the
    /// end of the run, whose outputs are complete.
    pub fn due(&mut self, s: &Solver) -> bool {
        let due = self.is_due(s);
        if due {
            self.next += self.every;
        }
        due
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn part_names_round_trip() {
        assert_eq!(part_name(3, false), "checkpoint_r0003.bin");
        assert_eq!(part_rank(&part_name(3, false)), Some(3));
        assert_eq!(part_rank(&part_name(12, true)), Some(12));
        assert_eq!(part_rank("checkpoint.bin"), None);
        assert_eq!(part_rank("checkpoint_r0003.bin.partial"), None);
    }
}
