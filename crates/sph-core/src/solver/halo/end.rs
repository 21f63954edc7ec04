//! The end of a completed run on ranks holding halos, without the whole state on any rank
//! (docs/parallel.md, "Output on several ranks"): rank 0 writes `particles.csv` from every
//! rank's own rows in turn (each rank's own rows are one range of global ids, in order), then
//! receives only the columns that the figures of `summary.json` read ([`Solver::end_on_first_rank`]).

use super::super::rows::Column;
use super::super::Solver;
use super::gather_columns;
use crate::output::{csv_columns, csv_width, format_csv_row, pack_csv_row, particles_header, CSV_ROWS_PER_WRITE};
use crate::particles::Particles;
use std::io::Write;

impl Solver {
    /// The end of a completed (or interrupted, its checkpoint written) run on ranks holding
    /// halos, after the last snapshot pieces: every rank gives back what only a further step
    /// reads (the rates, the lists, the per-row constants, the last good state); rank 0 writes
    /// `particles.csv` into `w` (`None` on the other ranks) from every rank's own rows in turn,
    /// byte for byte [`crate::output::write_particles_csv`] of the serial state; then it receives
    /// every row of only the columns the figures of `summary.json` read
    /// ([`Solver::summary_state_only`]), while the other ranks keep their rows. No step may
    /// follow. A collective: every rank takes part in every round even when rank 0 could not
    /// write (its error is returned at the end), so no rank waits for another. When the ranks
    /// hold every row (or in one process) rank 0 writes the file from its state, and nothing is
    /// gathered.
    pub fn end_on_first_rank(&mut self, w: Option<&mut dyn Write>) -> std::io::Result<()> {
        if !self.holds_halo_only() {
            let root = self.ranks.as_ref().is_none_or(|rk| rk.exchange.rank() == 0);
            return w.filter(|_| root).map_or(Ok(()), |w| crate::output::write_particles_csv(w, self));
        }
        self.end_steps();
        let written = self.write_particles_csv_in_rounds(w);
        self.gather_measured_on_first_rank();
        written
    }

    /// After the last step of a run on ranks holding halos, before its last outputs: give back
    /// what only a further step reads (the rates, the half step's state, the per-row constants,
    /// the neighbour lists and the last good state), so that the last snapshot pieces and
    /// [`Solver::end_on_first_rank`] come below the steps' peak. The particles stay. No step may
    /// follow. Nothing to do when the ranks hold every row, or in one process.
    pub fn end_steps(&mut self) {
        if let Some(rk) = self.ranks.as_mut().filter(|rk| rk.layout.is_some()) {
            rk.ended = true;
            self.last_good = self.last_good.take().map(|_| Box::default());
            self.drop_step_state();
        }
    }

    /// `particles.csv` on rank 0 from every rank's own rows, rank `r`'s sent in the `r`-th round
    /// (packed only then), so that rank 0 holds one rank's rows at a time and never the file.
    fn write_particles_csv_in_rounds(&self, w: Option<&mut dyn Write>) -> std::io::Result<()> {
        let rk = self.ranks.as_ref().expect("ranks");
        let l = rk.layout.as_ref().expect("halo layout");
        let (ex, rank) = (&*rk.exchange, rk.exchange.rank());
        let columns = csv_columns(&self.particles, &self.scenario);
        let width: usize = columns.iter().map(csv_width).sum();
        let (size, mut w) = (ex.size(), w.filter(|_| rank == 0));
        let mut result = Ok(());
        let mut text = format!("{}\n", particles_header());
        for r in 0..size {
            let rows = l.bounds[r]..l.bounds[r + 1];
            let (mut send, mut recv, mut local) = (vec![0; size], vec![0; size], Vec::new());
            if rank == r {
                local.reserve(l.own.len() * width);
                l.own.clone().for_each(|i| pack_csv_row(&columns, i, &mut local));
                send[0] = local.len();
            }
            if rank == 0 {
                recv[r] = rows.len() * width;
            }
            let mut all = vec![0.0; recv[r]];
            ex.all_to_all(&local, &send, &mut all, &recv);
            drop(local);
            let Some(w) = w.as_mut().filter(|_| result.is_ok()) else { continue };
            for (k, row) in all.chunks_exact(width.max(1)).enumerate() {
                format_csv_row(&mut text, rows.start + k, &columns, row);
                if (k + 1) % CSV_ROWS_PER_WRITE == 0 || k + 1 == rows.len() {
                    result = w.write_all(text.as_bytes());
                    text.clear();
                }
            }
        }
        match w {
            Some(w) if result.is_ok() => w.write_all(text.as_bytes()),
            _ => result,
        }
    }

    /// Rank 0 receives every row of the columns the figures of `summary.json` read (position,
    /// velocity, mass, density, specific internal energy, body, damage) and gives back every
    /// other per-row column; the other ranks keep their rows.
    fn gather_measured_on_first_rank(&mut self) {
        let Some(mut rk) = self.ranks.take() else { return };
        if let Some(l) = rk.layout.as_ref() {
            rk.ended = true;
            let root = rk.exchange.rank() == 0;
            let p = &mut self.particles;
            let mut cols = vec![
                Column::Vec3(&mut p.x),
                Column::Vec3(&mut p.v),
                Column::Real(&mut p.m),
                Column::Real(&mut p.rho),
                Column::Real(&mut p.e),
                Column::Index(&mut p.body),
            ];
            cols.extend(p.damage.as_mut().map(Column::Real));
            gather_columns(&*rk.exchange, &mut cols, l, Some(0));
            drop(cols);
            if root {
                self.particles = measured_rows(std::mem::take(&mut self.particles), l.n_global);
                rk.layout = None;
                rk.measured_only = true;
            }
        }
        self.ranks = Some(rk);
    }

    /// True on rank 0 after [`Solver::end_on_first_rank`] on ranks holding halos: the particles hold every
    /// row of the measured columns only (the others are empty), for `summary.json`.
    pub fn summary_state_only(&self) -> bool {
        self.ranks.as_ref().is_some_and(|rk| rk.measured_only)
    }
}

/// The gathered columns of `p` as the particles of `n` real rows, every other per-row column
/// empty, the bodies' ranges found again (bodies are consecutive global ids).
fn measured_rows(p: Particles, n: usize) -> Particles {
    let mut q = Particles {
        x: p.x,
        v: p.v,
        m: p.m,
        rho: p.rho,
        e: p.e,
        body: p.body,
        damage: p.damage,
        n_real: n,
        body_ranges: p.body_ranges,
        s: p.s.map(|_| Vec::new()),
        eps_p: p.eps_p.map(|_| Vec::new()),
        sigma_eff: p.sigma_eff.map(|_| Vec::new()),
        temperature: p.temperature.map(|_| Vec::new()),
        viscosity_multiplier: p.viscosity_multiplier.map(|_| Vec::new()),
        smoothing_tensor: p.smoothing_tensor.map(|_| Vec::new()),
        ..Default::default()
    };
    super::super::rows::find_body_ranges(&mut q);
    q
}
