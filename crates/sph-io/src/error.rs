//! The error type of `sph-io`: every variant names the file it is about.

/// Anything writing or reading snapshots, or drawing pictures, can fail with.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// The HDF5 library refused an operation.
    #[error("{path}: HDF5: {source}")]
    Hdf5 {
        /// The file involved.
        path: String,
        /// The underlying error.
        source: hdf5::Error,
    },
    /// File system.
    #[error("{path}: {source}")]
    Io {
        /// The path involved.
        path: String,
        /// The underlying error.
        source: std::io::Error,
    },
    /// A file that exists but does not hold what an `sph` snapshot or run directory holds.
    #[error("{path}: {message}")]
    Format {
        /// The file involved.
        path: String,
        /// What is wrong.
        message: String,
    },
    /// Drawing a picture failed.
    #[error("{path}: cannot draw: {message}")]
    Plot {
        /// The picture being drawn.
        path: String,
        /// What the plotting library said.
        message: String,
    },
}

/// Result with [`Error`].
pub type Result<T> = std::result::Result<T, Error>;

impl Error {
    pub(crate) fn hdf5(path: &std::path::Path) -> impl FnOnce(hdf5::Error) -> Error + '_ {
        move |source| Error::Hdf5 { path: path.display().to_string(), source }
    }
    pub(crate) fn io(path: &std::path::Path) -> impl FnOnce(std::io::Error) -> Error + '_ {
        move |source| Error::Io { path: path.display().to_string(), source }
    }
    pub(crate) fn format(path: &std::path::Path, message: impl Into<String>) -> Error {
        Error::Format { path: path.display().to_string(), message: message.into() }
    }
}

impl From<sph_core::Error> for Error {
    fn from(e: sph_core::Error) -> Error {
        match e {
            sph_core::Error::Io { path, source } => Error::Io { path, source },
            other => Error::Format { path: String::new(), message: other.to_string() },
        }
    }
}
