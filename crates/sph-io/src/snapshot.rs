//! HDF5 snapshots of the particle state, one file per output time (`snap_00000.h5`, ...), and the
//! XDMF file `snapshots.xdmf` beside them that makes the series one time-dependent data set in
//! ParaView. The layout is documented in `docs/output.md`.
//!
//! Every file is written under a temporary name (`*.partial`) and renamed when complete, so a run
//! killed at any moment leaves only whole snapshots, and an XDMF that lists exactly the snapshots
//! written so far.
//!
//! A run on several ranks writes each snapshot in pieces, one per rank, each holding the rows
//! that rank owns (`snap_NNNNN_rRRRR.h5`, with their global ids in `/particle_id`), and rank 0
//! writes the XDMF, which makes each snapshot a spatial collection of its pieces: ParaView opens
//! one time series as for one process. [`read_snapshot`] reads a snapshot in pieces whole.

mod read;
mod write;

pub use read::{read_header, read_snapshot, snapshot_files, Column, Header, Snapshot};

use crate::error::{Error, Result};
use crate::xdmf;
use sph_core::solver::Solver;
use sph_core::Real;
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use write::{write_snapshot, Part};

/// Name of the XDMF file written beside the snapshots.
pub const XDMF_NAME: &str = "snapshots.xdmf";

/// Units of every quantity in a snapshot, as stored in `/meta/units`.
pub fn units() -> String {
    sph_core::fields::units_line()
}

/// One per-particle dataset of a snapshot: a row of the field table of `sph-core`.
pub use sph_core::fields::Field as FieldInfo;
/// Storage type of a per-particle dataset.
pub use sph_core::fields::Kind;
/// Every per-particle dataset a snapshot can hold, in file order: the output rows of the field
/// table `sph_core::fields::FIELDS`.
pub use sph_core::fields::OUTPUT_FIELDS as FIELDS;

/// Name of the dataset holding the vertex list `0..N-1` of the XDMF polyvertex topology.
pub const CONNECTIVITY: &str = "connectivity";

/// Name of the dataset of a snapshot piece holding the global id of each of its rows.
pub const PARTICLE_ID: &str = "particle_id";

/// Component order of the deviatoric stress dataset.
pub const STRESS_COMPONENTS: [&str; 6] = ["xx", "yy", "zz", "xy", "xz", "yz"];

/// Look a field up by name.
pub fn field_info(name: &str) -> Option<&'static FieldInfo> {
    FIELDS.iter().find(|f| f.name == name)
}

/// The file name of snapshot number `index`.
pub fn snapshot_name(index: usize) -> String {
    format!("snap_{index:05}.h5")
}

/// The file name of rank `rank`'s piece of snapshot number `index` (a run on several ranks).
pub fn piece_name(index: usize, rank: usize) -> String {
    format!("snap_{index:05}_r{rank:04}.h5")
}

fn digits(s: &str, at_least: usize) -> Option<usize> {
    (s.len() >= at_least && s.bytes().all(|b| b.is_ascii_digit())).then(|| s.parse().ok()).flatten()
}

/// The snapshot index of a file name, and the rank of a piece: `snap_NNNNN.h5` or
/// `snap_NNNNN_rRRRR.h5`.
pub(crate) fn parse_name(name: &str) -> Option<(usize, Option<usize>)> {
    let stem = name.strip_prefix("snap_")?.strip_suffix(".h5")?;
    match stem.split_once("_r") {
        Some((index, rank)) => Some((digits(index, 5)?, Some(digits(rank, 4)?))),
        None => Some((digits(stem, 5)?, None)),
    }
}

/// The index in a snapshot file name `snap_NNNNN.h5`, if it is one.
pub fn snapshot_index(name: &str) -> Option<usize> {
    match parse_name(name)? {
        (k, None) => Some(k),
        (_, Some(_)) => None,
    }
}

