//! The integration tests of `sph-core`, one test binary (one link) with a module per subject.
//! `cargo test --release -p sph-core --test core SUBJECT::` runs one subject, e.g. `solver::`.

mod anisotropic_smoothing;
mod common;
mod fragmentation;
mod fragmentation_bar;
mod fuzz_regressions;
mod kernel_correction;
mod reconstruction;
mod restart;
mod scenario_errors;
mod schema;
mod solver;
mod wall_friction;
mod xsph;
