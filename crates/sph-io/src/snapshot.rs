//! HDF5 snapshots of the particle state, one file per output time (`snap_00000.h5`, ...), and the
//! XDMF file `snapshots.xdmf` beside them that makes the series one time-dependent data set in
//! ParaView. The layout is documented in `docs/output.md`.
//!
//! Every file is written under a temporary name (`*.partial`) and renamed when complete, so a run
//! killed at any moment leaves only whole snapshots, and an XDMF that lists exactly the snapshots
//! written so far.

use crate::error::{Error, Result};
use crate::xdmf;
use hdf5::file::LibraryVersion;
use hdf5::types::VarLenUnicode;
use sph_core::fields::Values;
use sph_core::solver::Solver;
use sph_core::Real;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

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
            if header.step > solver.step || name != expected || k != w.entries.len() {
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
            Some(every) => solver.time >= self.next_k as Real * every - 1e-9 * every,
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
            if last.step == solver.step && last.time == solver.time {
                return Ok(self.dir.join(&last.file));
            }
        }
        let name = snapshot_name(self.entries.len());
        let path = self.dir.join(&name);
        let fields = write_snapshot(&path, solver)?;
        self.entries.push(Entry { file: name, time: solver.time, step: solver.step, n: solver.n_particles(), fields });
        self.advance_past(solver.time);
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

fn partial_name(path: &Path) -> PathBuf {
    let mut s = path.as_os_str().to_owned();
    s.push(".partial");
    PathBuf::from(s)
}

fn varlen(path: &Path, s: &str) -> Result<VarLenUnicode> {
    s.replace('\0', " ")
        .parse::<VarLenUnicode>()
        .map_err(|e| Error::format(path, format!("text not storable in HDF5: {e}")))
}

fn string_attr(path: &Path, loc: &hdf5::Location, name: &str, value: &str) -> Result<()> {
    let v = varlen(path, value)?;
    loc.new_attr::<VarLenUnicode>().shape(()).create(name).and_then(|a| a.write_scalar(&v)).map_err(Error::hdf5(path))
}

fn string_dataset(path: &Path, g: &hdf5::Group, name: &str, value: &str) -> Result<()> {
    let v = varlen(path, value)?;
    g.new_dataset::<VarLenUnicode>().shape(()).create(name).and_then(|d| d.write_scalar(&v)).map_err(Error::hdf5(path))
}

fn string_list(path: &Path, g: &hdf5::Group, name: &str, values: &[String]) -> Result<()> {
    let v = values.iter().map(|s| varlen(path, s)).collect::<Result<Vec<_>>>()?;
    g.new_dataset_builder().with_data(v.as_slice()).create(name).map(|_| ()).map_err(Error::hdf5(path))
}

/// The per-particle columns of the solver's real rows, flattened row-major: every field of the
/// table that the scene has, in table order.
fn columns(solver: &Solver) -> Vec<(&'static FieldInfo, Column)> {
    let (p, sc) = (&solver.particles, &solver.scenario);
    let column = |v: Values| match v {
        Values::Scalar(v) => Column::F64 { data: v.to_vec(), components: 1 },
        Values::Vector(v) => Column::F64 { data: v.iter().flat_map(|x| [x.x, x.y, x.z]).collect(), components: 3 },
        Values::SymTensor(s) => {
            Column::F64 { data: s.iter().flat_map(|t| [t.xx, t.yy, t.zz, t.xy, t.xz, t.yz]).collect(), components: 6 }
        }
        Values::Index(v) => Column::U32(v.into_owned()),
    };
    FIELDS.iter().filter_map(|f| sph_core::fields::values(f.id, p, sc).map(|v| (f, column(v)))).collect()
}

