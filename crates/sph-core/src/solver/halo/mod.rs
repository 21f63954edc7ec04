//! The halo decomposition (docs/parallel.md): on several ranks, each rank holds only the rows it
//! owns and their halo, the other ranks' rows that its own rows' neighbour lists name, in
//! ascending global id, and keeps the serial run's bits.
//!
//! - **At a rebuild** the rows are cut by the weights of the last build; each rank lists its new
//!   own rows among the rows the old owners send it, those of its range and those within reach
//!   of its rows' bounding box ([`candidates`]; no rank holds every position), which gives one
//!   process's lists, and takes its new halo: a row new to a rank arrives whole from its former
//!   owner, every per-row column ([`super::rows`]). The lists are then renumbered locally; an
//!   increasing map, so every row keeps its neighbours in the serial order.
//! - **Every step** each rank evaluates the pair pass for its own rows and sends each rank the
//!   pass's outputs of the rows that rank holds in its halo; so do the other sums over the lists
//!   (summation density, kernel correction, XSPH, the anisotropic smoothing's velocity gradient:
//!   [`crate::ranks::Ranks::share_rows`]), and so does a user's damage law, which only the owner
//!   calls. Every other stage is per row and runs on the halo rows too, from the same bits,
//!   giving the owner's bits. The halo's state therefore needs no other exchange.
//! - **Sums and decisions** are taken over the own rows and merged across the ranks: the exact
//!   sums limb by limb, the time step as the smallest (with the lowest global id on ties), the
//!   Verlet check as the largest displacement; a failed health check replicates the state and
//!   names the particle as one process does.
//!
//! Between two calls of [`Solver::replicate`] the public particle fields hold this rank's rows
//! only; the measures and [`Solver::checkpoint`] read the whole state, so call it (or, at the
//! end, [`Solver::gather_on_first_rank`]) before them. A snapshot piece and a checkpoint part
//! need only the own rows ([`Solver::own_piece`], [`Solver::checkpoint_part`]).

mod candidates;
mod end;
mod gather;
mod probes;
pub(crate) mod setup;

use super::rows::Source;
use super::Solver;
use crate::boundary;
use crate::exact_sum::ExactSum;
use crate::math::{Real, Vec3};
use crate::neighbors::NeighbourList;
use crate::par::{exact_accumulators, exact_sums};
use crate::ranks::layout::{exports, halo_by_owner, local_of, owner, Layout};
use crate::ranks::{exchange_index_lists, exchange_lists, max_over_ranks, merge_sums, Exchange, Ranks};
use candidates::Candidates;
use gather::gather_columns;

impl Solver {
    /// Hold only this rank's own rows and their halo from now on (`true`), or every row again
    /// (`false`, [`Solver::replicate`]). Returns whether the decomposition is on: it needs a run
    /// on several ranks. The bits are those of
    /// the serial run either way. While on, the public `particles` hold this rank's rows only
    /// ([`Solver::global_ids`]) between the calls of [`Solver::replicate`], which the measures
    /// and the writers need first.
    pub fn set_halo_decomposition(&mut self, on: bool) -> bool {
        if !(on && self.ranks.is_some()) {
            self.replicate();
            if let Some(rk) = self.ranks.as_mut() {
                rk.halo = false;
            }
            return false;
        }
        let rk = self.ranks.as_mut().expect("ranks");
        rk.halo = true;
        if rk.layout.is_none() {
            self.rebuild_neighbours();
        }
        true
    }

    /// True when this rank holds only its own rows and their halo.
    pub fn holds_halo_only(&self) -> bool {
        self.ranks.as_ref().is_some_and(|rk| rk.layout.is_some())
    }

    /// The global id of every local real row (`None` when this process holds every row).
    pub fn global_ids(&self) -> Option<&[usize]> {
        self.ranks.as_ref()?.layout.as_ref().map(|l| l.gids.as_slice())
    }

    /// On several ranks: this rank, the row bounds of every rank's own rows (global ids, as
    /// [`Solver::rank_rows`]) and the local rows holding this rank's own rows (those global
    /// rows, in order): what a rank writes as its piece of a snapshot. `None` in one process.
    pub fn own_piece(&self) -> Option<(usize, &[usize], std::ops::Range<usize>)> {
        let (rank, bounds) = self.rank_rows()?;
        let local = match self.ranks.as_ref().and_then(|rk| rk.layout.as_ref()) {
            Some(l) => l.own.clone(),
            None => bounds[rank]..bounds[rank + 1],
        };
        Some((rank, bounds, local))
    }