/// Every snapshot file of a directory, pieces included, with its index and piece rank.
fn snapshot_entries(dir: &Path) -> Result<Vec<(usize, Option<usize>, PathBuf)>> {
    let mut found = Vec::new();
    for entry in std::fs::read_dir(dir).map_err(Error::io(dir))? {
        let entry = entry.map_err(Error::io(dir))?;
        if let Some((k, rank)) = entry.file_name().to_str().and_then(parse_name) {
            found.push((k, rank, entry.path()));
        }
    }
    found.sort();
    Ok(found)
}

/// The snapshots of a directory, in index order: one file per snapshot, the snapshot itself or,
/// for a snapshot written in pieces, its first piece ([`read_snapshot`] reads all of them).
pub fn list_snapshots(dir: &Path) -> Result<Vec<PathBuf>> {
    Ok(snapshot_entries(dir)?.into_iter().filter(|e| matches!(e.1, None | Some(0))).map(|e| e.2).collect())
}

/// What the XDMF needs to know about one written snapshot: its files (one, or one piece per
/// rank) and their particle counts.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Entry {
    pub files: Files,
    pub time: f64,
    pub step: u64,
    pub fields: Vec<&'static FieldInfo>,
}

/// Writes numbered HDF5 snapshots of a run and keeps `snapshots.xdmf` up to date.
///
/// With an interval (`[output] every`), [`SnapshotWriter::maybe_write`] writes the state at
/// `t = 0` and then after the first step that reaches each multiple of the interval;
/// [`SnapshotWriter::finish`] writes the final state (unless that step is already written) and the
/// XDMF. Without an interval only the final state is written.
///
/// On several ranks every rank has a writer ([`SnapshotWriter::on_rank`]) and writes its own
/// rows' piece of each snapshot at the same steps; rank 0 also writes the XDMF and is the one
/// that removes an earlier run's snapshots, which it must have done before the other ranks write.
#[derive(Debug)]
pub struct SnapshotWriter {
    dir: PathBuf,
    every: Option<Real>,
    next_k: u64,
    entries: Vec<Entry>,
    rank: usize,
}

impl SnapshotWriter {
    /// A writer into `dir` (created if missing), numbering from `snap_00000.h5`; `every` is the
    /// snapshot interval in seconds of simulated time (`None`: only the final state).
    ///
    /// Snapshot files already in `dir` (`snap_NNNNN.h5` and pieces, left by an earlier run) are
    /// removed, so that the directory holds one consistent series: whether an earlier run's
    /// results may be replaced is for the caller to decide before it creates the writer.
    pub fn new(dir: impl AsRef<Path>, every: Option<Real>) -> Result<SnapshotWriter> {
        let w = SnapshotWriter::open(dir, every, 0)?;
        for (_, _, old) in snapshot_entries(&w.dir)? {
            std::fs::remove_file(&old).map_err(Error::io(&old))?;
        }
        w.write_xdmf()?;
        Ok(w)
    }

    /// The writer of rank `rank` of a run on several ranks: rank 0's is [`SnapshotWriter::new`]
    /// (or [`SnapshotWriter::resume`] with `resumed`); another rank's removes nothing and, when
    /// `resumed`, continues after the snapshots that rank 0's writer kept (create it after that).
    pub fn on_rank(
        dir: impl AsRef<Path>,
        every: Option<Real>,
        rank: usize,
        resumed: bool,
        solver: &Solver,
    ) -> Result<SnapshotWriter> {
        match (rank, resumed) {
            (0, false) => SnapshotWriter::new(dir, every),
            (0, true) => SnapshotWriter::resume(dir, every, solver),
            _ => {
                let dir = dir.as_ref().to_path_buf();
                std::fs::create_dir_all(&dir).map_err(Error::io(&dir))?;
                let mut w = SnapshotWriter { dir, every, next_k: 0, entries: Vec::new(), rank };
                if resumed {
                    w.entries = kept_entries(&w.dir, solver)?.0;
                    w.advance_to_entries();
                }
                Ok(w)
            }
        }
    }

