//! `sph run`: run a scenario to its end time (or resume one) and write the results.
//!
//! Files in the output directory: `summary.json`, `energy.csv`, `particles.csv` (final state),
//! HDF5 snapshots with `snapshots.xdmf`, and `checkpoint.bin` (the last checkpoint, from which
//! `sph run --resume DIR` continues). Every file is written under a temporary name and renamed
//! when complete. Ctrl-C stops the run cleanly after writing a checkpoint and the outputs.
//!
//! The writing of the directory is [`RunRecorder`], which the Python bindings'
//! `Simulation.run(out=...)` drives too, so that both write the same files by the same code.
//!
//! When the health check stops a run (exit code 1), the final state written (`particles.csv`, the
//! last snapshot, the summary's step, time and energies) is the **last good state**, the one at the
//! start of the failed step (its step number is one less than the failure's); the failed state
//! itself is written to `particles_failed.csv` for diagnosis. With `--no-last-good` (saves one copy
//! of the particle columns) the failed state is the final one, as `particles.csv`.

use anyhow::Context;
use sph_core::output;
use sph_core::solver::Solver;
use sph_core::Real;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Instant;

use crate::{load, EXIT_BAD_INPUT, EXIT_FAILED, EXIT_INTERRUPTED, EXIT_OK};

pub mod checkpoints;
mod console;
mod end;
#[cfg(feature = "mpi")]
pub(crate) mod ranks;
pub use checkpoints::CHECKPOINT;
use checkpoints::{read_checkpoint, write_checkpoint, Schedule};
use console::{announce, report_completion, report_failure, Progress};

/// Name of the failed state of a run the health check stopped (same columns as `particles.csv`).
pub const FAILED_STATE: &str = "particles_failed.csv";

/// Options of `sph run`.
pub struct RunOptions {
    /// Scenario file (absent when resuming).
    pub file: Option<PathBuf>,
    /// Output directory.
    pub out: Option<PathBuf>,
    /// Replace existing results.
    pub force: bool,
    /// No progress output.
    pub quiet: bool,
    /// Worker threads.
    pub threads: Option<usize>,
    /// Checkpoint interval in simulated seconds.
    pub checkpoint_every: Option<f64>,
    /// Run directory to resume.
    pub resume: Option<PathBuf>,
    /// Do not keep a copy of the last good state.
    pub no_last_good: bool,
    /// On several ranks: each holds only its own particles and their halo (false: every
    /// particle, `--replicated`).
    pub halo: bool,
}

/// How a run ended.
enum Outcome {
    Completed,
    Failed,
    Interrupted,
}

pub fn run(o: RunOptions) -> u8 {
    #[cfg(feature = "mpi")]
    if crate::rank_and_size().1 > 1 {
        return ranks::run(o);
    }
    if let Err(code) = crate::start_threads(o.threads) {
        return code;
    }
    if let Some(every) = o.checkpoint_every {
        if !(every.is_finite() && every > 0.0) {
            eprintln!("error: --checkpoint-every must be a positive number of seconds, got {every}");
            return EXIT_BAD_INPUT;
        }
    }
    let (solver, dir, resumed) = match (&o.resume, &o.file) {
        (Some(dir), _) => {
            match read_checkpoint(dir).and_then(|ck| Solver::from_checkpoint(ck).map_err(|e| e.to_string())) {
                Ok(s) => (s, dir.clone(), true),
                Err(e) => {
                    eprintln!("error: {e}");
                    return EXIT_BAD_INPUT;
                }
            }
        }
        (None, Some(file)) => {
            let sc = match load(file) {
                Ok(sc) => sc,
                Err(code) => return code,
            };
            let dir = o.out.clone().unwrap_or_else(|| Path::new("out").join(&sc.name));
            if let Err(e) = may_write(&dir, o.force) {
                eprintln!("error: {e}");
                return EXIT_BAD_INPUT;
            }
            (Solver::new(sc), dir, false)
        }
        (None, None) => {
            eprintln!("error: give a scenario file or --resume DIR");
            return EXIT_BAD_INPUT;
        }
    };
    let mut solver = solver;
    solver.set_keep_last_good(!o.no_last_good);
    match execute(solver, &dir, resumed, &o, &|stop| stop) {
        Ok(Outcome::Completed) => EXIT_OK,
        Ok(Outcome::Failed) => EXIT_FAILED,
        Ok(Outcome::Interrupted) => EXIT_INTERRUPTED,
        Err(e) => {
            eprintln!("error: {e:#}");
            EXIT_FAILED
        }
    }
}

