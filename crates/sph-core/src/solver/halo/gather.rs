//! The whole state from the ranks' own rows: on every rank ([`Solver::replicate`], for a run
//! that stops early: a failed step, an interrupt) or on rank 0 alone at the end of a run
//! ([`Solver::gather_on_first_rank`], for the outputs that read every row).

use super::super::rows::{self, Source};
use super::super::Solver;
use crate::neighbors::NeighbourList;
use crate::ranks::layout::Layout;
use crate::ranks::Exchange;

impl Solver {
    /// Hold every row again, bit for bit the serial state, with the lists of every row rebuilt
    /// (the pairs inside the support are the same whenever a list is built). A collective when
    /// the ranks hold halos; nothing to do otherwise. The measures and the writers read the whole
    /// state: call this before them.
    pub fn replicate(&mut self) {
        let Some(mut rk) = self.ranks.take() else { return };
        let Some(l) = rk.layout.take() else {
            self.ranks = Some(rk);
            return;
        };
        gather_columns(&*rk.exchange, &mut self.row_columns(), &l, None);
        self.hold_every_row(l.n_global);
        // The last good state, in the layout it was saved in.
        if let Some(lg) = self.last_good.as_mut().filter(|lg| lg.valid) {
            if let Some(ll) = lg.layout.take() {
                gather_columns(&*rk.exchange, &mut rows::particle_columns(&mut lg.particles), &ll, None);
                rows::finish_rows(&mut lg.particles, ll.n_global);
            }
        }
        let halo = std::mem::replace(&mut rk.halo, false);
        self.ranks = Some(rk);
        self.rebuild_neighbours();
        self.ranks.as_mut().expect("ranks").halo = halo;
    }

    /// The end of a run on ranks holding halos: the particles of every row gathered on rank 0
    /// alone, which then holds the serial state's particles, bit for bit, for the outputs that
    /// read every row (`particles.csv`, the measures of `summary.json`); the other ranks keep
    /// their own rows and their halo (their snapshot pieces). So no rank but rank 0 ever holds
    /// the whole run, and rank 0 only its particle fields: what only a further step reads is
    /// given back on every rank (the last good state: a failed run replicates instead,
    /// [`Solver::replicate`]) and on rank 0 is not gathered (the rates, the per-row constants,
    /// the neighbour lists). No step may follow. A collective; nothing to do when the ranks
    /// hold every row.
    pub fn gather_on_first_rank(&mut self) {
        let Some(mut rk) = self.ranks.take() else { return };
        if let Some(l) = rk.layout.as_ref() {
            rk.ended = true;
            self.last_good = self.last_good.take().map(|_| Box::default());
            let root = rk.exchange.rank() == 0;
            if root {
                self.drop_step_state();
            }
            gather_columns(&*rk.exchange, &mut rows::particle_columns(&mut self.particles), l, Some(0));
            if root {
                self.hold_every_row(l.n_global);
                rk.layout = None;
            }
        }
        self.ranks = Some(rk);
    }

    /// Give back what only a further step reads: the rates, the half step's state, the per-row
    /// constants and the neighbour lists (rank 0 at the end, before it gathers the rows).
    pub(super) fn drop_step_state(&mut self) {
        self.rates = Default::default();
        self.half_step = Default::default();
        self.consts.h0 = Vec::new();
        self.consts.volume0_number0 = Vec::new();
        self.neighbours.nl = NeighbourList::default();
        self.neighbours.x_build = Vec::new();
        self.neighbours.h_build = Vec::new();
    }

    /// After the columns were gathered: `n` real rows, no ghost rows (the flaws are every row's
    /// already).
    fn hold_every_row(&mut self, n: usize) {
        rows::finish_rows(&mut self.particles, n);
    }
}

/// Every column of `cols` made the whole run's, in global order, from every rank's own rows of
/// `layout`, on every rank (`root` `None`) or on rank `root` alone (the others' columns stay as
/// they are): one column at a time, so that the gathered buffer is one column of the run, not a
/// packed row of every column.
pub(super) fn gather_columns(ex: &dyn Exchange, cols: &mut [rows::Column<'_>], layout: &Layout, root: Option<usize>) {
    let sources: Vec<Source> = (0..layout.n_global).map(Source::Packed).collect();
    let size = ex.size();
    for c in cols.iter_mut() {
        let width = c.width();
        let mut local = Vec::with_capacity(layout.own.len() * width);
        for i in layout.own.clone() {
            c.pack(i, &mut local);
        }
        let counts: Vec<usize> = layout.bounds.windows(2).map(|b| (b[1] - b[0]) * width).collect();
        let receives = root.is_none_or(|r| r == ex.rank());
        let mut all = vec![0.0; if receives { layout.n_global * width } else { 0 }];
        match root {
            None => ex.all_gather(&local, &counts, &mut all),
            Some(r) => {
                let mut send = vec![0; size];
                send[r] = local.len();
                let recv = if receives { counts } else { vec![0; size] };
                ex.all_to_all(&local, &send, &mut all, &recv);
            }
        }
        drop(local);
        if receives {
            c.assemble(&sources, &all, width, 0);
        }
    }
}
