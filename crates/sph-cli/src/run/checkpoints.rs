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
use sph_core::solver::checkpoint::{Checkpoint, CheckpointPart, CheckpointRows, PartHeader};
use sph_core::solver::Solver;
use sph_core::Real;
use std::collections::BTreeMap;
use std::ops::Range;
use std::path::{Path, PathBuf};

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
/// Both are encoded from the solver's columns in place ([`Solver::write_checkpoint_part_to`],
/// [`Solver::write_checkpoint_to`]), no copy of the state taken first.
pub fn write_checkpoint(dir: &Path, s: &Solver) -> anyhow::Result<()> {
    let context = || format!("writing the checkpoint into {}", dir.display());
    match s.rank_rows() {
        Some((rank, _)) => {
            let (path, previous) = (dir.join(part_name(rank, false)), dir.join(part_name(rank, true)));
            if path.exists() {
                std::fs::rename(&path, &previous).with_context(context)?;
            }
            let write = |w: &mut dyn std::io::Write| {
                let written = s.write_checkpoint_part_to(w).expect("a solver on ranks has a part");
                written.map(|_| ())
            };
            output::write_atomic_with(&path, write).with_context(context)
        }
        None => output::write_atomic_with(&dir.join(CHECKPOINT), |w| s.write_checkpoint_to(w)).with_context(context),
    }
}

/// The checkpoint of the run directory `dir` that `--resume` continues (the newest of
/// `checkpoint.bin` and the newest complete set of parts), or the message that says why it
/// cannot be read, naming the file.
pub fn read_checkpoint(dir: &Path) -> Result<Checkpoint, String> {
    match newest(dir)? {
        Newest::Whole(path) => read_whole(&path),
        Newest::Parts(set) => {
            let parts = set.read(0..set.files.len())?;
            Checkpoint::join(parts, &set.origin(0..set.files.len())).map_err(|e| e.to_string())
        }
    }
}

/// Rank `rank`'s rows of that checkpoint on `ranks` ranks ([`CheckpointRows::share`]): read
/// from the parts that hold them alone, or cut from `checkpoint.bin` as it is read.
pub fn read_checkpoint_rows(dir: &Path, ranks: usize, rank: usize) -> Result<CheckpointRows, String> {
    match newest(dir)? {
        Newest::Whole(path) => {
            let ck = read_whole(&path)?;
            let n = ck.n_particles();
            Ok(CheckpointRows::of_whole(ck, CheckpointRows::share(n, ranks, rank)))
        }
        Newest::Parts(set) => {
            let share = CheckpointRows::share(set.files[0].1.n_real, ranks, rank);
            let rows: Vec<_> = set.files.iter().map(|f| f.1.rows.clone()).collect();
            let read = CheckpointRows::parts_holding(&rows, &share);
            let parts = set.read(read.clone())?;
            CheckpointRows::join(parts, share, &set.origin(read)).map_err(|e| e.to_string())
        }
    }
}

/// The newest checkpoint of a run directory.
enum Newest {
    Whole(PathBuf),
    Parts(Parts),
}

/// The newest of `checkpoint.bin` and the newest complete set of parts, from their headers.
fn newest(dir: &Path) -> Result<Newest, String> {
    let path = dir.join(CHECKPOINT);
    let whole = if path.exists() || part_files(dir).map_or(true, |p| p.is_empty()) {
        let mut file = open(&path, "checkpoint")?;
        Some(Checkpoint::read_header(&mut file, &path.display().to_string()).map_err(|e| e.to_string())?.step)
    } else {
        None
    };
    match (whole, newest_parts(dir)?) {
        (Some(w), Some(p)) if w >= p.step() => Ok(Newest::Whole(path)),
        (_, Some(p)) => Ok(Newest::Parts(p)),
        (Some(_), None) => Ok(Newest::Whole(path)),
        (None, None) => Err(format!(
            "{}: no complete set of checkpoint parts ({})",
            dir.display(),
            part_files(dir).unwrap_or_default().join(", ")
        )),
    }
}

fn open(path: &Path, what: &str) -> Result<std::io::BufReader<std::fs::File>, String> {
    let file = std::fs::File::open(path).map_err(|e| format!("{}: cannot read the {what}: {e}", path.display()))?;
    Ok(std::io::BufReader::new(file))
}

