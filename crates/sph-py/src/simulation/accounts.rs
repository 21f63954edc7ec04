//! Energy accounts, probes and fragments as Python dicts of numbers and numpy arrays.

use numpy::ndarray::Array2;
use numpy::IntoPyArray;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use sph_core::diagnostics::EnergyRecord;
use sph_core::fragments::Fragments;
use sph_core::math::Vec3;
use sph_core::probe::{ProbeRecord, ProbeState};

/// One energy record (J) with its time (s) and step.
pub(super) fn energy<'py>(py: Python<'py>, r: &EnergyRecord) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("time", r.time)?;
    d.set_item("step", r.step)?;
    d.set_item("kinetic", r.kinetic)?;
    d.set_item("internal", r.internal)?;
    d.set_item("plastic_work", r.plastic_work)?;
    d.set_item("viscous_dissipation", r.viscous_dissipation)?;
    d.set_item("wall_work", r.wall_work)?;
    d.set_item("total", r.total)?;
    Ok(d)
}

/// The energy history, one (K,) array per account (the columns of energy.csv).
pub(super) fn energy_history<'py>(py: Python<'py>, h: &[EnergyRecord]) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let col = |f: fn(&EnergyRecord) -> f64| h.iter().map(f).collect::<Vec<f64>>().into_pyarray(py);
    d.set_item("time", col(|r| r.time))?;
    d.set_item("step", h.iter().map(|r| r.step as i64).collect::<Vec<i64>>().into_pyarray(py))?;
    d.set_item("kinetic", col(|r| r.kinetic))?;
    d.set_item("internal", col(|r| r.internal))?;
    d.set_item("plastic_work", col(|r| r.plastic_work))?;
    d.set_item("viscous_dissipation", col(|r| r.viscous_dissipation))?;
    d.set_item("wall_work", col(|r| r.wall_work))?;
    d.set_item("total", col(|r| r.total))?;
    Ok(d)
}

/// The velocity probes by name, each a dict of `time` (K,), `velocity` and `position` (K, 3).
pub(super) fn probes<'py>(py: Python<'py>, probes: &[ProbeState]) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for pr in probes {
        let k = pr.records.len();
        let rows = |f: fn(&ProbeRecord) -> Vec3| {
            let flat: Vec<f64> = pr.records.iter().map(f).flat_map(|v| [v.x, v.y, v.z]).collect();
            Array2::from_shape_vec((k, 3), flat).expect("k rows of 3").into_pyarray(py)
        };
        let e = PyDict::new(py);
        e.set_item("time", pr.records.iter().map(|r| r.time).collect::<Vec<f64>>().into_pyarray(py))?;
        e.set_item("velocity", rows(|r| r.velocity))?;
        e.set_item("position", rows(|r| r.position))?;
        d.set_item(&pr.name, e)?;
    }
    Ok(d)
}

/// The fragments: counts and fractions, and by decreasing mass their masses (kg) and particle counts.
pub(super) fn fragments<'py>(py: Python<'py>, f: &Fragments) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("count", f.count())?;
    d.set_item("largest_mass_fraction", f.largest_mass_fraction())?;
    d.set_item("link_length_m", f.link_length)?;
    d.set_item("total_mass_kg", f.total_mass)?;
    d.set_item("masses", f.fragments.iter().map(|g| g.mass).collect::<Vec<f64>>().into_pyarray(py))?;
    d.set_item("particles", f.fragments.iter().map(|g| g.particles as u64).collect::<Vec<u64>>().into_pyarray(py))?;
    Ok(d)
}