    /// On several ranks, gather every rank's resident set and its peak so far into the exchange
    /// statistics ([`crate::ranks::ExchangeStats::resident_bytes`]), with the rows each laid out
    /// at its start ([`crate::ranks::ExchangeStats::laid_out_per_rank`]): called after the last step,
    /// before the outputs gather the whole state. A collective; nothing in one process.
    pub fn note_resident_sets(&mut self) {
        let Some(rk) = self.ranks.as_mut() else { return };
        let size = rk.exchange.size();
        let (now, peak) = crate::ranks::resident_bytes().unwrap_or((0, 0));
        let mut all = vec![0.0; 3 * size];
        rk.exchange.all_gather(&[now as f64, peak as f64, rk.laid_out as f64], &vec![3; size], &mut all);
        rk.resident = all.chunks_exact(3).map(|v| (v[0] as u64, v[1] as u64)).collect();
        rk.laid_out_all = all.chunks_exact(3).map(|v| v[2] as usize).collect();
    }

    /// The local rows whose sums this rank contributes (all rows when it holds every row).
    pub(crate) fn own_rows(&self) -> std::ops::Range<usize> {
        match self.ranks.as_ref().and_then(|rk| rk.layout.as_ref()) {
            Some(l) => l.own.clone(),
            None => 0..self.particles.n_real,
        }
    }

    /// Merge this rank's exact accumulators with the other ranks' when each holds some rows.
    pub(crate) fn merge_own_sums(&self, sums: &mut [ExactSum]) {
        if let Some(rk) = self.ranks.as_ref().filter(|rk| rk.layout.is_some()) {
            merge_sums(&*rk.exchange, sums);
        }
    }

    /// `sum_i term(i)` over every real row of the run, exact ([`crate::par::exact_sums`]): over
    /// this rank's own rows merged with the other ranks' when each holds some rows.
    pub(crate) fn own_sums<const K: usize>(&self, term: impl Fn(usize) -> [f64; K] + Sync) -> [f64; K] {
        if !self.holds_halo_only() {
            return exact_sums(self.particles.n_real, term);
        }
        let own = self.own_rows();
        let mut acc = exact_accumulators(self.particles.n_real, |i| if own.contains(&i) { term(i) } else { [0.0; K] });
        self.merge_own_sums(&mut acc);
        acc.map(|s| s.value())
    }

    /// The time step and the particle that sets it, over every rank: the smallest step, the
    /// lowest global id on ties (what one process's scan finds).
    pub(crate) fn step_over_ranks(&self, dt: Real, who: Option<usize>) -> (Real, Option<usize>) {
        let Some((rk, l)) = self.ranks.as_ref().and_then(|rk| rk.layout.as_ref().map(|l| (rk, l))) else {
            return (dt, who);
        };
        let size = rk.exchange.size();
        let mut all = vec![0.0; 2 * size];
        let gid = who.map_or(-1.0, |i| l.gids[i] as f64);
        rk.exchange.all_gather(&[dt, gid], &vec![2; size], &mut all);
        let best = all.chunks_exact(2).fold((Real::INFINITY, -1.0), |b, v| {
            let better = v[0] < b.0 || (v[0] == b.0 && v[1] >= 0.0 && (b.1 < 0.0 || v[1] < b.1));
            if better {
                (v[0], v[1])
            } else {
                b
            }
        });
        (best.0, (best.1 >= 0.0).then_some(best.1 as usize))
    }

    /// The Verlet check of a scene with walls over every rank (walls do not move: absolute
    /// displacements), `2 max |d| + SUPPORT max dh`, the largest over the ranks: the value of
    /// `skin_used_global` in one process.
    pub(crate) fn skin_used_over_ranks(&self) -> Real {
        let (p, nb) = (&self.particles, &self.neighbours);
        let widen = self.list_support() / self.scenario.kernel.support();
        let own = self.own_rows();
        let rk = self.ranks.as_ref().expect("ranks");
        let (mut dh, mut r2): (Real, Real) = (0.0, 0.0);
        for i in own {
            dh = dh.max(p.h[i] - widen * nb.h_build[i]);
            let d2 = (p.x[i] - nb.x_build[i]).norm_squared();
            r2 = if d2.is_nan() || r2.is_nan() { Real::NAN } else { r2.max(d2) };
        }
        let dh = if dh.is_nan() || r2.is_nan() { Real::NAN } else { dh };
        let used = 2.0 * r2.sqrt() + self.scenario.kernel.support() * dh;
        max_over_ranks(&*rk.exchange, used)
    }