/// True when `dir` already holds the results of a run (a summary, a checkpoint or snapshots),
/// which `sph run` replaces only with `--force` (and `Simulation.run(out=...)` only with
/// `force=True`).
pub fn holds_results(dir: &Path) -> bool {
    dir.join("summary.json").exists()
        || checkpoints::holds_checkpoint(dir)
        || sph_io::list_snapshots(dir).is_ok_and(|s| !s.is_empty())
}

/// `Ok` when a new run may write into `dir`: it holds no results, or `force` replaces them.
fn may_write(dir: &Path, force: bool) -> Result<(), String> {
    if holds_results(dir) && !force {
        return Err(format!(
            "{} already holds results (summary, checkpoint or snapshots); pass --force to replace them, --out to choose another directory, or --resume to continue it",
            dir.display()
        ));
    }
    Ok(())
}

/// How a recorded run (or a piece of one) ended, for [`RunRecorder::finish`].
#[derive(Debug, Clone)]
pub enum RunEnd {
    /// The end time (or step limit) is reached.
    Completed,
    /// The health check stopped the run with this message.
    Failed(String),
    /// Stopped by Ctrl-C (`sph run`) or by `KeyboardInterrupt` (Python): status `interrupted`.
    Interrupted,
    /// Stopped before the end for another reason (Python's `until`, a callback returning False):
    /// status `incomplete`.
    Paused,
}

/// What [`RunRecorder::finish`] wrote.
#[derive(Debug)]
pub struct Finished {
    /// The summary written as `summary.json`.
    pub summary: serde_json::Value,
    /// For a failed run: true when the solver went back to its last good state, which is then the
    /// final state of every output (the failed one is in [`FAILED_STATE`]).
    pub restored: bool,
}

/// The outputs of a run in its directory, as `sph run` writes them: the HDF5 snapshot series
/// with `snapshots.xdmf` (written as the run goes, `[output] every`), `checkpoint.bin` (every
/// `checkpoint_every` of simulated time, and when the run stops before its end), and at the end
/// `summary.json`, `energy.csv`, `particles.csv` (with `fragments.csv` and `probes.csv` when the
/// scenario has them) and, for a failed run, [`FAILED_STATE`].
///
/// `sph run` and the Python bindings' `Simulation.run(out=...)` both drive a run through this
/// type: [`RunRecorder::start`] before the first step, [`RunRecorder::after_step`] after every
/// step, [`RunRecorder::finish`] at the end. Whether the directory's earlier results may be
/// replaced ([`holds_results`]) is for the caller to decide before `start`.
#[derive(Debug)]
pub struct RunRecorder {
    dir: PathBuf,
    snaps: sph_io::SnapshotWriter,
    checkpoints: Schedule,
    snap_err: Option<anyhow::Error>,
    ck_err: Option<anyhow::Error>,
    /// The step of a checkpoint written at the end by [`RunRecorder::checkpoint_now`].
    final_checkpoint: Option<u64>,
    /// True once the last snapshot and the XDMF are written ([`RunRecorder::finish_snapshots`]).
    snapshots_done: bool,
    /// How `particles.csv` was written before the end's gather on ranks holding halos
    /// ([`end::end_after_steps`]); `None`: [`RunRecorder::finish`] writes it.
    particles_written: Option<anyhow::Result<()>>,
}

impl RunRecorder {
    /// Start recording `solver`'s run into `dir` (created if needed): a new snapshot series (old
    /// snapshots removed), or with `resumed` the series already there continued from the
    /// solver's step; the current state is written when a snapshot is due. `checkpoint_every`
    /// is the checkpoint interval in simulated seconds (`None`: a tenth of the end time); it must
    /// be positive (checked by the callers, whose messages name their option).
    pub fn start(dir: &Path, solver: &Solver, resumed: bool, checkpoint_every: Option<Real>) -> anyhow::Result<Self> {
        std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
        let snaps = open_snapshots(dir, resumed, solver)?;
        Ok(RunRecorder {
            dir: dir.to_path_buf(),
            snaps,
            checkpoints: Schedule::new(solver, checkpoint_every),
            snap_err: None,
            ck_err: None,
            final_checkpoint: None,
            snapshots_done: false,
            particles_written: None,
        })
    }

    /// The run directory.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// After a step: the snapshot and the checkpoint when due. False when one could not be
    /// written (the run should stop; [`RunRecorder::finish`] reports the error).
    pub fn after_step(&mut self, s: &Solver) -> bool {
        if let Err(e) = self.snaps.maybe_write(s) {
            self.snap_err = Some(e.into());
            return false;
        }
        if self.checkpoints.due(s) {
            if let Err(e) = write_checkpoint(&self.dir, s) {
                self.ck_err = Some(e);
                return false;
            }
        }
        true
    }

