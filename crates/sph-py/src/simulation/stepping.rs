//! Stepping from Python: whole steps without the interpreter lock, in chunks between which
//! signals (Ctrl-C) are checked, the progress display is updated and the callback of
//! `Simulation.run` is called. With `out=`, the CLI's [`RunRecorder`] writes the run directory as
//! the steps go (snapshots, checkpoints) and when the call ends (the results), as `sph run` does.

use super::Simulation;
use crate::errors;
use pyo3::exceptions::{PyKeyboardInterrupt, PyOSError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyBool;
use sph_cli::run::{holds_results, RunEnd, RunRecorder};
use sph_core::solver::Solver;
use sph_core::SimError;
use std::path::PathBuf;
use std::time::{Duration, Instant};

/// Longest stretch of stepping without the interpreter lock before pending signals (Ctrl-C) are
/// checked. It only splits the work into chunks: results do not depend on it.
const SIGNAL_CHECK_INTERVAL: Duration = Duration::from_millis(50);

/// How a stretch of steps without the interpreter lock ended.
enum Chunk {
    /// The target (end time, `until`, step count) is reached.
    Done,
    /// The callback is due.
    Callback,
    /// Time to check for signals.
    Pause,
    /// The solver went unstable.
    Failed(SimError),
    /// A snapshot or checkpoint could not be written (the recorder holds the error).
    Io,
}

/// Where `run(out=...)` writes the run directory.
pub(super) struct Recording {
    /// The run directory.
    pub dir: PathBuf,
    /// Replace the results a directory holds.
    pub force: bool,
    /// Checkpoint interval in simulated seconds (default a tenth of the end time).
    pub checkpoint_every: Option<f64>,
}

/// How a call of `advance` ended: the steps taken, the end for the recorder, and the error to
/// raise.
struct Ended {
    taken: u64,
    end: RunEnd,
    err: Option<PyErr>,
}

/// Where a call of `step` or `run` stops and when its callback is due.
#[derive(Clone, Copy)]
pub(super) struct Targets {
    /// Most steps to take.
    pub max_steps: Option<u64>,
    /// Stop once `time >= until` (s).
    pub until: Option<f64>,
    /// Call back after every `every`-th step (counted from the start).
    pub every: Option<u64>,
    /// Call back after the first step past each multiple of `every_time` (s).
    pub every_time: Option<f64>,
}

impl Targets {
    /// Reject a zero step interval, a time interval that is not positive and a NaN `until`.
    fn check(&self) -> PyResult<()> {
        if self.every == Some(0) {
            return Err(PyValueError::new_err("every must be at least 1 step"));
        }
        if let Some(dt) = self.every_time {
            if !(dt.is_finite() && dt > 0.0) {
                return Err(PyValueError::new_err(format!("every_time must be a positive time in s, got {dt}")));
            }
        }
        if self.until.is_some_and(f64::is_nan) {
            return Err(PyValueError::new_err("until must be a time in s, got nan"));
        }
        Ok(())
    }
}

/// The first multiple of `dt` after `t`.
fn next_after(t: f64, dt: f64) -> f64 {
    ((t / dt).floor() + 1.0) * dt
}

/// Step `solver` until a target, a due callback, a failure or the signal check interval;
/// `taken` counts the steps of the whole call.
fn chunk(
    solver: &mut Solver,
    t: &Targets,
    has_cb: bool,
    next_time: Option<f64>,
    taken: &mut u64,
    mut recorder: Option<&mut RunRecorder>,
) -> Chunk {
    let started = Instant::now();
    loop {
        if solver.finished()
            || t.max_steps.is_some_and(|m| *taken >= m)
            || t.until.is_some_and(|u| solver.clock.time >= u)
        {
            return Chunk::Done;
        }
        if let Err(e) = solver.step() {
            return Chunk::Failed(e);
        }
        *taken += 1;
        if recorder.as_mut().is_some_and(|r| !r.after_step(solver)) {
            return Chunk::Io;
        }
        if has_cb
            && (t.every.is_some_and(|k| solver.clock.step % k == 0)
                || next_time.is_some_and(|u| solver.clock.time >= u))
        {
            return Chunk::Callback;
        }
        if started.elapsed() >= SIGNAL_CHECK_INTERVAL {
            return Chunk::Pause;
        }
    }
}

impl Simulation {
    /// Run whole steps until a target or a stop; see `run`. With `recording`, the run directory
    /// is written as `sph run` writes it; `progress` is the `progress` argument of `run`.
    pub(super) fn advance(
        slf: &Bound<'_, Self>,
        targets: Targets,
        callback: Option<&Bound<'_, PyAny>>,
        recording: Option<Recording>,
        progress: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<u64> {
        let py = slf.py();
        targets.check()?;
        if let Some(e) = &slf.try_borrow()?.failure {
            return Err(errors::simulation_error(py, e, true));
        }
        let mut recorder = recording.map(|r| Simulation::start_recording(slf, r)).transpose()?;
        let bar = match progress {
            Some(p) => py.import("sph._progress")?.call_method1("start", (p, slf))?,
            None => py.None().into_bound(py),
        };
        let bar = (!bar.is_none()).then_some(bar);
        let ended = Simulation::steps(slf, targets, callback, recorder.as_mut(), bar.as_ref());
        let closed = bar.map_or(Ok(()), |b| b.call_method0("close").map(|_| ()));
        let Ended { taken, end, err } = ended;
        if let Some(rec) = recorder {
            let written = Simulation::finish_recording(slf, rec, &end);
            if err.is_none() {
                written?;
            }
        }
        match err {
            Some(e) => Err(e),
            None => closed.map(|_| taken),
        }
    }

    /// The recorder of `run(out=...)`: the directory this simulation last recorded into is
    /// continued (its snapshot series kept up to the current step); any other is started anew,
    /// refused (`sph.OutputExistsError`) when it holds results and `force` is not given.
    fn start_recording(slf: &Bound<'_, Self>, r: Recording) -> PyResult<RunRecorder> {
        let py = slf.py();
        if let Some(c) = r.checkpoint_every {
            if !(c.is_finite() && c > 0.0) {
                return Err(PyValueError::new_err(format!("checkpoint_every must be a positive time in s, got {c}")));
            }
        }
        let dir = std::path::absolute(&r.dir).map_err(|e| PyOSError::new_err(format!("{}: {e}", r.dir.display())))?;
        let started = {
            let this = slf.try_borrow()?;
            let continuing = this.recording.as_deref() == Some(dir.as_path());
            if !continuing && !r.force && holds_results(&dir) {
                return Err(errors::output_exists(py, &r.dir));
            }
            let solver = &this.solver;
            py.detach(|| RunRecorder::start(&dir, solver, continuing, r.checkpoint_every))
        };
        let rec = started.map_err(|e| PyOSError::new_err(format!("{e:#}")))?;
        slf.try_borrow_mut()?.recording = Some(dir);
        Ok(rec)
    }

    /// Write the results of a recorded call (see `RunRecorder::finish`); a failed run goes back
    /// to its last good state, as `sph run` writes it.
    fn finish_recording(slf: &Bound<'_, Self>, rec: RunRecorder, end: &RunEnd) -> PyResult<()> {
        let py = slf.py();
        let mut guard = slf.try_borrow_mut()?;
        let this = &mut *guard;
        let wall = this.wall_seconds;
        let solver = &mut this.solver;
        py.detach(|| rec.finish(solver, end, wall, rayon::current_num_threads()))
            .map(|_| ())
            .map_err(|e| PyOSError::new_err(format!("{e:#}")))
    }

    /// The stepping loop of `advance`.
    fn steps(
        slf: &Bound<'_, Self>,
        targets: Targets,
        callback: Option<&Bound<'_, PyAny>>,
        mut recorder: Option<&mut RunRecorder>,
        bar: Option<&Bound<'_, PyAny>>,
    ) -> Ended {
        let py = slf.py();
        let has_cb = callback.is_some();
        let mut t = targets;
        if has_cb && t.every.is_none() && t.every_time.is_none() {
            t.every = Some(1);
        }
        let mut taken = 0u64;
        let stopped = |taken: u64, err: PyErr| {
            let end = if err.is_instance_of::<PyKeyboardInterrupt>(py) { RunEnd::Interrupted } else { RunEnd::Paused };
            Ended { taken, end, err: Some(err) }
        };
        let t0 = match slf.try_borrow() {
            Ok(s) => s.solver.clock.time,
            Err(e) => return stopped(0, e.into()),
        };
        let mut next_time = t.every_time.map(|dt| next_after(t0, dt));
        loop {
            if let Err(e) = py.check_signals() {
                return stopped(taken, e);
            }
            let chunk = {
                let mut guard = match slf.try_borrow_mut() {
                    Ok(g) => g,
                    Err(e) => return stopped(taken, e.into()),
                };
                let this = &mut *guard;
                let solver = &mut this.solver;
                let started = Instant::now();
                let rec = recorder.as_deref_mut();
                let chunk = py.detach(|| chunk(solver, &t, has_cb, next_time, &mut taken, rec));
                this.wall_seconds += started.elapsed().as_secs_f64();
                if let Chunk::Failed(e) = &chunk {
                    this.failure = Some(e.clone());
                }
                chunk
            };
            if let Some(b) = bar {
                if let Err(e) = b.call_method1("update", (slf,)) {
                    return stopped(taken, e);
                }
            }
            match chunk {
                Chunk::Done => {
                    let finished = slf.try_borrow().is_ok_and(|s| s.solver.finished());
                    let end = if finished { RunEnd::Completed } else { RunEnd::Paused };
                    return Ended { taken, end, err: None };
                }
                Chunk::Pause => {}
                Chunk::Io => return Ended { taken, end: RunEnd::Paused, err: None },
                Chunk::Failed(e) => {
                    let err = errors::simulation_error(py, &e, false);
                    return Ended { taken, end: RunEnd::Failed(e.to_string()), err: Some(err) };
                }
                Chunk::Callback => {
                    if let (Some(dt), Some(nt)) = (t.every_time, next_time.as_mut()) {
                        match slf.try_borrow() {
                            Ok(s) => *nt = next_after(s.solver.clock.time, dt),
                            Err(e) => return stopped(taken, e.into()),
                        }
                    }
                    let cb = callback.expect("a callback is due only when one is given");
                    match cb.call1((slf,)) {
                        Err(e) => return stopped(taken, e),
                        Ok(answer) if answer.is_instance_of::<PyBool>() && !answer.is_truthy().unwrap_or(true) => {
                            return Ended { taken, end: RunEnd::Paused, err: None };
                        }
                        Ok(_) => {}
                    }
                }
            }
        }
    }
}
