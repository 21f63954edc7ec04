//! The other rows' values of a per-row neighbour sum that each rank evaluates for its own rows
//! only (docs/parallel.md, "Stages that sum over the lists"): the summation density (its number
//! density, then its density), the kernel-correction matrices, the XSPH velocity and the velocity
//! gradient of anisotropic smoothing. Such a sum reads a row's list, which a rank holds for its
//! own rows only; the rows it holds besides (its halo, or every other row when it holds them all)
//! take their owners' values, the same bits as one process's.

use super::Ranks;
use crate::solver::rows::Column;
use std::time::Instant;

impl Ranks {
    /// After a per-row sum that this rank evaluated for its rows [`Ranks::pass_rows`]: set every
    /// other real row that it holds in `col` from the row's owner. With halos each owner sends
    /// every rank the rows of its halo (the plan of the pair pass's exchange, `Layout::export`
    /// and `Layout::import`); holding every row, the ranks gather every rank's rows. A
    /// collective.
    pub(crate) fn share_rows(&mut self, col: &mut Column<'_>) {
        let t0 = Instant::now();
        let width = col.width();
        if self.layout.is_none() {
            self.local.clear();
            for i in self.own() {
                col.pack(i, &mut self.local);
            }
            self.gather_rows(width);
            for (i, v) in self.all.chunks_exact(width).enumerate() {
                col.set(i, v);
            }
            return;
        }
        self.receive_halo_rows(width, |i, out| col.pack(i, out));
        let l = self.layout.as_ref().expect("a halo layout");
        for (&i, v) in l.import.iter().flatten().zip(self.all.chunks_exact(width)) {
            col.set(i, v);
        }
        self.seconds += t0.elapsed().as_secs_f64();
    }

    /// With halos: the `width` values that `pack` writes of each row that this rank owns and
    /// other ranks hold in their halos, sent to them (a personal exchange), and those of this
    /// rank's halo rows received into `self.all`, in the order of `Layout::import`. A
    /// collective.
    pub(crate) fn receive_halo_rows(&mut self, width: usize, pack: impl Fn(usize, &mut Vec<f64>)) {
        let l = self.layout.as_ref().expect("a halo layout");
        self.local.clear();
        for &i in l.export.iter().flatten() {
            pack(i, &mut self.local);
        }
        let sent: Vec<usize> = l.export.iter().map(|e| e.len() * width).collect();
        let received: Vec<usize> = l.import.iter().map(|i| i.len() * width).collect();
        self.all.resize(received.iter().sum(), 0.0);
        self.exchange.all_to_all(&self.local, &sent, &mut self.all, &received);
        self.values += self.all.len() as u64;
    }
}

/// [`Ranks::share_rows`] on several ranks (`ranks`); nothing in one process, which evaluates every
/// row.
pub(crate) fn share_rows(ranks: Option<&mut Ranks>, mut col: Column<'_>) {
    if let Some(rk) = ranks {
        rk.share_rows(&mut col);
    }
}
