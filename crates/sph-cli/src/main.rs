//! `sph`: run, check and plan SPH impact scenarios written in TOML, and print their JSON Schema.
//! The command is the library's [`sph_cli::main_with_args`] (shared with the Python package's
//! console script).
//!
//! Exit codes: 0 success, 1 a run that failed (unstable or I/O), 2 bad input, 130 interrupted.

use std::process::ExitCode;

fn main() -> ExitCode {
    #[cfg(feature = "mpi")]
    return ExitCode::from(sph_cli::main_with_mpi(std::env::args_os()));
    #[cfg(not(feature = "mpi"))]
    ExitCode::from(sph_cli::main_with_args(std::env::args_os()))
}
