//! The end of a run's steps on several ranks: what is gathered on rank 0, and what is written
//! before, from each rank's own rows (docs/parallel.md, "Output on several ranks").

use anyhow::Context;
use sph_core::output;
use sph_core::solver::Solver;
use std::path::Path;

/// After the steps, every rank's resident set noted ([`Solver::note_resident_sets`]). On ranks
/// holding halos, a completed or interrupted run gives back what only a further step reads
/// ([`Solver::end_steps`]), writes its last snapshot pieces (`snapshot`, each rank its own), then
/// ends on rank 0 ([`Solver::end_on_first_rank`]): `particles.csv`
/// into `dir` (given on rank 0 alone) from every rank's rows in turn, then only the columns the
/// figures of `summary.json` read gathered there; returns rank 0's result of writing
/// `particles.csv`. A failed step replicates instead
/// ([`Solver::replicate`]: its last good state is every rank's), and one process or the
/// replicated state has nothing to gather: `None` then, `snapshot` not called, and everything is
/// written from the whole state after. Every rank stops for the same reason at the same step,
/// so all take the same path. A collective on several ranks.
pub(crate) fn end_after_steps(
    solver: &mut Solver,
    failed: bool,
    dir: Option<&Path>,
    snapshot: impl FnOnce(&Solver),
) -> Option<anyhow::Result<()>> {
    solver.note_resident_sets();
    if failed {
        solver.replicate();
        return None;
    }
    if !solver.holds_halo_only() {
        return None;
    }
    solver.end_steps();
    snapshot(solver);
    let Some(dir) = dir else {
        let _ = solver.end_on_first_rank(None);
        return None;
    };
    let mut took_part = false;
    let r = output::write_atomic_with(&dir.join("particles.csv"), |w| {
        took_part = true;
        solver.end_on_first_rank(Some(w))
    });
    if !took_part {
        // The file could not be made: the rounds must still be taken with the other ranks.
        let _ = solver.end_on_first_rank(Some(&mut std::io::sink()));
    }
    Some(r.with_context(|| format!("writing results into {}", dir.display())))
}
