//! The path a scenario text takes in the fuzz target (`fuzz/fuzz_targets/scenario.rs`) and in the
//! regression test (`tests/core/fuzz_regressions.rs`): parse, plan, and build the solver when the scene
//! is small. Shared by `#[path]` so that both run exactly the same code.
//!
//! A refused scenario must carry a clear error (the file named, a non-empty message); anything
//! else (a panic, an empty message) is a bug, reported by panicking.
#![allow(dead_code)]

use sph_core::plan::Plan;
use sph_core::scenario::{parse_scenario_with_ceiling, Scenario};
use sph_core::solver::Solver;
use sph_core::ConfigError;

/// The file name given to the parser.
pub const FILE: &str = "fuzz.toml";

/// Hard particle ceiling for the parser: a huge scene is legitimate input, but the fuzzer must not
/// allocate it (libFuzzer's `-rss_limit_mb` would report it as a crash).
pub const PARSE_CEILING: u64 = 100_000;

/// Scenes up to this many lattice particles also go through [`Solver::new`] (particles, walls,
/// neighbour lists, the first evaluation of the rates).
pub const SETUP_LIMIT: usize = 400;

/// What became of one input.
#[derive(Debug)]
pub enum Outcome {
    /// Refused with this (clear) error.
    Refused(ConfigError),
    /// Parsed and planned; too large to build the solver in the fuzz loop.
    Planned,
    /// Parsed, planned and the solver built with this many particles.
    Built(usize),
}

/// Run one scenario text through parse, plan and (small scenes) solver setup.
pub fn exercise(text: &str) -> Outcome {
    let sc = match parse_scenario_with_ceiling(text, FILE, PARSE_CEILING) {
        Ok(sc) => sc,
        Err(e) => {
            check_error(&e);
            return Outcome::Refused(e);
        }
    };
    let plan = Plan::new(&sc);
    let shown = plan.to_string();
    assert!(shown.contains("stages:"), "the plan prints its stages");
    let n = lattice_particles(&sc);
    if n > SETUP_LIMIT {
        return Outcome::Planned;
    }
    let solver = Solver::new(sc);
    assert_eq!(solver.n_particles(), n, "the solver holds the lattice particles");
    Outcome::Built(n)
}

fn lattice_particles(sc: &Scenario) -> usize {
    sc.bodies.iter().map(|b| b.lattice().len()).sum()
}

/// A clear error names the file and says what is wrong.
pub fn check_error(e: &ConfigError) {
    assert_eq!(e.file, FILE, "the error names the file: {e}");
    assert!(!e.message.trim().is_empty(), "the error has a message: {e:?}");
    assert!(e.to_string().starts_with(FILE), "the error starts with the file: {e}");
}
