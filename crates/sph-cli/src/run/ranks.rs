//! `mpirun -n R sph run FILE`: one scenario on R ranks (the `mpi` feature; docs/parallel.md).
//!
//! Every rank reads the scenario; each holds only its own rows and their halo from the setup on
//! ([`Solver::new_on_ranks_with_halos`]; a resumed run reads only its share of the checkpoint's
//! rows, [`Solver::from_checkpoint_rows_on_ranks`]), and after each pair pass the ranks send each
//! other the rows they hold of one another, so that every rank's rows have the serial run's bits.
//! With `--replicated` every rank holds the whole state instead ([`Solver::new_on_ranks`]), the
//! ranks sharing every row they evaluated. Rank 0 alone prints and writes the outputs that read
//! every row (the same files as one process); each rank writes its pieces of the snapshots and
//! its checkpoint parts. The ranks agree before they start (a bad scenario or option fails on
//! every rank, with one message, that of rank 0, or of the rank that alone failed, named) and
//! after every step (a rank that stops, on Ctrl-C or a failed write, stops them all at the same
//! step). A rank that panics names itself and aborts every rank (the panic hook of
//! [`crate::main_with_mpi`]); a rank that dies is MPI's to report, and mpirun stops the others.

use super::checkpoints::{write_checkpoint, Schedule};
use super::{execute, Outcome, RunOptions};
use crate::{EXIT_BAD_INPUT, EXIT_FAILED, EXIT_INTERRUPTED, EXIT_OK};
use sph_core::ranks::mpi::World;
use sph_core::ranks::Exchange;
use sph_core::scenario::parse_scenario_file;
use sph_core::solver::Solver;
use sph_io::SnapshotWriter;
use std::path::Path;
use std::sync::atomic::Ordering;

/// A check that every rank makes: `Ok` on every rank, or the worst exit code on every rank, with
/// one message printed (rank 0's, or else that of the failing ranks, each naming itself).
fn agree<T>(r: Result<T, (u8, String)>) -> Result<T, u8> {
    let rank = World.rank();
    let code = r.as_ref().err().map_or(0, |e| e.0);
    let worst = World.max_u64(u64::from(code));
    let root = World.max_u64(if rank == 0 { u64::from(code) } else { 0 });
    match r {
        Ok(v) if worst == 0 => Ok(v),
        Ok(_) => Err(worst as u8),
        Err((_, msg)) => {
            if rank == 0 {
                eprintln!("error: {msg}");
            } else if root == 0 {
                eprintln!("error: rank {rank}: {msg}");
            }
            Err(worst as u8)
        }
    }
}

/// Whether any rank wants to stop after this step (a collective: every rank calls it every step).
fn stop_any(stop: bool) -> bool {
    World.max_u64(u64::from(stop)) != 0
}

pub(crate) fn run(o: RunOptions) -> u8 {
    match run_checked(o) {
        Ok(code) | Err(code) => code,
    }
}

fn run_checked(o: RunOptions) -> Result<u8, u8> {
    let rank = World.rank();
    agree(match (o.threads, o.checkpoint_every) {
        (Some(0), _) => Err((EXIT_BAD_INPUT, "--threads must be at least 1".to_string())),
        (_, Some(every)) if !(every.is_finite() && every > 0.0) => {
            Err((EXIT_BAD_INPUT, format!("--checkpoint-every must be a positive number of seconds, got {every}")))
        }
        _ => Ok(()),
    })?;
    agree(match o.threads {
        Some(t) => rayon::ThreadPoolBuilder::new()
            .num_threads(t)
            .build_global()
            .map_err(|e| (EXIT_FAILED, format!("cannot start {t} threads: {e}"))),
        None => Ok(()),
    })?;
    let (mut solver, dir, resumed) = match &o.resume {
        // With halos each rank reads its share of the rows alone, from the parts that hold them
        // (`--replicated`: every rank restores the whole checkpoint), so a run resumes on any
        // number of ranks, whatever number wrote it.
        Some(dir) if o.halo => {
            let rows = super::checkpoints::read_checkpoint_rows(dir, World.size(), rank);
            let ckr = agree(rows.map_err(|e| (EXIT_BAD_INPUT, e)))?;
            let s = Solver::from_checkpoint_rows_on_ranks(ckr, Box::new(World));
            (agree(s.map_err(|e| (EXIT_BAD_INPUT, e.to_string())))?, dir.clone(), true)
        }
        Some(dir) => {
            let ck = agree(super::read_checkpoint(dir).map_err(|e| (EXIT_BAD_INPUT, e)))?;
            let s = Solver::from_checkpoint_on_ranks(ck, Box::new(World));
            (agree(s.map_err(|e| (EXIT_BAD_INPUT, e.to_string())))?, dir.clone(), true)
        }
        None => {
            let file = o.file.clone().expect("clap requires a file without --resume");
            let sc = agree(parse_scenario_file(&file).map_err(|e| (EXIT_BAD_INPUT, e.to_string())))?;
            let dir = o.out.clone().unwrap_or_else(|| Path::new("out").join(&sc.name));
            agree(if rank == 0 { super::may_write(&dir, o.force).map_err(|e| (EXIT_BAD_INPUT, e)) } else { Ok(()) })?;
            // With halos (unless `--replicated`) no rank holds the whole state past laying out
            // the particles.
            let s = if o.halo {
                Solver::new_on_ranks_with_halos(sc, Box::new(World))
            } else {
                Solver::new_on_ranks(sc, Box::new(World))
            };
            (s, dir, false)
        }
    };
    solver.set_keep_last_good(!o.no_last_good);
    if rank == 0 {
        return Ok(match execute(solver, &dir, resumed, &o, &stop_any) {
            Ok(Outcome::Completed) => EXIT_OK,
            Ok(Outcome::Failed) => EXIT_FAILED,
            Ok(Outcome::Interrupted) => EXIT_INTERRUPTED,
            Err(e) => {
                eprintln!("error: {e:#}");
                EXIT_FAILED
            }
        });
    }
    // The other ranks take the same steps, silently, each writing its piece of every snapshot
    // (docs/output.md), once rank 0 has prepared the directory (the collective in `execute`).
    if stop_any(false) {
        return Ok(EXIT_FAILED);
    }
    let every = solver.scenario.snapshot_every;
    let writer = SnapshotWriter::on_rank(&dir, every, rank, resumed, &solver);
    let mut outputs = RankOutputs::new(writer, &dir, Schedule::new(&solver, o.checkpoint_every));
    let stop = super::stop_flag();
    let mut interrupted = false;
    outputs.write(&solver, false);
    solver.set_halo_decomposition(o.halo);
    let result = super::run_steps(&mut solver, |s| {
        let recorded = outputs.write(s, false);
        injected_failure(s);
        if stop_any(!recorded || stop.load(Ordering::SeqCst)) {
            interrupted = recorded;
            return false;
        }
        true
    });
    // As on rank 0: the checkpoint part of an interrupted run from this rank's own rows, then
    // the gather; the final state of the outputs the last good one after a failure.
    if interrupted {
        outputs.checkpoint(&solver);
    }
    let mut last_written = false;
    super::end::end_after_steps(&mut solver, result.is_err(), None, |s| {
        outputs.write(s, true);
        last_written = true;
    });
    if result.is_err() && !o.no_last_good {
        solver.restore_last_good();
    }
    if !last_written {
        outputs.write(&solver, true);
    }
    if let Some(e) = outputs.failed {
        eprintln!("error: rank {rank}: {e:#}");
        return Ok(EXIT_FAILED);
    }
    Ok(match result {
        Ok(()) if interrupted => EXIT_INTERRUPTED,
        Ok(()) => EXIT_OK,
        Err(_) => EXIT_FAILED,
    })
}

