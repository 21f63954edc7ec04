//! Reading snapshots back: the header alone, or every dataset with its shape checked; a snapshot
//! written in pieces (one per rank) is read whole, its rows in global-id order.

use super::{parse_name, piece_name, Kind, FIELDS, PARTICLE_ID};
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
    /// Number of particles in this file.
    pub n: usize,
    /// Names of the per-particle datasets present.
    pub fields: Vec<&'static str>,
    /// The files the snapshot is written in: 1, or the number of ranks that wrote it in pieces.
    pub pieces: usize,
    /// Number of particles of the whole snapshot (all pieces).
    pub n_total: usize,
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
    let count = |name: &str| -> Result<Option<usize>> {
        match file.attr(name) {
            Ok(a) => a.read_scalar::<u64>().map(|v| Some(v as usize)).map_err(Error::hdf5(path)),
            Err(_) => Ok(None),
        }
    };
    let pieces = count("pieces")?.unwrap_or(1);
    let n_total = count("n_particles_total")?.unwrap_or(n);
    Ok(Header { time, step, n, fields, pieces, n_total })
}

/// The files of the snapshot that `path` names: itself, or for a snapshot written in pieces
/// every piece (`snap_NNNNN_rRRRR.h5`, rank order) beside it.
pub fn snapshot_files(path: &Path) -> Result<Vec<PathBuf>> {
    let header = read_header(path)?;
    if header.pieces <= 1 {
        return Ok(vec![path.to_path_buf()]);
    }
    let name = path.file_name().and_then(|n| n.to_str()).unwrap_or_default();
    let Some((index, Some(_))) = parse_name(name) else {
        return Err(Error::format(path, "a snapshot piece must be named snap_NNNNN_rRRRR.h5"));
    };
    let dir = path.parent().unwrap_or(Path::new("."));
    Ok((0..header.pieces).map(|r| dir.join(piece_name(index, r))).collect())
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

/// Read a whole snapshot, checking that every dataset has one row per particle. For a snapshot in
/// pieces (`path` any of them), every piece is read and the rows are put in global-id order, so
/// that the result is the snapshot one process would have written.
pub fn read_snapshot(path: &Path) -> Result<Snapshot> {
    let files = snapshot_files(path)?;
    if files.len() == 1 {
        return read_file(path).map(|(s, _)| s);
    }
    let parts = files.iter().map(|f| read_file(f)).collect::<Result<Vec<_>>>()?;
    assemble(path, parts)
}

/// The pieces of one snapshot as one: the columns concatenated, then the rows put in the order
/// of their global ids, which must be every id from 0 once.
fn assemble(path: &Path, parts: Vec<(Snapshot, Option<Vec<u32>>)>) -> Result<Snapshot> {
    let mut ids: Vec<u32> = Vec::new();
    let mut whole = parts[0].0.clone();
    whole.columns.clear();
    for (piece, piece_ids) in &parts {
        if (piece.time, piece.step) != (whole.time, whole.step) || piece.columns.len() != parts[0].0.columns.len() {
            return Err(Error::format(&piece.path, "its pieces disagree (time, step or fields)"));
        }
        let piece_ids = piece_ids.as_ref().ok_or_else(|| Error::format(&piece.path, "a piece without particle_id"))?;
        ids.extend_from_slice(piece_ids);
        for (name, col) in &piece.columns {
            match (whole.columns.entry(name.clone()).or_insert_with(|| empty_like(col)), col) {
                (Column::F64 { data, .. }, Column::F64 { data: d, .. }) => data.extend_from_slice(d),
                (Column::U32(data), Column::U32(d)) => data.extend_from_slice(d),
                _ => return Err(Error::format(&piece.path, format!("dataset `{name}` changes type"))),
            }
        }
    }
    let n = ids.len();
    let mut order: Vec<usize> = vec![usize::MAX; n];
    for (row, &id) in ids.iter().enumerate() {
        match order.get_mut(id as usize) {
            Some(slot) if *slot == usize::MAX => *slot = row,
            _ => return Err(Error::format(path, format!("particle id {id} twice or beyond the {n} particles"))),
        }
    }
    for col in whole.columns.values_mut() {
        *col = match col {
            Column::F64 { data, components } => Column::F64 {
                data: order
                    .iter()
                    .flat_map(|&r| data[r * *components..(r + 1) * *components].iter().copied())
                    .collect(),
                components: *components,
            },
            Column::U32(data) => Column::U32(order.iter().map(|&r| data[r]).collect()),
        };
    }
    whole.n = n;
    whole.path = path.to_path_buf();
    Ok(whole)
}

fn empty_like(col: &Column) -> Column {
    match col {
        Column::F64 { components, .. } => Column::F64 { data: Vec::new(), components: *components },
        Column::U32(_) => Column::U32(Vec::new()),
    }
}

/// One snapshot file, and the global ids of its rows when it is a piece.
fn read_file(path: &Path) -> Result<(Snapshot, Option<Vec<u32>>)> {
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
    let ids = match file.dataset(PARTICLE_ID) {
        Ok(ds) if ds.shape() == [n] => Some(ds.read_raw::<u32>().map_err(Error::hdf5(path))?),
        Ok(_) => return Err(Error::format(path, format!("dataset `{PARTICLE_ID}` does not have {n} rows"))),
        Err(_) => None,
    };
    let meta = file.group("meta").map_err(Error::hdf5(path))?;
    let snapshot = Snapshot {
        path: path.to_path_buf(),
        time: header.time,
        step: header.step,
        n,
        columns,
        scenario_name: read_string(path, &meta, "scenario_name")?,
        body_names: read_strings(path, &meta, "body_names")?,
        material_names: read_strings(path, &meta, "material_names")?,
        code_version: read_string(path, &meta, "code_version")?,
    };
    Ok((snapshot, ids))
}
