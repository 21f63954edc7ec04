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

/// The `sph` command line (`sph._cli.main`, the console script): `argv` as `sys.argv` (the
/// first item is the program name); returns the exit code. Runs without the interpreter lock.
/// `sph run` installs its own Ctrl-C handler for the process (a checkpoint, exit code 130), so
/// this is meant for the console script, not for an interactive session.
#[pyfunction]
fn _cli_main(py: Python<'_>, argv: Vec<std::ffi::OsString>) -> i32 {
    py.detach(|| i32::from(sph_cli::main_with_args(argv)))
}

/// `sph render`: draw the pictures of a run directory; returns their paths (see `sph.render`).
#[pyfunction]
#[pyo3(signature = (run_dir, time, snapshot, all, field, view, out, size, range, no_energy))]
#[allow(clippy::too_many_arguments)]
fn _render(
    py: Python<'_>,
    run_dir: std::path::PathBuf,
    time: Vec<f64>,
    snapshot: Vec<usize>,
    all: bool,
    field: String,
    view: Vec<String>,
    out: Option<std::path::PathBuf>,
    size: String,
    range: Vec<f64>,
    no_energy: bool,
) -> PyResult<Vec<std::path::PathBuf>> {
    let args = sph_cli::render::RenderArgs { run_dir, time, snapshot, all, field, view, out, size, range, no_energy };
    let mut written = Vec::new();
    py.detach(|| sph_cli::render::render_pictures(&args, &mut |p| written.push(p.to_path_buf())))
        .map_err(|e| errors::render_error(py, &e))?;
    Ok(written)
}

/// Compiled part of the `sph` package.
#[pymodule]
fn _sph(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<simulation::Simulation>()?;
    m.add_function(wrap_pyfunction!(set_num_threads, m)?)?;
    m.add_function(wrap_pyfunction!(num_threads, m)?)?;
    m.add_function(wrap_pyfunction!(_cli_main, m)?)?;
    m.add_function(wrap_pyfunction!(_render, m)?)?;
    m.add("__version__", sph_core::VERSION)?;
    m.add("FIELDS", simulation::field_names(m.py())?)?;
    Ok(())
}