    /// A rebuild of the halo decomposition (the module documentation).
    pub(crate) fn rebuild_halo(&mut self) {
        let mut rk = self.ranks.take().expect("a halo rebuild on ranks");
        let old = rk.layout.take();
        rk.cut_for_build(old.as_ref().map_or(self.particles.n_real, |l| l.n_global));
        let own = rk.own();
        let cand = self.candidates(&rk, old.as_ref());
        let l = self.list_own_rows(&mut rk, cand);
        rk.arrived_rows += self.migrate(&*rk.exchange, &l.gids, old.as_ref());
        self.particles.set_ghosts(l.ghosts);
        boundary::refresh_ghosts(&self.walls, &mut self.particles);
        let (nloc, start) = (l.gids.len(), l.gids.partition_point(|&g| g < own.start));
        self.neighbours.nl = l.nl.into_translated(nloc, start, l.own, |j| l.local[j as usize]);
        let nb = &mut self.neighbours;
        nb.x_build.clear();
        nb.x_build.extend_from_slice(&self.particles.x[..nloc]);
        nb.h_build.clear();
        nb.h_build.extend_from_slice(&self.particles.h[..nloc]);
        rk.layout = Some(new_layout(&rk, l.gids, start..start + own.len()));
        rk.shrink_scratch();
        self.ranks = Some(rk);
        self.shrink_row_buffers();
        self.counters.rebuilds += 1;
    }

    /// List this rank's new own rows among the candidates, with the ghosts selected among them,
    /// and find the rows it must hold ([`Listed`]).
    fn list_own_rows(&mut self, rk: &mut Ranks, cand: Candidates) -> Listed {
        let Candidates { gids: cgids, x, h } = cand;
        let (nc, own) = (cgids.len(), candidates::range_of(&cgids, &rk.own()));
        let (x, h, ghosts) = self.with_ghost_images(x, h);
        // The old lists' buffers are reused for the new ones (not both in memory).
        let mut nl = std::mem::take(&mut self.neighbours.nl);
        let (support, skin) = (self.list_support(), self.neighbours.skin);
        nl.rebuild_rows(self.scenario.neighbour_search, &x, &h, (nc, own.clone()), support, skin);
        drop((x, h));
        rk.after_build_rows(&nl, own.clone());
        rk.listed_among = nc;
        let (held, named) = held_rows(&nl, own.clone(), nc, &ghosts);
        let gids = cgids.iter().zip(&held).filter(|(_, &k)| k).map(|(&g, _)| g).collect();
        let local = local_numbering(&held, &named);
        let kept = ghosts.iter().zip(&named).filter(|(_, &k)| k);
        let ghosts = kept.map(|(&(parent, f), _)| (local[parent as usize], f)).collect();
        Listed { nl, own, gids, local, ghosts }
    }

    /// After the rows held changed: give back what the buffers sized for more rows hold beyond
    /// their length (the whole run's, before the first halo rebuild), so that a rank's memory
    /// follows its rows.
    fn shrink_row_buffers(&mut self) {
        self.particles.shrink_to_fit();
        self.half_step.shrink_to_fit();
        self.rates.balsara_next.shrink_to_fit();
        self.neighbours.x_build.shrink_to_fit();
        self.neighbours.h_build.shrink_to_fit();
        if let Some(lg) = self.last_good.as_mut() {
            lg.particles.shrink_to_fit();
        }
    }

    /// The points this rank lists its new own rows among: every row when it holds the whole
    /// state, else those the old owners send ([`candidates::exchange_candidates`]).
    fn candidates(&self, rk: &Ranks, old: Option<&Layout>) -> Candidates {
        let p = &self.particles;
        let Some(l) = old else { return Candidates::every_row(&p.x[..p.n_real], &p.h[..p.n_real]) };
        let (support, skin) = (self.list_support(), self.neighbours.skin);
        let radius = |h: Real| support * h + skin;
        candidates::exchange_candidates(&*rk.exchange, l, (&p.x, &p.h), &rk.bounds, radius, &self.walls)
    }

    /// The candidates' positions `x` and smoothing lengths `h` with the wall images appended (the
    /// ghost rows of one process's selection whose parents are candidates, in its order), and
    /// the ghosts as (parent candidate, frame).
    fn with_ghost_images(&self, mut x: Vec<Vec3>, mut h: Vec<Real>) -> (Vec<Vec3>, Vec<Real>, Vec<(u32, u16)>) {
        let (support, skin) = (self.list_support(), self.neighbours.skin);
        let ghosts = if self.plan.ghosts {
            boundary::select_ghosts_at(&self.walls, &x, |i| support * h[i] + skin)
        } else {
            Vec::new()
        };
        let frames = boundary::ghost_frames(&self.walls);
        for &(parent, f) in &ghosts {
            let image = frames[f as usize].image(&self.walls, &x[parent as usize]);
            x.push(image);
            h.push(h[parent as usize]);
        }
        (x, h, ghosts)
    }