/// A rank's outputs (the rank's rows of every snapshot and checkpoint, docs/parallel.md), and the
/// first error it met, after which it writes no more and the run stops at the next step.
struct RankOutputs {
    writer: Option<SnapshotWriter>,
    dir: std::path::PathBuf,
    checkpoints: Schedule,
    failed: Option<anyhow::Error>,
}

impl RankOutputs {
    fn new(writer: sph_io::Result<SnapshotWriter>, dir: &Path, checkpoints: Schedule) -> RankOutputs {
        let (writer, failed) = match writer {
            Ok(w) => (Some(w), None),
            Err(e) => (None, Some(e)),
        };
        let mut o = RankOutputs { writer, dir: dir.to_path_buf(), checkpoints, failed: None };
        o.failed = failed.map(|e| o.snapshot_error(e));
        o
    }

    fn snapshot_error(&self, e: sph_io::Error) -> anyhow::Error {
        anyhow::Error::from(e).context(format!("writing its snapshot pieces into {}", self.dir.display()))
    }

    /// After a step (`last`: at the end, the final snapshot unless written): this rank's
    /// snapshot piece and checkpoint part when due, as rank 0's [`super::RunRecorder`] writes
    /// them; false once failed.
    fn write(&mut self, s: &Solver, last: bool) -> bool {
        if let (Some(w), None) = (&mut self.writer, &self.failed) {
            let done = if last { w.finish(s).map(|_| ()) } else { w.maybe_write(s).map(|_| ()) };
            self.failed = done.err().map(|e| self.snapshot_error(e));
        }
        if !last && self.failed.is_none() && self.checkpoints.due(s) {
            self.checkpoint(s);
        }
        self.failed.is_none()
    }

    /// This rank's checkpoint part now (the end of an interrupted run).
    fn checkpoint(&mut self, s: &Solver) {
        if self.failed.is_none() {
            self.failed = write_checkpoint(&self.dir, s).err();
        }
    }
}

/// For the tests of a failing rank: with `SPH_MPI_FAIL_RANK=r` and `SPH_MPI_FAIL_STEP=k` in the
/// environment, rank `r` fails after step `k`, by a panic, or with `SPH_MPI_FAIL_MODE=exit` by
/// leaving the process at once (exit code 3, without finalising MPI), as a crash would.
pub(crate) fn injected_failure(s: &Solver) {
    static PLAN: std::sync::OnceLock<Option<(usize, u64, bool)>> = std::sync::OnceLock::new();
    let plan = PLAN.get_or_init(|| {
        let rank = std::env::var("SPH_MPI_FAIL_RANK").ok()?.parse().ok()?;
        let step = std::env::var("SPH_MPI_FAIL_STEP").ok().and_then(|v| v.parse().ok()).unwrap_or(1);
        let exit = std::env::var("SPH_MPI_FAIL_MODE").is_ok_and(|m| m == "exit");
        Some((rank, step, exit))
    });
    if let Some((rank, step, exit)) = *plan {
        if rank == World.rank() && s.clock.step == step {
            if exit {
                eprintln!("rank {rank}: leaving after step {step} (SPH_MPI_FAIL_MODE=exit)");
                std::process::exit(3);
            }
            panic!("injected failure after step {step} (SPH_MPI_FAIL_RANK={rank})");
        }
    }
}
