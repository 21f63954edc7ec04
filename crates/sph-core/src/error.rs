//! Error types: [`ConfigError`] for bad input (names the file, line and key; the CLI exits 2) and
//! [`SimError`] for a run that went unstable (names the step, time, particle, body and quantity;
//! the CLI exits 1 after writing the last good state).

use crate::math::Real;
use std::fmt;

/// A scenario that cannot be run as written.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub struct ConfigError {
    /// File the scenario came from (or `<string>`).
    pub file: String,
    /// 1-based line of the offending key, when known.
    pub line: Option<usize>,
    /// Dotted key path, e.g. `material[0].eos.rho0`, when known.
    pub key: Option<String>,
    /// What is wrong and, where possible, what to write instead.
    pub message: String,
}

impl fmt::Display for ConfigError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.file)?;
        if let Some(line) = self.line {
            write!(f, ":{line}")?;
        }
        write!(f, ": ")?;
        if let Some(key) = &self.key {
            write!(f, "key `{key}`: ")?;
        }
        write!(f, "{}", self.message)
    }
}

/// A run that cannot continue: a non-finite or non-physical value, or a collapsed time step.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("simulation unstable at step {step} (t = {time:.6e} s): particle {particle} of body `{body}`: {quantity} = {value:e} ({reason})")]
pub struct SimError {
    /// Step at which the problem was detected.
    pub step: u64,
    /// Simulated time (s).
    pub time: Real,
    /// Particle index.
    pub particle: usize,
    /// Body name.
    pub body: String,
    /// Quantity name (`density`, `velocity`, ...).
    pub quantity: String,
    /// The offending value.
    pub value: Real,
    /// Why it is a problem.
    pub reason: String,
}

/// Anything the library can fail with.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// Bad input.
    #[error(transparent)]
    Config(#[from] ConfigError),
    /// Unstable run.
    #[error(transparent)]
    Sim(#[from] SimError),
    /// File system.
    #[error("{path}: {source}")]
    Io {
        /// The path involved.
        path: String,
        /// The underlying error.
        source: std::io::Error,
    },
}