/// Write one snapshot of `solver` to `path` (through `path.partial`, renamed when complete);
/// returns the fields written.
pub(crate) fn write_snapshot(path: &Path, solver: &Solver) -> Result<Vec<&'static FieldInfo>> {
    let tmp = partial_name(path);
    let fields = {
        let h = Error::hdf5(path);
        // Objects in the HDF5 1.8 format, so that older readers (ParaView, VisIt, h5py) open it.
        let file = hdf5::File::with_options()
            .with_fapl(|p| p.libver_bounds(LibraryVersion::Earliest, LibraryVersion::V18))
            .create(&tmp)
            .map_err(h)?;
        let n = solver.n_particles();
        file.new_attr::<f64>()
            .shape(())
            .create("time")
            .and_then(|a| a.write_scalar(&solver.time))
            .map_err(Error::hdf5(path))?;
        file.new_attr::<u64>()
            .shape(())
            .create("step")
            .and_then(|a| a.write_scalar(&solver.step))
            .map_err(Error::hdf5(path))?;
        file.new_attr::<u64>()
            .shape(())
            .create("n_particles")
            .and_then(|a| a.write_scalar(&(n as u64)))
            .map_err(Error::hdf5(path))?;
        string_attr(path, &file, "time_units", "s")?;
        let mut fields = Vec::new();
        for (info, col) in columns(solver) {
            let ds = match &col {
                Column::F64 { data, components } => {
                    let b = file.new_dataset::<f64>();
                    let ds = if *components == 1 {
                        b.shape([n]).create(info.name)
                    } else {
                        b.shape([n, *components]).create(info.name)
                    };
                    ds.and_then(|d| d.write_raw(data.as_slice()).map(|_| d))
                }
                Column::U32(data) => file
                    .new_dataset::<u32>()
                    .shape([n])
                    .create(info.name)
                    .and_then(|d| d.write_raw(data.as_slice()).map(|_| d)),
            }
            .map_err(Error::hdf5(path))?;
            string_attr(path, &ds, "units", info.unit)?;
            if info.name == "deviatoric_stress" {
                string_attr(path, &ds, "components", &STRESS_COMPONENTS.join(" "))?;
            }
            fields.push(info);
        }
        // The vertex list 0..N-1 of the XDMF polyvertex topology (ParaView's Xdmf3 readers make
        // no cells without it).
        let vertices: Vec<u32> = (0..n as u32).collect();
        let ds = file
            .new_dataset::<u32>()
            .shape([n])
            .create(CONNECTIVITY)
            .and_then(|d| d.write_raw(vertices.as_slice()).map(|_| d))
            .map_err(Error::hdf5(path))?;
        string_attr(path, &ds, "description", "vertex list 0..N-1 of the XDMF polyvertex topology")?;
        let meta = file.create_group("meta").map_err(Error::hdf5(path))?;
        let sc = &solver.scenario;
        string_dataset(path, &meta, "scenario", &sc.source)?;
        string_dataset(path, &meta, "scenario_file", &sc.file)?;
        string_dataset(path, &meta, "scenario_name", &sc.name)?;
        string_dataset(path, &meta, "plan", &format!("{}", solver.plan))?;
        string_dataset(path, &meta, "code_version", sph_core::VERSION)?;
        string_dataset(path, &meta, "units", &units())?;
        string_list(path, &meta, "body_names", &sc.bodies.iter().map(|b| b.name.clone()).collect::<Vec<_>>())?;
        string_list(path, &meta, "material_names", &sc.materials.iter().map(|m| m.name.clone()).collect::<Vec<_>>())?;
        let body_material: Vec<u32> = sc.bodies.iter().map(|b| b.material as u32).collect();
        meta.new_dataset_builder()
            .with_data(body_material.as_slice())
            .create("body_material")
            .map_err(Error::hdf5(path))?;
        file.close().map_err(Error::hdf5(path))?;
        fields
    };
    std::fs::rename(&tmp, path).map_err(Error::io(path))?;
    Ok(fields)
}

/// One per-particle column read back from a snapshot.
#[derive(Clone, Debug, PartialEq)]
pub enum Column {
    /// Floating-point values, `components` per particle, row-major.
    F64 {
        /// The values.
        data: Vec<f64>,
        /// Values per particle.
        components: usize,
    },
    /// Integer values, one per particle.
    U32(Vec<u32>),
}

/// A snapshot read back from its HDF5 file.
#[derive(Clone, Debug, PartialEq)]
pub struct Snapshot {
    /// The file.
    pub path: PathBuf,
    /// Simulated time (s).
    pub time: f64,
    /// Step count.
    pub step: u64,
    /// Number of particles.
    pub n: usize,
    /// Per-particle columns by dataset name.
    pub columns: BTreeMap<String, Column>,
    /// Scenario name.
    pub scenario_name: String,
    /// Body names, indexed by `body_id`.
    pub body_names: Vec<String>,
    /// Material names, indexed by `material_id`.
    pub material_names: Vec<String>,
    /// Code version that wrote the file.
    pub code_version: String,
}

