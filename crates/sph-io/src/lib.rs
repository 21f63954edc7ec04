//! `sph-io`: results people can look at.
//!
//! - [`snapshot`]: HDF5 snapshots of the particle state (`snap_00000.h5`, ...), one per output
//!   time, with every per-particle field the plan allocates, the time and step as attributes and a
//!   `/meta` group (scenario text, plan, code version, units); and `snapshots.xdmf`, which makes the
//!   series one time-dependent data set in ParaView. HDF5 is built from source and linked
//!   statically, so no system HDF5 is needed.
//! - [`render`]: PNG pictures of snapshots (top, side and 3D oblique views, coloured by material or
//!   by a field, with a colour bar and the time) and of the energy history, drawn with `plotters`
//!   and an embedded font (DejaVu Sans), so they work on a machine without system fonts.
//!
//! The file layout is documented in `docs/output.md`.
//!
//! ```no_run
//! # fn main() -> Result<(), sph_io::Error> {
//! let text = std::fs::read_to_string("scenarios/taylor/case07_iron.toml").unwrap();
//! let sc = sph_core::scenario::parse_scenario(&text, "case07_iron.toml").unwrap();
//! let every = sc.snapshot_every;
//! let mut solver = sph_core::solver::Solver::new(sc);
//! let mut snaps = sph_io::SnapshotWriter::new("out/taylor_iron", every)?;
//! snaps.maybe_write(&solver)?;
//! while !solver.finished() {
//!     solver.step().unwrap();
//!     snaps.maybe_write(&solver)?;
//! }
//! snaps.finish(&solver)?; // the final state and snapshots.xdmf
//! # Ok(())
//! # }
//! ```

#![warn(missing_docs)]

pub mod error;
pub mod render;
pub mod snapshot;
mod xdmf;

pub use error::{Error, Result};
pub use snapshot::{list_snapshots, read_header, read_snapshot, Snapshot, SnapshotWriter, XDMF_NAME};