fn read_whole(path: &Path) -> Result<Checkpoint, String> {
    let bytes = std::fs::read(path).map_err(|e| format!("{}: cannot read the checkpoint: {e}", path.display()))?;
    Checkpoint::from_bytes(&bytes, &path.display().to_string()).map_err(|e| e.to_string())
}

/// A complete set of checkpoint parts: their files and headers, in rank order.
struct Parts {
    dir: PathBuf,
    files: Vec<(String, PartHeader)>,
}

impl Parts {
    fn step(&self) -> u64 {
        self.files[0].1.ck.step
    }

    /// The parts `which` (rank order), read whole.
    fn read(&self, which: Range<usize>) -> Result<Vec<CheckpointPart>, String> {
        let read = |(name, _): &(String, PartHeader)| {
            let path = self.dir.join(name);
            let origin = path.display().to_string();
            let bytes = std::fs::read(&path).map_err(|e| format!("{origin}: cannot read the checkpoint part: {e}"))?;
            CheckpointPart::from_bytes(&bytes, &origin).map_err(|e| e.to_string())
        };
        self.files[which].iter().map(read).collect()
    }

    /// The files `which` for messages: the directory and their names.
    fn origin(&self, which: Range<usize>) -> String {
        let names: Vec<&str> = self.files[which].iter().map(|f| f.0.as_str()).collect();
        format!("{} ({})", self.dir.display(), names.join(", "))
    }
}

/// The newest step at which every rank's part is in `dir` (newest or previous file), from the
/// parts' headers alone.
fn newest_parts(dir: &Path) -> Result<Option<Parts>, String> {
    let names = part_files(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let mut by_step: BTreeMap<u64, BTreeMap<usize, (String, PartHeader)>> = BTreeMap::new();
    for name in names {
        let path = dir.join(&name);
        let mut file = open(&path, "checkpoint part")?;
        let header = CheckpointPart::read_header(&mut file, &path.display().to_string()).map_err(|e| e.to_string())?;
        by_step.entry(header.ck.step).or_default().insert(header.piece, (name, header));
    }
    for (_, set) in by_step.into_iter().rev() {
        let pieces = set.values().next().map_or(0, |p| p.1.pieces);
        if set.len() == pieces && set.keys().copied().eq(0..pieces) {
            return Ok(Some(Parts { dir: dir.to_path_buf(), files: set.into_values().collect() }));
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

    /// A rank reads only the parts that hold its share of the rows: with three parts of a
    /// checkpoint in a directory, the third cut short at its end, rank 0 of 3 reads its
    /// rows and rank 2 of 3, whose rows the third part holds, is refused naming that file, as is
    /// the whole checkpoint; an older complete set beside them is not chosen.
    #[test]
    fn a_rank_reads_only_the_parts_that_hold_its_rows() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios/taylor/case07_iron.toml");
        let mut sc = sph_core::scenario::parse_scenario_file(std::path::Path::new(path)).expect("scenario");
        sc.max_steps = Some(2);
        let mut s = Solver::new(sc);
        let dir = std::env::temp_dir().join(format!("sph-parts-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("a directory");
        s.run(|s| s.clock.step < 1).expect("one step");
        let n = s.n_particles();
        let bounds = [0, n / 3, 2 * n / 3, n];
        for r in 0..3 {
            let bytes = s.checkpoint().part(&bounds, r).to_bytes();
            std::fs::write(dir.join(part_name(r, true)), bytes).expect("an older part");
        }
        s.run(|_| true).expect("one more step");
        for r in 0..3 {
            let bytes = s.checkpoint().part(&bounds, r).to_bytes();
            let keep = if r == 2 { bytes.len() - 100 } else { bytes.len() };
            std::fs::write(dir.join(part_name(r, false)), &bytes[..keep]).expect("a part");
        }
        let rows = read_checkpoint_rows(&dir, 3, 0).expect("rank 0's rows");
        assert_eq!((rows.rows(), rows.step(), rows.n_global()), (0..n / 3, 2, n));
        let e = read_checkpoint_rows(&dir, 3, 2).expect_err("rank 2 reads the third part");
        assert!(e.contains("checkpoint_r0002.bin"), "{e}");
        let e = read_checkpoint(&dir).expect_err("the whole reads every part");
        assert!(e.contains("checkpoint_r0002.bin"), "{e}");
        std::fs::remove_dir_all(&dir).expect("removed");
    }
}