impl Snapshot {
    /// A floating-point column and its components per particle.
    pub fn f64(&self, name: &str) -> Option<(&[f64], usize)> {
        match self.columns.get(name) {
            Some(Column::F64 { data, components }) => Some((data.as_slice(), *components)),
            _ => None,
        }
    }
    /// An integer column.
    pub fn u32(&self, name: &str) -> Option<&[u32]> {
        match self.columns.get(name) {
            Some(Column::U32(data)) => Some(data.as_slice()),
            _ => None,
        }
    }
    /// Positions (m), `[x, y, z]` per particle.
    pub fn positions(&self) -> Vec<[f64; 3]> {
        let (d, _) = self.f64("position").expect("a read snapshot has positions");
        d.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect()
    }
}

/// The attributes of a snapshot file, without its data.
#[derive(Clone, Debug, PartialEq)]
pub struct Header {
    /// Simulated time (s).
    pub time: f64,
    /// Step count.
    pub step: u64,
    /// Number of particles.
    pub n: usize,
    /// Names of the per-particle datasets present.
    pub fields: Vec<&'static str>,
}

fn open(path: &Path) -> Result<hdf5::File> {
    if !path.exists() {
        return Err(Error::Io { path: path.display().to_string(), source: std::io::ErrorKind::NotFound.into() });
    }
    hdf5::File::open(path).map_err(Error::hdf5(path))
}

fn header_of(path: &Path, file: &hdf5::File) -> Result<Header> {
    let h = Error::hdf5(path);
    let time = file.attr("time").and_then(|a| a.read_scalar::<f64>()).map_err(h)?;
    let step = file.attr("step").and_then(|a| a.read_scalar::<u64>()).map_err(Error::hdf5(path))?;
    let pos = file.dataset("position").map_err(Error::hdf5(path))?;
    let n = pos.shape().first().copied().unwrap_or(0);
    let fields = FIELDS.iter().filter(|f| file.link_exists(f.name)).map(|f| f.name).collect();
    Ok(Header { time, step, n, fields })
}

/// Read the time, step, particle count and field names of a snapshot.
pub fn read_header(path: &Path) -> Result<Header> {
    let file = open(path)?;
    header_of(path, &file)
}

fn read_string(path: &Path, g: &hdf5::Group, name: &str) -> Result<String> {
    g.dataset(name)
        .and_then(|d| d.read_scalar::<VarLenUnicode>())
        .map(|s| s.as_str().to_string())
        .map_err(Error::hdf5(path))
}

fn read_strings(path: &Path, g: &hdf5::Group, name: &str) -> Result<Vec<String>> {
    g.dataset(name)
        .and_then(|d| d.read_raw::<VarLenUnicode>())
        .map(|v| v.iter().map(|s| s.as_str().to_string()).collect())
        .map_err(Error::hdf5(path))
}

/// Read a whole snapshot, checking that every dataset has one row per particle.
pub fn read_snapshot(path: &Path) -> Result<Snapshot> {
    let file = open(path)?;
    let header = header_of(path, &file)?;
    let n = header.n;
    let mut columns = BTreeMap::new();
    for info in FIELDS {
        if !file.link_exists(info.name) {
            if info.optional() {
                continue;
            }
            return Err(Error::format(path, format!("no dataset `{}`", info.name)));
        }
        let ds = file.dataset(info.name).map_err(Error::hdf5(path))?;
        let c = info.components();
        let want: Vec<usize> = if c == 1 { vec![n] } else { vec![n, c] };
        if ds.shape() != want {
            return Err(Error::format(
                path,
                format!("dataset `{}` has shape {:?}, expected {:?}", info.name, ds.shape(), want),
            ));
        }
        let col = match info.kind {
            Kind::F64 => Column::F64 { data: ds.read_raw::<f64>().map_err(Error::hdf5(path))?, components: c },
            Kind::U32 => Column::U32(ds.read_raw::<u32>().map_err(Error::hdf5(path))?),
        };
        columns.insert(info.name.to_string(), col);
    }
    let meta = file.group("meta").map_err(Error::hdf5(path))?;
    Ok(Snapshot {
        path: path.to_path_buf(),
        time: header.time,
        step: header.step,
        n,
        columns,
        scenario_name: read_string(path, &meta, "scenario_name")?,
        body_names: read_strings(path, &meta, "body_names")?,
        material_names: read_strings(path, &meta, "material_names")?,
        code_version: read_string(path, &meta, "code_version")?,
    })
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