    fn open(dir: impl AsRef<Path>, every: Option<Real>, rank: usize) -> Result<SnapshotWriter> {
        let dir = dir.as_ref().to_path_buf();
        std::fs::create_dir_all(&dir).map_err(Error::io(&dir))?;
        // Remove the unfinished snapshot a killed run may have left.
        for entry in std::fs::read_dir(&dir).map_err(Error::io(&dir))? {
            let path = entry.map_err(Error::io(&dir))?.path();
            let name = path.file_name().and_then(|n| n.to_str()).unwrap_or_default();
            if name.strip_suffix(".partial").is_some_and(|n| parse_name(n).is_some()) {
                std::fs::remove_file(&path).map_err(Error::io(&path))?;
            }
        }
        Ok(SnapshotWriter { dir, every, next_k: 0, entries: Vec::new(), rank })
    }

    /// A writer that continues the snapshots already in `dir` after a restart from `solver`'s
    /// state: snapshots of steps up to `solver.step` are kept (and listed in the XDMF), later ones
    /// (written by the interrupted run past its last checkpoint) are removed, as are snapshots
    /// missing a piece, and the next output time follows the last kept snapshot.
    pub fn resume(dir: impl AsRef<Path>, every: Option<Real>, solver: &Solver) -> Result<SnapshotWriter> {
        let mut w = SnapshotWriter::open(dir, every, 0)?;
        let (entries, keep) = kept_entries(&w.dir, solver)?;
        for (_, _, path) in snapshot_entries(&w.dir)? {
            if !path.file_name().and_then(|n| n.to_str()).is_some_and(|n| keep.contains(n)) {
                std::fs::remove_file(&path).map_err(Error::io(&path))?;
            }
        }
        w.entries = entries;
        w.advance_to_entries();
        w.write_xdmf()?;
        Ok(w)
    }

    fn advance_to_entries(&mut self) {
        if let Some(last) = self.entries.last() {
            self.advance_past(last.time);
        }
    }

    /// The output directory.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// Number of snapshots written (or kept on resume).
    pub fn len(&self) -> usize {
        self.entries.len()
    }

    /// True when no snapshot has been written yet.
    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }

    /// Times (s) of the snapshots written so far.
    pub fn times(&self) -> Vec<f64> {
        self.entries.iter().map(|e| e.time).collect()
    }

    /// The next output time (s), when an interval is set.
    pub fn next_time(&self) -> Option<Real> {
        self.every.map(|e| self.next_k as Real * e)
    }

    /// True when the solver's time has reached the next output time.
    pub fn due(&self, solver: &Solver) -> bool {
        match self.every {
            Some(every) => solver.clock.time >= self.next_k as Real * every - 1e-9 * every,
            None => false,
        }
    }

    fn advance_past(&mut self, time: Real) {
        if let Some(every) = self.every {
            while self.next_k as Real * every - 1e-9 * every <= time {
                self.next_k += 1;
            }
        }
    }

    /// Write a snapshot if the solver has reached the next output time (see [`SnapshotWriter`]).
    pub fn maybe_write(&mut self, solver: &Solver) -> Result<Option<PathBuf>> {
        if self.due(solver) {
            self.write(solver).map(Some)
        } else {
            Ok(None)
        }
    }

    /// Write the solver's current state as the next snapshot (this rank's piece of it, on several
    /// ranks) and rewrite the XDMF. Writing the same step twice writes once and returns the same
    /// path.
    pub fn write(&mut self, solver: &Solver) -> Result<PathBuf> {
        if let Some(last) = self.entries.last() {
            if last.step == solver.clock.step && last.time == solver.clock.time {
                return Ok(self.dir.join(&last.files[0].0));
            }
        }
        let index = self.entries.len();
        let (files, mine) = layout(index, solver, self.rank);
        let fields = match &mine {
            Some((name, part)) => write_snapshot(&self.dir.join(name), solver, part)?,
            None => Vec::new(),
        };
        let path = self.dir.join(mine.map_or_else(|| files[0].0.clone(), |m| m.0));
        self.entries.push(Entry { files, time: solver.clock.time, step: solver.clock.step, fields });
        self.advance_past(solver.clock.time);
        self.write_xdmf()?;
        Ok(path)
    }

    /// Write the final state (unless this step is already written) and the XDMF; returns the path
    /// of the XDMF.
    pub fn finish(&mut self, solver: &Solver) -> Result<PathBuf> {
        self.write(solver)?;
        self.write_xdmf()
    }

    fn write_xdmf(&self) -> Result<PathBuf> {
        let path = self.dir.join(XDMF_NAME);
        if self.rank == 0 {
            sph_core::output::write_atomic(&path, xdmf::document(&self.entries).as_bytes())?;
        }
        Ok(path)
    }
}

