//! Reading snapshots back: the header alone, or every dataset with its shape checked.

use super::{Kind, FIELDS};
use crate::error::{Error, Result};
use hdf5::types::VarLenUnicode;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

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