    /// Make the local rows those of `gids`: the rows this rank holds stay, the others arrive
    /// whole from their owners under the old layout (all rows are held without one). Each rank
    /// asks the owners for its missing rows and receives only those ([`exchange_lists`]).
    fn migrate(&mut self, ex: &dyn Exchange, gids: &[usize], old: Option<&Layout>) -> u64 {
        let width = self.row_width();
        let (sources, packed): (Vec<Source>, Vec<f64>) = match old {
            None => (gids.iter().map(|&g| Source::Local(g)).collect(), Vec::new()),
            Some(l) => {
                let mut asked = vec![Vec::new(); ex.size()];
                for &g in gids.iter().filter(|&&g| local_of(&l.gids, g).is_none()) {
                    asked[owner(&l.bounds, g)].push(g);
                }
                let sent: Vec<Vec<f64>> = exchange_index_lists(ex, &asked)
                    .iter()
                    .map(|w| {
                        let mut rows = Vec::with_capacity(w.len() * width);
                        let at = w.iter().map(|&g| local_of(&l.gids, g).expect("an owner holds its rows"));
                        self.pack_row_values(at, &mut rows);
                        rows
                    })
                    .collect();
                // The rows arrive owner by owner, each owner's in the order asked (ascending).
                let mut next: Vec<usize> =
                    asked.iter().scan(0, |at, a| Some(std::mem::replace(at, *at + a.len()))).collect();
                let sources = gids
                    .iter()
                    .map(|&g| match local_of(&l.gids, g) {
                        Some(i) => Source::Local(i),
                        None => {
                            let o = owner(&l.bounds, g);
                            next[o] += 1;
                            Source::Packed(next[o] - 1)
                        }
                    })
                    .collect();
                (sources, exchange_lists(ex, &sent).concat())
            }
        };
        let arrived = sources.iter().filter(|s| matches!(s, Source::Packed(_))).count();
        self.assemble_rows(&sources, &packed);
        arrived as u64
    }

    /// The health check on several ranks holding halos: each rank checks its rows; if any fails,
    /// the state is replicated and checked as in one process, which names the same particle
    /// with the same values on every rank.
    pub(crate) fn health_check_over_ranks(&mut self) -> Result<(), crate::error::SimError> {
        let failed = self.health_check().is_err();
        let rk = self.ranks.as_ref().expect("ranks");
        if max_over_ranks(&*rk.exchange, f64::from(u8::from(failed))) == 0.0 {
            return Ok(());
        }
        self.replicate();
        self.health_check()
    }
}

/// The rows a rank must hold for its own rows `own` (of `n` real rows): its own, every real row
/// their lists name, and the parent of every ghost row they name; and which ghost rows are named.
fn held_rows(
    nl: &NeighbourList,
    own: std::ops::Range<usize>,
    n: usize,
    ghosts: &[(u32, u16)],
) -> (Vec<bool>, Vec<bool>) {
    let mut held = vec![false; n];
    let mut named = vec![false; ghosts.len()];
    for i in own {
        held[i] = true;
        for &j in nl.row(i) {
            let j = j as usize;
            if j < n {
                held[j] = true;
            } else {
                named[j - n] = true;
                held[ghosts[j - n].0 as usize] = true;
            }
        }
    }
    (held, named)
}

/// What a rank's new own rows' lists ask it to hold ([`Solver::list_own_rows`]).
struct Listed {
    /// The own rows' lists in the candidates' numbering (real candidates, then their ghosts).
    nl: NeighbourList,
    /// The own rows in the candidates' numbering.
    own: std::ops::Range<usize>,
    /// The global ids of the real rows to hold, ascending.
    gids: Vec<usize>,
    /// The local index of every listed point (`u32::MAX` for those not held).
    local: Vec<u32>,
    /// The ghost rows to hold: (local parent, frame), in the serial order.
    ghosts: Vec<(u32, u16)>,
}

/// The local index of every listed point (`u32::MAX` for those not held): the held real points
/// in their order, then the named ghost rows in theirs.
fn local_numbering(held: &[bool], named: &[bool]) -> Vec<u32> {
    let mut local = vec![u32::MAX; held.len() + named.len()];
    let mut next = 0;
    for (l, &is) in local.iter_mut().zip(held.iter().chain(named)) {
        if is {
            *l = next;
            next += 1;
        }
    }
    local
}

/// The layout of the held rows `gids` (own rows `own`, local) under the cut of this build, with
/// the plan of the exchange after every pass: each rank asks the owners of its halo rows for
/// them ([`exchange_lists`]), so that each owner knows what to send whom. A collective.
fn new_layout(rk: &Ranks, gids: Vec<usize>, own: std::ops::Range<usize>) -> Layout {
    let (asked, import) = halo_by_owner(&gids, &rk.own(), &rk.bounds);
    let export = exports(&gids, &exchange_index_lists(&*rk.exchange, &asked));
    Layout { gids, own, n_global: *rk.bounds.last().expect("bounds"), bounds: rk.bounds.clone(), export, import }
}
