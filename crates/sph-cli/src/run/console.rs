//! What `sph run` prints on the console: the first line, the progress (a bar on a terminal, a line
//! every 2 s otherwise), and where a finished or failed run left its results.

use super::{CHECKPOINT, FAILED_STATE};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use sph_core::solver::Solver;
use sph_core::Real;
use std::io::IsTerminal;
use std::path::Path;
use std::time::Instant;

fn progress_bar(quiet: bool) -> Option<ProgressBar> {
    if quiet || !std::io::stderr().is_terminal() {
        return None;
    }
    let bar = ProgressBar::with_draw_target(Some(1000), ProgressDrawTarget::stderr());
    bar.set_style(
        ProgressStyle::with_template("{bar:30} {percent:>3}%  {msg}  ETA {eta}")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    Some(bar)
}

/// The first line of a run: scene, particles, threads, end time; on several ranks a second, the
/// mode: `halo` whether the ranks hold halos (the default; `--replicated` not given).
pub(super) fn announce(solver: &Solver, resumed: bool, threads: usize, halo: bool) {
    eprintln!(
        "sph: {}{} with {} particles ({} repulsive wall particles) on {} threads, to t = {:e} s",
        if resumed { "resuming " } else { "" },
        solver.scenario.name,
        solver.n_particles(),
        solver.n_repulsive_particles(),
        threads,
        solver.scenario.end_time
    );
    if let Some(st) = solver.exchange_stats() {
        eprintln!(
            "sph: on {} MPI ranks ({}; each rank evaluates the pair pass of its own rows)",
            st.ranks,
            if halo {
                "halo decomposition: each rank holds its own rows and their halo"
            } else {
                "replicated state (--replicated)"
            }
        );
    }
}

/// The progress of a run: a bar on a terminal, a line every 2 s otherwise, nothing when quiet.
pub(super) struct Progress {
    bar: Option<ProgressBar>,
    plain: bool,
    last_print: Instant,
    t0: Real,
    step0: u64,
}

impl Progress {
    pub(super) fn new(solver: &Solver, quiet: bool) -> Progress {
        let bar = progress_bar(quiet);
        let plain = !quiet && bar.is_none();
        Progress { bar, plain, last_print: Instant::now(), t0: solver.clock.time, step0: solver.clock.step }
    }

    /// Show the state after a step of a run started at `started`.
    pub(super) fn show(&mut self, s: &Solver, started: Instant) {
        let end = s.scenario.end_time;
        let el = started.elapsed().as_secs_f64().max(1e-9);
        let frac = ((s.clock.time - self.t0) / (end - self.t0)).clamp(1e-12, 1.0);
        let line = format!(
            "t = {:.4e} s  step {}  dt = {:.3e} s  {:.0} steps/s",
            s.clock.time,
            s.clock.step,
            s.clock.dt,
            (s.clock.step - self.step0) as f64 / el
        );
        if let Some(bar) = &self.bar {
            bar.set_position((1000.0 * s.clock.time / end) as u64);
            bar.set_message(line);
        } else if self.plain && self.last_print.elapsed().as_secs_f64() >= 2.0 {
            self.last_print = Instant::now();
            eprintln!("{line}  ({:.1}%, ETA {:.0} s)", 100.0 * s.clock.time / end, el * (1.0 - frac) / frac);
        }
    }

    pub(super) fn finish(&self) {
        if let Some(bar) = &self.bar {
            bar.finish_and_clear();
        }
    }
}

/// Say where the states of a failed run are: the last good one (if kept), the failed one, the
/// last snapshot and checkpoint.
pub(super) fn report_failure(solver: &Solver, dir: &Path, err: &str, restored: bool) {
    eprintln!("error: {err}");
    let last_snap = sph_io::list_snapshots(dir).ok().and_then(|v| v.last().cloned());
    let ck = match (dir.join(CHECKPOINT), solver.rank_rows()) {
        (_, Some(_)) => format!("; the last checkpoint is in {} (one part per rank, checkpoint_r*.bin)", dir.display()),
        (ck, None) if ck.exists() => format!("; the last checkpoint is {}", ck.display()),
        _ => String::new(),
    };
    let snap = last_snap.as_ref().and_then(|p| p.file_name()).map_or("-".into(), |n| n.to_string_lossy());
    if restored {
        eprintln!(
            "the last good state (step {}, t = {:.6e} s) is in {} (particles.csv and the last snapshot, {snap}); the failed state is in {}{ck}",
            solver.clock.step,
            solver.clock.time,
            dir.display(),
            dir.join(FAILED_STATE).display(),
        );
    } else {
        eprintln!(
            "the state at the failure is in {} (particles.csv, {FAILED_STATE} and the last snapshot, {snap}; no last good state was kept){ck}",
            dir.display(),
        );
    }
}

/// The last lines of a completed run: cost, energy drift, measures.
pub(super) fn report_completion(solver: &Solver, dir: &Path, wall: f64, summary: &serde_json::Value) {
    eprintln!(
        "done: {} steps in {:.2} s ({:.3e} pair interactions/s), energy drift {:+.3e}; results in {}",
        solver.clock.step,
        wall,
        solver.counters.pair_interactions as f64 / wall,
        solver.energy_drift(),
        dir.display()
    );
    if let Some(m) = summary.get("measures").and_then(|m| m.as_object()).filter(|m| !m.is_empty()) {
        eprintln!("measures: {}", serde_json::to_string(m).unwrap_or_default());
    }
}
