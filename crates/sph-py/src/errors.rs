//! Mapping of the core's errors onto the Python exceptions of `sph._errors`.
//!
//! The classes are defined in Python (`ConfigError` derives from both `SphError` and `ValueError`,
//! which a Rust-defined exception cannot express) and looked up when an error is raised. Each
//! instance carries the core's message as its `str()` and the structured fields as attributes.

use pyo3::prelude::*;
use sph_core::{ConfigError, SimError};

/// Look up one of the exception classes of `sph._errors`.
fn class<'py>(py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyAny>> {
    py.import("sph._errors")?.getattr(name)
}

/// Build an exception of class `name` with `text` as its message and `attrs` set on it.
fn build<'py>(
    py: Python<'py>,
    name: &str,
    text: String,
    attrs: impl FnOnce(&Bound<'py, PyAny>) -> PyResult<()>,
) -> PyErr {
    let make = || -> PyResult<PyErr> {
        let inst = class(py, name)?.call1((text,))?;
        attrs(&inst)?;
        Ok(PyErr::from_value(inst))
    };
    make().unwrap_or_else(|e| e)
}

/// `sph.ConfigError` from the core's [`ConfigError`]; `str()` is the message the CLI prints after
/// `error: `.
pub fn config_error(py: Python<'_>, e: &ConfigError) -> PyErr {
    build(py, "ConfigError", e.to_string(), |inst| {
        inst.setattr("file", &e.file)?;
        inst.setattr("line", e.line)?;
        inst.setattr("key", e.key.as_deref())?;
        inst.setattr("message", &e.message)
    })
}

/// `sph.SimulationError` from the core's [`SimError`]. With `earlier`, the message says that the
/// failure happened in an earlier call (a failed simulation cannot be stepped again).
pub fn simulation_error(py: Python<'_>, e: &SimError, earlier: bool) -> PyErr {
    let text = if earlier { format!("the simulation failed earlier and cannot continue: {e}") } else { e.to_string() };
    build(py, "SimulationError", text, |inst| {
        inst.setattr("step", e.step)?;
        inst.setattr("time", e.time)?;
        inst.setattr("particle", e.particle)?;
        inst.setattr("body", &e.body)?;
        inst.setattr("quantity", &e.quantity)?;
        inst.setattr("value", e.value)?;
        inst.setattr("reason", &e.reason)
    })
}

/// A plain `sph.SphError` (for example a thread pool that cannot be configured).
pub fn sph_error(py: Python<'_>, text: String) -> PyErr {
    build(py, "SphError", text, |_| Ok(()))
}

/// `sph.OutputExistsError`: a directory that already holds results, which are replaced only
/// with `force=True` (the CLI's `--force`).
pub fn output_exists(py: Python<'_>, dir: &std::path::Path) -> PyErr {
    let text = format!(
        "{} already holds results (summary, checkpoint or snapshots); pass force=True to replace them, or choose another directory",
        dir.display()
    );
    build(py, "OutputExistsError", text, |inst| inst.setattr("directory", dir.display().to_string()))
}

/// `sph.RenderError` from the error of `sph render`, with its exit code.
pub fn render_error(py: Python<'_>, e: &sph_cli::render::RenderError) -> PyErr {
    build(py, "RenderError", e.message.clone(), |inst| inst.setattr("exit_code", e.code))
}
