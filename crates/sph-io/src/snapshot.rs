//! HDF5 snapshots of the particle state, one file per output time (`snap_00000.h5`, ...), and the
//! XDMF file `snapshots.xdmf` beside them that makes the series one time-dependent data set in
//! ParaView. The layout is documented in `docs/output.md`.
//!
//! Every file is written under a temporary name (`*.partial`) and renamed when complete, so a run
//! killed at any moment leaves only whole snapshots, and an XDMF that lists exactly the snapshots
//! written so far.

mod read;
mod write;

pub use read::{read_header, read_snapshot, Column, Header, Snapshot};

use crate::error::{Error, Result};
use crate::xdmf;
use sph_core::solver::Solver;
use sph_core::Real;
use std::path::{Path, PathBuf};
use write::write_snapshot;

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

/// The index in a snapshot file name `snap_NNNNN.h5`, if it is one.
pub fn snapshot_index(name: &str) -> Option<usize> {
    let digits = name.strip_prefix("snap_")?.strip_suffix(".h5")?;
    if digits.len() >= 5 && digits.bytes().all(|b| b.is_ascii_digit()) {
        digits.parse().ok()
    } else {
        None
    }
}

/// The snapshot files of a directory, in index order.
pub fn list_snapshots(dir: &Path) -> Result<Vec<PathBuf>> {
    let mut found: Vec<(usize, PathBuf)> = Vec::new();
    for entry in std::fs::read_dir(dir).map_err(Error::io(dir))? {
        let entry = entry.map_err(Error::io(dir))?;
        let name = entry.file_name();
        if let Some(k) = name.to_str().and_then(snapshot_index) {
            found.push((k, entry.path()));
        }
    }
    found.sort();
    Ok(found.into_iter().map(|(_, p)| p).collect())
}

/// What the XDMF needs to know about one written snapshot.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Entry {
    pub file: String,
    pub time: f64,
    pub step: u64,
    pub n: usize,
    pub fields: Vec<&'static FieldInfo>,
}

/// Writes numbered HDF5 snapshots of a run and keeps `snapshots.xdmf` up to date.
///
/// With an interval (`[output] every`), [`SnapshotWriter::maybe_write`] writes the state at
/// `t = 0` and then after the first step that reaches each multiple of the interval;
/// [`SnapshotWriter::finish`] writes the final state (unless that step is already written) and the
/// XDMF. Without an interval only the final state is written.
#[derive(Debug)]
pub struct SnapshotWriter {
    dir: PathBuf,
    every: Option<Real>,
    next_k: u64,
    entries: Vec<Entry>,
}

impl SnapshotWriter {
    /// A writer into `dir` (created if missing), numbering from `snap_00000.h5`; `every` is the
    /// snapshot interval in seconds of simulated time (`None`: only the final state).
    ///
    /// Snapshot files already in `dir` (`snap_NNNNN.h5`, left by an earlier run) are removed, so
    /// that the directory holds one consistent series: whether an earlier run's results may be
    /// replaced is for the caller to decide before it creates the writer.
    pub fn new(dir: impl AsRef<Path>, every: Option<Real>) -> Result<SnapshotWriter> {
        let w = SnapshotWriter::open(dir, every)?;
        for old in list_snapshots(&w.dir)? {
            std::fs::remove_file(&old).map_err(Error::io(&old))?;
        }
        w.write_xdmf()?;
        Ok(w)
    }

    fn open(dir: impl AsRef<Path>, every: Option<Real>) -> Result<SnapshotWriter> {
        let dir = dir.as_ref().to_path_buf();
        std::fs::create_dir_all(&dir).map_err(Error::io(&dir))?;
        // Remove the unfinished snapshot a killed run may have left.
        for entry in std::fs::read_dir(&dir).map_err(Error::io(&dir))? {
            let path = entry.map_err(Error::io(&dir))?.path();
            let name = path.file_name().and_then(|n| n.to_str()).unwrap_or_default();
            if name.strip_suffix(".partial").is_some_and(|n| snapshot_index(n).is_some()) {
                std::fs::remove_file(&path).map_err(Error::io(&path))?;
            }
        }
        Ok(SnapshotWriter { dir, every, next_k: 0, entries: Vec::new() })
    }

    /// A writer that continues the snapshots already in `dir` after a restart from `solver`'s
    /// state: snapshots of steps up to `solver.step` are kept (and listed in the XDMF), later ones
    /// (written by the interrupted run past its last checkpoint) are removed, and the next output
    /// time follows the last kept snapshot.
    pub fn resume(dir: impl AsRef<Path>, every: Option<Real>, solver: &Solver) -> Result<SnapshotWriter> {
        let mut w = SnapshotWriter::open(dir, every)?;
        for (k, path) in list_snapshots(&w.dir)?.into_iter().enumerate() {
            let header = read_header(&path)?;
            let expected = snapshot_name(k);
            let name = path.file_name().and_then(|n| n.to_str()).unwrap_or_default().to_string();
            if header.step > solver.clock.step || name != expected || k != w.entries.len() {
                std::fs::remove_file(&path).map_err(Error::io(&path))?;
                continue;
            }
            let fields = FIELDS.iter().filter(|f| header.fields.contains(&f.name)).collect();
            w.entries.push(Entry { file: name, time: header.time, step: header.step, n: header.n, fields });
        }
        if let Some(last) = w.entries.last() {
            w.advance_past(last.time);
        }
        w.write_xdmf()?;
        Ok(w)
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

    /// Write the solver's current state as the next snapshot and rewrite the XDMF. Writing the same
    /// step twice writes once and returns the same path.
    pub fn write(&mut self, solver: &Solver) -> Result<PathBuf> {
        if let Some(last) = self.entries.last() {
            if last.step == solver.clock.step && last.time == solver.clock.time {
                return Ok(self.dir.join(&last.file));
            }
        }
        let name = snapshot_name(self.entries.len());
        let path = self.dir.join(&name);
        let fields = write_snapshot(&path, solver)?;
        self.entries.push(Entry {
            file: name,
            time: solver.clock.time,
            step: solver.clock.step,
            n: solver.n_particles(),
            fields,
        });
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
        sph_core::output::write_atomic(&path, xdmf::document(&self.entries).as_bytes())?;
        Ok(path)
    }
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
    }
}
