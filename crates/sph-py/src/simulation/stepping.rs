//! Stepping from Python: whole steps without the interpreter lock, in chunks between which
//! signals (Ctrl-C) are checked and the callback of `Simulation.run` is called.

use super::Simulation;
use crate::errors;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyBool;
use sph_core::solver::Solver;
use sph_core::SimError;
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
fn chunk(solver: &mut Solver, t: &Targets, has_cb: bool, next_time: Option<f64>, taken: &mut u64) -> Chunk {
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
    /// Run whole steps until a target or a stop; see `run`.
    pub(super) fn advance(
        slf: &Bound<'_, Self>,
        targets: Targets,
        callback: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<u64> {
        let py = slf.py();
        targets.check()?;
        let has_cb = callback.is_some();
        let mut t = targets;
        if has_cb && t.every.is_none() && t.every_time.is_none() {
            t.every = Some(1);
        }
        let t0 = slf.try_borrow()?.solver.clock.time;
        let mut next_time = t.every_time.map(|dt| next_after(t0, dt));
        let mut taken = 0u64;
        loop {
            py.check_signals()?;
            let chunk = {
                let mut guard = slf.try_borrow_mut()?;
                let this = &mut *guard;
                if let Some(e) = &this.failure {
                    return Err(errors::simulation_error(py, e, true));
                }
                let solver = &mut this.solver;
                let started = Instant::now();
                let chunk = py.detach(|| chunk(solver, &t, has_cb, next_time, &mut taken));
                this.wall_seconds += started.elapsed().as_secs_f64();
                if let Chunk::Failed(e) = &chunk {
                    this.failure = Some(e.clone());
                }
                chunk
            };
            match chunk {
                Chunk::Done => return Ok(taken),
                Chunk::Pause => {}
                Chunk::Failed(e) => return Err(errors::simulation_error(py, &e, false)),
                Chunk::Callback => {
                    if let (Some(dt), Some(nt)) = (t.every_time, next_time.as_mut()) {
                        *nt = next_after(slf.try_borrow()?.solver.clock.time, dt);
                    }
                    let cb = callback.expect("a callback is due only when one is given");
                    let answer = cb.call1((slf,))?;
                    if answer.is_instance_of::<PyBool>() && !answer.is_truthy()? {
                        return Ok(taken);
                    }
                }
            }
        }
    }
}