    /// The checkpoint of a run that stops before its end, now (on several ranks holding halos,
    /// before the rows are gathered: each rank's part from its own rows), so that
    /// [`RunRecorder::finish`] does not write it again; an error is reported by `finish`.
    pub fn checkpoint_now(&mut self, s: &Solver) {
        if self.ck_err.is_none() {
            self.ck_err = write_checkpoint(&self.dir, s).err();
            self.final_checkpoint = Some(s.clock.step);
        }
    }

    /// The last snapshot and the XDMF now (on ranks holding halos, before the end's gather:
    /// rank 0's piece from its own rows), so that [`RunRecorder::finish`] does not write them
    /// again; an error is reported by `finish`.
    pub fn finish_snapshots(&mut self, s: &Solver) {
        if self.snap_err.is_none() {
            self.snap_err = self.snaps.finish(s).err().map(anyhow::Error::from);
        }
        self.snapshots_done = true;
    }

    /// The end of the run: for a failed run the failed state into [`FAILED_STATE`] and the
    /// solver back to its last good state (when kept); then the final snapshot and the XDMF,
    /// `summary.json` (`wall` seconds on `threads` threads), `energy.csv`, `particles.csv`; and a
    /// checkpoint when the run stopped before its end, from which `sph run --resume` continues.
    /// An error of a snapshot or checkpoint written during the run is returned here, after the
    /// results are written.
    pub fn finish(mut self, solver: &mut Solver, end: &RunEnd, wall: f64, threads: usize) -> anyhow::Result<Finished> {
        let dir = self.dir.clone();
        let (status, err) = match end {
            RunEnd::Completed => ("completed", None),
            RunEnd::Failed(e) => ("failed", Some(e.as_str())),
            RunEnd::Interrupted => ("interrupted", None),
            RunEnd::Paused => ("incomplete", None),
        };
        let restored = matches!(end, RunEnd::Failed(_)) && keep_failed_state(solver, &dir)?;
        let mut summary = output::summary(solver, wall, threads, status, err);
        if let (Some(st), Some(m)) = (solver.exchange_stats(), summary.as_object_mut()) {
            // A run on several MPI ranks: what this rank (0) spent gathering the others' rows.
            m.insert(
                "mpi".into(),
                serde_json::json!({
                    "ranks": st.ranks,
                    "exchange_seconds": st.seconds,
                    "exchanged_values": st.values,
                    "rows_per_rank": st.rows,
                    "halo_rows_per_rank": st.halo,
                    "halo_decomposition": st.halo_decomposition,
                    "rows_arrived": st.arrived_rows,
                    "rows_listed_among": st.listed_among,
                    "rows_laid_out_per_rank": st.laid_out_per_rank,
                    "resident_bytes_after_steps": st.resident_bytes.iter().map(|r| r.0).collect::<Vec<_>>(),
                    "peak_resident_bytes_after_steps": st.resident_bytes.iter().map(|r| r.1).collect::<Vec<_>>(),
                }),
            );
        }
        if let (RunEnd::Failed(_), Some(m)) = (end, summary.as_object_mut()) {
            // `final_state`, `failed_step` and `failed_time` come from the solver (as in Python).
            debug_assert_eq!(
                m.get("final_state"),
                Some(&serde_json::json!(if restored { "last_good" } else { "failed" }))
            );
            m.insert("failed_state_file".into(), serde_json::json!(FAILED_STATE));
        }
        let snapped = match self.snap_err.take() {
            Some(e) => Err(e),
            None if self.snapshots_done => Ok(()),
            None => self.snaps.finish(solver).map(|_| ()).map_err(anyhow::Error::from),
        };
        let particles = self.particles_written.take();
        output::write_run_with(&dir, solver, &summary, particles.is_none())
            .with_context(|| format!("writing results into {}", dir.display()))?;
        particles.transpose()?;
        snapped.with_context(|| format!("writing snapshots into {}", dir.display()))?;
        if let Some(e) = self.ck_err.take() {
            return Err(e);
        }
        if matches!(end, RunEnd::Interrupted | RunEnd::Paused) && self.final_checkpoint != Some(solver.clock.step) {
            write_checkpoint(&dir, solver)?;
        }
        Ok(Finished { summary, restored })
    }
}

/// Step `solver` until its end or until `progress` returns false, as [`Solver::run`] does (the
/// outputs after each step, snapshot pieces and checkpoint parts, are written from each rank's
/// own rows when the ranks hold halos); the end follows in [`end::end_after_steps`] (an
/// interrupted run first writes its checkpoint parts, from each rank's own rows).
pub(crate) fn run_steps(
    solver: &mut Solver,
    mut progress: impl FnMut(&Solver) -> bool,
) -> Result<(), sph_core::error::SimError> {
    while !solver.finished() {
        solver.step()?;
        if !progress(solver) {
            break;
        }
    }
    Ok(())
}