/// A snapshot's files with their particle counts.
type Files = Vec<(String, usize)>;

/// The files of snapshot `index` of `solver`'s state, and the one this rank writes (its name and
/// rows): one file written by rank 0 in one process, one piece per rank on several.
fn layout(index: usize, solver: &Solver, rank: usize) -> (Files, Option<(String, Part)>) {
    match solver.own_piece() {
        Some((own, bounds, rows)) => {
            debug_assert_eq!(own, rank, "the writer's rank is the solver's");
            let ranks = bounds.len() - 1;
            let files = (0..ranks).map(|r| (piece_name(index, r), bounds[r + 1] - bounds[r])).collect();
            let part = Part { rows, first_id: bounds[own], piece: Some((own, ranks)) };
            (files, Some((piece_name(index, own), part)))
        }
        None => {
            let name = snapshot_name(index);
            let mine = (rank == 0).then(|| (name.clone(), Part::whole(solver)));
            (vec![(name, solver.n_particles())], mine)
        }
    }
}

/// The snapshots of `dir` that a run resumed from `solver`'s state keeps: those numbered from 0
/// without a gap, of steps up to the solver's, with every piece present; and the names of their
/// files.
fn kept_entries(dir: &Path, solver: &Solver) -> Result<(Vec<Entry>, BTreeSet<String>)> {
    let (mut entries, mut keep) = (Vec::new(), BTreeSet::new());
    for (k, path) in list_snapshots(dir)?.into_iter().enumerate() {
        let header = read_header(&path)?;
        let name = path.file_name().and_then(|n| n.to_str()).unwrap_or_default();
        let files: Vec<String> = if header.pieces > 1 {
            (0..header.pieces).map(|r| piece_name(k, r)).collect()
        } else {
            vec![snapshot_name(k)]
        };
        if header.step > solver.clock.step || name != files[0] || !files.iter().all(|f| dir.join(f).exists()) {
            break;
        }
        let mut counted = Vec::new();
        for f in files {
            let n = if counted.is_empty() { header.n } else { read_header(&dir.join(&f))?.n };
            counted.push((f, n));
        }
        keep.extend(counted.iter().map(|f| f.0.clone()));
        let fields = FIELDS.iter().filter(|f| header.fields.contains(&f.name)).collect();
        entries.push(Entry { files: counted, time: header.time, step: header.step, fields });
    }
    Ok((entries, keep))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn snapshot_names_round_trip() {
        assert_eq!(snapshot_name(7), "snap_00007.h5");
        assert_eq!(snapshot_index("snap_00007.h5"), Some(7));
        assert_eq!(snapshot_index("snap_123456.h5"), Some(123456));
        assert_eq!(snapshot_index("snap_0007.h5"), None);
        assert_eq!(snapshot_index("snap_00007.h5.partial"), None);
        assert_eq!(snapshot_index("snapshots.xdmf"), None);
        // Pieces of a run on several ranks: not whole snapshots, but named by index and rank.
        assert_eq!(piece_name(7, 2), "snap_00007_r0002.h5");
        assert_eq!(snapshot_index("snap_00007_r0002.h5"), None);
        assert_eq!(parse_name("snap_00007_r0002.h5"), Some((7, Some(2))));
        assert_eq!(parse_name("snap_00007.h5"), Some((7, None)));
        assert_eq!(parse_name("snap_00007_r02.h5"), None);
        assert_eq!(parse_name("snap_00007_r0002.h5.partial"), None);
    }
}
