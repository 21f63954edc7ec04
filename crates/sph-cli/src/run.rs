//! `sph run`: run a scenario to its end time and write the results.

use anyhow::Context;
use sph_core::output;
use sph_core::scenario::Scenario;
use sph_core::solver::Solver;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use crate::load;

pub fn run(file: &Path, out: Option<PathBuf>, force: bool, quiet: bool, threads: Option<usize>) -> ExitCode {
    let sc = match load(file) {
        Ok(sc) => sc,
        Err(code) => return code,
    };
    if let Some(t) = threads {
        if t == 0 {
            eprintln!("error: --threads must be at least 1");
            return ExitCode::from(2);
        }
        if let Err(e) = rayon::ThreadPoolBuilder::new().num_threads(t).build_global() {
            eprintln!("error: cannot start {t} threads: {e}");
            return ExitCode::from(1);
        }
    }
    let dir = out.unwrap_or_else(|| Path::new("out").join(&sc.name));
    if dir.join("summary.json").exists() && !force {
        eprintln!(
            "error: {} already holds results (summary.json); pass --force to replace them or --out to choose another directory",
            dir.display()
        );
        return ExitCode::from(2);
    }
    match execute(sc, &dir, quiet) {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::from(1),
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::from(1)
        }
    }
}

/// Run to the end and write the outputs; `Ok(false)` when the run went unstable (its state up to
/// the failure is still written).
fn execute(sc: Scenario, dir: &Path, quiet: bool) -> anyhow::Result<bool> {
    let started = Instant::now();
    let mut solver = Solver::new(sc);
    let threads = rayon::current_num_threads();
    let end = solver.scenario.end_time;
    if !quiet {
        eprintln!(
            "sph: {} with {} particles ({} repulsive wall particles) on {} threads, to t = {:e} s",
            solver.scenario.name,
            solver.n_particles(),
            solver.n_repulsive_particles(),
            threads,
            end
        );
    }
    let tty = std::io::stderr().is_terminal();
    let mut last_print = Instant::now();
    let result = solver.run(|s| {
        if !quiet && last_print.elapsed().as_secs_f64() >= if tty { 0.25 } else { 2.0 } {
            last_print = Instant::now();
            let el = started.elapsed().as_secs_f64();
            let frac = (s.time / end).clamp(1e-12, 1.0);
            let eta = el * (1.0 - frac) / frac;
            let line = format!(
                "t = {:.4e} s ({:5.1}%)  step {}  dt = {:.3e} s  {:.0} steps/s  ETA {:.0} s",
                s.time,
                100.0 * frac,
                s.step,
                s.dt,
                s.step as f64 / el.max(1e-9),
                eta
            );
            if tty {
                eprint!("\r{line}   ");
            } else {
                eprintln!("{line}");
            }
        }
        true
    });
    if !quiet && tty {
        eprintln!();
    }
    let wall = started.elapsed().as_secs_f64();
    let (status, err) = match &result {
        Ok(()) => ("completed", None),
        Err(e) => ("failed", Some(e.to_string())),
    };
    let summary = output::summary(&solver, wall, threads, status, err.as_deref());
    output::write_run(dir, &solver, &summary).with_context(|| format!("writing results into {}", dir.display()))?;
    if let Some(e) = &err {
        eprintln!("error: {e}");
        eprintln!("the state at the failure is in {}", dir.display());
        return Ok(false);
    }
    if !quiet {
        eprintln!(
            "done: {} steps in {:.2} s ({:.3e} pair interactions/s), energy drift {:+.3e}; results in {}",
            solver.step,
            wall,
            solver.pair_interactions as f64 / wall,
            solver.energy_drift(),
            dir.display()
        );
        if let Some(m) = summary.get("measures").and_then(|m| m.as_object()).filter(|m| !m.is_empty()) {
            eprintln!("measures: {}", serde_json::to_string(m).unwrap_or_default());
        }
    }
    Ok(true)
}