/// Run `solver` to its end, recording it into `dir`. `stop_any` turns this process's wish to stop
/// after a step into the run's decision (one process: the wish itself; on several ranks: whether
/// any rank wishes so, so that every rank takes the same steps).
fn execute(
    mut solver: Solver,
    dir: &Path,
    resumed: bool,
    o: &RunOptions,
    stop_any: &dyn Fn(bool) -> bool,
) -> anyhow::Result<Outcome> {
    let started = Instant::now();
    let recorder = RunRecorder::start(dir, &solver, resumed, o.checkpoint_every);
    // On several ranks a collective: the other ranks write their snapshot pieces only after it,
    // once this rank's writer has cleared (or, resumed, pruned) the directory's snapshots.
    let _ = stop_any(recorder.is_err());
    let mut recorder = recorder?;
    let threads = rayon::current_num_threads();
    let stop = stop_flag();
    // On several ranks each holds its own particles and their halo unless `--replicated` (a
    // no-op in one process); the same call on every rank.
    let halo = solver.set_halo_decomposition(o.halo);
    if !o.quiet {
        announce(&solver, resumed, threads, halo);
    }
    let mut progress = Progress::new(&solver, o.quiet);
    let mut interrupted = false;
    let result = run_steps(&mut solver, |s| {
        let recorded = recorder.after_step(s);
        if recorded {
            progress.show(s, started);
        }
        #[cfg(feature = "mpi")]
        ranks::injected_failure(s);
        if !stop_any(!recorded || stop.load(Ordering::SeqCst)) {
            return true;
        }
        interrupted = recorded;
        false
    });
    if interrupted {
        // The checkpoint (on ranks holding halos, this rank's part, from its own rows) before
        // the rows are gathered.
        recorder.checkpoint_now(&solver);
    }
    let particles = end::end_after_steps(&mut solver, result.is_err(), Some(dir), |s| recorder.finish_snapshots(s));
    recorder.particles_written = particles;
    progress.finish();
    let wall = started.elapsed().as_secs_f64();
    let end = match &result {
        Ok(()) if interrupted => RunEnd::Interrupted,
        Ok(()) => RunEnd::Completed,
        Err(e) => RunEnd::Failed(e.to_string()),
    };
    let Finished { summary, restored } = recorder.finish(&mut solver, &end, wall, threads)?;
    let outcome = match end {
        RunEnd::Interrupted => {
            eprintln!(
                "interrupted at t = {:.4e} s (step {}); the state is in {}; continue with: sph run --resume {}",
                solver.clock.time,
                solver.clock.step,
                dir.display(),
                dir.display()
            );
            Outcome::Interrupted
        }
        RunEnd::Failed(err) => {
            report_failure(&solver, dir, &err, restored);
            Outcome::Failed
        }
        RunEnd::Completed | RunEnd::Paused => {
            if !o.quiet {
                report_completion(&solver, dir, wall, &summary);
            }
            Outcome::Completed
        }
    };
    Ok(outcome)
}

/// The snapshot series of the run: a new one, or the one a resumed run continues; the state
/// now written when due.
fn open_snapshots(dir: &Path, resumed: bool, solver: &Solver) -> anyhow::Result<sph_io::SnapshotWriter> {
    let every = solver.scenario.snapshot_every;
    let mut snaps = if resumed {
        sph_io::SnapshotWriter::resume(dir, every, solver)?
    } else {
        sph_io::SnapshotWriter::new(dir, every)?
    };
    snaps.maybe_write(solver)?;
    Ok(snaps)
}

/// A failed run: keep the failed state for diagnosis, then go back to the last good one, which
/// becomes the final state of every output; true when there was one to go back to.
fn keep_failed_state(solver: &mut Solver, dir: &Path) -> anyhow::Result<bool> {
    output::write_atomic_with(&dir.join(FAILED_STATE), |w| output::write_particles_csv(w, solver))
        .with_context(|| format!("writing the failed state into {}", dir.display()))?;
    Ok(solver.restore_last_good())
}

/// A flag set by Ctrl-C: the run stops after the current step and leaves a checkpoint.
pub(crate) fn stop_flag() -> Arc<AtomicBool> {
    let stop = Arc::new(AtomicBool::new(false));
    let flag = stop.clone();
    // A second handler cannot be installed (tests call run once per process); ignore that.
    let _ = ctrlc::set_handler(move || flag.store(true, Ordering::SeqCst));
    stop
}
