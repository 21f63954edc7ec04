//! Python bindings of `sph-core` (module `sph._sph`, re-exported by the Python package `sph`).
//!
//! A [`simulation::Simulation`] owns a scenario and its solver. Scenarios come from a TOML file or
//! text, from a Python dict (written to TOML and parsed by the same strict parser as the CLI, so the
//! validation and the messages are the CLI's), or from numpy arrays of particles. Long runs release
//! the interpreter lock and check for Ctrl-C between steps. Errors map to `sph.ConfigError` and
//! `sph.SimulationError` (see `python/sph/_errors.py`). SI units throughout.

mod bodies;
mod convert;
mod errors;
mod simulation;

use pyo3::prelude::*;

/// Set the number of worker threads of the solver. Only possible before the first simulation is
/// built (the pool is created once per process); results do not depend on it.
#[pyfunction]
fn set_num_threads(py: Python<'_>, n: usize) -> PyResult<()> {
    if n == 0 {
        return Err(pyo3::exceptions::PyValueError::new_err("the number of threads must be at least 1"));
    }
    rayon::ThreadPoolBuilder::new().num_threads(n).build_global().map_err(|e| {
        errors::sph_error(
            py,
            format!("cannot set {n} threads: {e} (call set_num_threads before building a simulation)"),
        )
    })
}

/// The number of worker threads the solver uses.
#[pyfunction]
fn num_threads() -> usize {
    rayon::current_num_threads()
}

/// Compiled part of the `sph` package.
#[pymodule]
fn _sph(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<simulation::Simulation>()?;
    m.add_function(wrap_pyfunction!(set_num_threads, m)?)?;
    m.add_function(wrap_pyfunction!(num_threads, m)?)?;
    m.add("__version__", sph_core::VERSION)?;
    m.add("FIELDS", simulation::field_names(m.py())?)?;
    Ok(())
}
