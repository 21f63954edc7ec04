//! Writing one snapshot file: root attributes, one dataset per field of the table, the XDMF
//! vertex list and the `/meta` group. A piece of a snapshot (one rank's rows, docs/output.md)
//! also holds the global ids of its rows (`/particle_id`) and says which piece of how many it is.

use super::{units, Column, FieldInfo, CONNECTIVITY, FIELDS, PARTICLE_ID, STRESS_COMPONENTS};
use crate::error::{Error, Result};
use hdf5::file::LibraryVersion;
use hdf5::types::VarLenUnicode;
use sph_core::fields::Values;
use sph_core::solver::Solver;
use std::ops::Range;
use std::path::{Path, PathBuf};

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

/// The per-particle columns of the solver's real rows `rows`, flattened row-major: every field of
/// the table that the scene has, in table order.
fn columns(solver: &Solver, rows: &Range<usize>) -> Vec<(&'static FieldInfo, Column)> {
    let (p, sc) = (&solver.particles, &solver.scenario);
    let column = |v: Values| match v {
        Values::Scalar(v) => Column::F64 { data: v[rows.clone()].to_vec(), components: 1 },
        Values::Vector(v) => {
            Column::F64 { data: v[rows.clone()].iter().flat_map(|x| [x.x, x.y, x.z]).collect(), components: 3 }
        }
        Values::SymTensor(s) => {
            Column::F64 { data: s[rows.clone()].iter().flat_map(|t| t.components()).collect(), components: 6 }
        }
        Values::Index(v) => Column::U32(v[rows.clone()].to_vec()),
    };
    FIELDS.iter().filter_map(|f| sph_core::fields::values(f.id, p, sc).map(|v| (f, column(v)))).collect()
}

/// Which rows of the solver a file holds: all of them, or piece `piece` of `pieces` (one rank's
/// rows of a run on several ranks): the solver's local rows `rows`, whose global ids start at
/// `first_id` (with the halo decomposition a rank's own rows are not its first local rows).
#[derive(Clone, Debug)]
pub(crate) struct Part {
    pub rows: Range<usize>,
    pub first_id: usize,
    pub piece: Option<(usize, usize)>,
}

impl Part {
    /// Every real row, one file.
    pub fn whole(solver: &Solver) -> Part {
        Part { rows: 0..solver.n_particles(), first_id: 0, piece: None }
    }
}

/// Write one snapshot file of `solver`'s rows `part` to `path` (through `path.partial`, renamed
/// when complete); returns the fields written.
pub(crate) fn write_snapshot(path: &Path, solver: &Solver, part: &Part) -> Result<Vec<&'static FieldInfo>> {
    let tmp = partial_name(path);
    let fields = {
        // Objects in the HDF5 1.8 format, so that older readers (ParaView, VisIt, h5py) open it.
        let file = hdf5::File::with_options()
            .with_fapl(|p| p.libver_bounds(LibraryVersion::Earliest, LibraryVersion::V18))
            .create(&tmp)
            .map_err(Error::hdf5(path))?;
        write_attributes(path, &file, solver, part)?;
        let fields = write_fields(path, &file, solver, &part.rows)?;
        write_connectivity(path, &file, part.rows.len())?;
        if part.piece.is_some() {
            write_ids(path, &file, &(part.first_id..part.first_id + part.rows.len()))?;
        }
        write_meta(path, &file, solver)?;
        file.close().map_err(Error::hdf5(path))?;
        fields
    };
    std::fs::rename(&tmp, path).map_err(Error::io(path))?;
    Ok(fields)
}

fn u64_attr(path: &Path, file: &hdf5::File, name: &str, value: u64) -> Result<()> {
    file.new_attr::<u64>().shape(()).create(name).and_then(|a| a.write_scalar(&value)).map_err(Error::hdf5(path))
}

/// The root attributes: time (s), step, particle count (of the file), time units; for a piece,
/// `piece`, `pieces` and the run's particle count `n_particles_total`.
fn write_attributes(path: &Path, file: &hdf5::File, solver: &Solver, part: &Part) -> Result<()> {
    let n = part.rows.len();
    if let Some((piece, pieces)) = part.piece {
        u64_attr(path, file, "piece", piece as u64)?;
        u64_attr(path, file, "pieces", pieces as u64)?;
        u64_attr(path, file, "n_particles_total", solver.n_particles() as u64)?;
    }
    file.new_attr::<f64>()
        .shape(())
        .create("time")
        .and_then(|a| a.write_scalar(&solver.clock.time))
        .map_err(Error::hdf5(path))?;
    u64_attr(path, file, "step", solver.clock.step)?;
    u64_attr(path, file, "n_particles", n as u64)?;
    string_attr(path, file, "time_units", "s")
}

/// One dataset per field of the table that the scene has, each with its `units` attribute.
fn write_fields(
    path: &Path,
    file: &hdf5::File,
    solver: &Solver,
    rows: &Range<usize>,
) -> Result<Vec<&'static FieldInfo>> {
    let n = rows.len();
    let mut fields = Vec::new();
    for (info, col) in columns(solver, rows) {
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
    Ok(fields)
}

/// The vertex list 0..N-1 of the XDMF polyvertex topology (ParaView's Xdmf3 readers make no
/// cells without it).
fn write_connectivity(path: &Path, file: &hdf5::File, n: usize) -> Result<()> {
    index_dataset(path, file, CONNECTIVITY, 0..n, "vertex list 0..N-1 of the XDMF polyvertex topology")
}

/// A dataset of the indices `values` (uint32) with its `description` attribute.
fn index_dataset(path: &Path, file: &hdf5::File, name: &str, values: Range<usize>, description: &str) -> Result<()> {
    let data: Vec<u32> = values.map(|i| i as u32).collect();
    let ds = file
        .new_dataset::<u32>()
        .shape([data.len()])
        .create(name)
        .and_then(|d| d.write_raw(data.as_slice()).map(|_| d))
        .map_err(Error::hdf5(path))?;
    string_attr(path, &ds, "description", description)
}

/// The global ids of a piece's rows (`/particle_id`: the particle's row in the run, the order of
/// `particles.csv`).
fn write_ids(path: &Path, file: &hdf5::File, rows: &Range<usize>) -> Result<()> {
    let description = "global id of each row (its row in the whole run and in particles.csv)";
    index_dataset(path, file, PARTICLE_ID, rows.clone(), description)
}

/// The group `/meta`: scenario text, file and name, plan, code version, units, names.
fn write_meta(path: &Path, file: &hdf5::File, solver: &Solver) -> Result<()> {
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
        .map(|_| ())
        .map_err(Error::hdf5(path))
}
