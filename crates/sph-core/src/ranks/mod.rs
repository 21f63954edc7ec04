//! One scenario on several processes (ranks): the partition of the rows among the ranks and the
//! exchange the solver calls to share what each rank evaluated (docs/parallel.md).
//!
//! **This is the first slice: replicated state.** Every rank holds every particle and runs every
//! stage of the step on all of them, except the neighbour queries of a rebuild, the fused pair pass
//! (the bulk of a step's work) and the other sums over the lists ([`share`]): each rank lists and
//! evaluates only the rows it owns, a contiguous range of global ids weighted by the rows'
//! neighbour counts ([`partition`]; a body's rows are in recursive-bisection order,
//! `crate::scenario::bisection`, so such a range is a compact piece of the body), and the ranks
//! then gather every row's results ([`Exchange::all_gather`]). A row's arithmetic does not depend
//! on which rank evaluates it (its neighbours are the same, in the same order: ascending global
//! id), the gathered values are copies of the bits, and the totals of the pass are exact sums, so
//! a run on any number of ranks has the bits of the serial run. The halo decomposition
//! (`crate::solver::Solver::set_halo_decomposition`: each rank holding only its own rows and
//! their halo, `layout`) keeps the partition, the own rows' lists and the owner-computes rule
//! of this slice.
//!
//! The exchange is a trait so that the solver does not depend on MPI: the `mpi` cargo feature
//! provides `mpi::World`, an implementation over rsmpi's world communicator, and [`Threads`] makes
//! ranks of the threads of one process (for the tests, in every build).

mod collective;
mod share;
pub(crate) use share::share_rows;
pub(crate) mod layout;
#[cfg(feature = "mpi")]
pub mod mpi;
mod threads;

pub use collective::{
    exchange_index_lists, exchange_lists, gather_lists, indices_as_values, max_over_ranks, merge_sums,
};

pub use threads::Threads;

use crate::neighbors::NeighbourList;
use crate::solver::stages::force_pass::pass::RowTerms;
use std::ops::Range;

/// What the solver needs of the other ranks.
pub trait Exchange: Send + Sync {
    /// This process's rank, `0..size`.
    fn rank(&self) -> usize;
    /// Number of ranks.
    fn size(&self) -> usize;
    /// Every rank's `local` (rank `r` contributes `counts[r]` values), concatenated in rank order
    /// into `all` (`sum counts` values), on every rank. A collective: every rank calls it.
    fn all_gather(&self, local: &[f64], counts: &[usize], all: &mut [f64]);
    /// Personal exchange: `send` holds, in rank order, `send_counts[q]` values for each rank `q`;
    /// `recv` receives, in rank order, the `recv_counts[q]` values rank `q` sent to this one. A
    /// collective: every rank calls it (with counts that agree: see [`exchange_lists`]).
    fn all_to_all(&self, send: &[f64], send_counts: &[usize], recv: &mut [f64], recv_counts: &[usize]);
}

/// The rows `0..weights.len()` cut into `parts` contiguous ranges of nearly equal total weight
/// (`parts + 1` bounds, the first 0 and the last `weights.len()`): range `r` is
/// `bounds[r]..bounds[r + 1]`. Integer arithmetic only, so every rank computes the same bounds.
pub fn partition(weights: &[u64], parts: usize) -> Vec<usize> {
    assert!(parts > 0, "a partition into no parts");
    let total: u128 = weights.iter().map(|&w| w as u128).sum();
    let mut bounds = Vec::with_capacity(parts + 1);
    bounds.push(0);
    let (mut row, mut prefix) = (0usize, 0u128);
    for k in 1..parts {
        // The first row whose prefix sum reaches k/parts of the total.
        let target = total * k as u128 / parts as u128;
        while row < weights.len() && prefix + (weights[row] as u128) <= target {
            prefix += weights[row] as u128;
            row += 1;
        }
        bounds.push(row);
    }
    bounds.push(weights.len());
    bounds
}

/// The rows `0..rows` cut into `parts` contiguous ranges of equal size but for one row (`parts + 1`
/// bounds, `bounds[r] = r rows / parts`): the [`partition`] of equal weights, without them.
pub fn even_bounds(rows: usize, parts: usize) -> Vec<usize> {
    assert!(parts > 0, "a partition into no parts");
    (0..=parts).map(|r| (r as u128 * rows as u128 / parts as u128) as usize).collect()
}

/// For each rank of the cut `bounds` ([`partition`]), its halo: the number of distinct real rows
/// outside its range that its rows' neighbour lists name (`j < n_real`; ghost rows are images of
/// real rows and are not counted). That is what a halo decomposition with this cut would have to
/// receive every step (the neighbours within the search radius plus the Verlet skin).
pub fn halo_rows(nl: &NeighbourList, bounds: &[usize], n_real: usize) -> Vec<usize> {
    // `seen[j] == r + 1`: row `j` already counted for rank `r` (no clearing between ranks).
    let mut seen = vec![0u32; n_real];
    bounds
        .windows(2)
        .enumerate()
        .map(|(r, b)| {
            let mut count = 0;
            for i in b[0]..b[1] {
                // A row is sorted: the other ranks' real rows are the entries below the range
                // and those from its end up to the first ghost.
                let row = nl.row(i);
                let below = row.partition_point(|&j| (j as usize) < b[0]);
                let (above, real) =
                    (row.partition_point(|&j| (j as usize) < b[1]), row.partition_point(|&j| (j as usize) < n_real));
                for &j in row[..below].iter().chain(&row[above..real]) {
                    let j = j as usize;
                    if seen[j] != r as u32 + 1 {
                        seen[j] = r as u32 + 1;
                        count += 1;
                    }
                }
            }
            count
        })
        .collect()
}

/// The ranks of a run and the rows each one owns.
pub(crate) struct Ranks {
    /// The exchange with the other ranks.
    pub(crate) exchange: Box<dyn Exchange>,
    /// Row bounds of the ranks ([`partition`]), set at every neighbour-list rebuild.
    pub(crate) bounds: Vec<usize>,
    /// Every row's weight (its list length plus one) at the last build, gathered from the ranks
    /// that listed it (empty before the first build: equal weights). The cut is made from them
    /// before each rebuild ([`Ranks::cut_for_build`]), and each rank lists only its own rows.
    weights: Vec<u64>,
    /// Every rank's halo at the last build, gathered.
    halos: Vec<usize>,
    /// The pass's terms of the totals of this rank's rows, in row order.
    pub(crate) terms: Vec<RowTerms>,
    /// Scratch: this rank's packed rows, and every rank's.
    pub(crate) local: Vec<f64>,
    pub(crate) all: Vec<f64>,
    /// Wall-clock seconds spent in the exchange, and values gathered (for reports).
    pub(crate) seconds: f64,
    pub(crate) values: u64,
    /// True when this rank holds only its own rows and their halo from the next rebuild on
    /// ([`crate::solver::Solver::set_halo_decomposition`]).
    pub(crate) halo: bool,
    /// The rows this rank holds, when it holds only its own and their halo (`None`: every row).
    pub(crate) layout: Option<layout::Layout>,
    /// Rows that arrived from other ranks at the rebuilds with halos (the migration).
    pub(crate) arrived_rows: u64,
    /// The points this rank listed its own rows among at the last rebuild of the halo
    /// decomposition (0 before any; every row when the halos were taken from the whole state).
    pub(crate) listed_among: usize,
    /// Every rank's resident set and its peak (bytes) after its steps, when gathered
    /// ([`crate::solver::Solver::note_resident_sets`]).
    pub(crate) resident: Vec<(u64, u64)>,
    /// True once the rows were gathered on rank 0 at the end of the run
    /// ([`crate::solver::Solver::gather_on_first_rank`]): no step may follow.
    pub(crate) ended: bool,
    /// The whole run's row range of every body (global ids), as the setup or the restored
    /// checkpoint laid them out: what a checkpoint part of the halo decomposition records.
    pub(crate) body_ranges: Vec<Range<usize>>,
    /// The real rows this rank laid out at the setup or read at a resume (its share with halos
    /// from the setup; every row otherwise), and every rank's, gathered with the resident sets.
    pub(crate) laid_out: usize,
    pub(crate) laid_out_all: Vec<usize>,
    /// True on rank 0 once it holds the measured columns of every row alone
    /// ([`crate::solver::Solver::end_on_first_rank`]).
    pub(crate) measured_only: bool,
}

impl Ranks {
    pub(crate) fn new(exchange: Box<dyn Exchange>) -> Ranks {
        Ranks {
            exchange,
            bounds: Vec::new(),
            weights: Vec::new(),
            halos: Vec::new(),
            terms: Vec::new(),
            local: Vec::new(),
            all: Vec::new(),
            seconds: 0.0,
            values: 0,
            halo: false,
            layout: None,
            arrived_rows: 0,
            listed_among: 0,
            resident: Vec::new(),
            ended: false,
            body_ranges: Vec::new(),
            laid_out: 0,
            laid_out_all: Vec::new(),
            measured_only: false,
        }
    }

    /// Before a rebuild: cut the `rows` real rows by the weights of the last build
    /// (equal weights at the first build). Every rank has the same weights, so every rank computes
    /// the same cut; the cut decides only which rank evaluates a row, never its bits.
    pub(crate) fn cut_for_build(&mut self, rows: usize) {
        if self.weights.len() != rows {
            self.weights = vec![1; rows];
        }
        self.bounds = partition(&self.weights, self.exchange.size());
    }

    /// After every rebuild: each row weighs its list length plus one (the pass tests every listed
    /// neighbour against the support and evaluates the pairs inside it; a weight that adds the
    /// row's pairs inside the support, four times over, was measured slower on 2 ranks:
    /// docs/parallel.md). `nl` holds this rank's rows of the cut: the ranks gather every row's
    /// weight, for the next cut, and every rank's halo, for the reports. A collective.
    pub(crate) fn after_build(&mut self, nl: &NeighbourList) {
        self.after_build_rows(nl, self.own());
    }

    /// [`Ranks::after_build`], this rank's rows being the rows `own` of `nl`
    /// (whose real rows may be fewer than the run's: the halo decomposition's candidates).
    pub(crate) fn after_build_rows(&mut self, nl: &NeighbourList, own: Range<usize>) {
        let t0 = std::time::Instant::now();
        let size = self.exchange.size();
        let n = *self.bounds.last().expect("a cut before the build");
        self.local.clear();
        self.local.extend(own.clone().map(|i| nl.row(i).len() as f64));
        self.local.push(halo_rows(nl, &[own.start, own.end], nl.rows())[0] as f64);
        let counts: Vec<usize> = self.bounds.windows(2).map(|b| b[1] - b[0] + 1).collect();
        self.all.resize(n + size, 0.0);
        self.exchange.all_gather(&self.local, &counts, &mut self.all);
        self.weights.clear();
        self.halos.clear();
        let mut at = 0;
        for c in counts {
            self.weights.extend(self.all[at..at + c - 1].iter().map(|&len| len as u64 + 1));
            self.halos.push(self.all[at + c - 1] as usize);
            at += c;
        }
        self.values += (n + size) as u64;
        self.seconds += t0.elapsed().as_secs_f64();
    }

    /// Statistics of the exchange so far, with the halos of the last cut gathered at the last
    /// rebuild (which stay the last cut's when the lists are dropped or the rows gathered at the
    /// end).
    pub(crate) fn stats(&self) -> ExchangeStats {
        ExchangeStats {
            ranks: self.exchange.size(),
            rank: self.exchange.rank(),
            seconds: self.seconds,
            values: self.values,
            rows: self.bounds.windows(2).map(|b| b[1] - b[0]).collect(),
            halo: self.halos.clone(),
            arrived_rows: self.arrived_rows,
            listed_among: self.listed_among,
            resident_bytes: self.resident.clone(),
            laid_out: self.laid_out,
            laid_out_per_rank: self.laid_out_all.clone(),
            halo_decomposition: self.halo,
        }
    }

    /// The rows this rank evaluates the pair pass for: its own, in the local numbering when it
    /// holds only its own rows and their halo.
    pub(crate) fn pass_rows(&self) -> Range<usize> {
        match &self.layout {
            Some(l) => l.own.clone(),
            None => self.own(),
        }
    }

    /// The rows this rank owns (global ids).
    pub(crate) fn own(&self) -> Range<usize> {
        let r = self.exchange.rank();
        self.bounds[r]..self.bounds[r + 1]
    }

    /// Give back the capacity of the scratch buffers beyond their length (the rows held became
    /// fewer: the halo decomposition's rebuilds).
    pub(crate) fn shrink_scratch(&mut self) {
        self.local.shrink_to_fit();
        self.all.shrink_to_fit();
        self.terms.shrink_to_fit();
    }

    /// Gather rows of `width` values each: this rank's rows are in `self.local`, every rank's
    /// (all rows, in order) end up in `self.all`.
    pub(crate) fn gather_rows(&mut self, width: usize) {
        let t0 = std::time::Instant::now();
        let counts: Vec<usize> = self.bounds.windows(2).map(|b| (b[1] - b[0]) * width).collect();
        let total = *self.bounds.last().expect("bounds") * width;
        debug_assert_eq!(self.local.len(), counts[self.exchange.rank()]);
        self.all.resize(total, 0.0);
        self.exchange.all_gather(&self.local, &counts, &mut self.all);
        self.values += total as u64;
        self.seconds += t0.elapsed().as_secs_f64();
    }
}

/// This process's resident set now and its peak so far, in bytes (`VmRSS` and `VmHWM` of
/// `/proc/self/status`; `None` where the system has no such file).
pub fn resident_bytes() -> Option<(u64, u64)> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let field = |name: &str| -> Option<u64> {
        let line = status.lines().find(|l| l.starts_with(name))?;
        let kib: u64 = line[name.len()..].trim().trim_end_matches("kB").trim().parse().ok()?;
        Some(kib * 1024)
    };
    Some((field("VmRSS:")?, field("VmHWM:")?))
}

/// What a distributed run has cost in communication (for reports).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ExchangeStats {
    /// Number of ranks.
    pub ranks: usize,
    /// This rank.
    pub rank: usize,
    /// Seconds spent in the exchange on this rank.
    pub seconds: f64,
    /// Values (f64) received by this rank, all exchanges together.
    pub values: u64,
    /// Every rank's real rows under the last cut.
    pub rows: Vec<usize>,
    /// Every rank's halo under the last cut ([`halo_rows`]).
    pub halo: Vec<usize>,
    /// Rows that arrived whole from other ranks at the rebuilds of a halo decomposition: rows
    /// that became this rank's own or its halo (`Solver::set_halo_decomposition`).
    pub arrived_rows: u64,
    /// The points (real rows) this rank listed its own rows among at the last rebuild of the halo
    /// decomposition: those the ranks near it sent (every row at a first rebuild made from the
    /// whole state, when the halos are switched on after a replicated setup; 0 without halos).
    pub listed_among: usize,
    /// Every rank's resident set and its peak so far in bytes (Linux's `VmRSS` and `VmHWM`, 0
    /// where unknown) after its last step, before the outputs of the end gather the whole
    /// state; empty until noted. The peak includes the setup (with halos from the setup, each
    /// rank lays out its share of the rows: `laid_out`).
    pub resident_bytes: Vec<(u64, u64)>,
    /// The real rows this rank laid out at the setup, or read at a resume: its share of the
    /// even cut when the ranks hold halos from the setup, every row when they do not.
    pub laid_out: usize,
    /// Every rank's `laid_out`, gathered with the resident sets (empty until noted).
    pub laid_out_per_rank: Vec<usize>,
    /// True when the ranks hold only their own rows and their halos between checkpoints.
    pub halo_decomposition: bool,
}

#[cfg(test)]
mod tests {
    use super::{even_bounds, halo_rows, partition};
    use crate::math::Vec3;
    use crate::neighbors::brute_force;

    #[test]
    fn partition_covers_the_rows_in_order_and_balances_the_weight() {
        let w: Vec<u64> = (0..1000).map(|i| 1 + (i % 7) as u64).collect();
        for parts in 1..6 {
            let b = partition(&w, parts);
            assert_eq!(b.len(), parts + 1);
            assert_eq!((b[0], b[parts]), (0, w.len()));
            assert!(b.windows(2).all(|x| x[0] <= x[1]));
            let total: u64 = w.iter().sum();
            for r in 0..parts {
                let load: u64 = w[b[r]..b[r + 1]].iter().sum();
                assert!(load.abs_diff(total / parts as u64) <= 7, "part {r} of {parts}: {load} of {total}");
            }
        }
        // More parts than rows: empty ranges, still covering everything.
        assert_eq!(partition(&[5, 5], 4), vec![0, 0, 1, 1, 2]);
        assert_eq!(partition(&[], 3), vec![0, 0, 0, 0]);
    }

    /// The even cut is the partition of equal weights (what a resumed run's ranks take before
    /// any list gives them weights), here for every row count up to 50 on 1 to 7 parts.
    #[test]
    fn the_even_cut_is_the_partition_of_equal_weights() {
        for rows in 0..50 {
            for parts in 1..8 {
                assert_eq!(even_bounds(rows, parts), partition(&vec![1; rows], parts), "{rows} rows, {parts} parts");
            }
        }
    }

    #[test]
    fn a_halo_is_the_distinct_rows_of_other_ranks_in_a_ranks_lists() {
        // Ten points a unit apart on a line, and two ghost rows beyond the ends; search radius
        // 1.5 (support 1, h 1, skin 0.5): each row lists its two neighbours.
        let mut x: Vec<Vec3> = (0..10).map(|i| Vec3::new(i as f64, 0.0, 0.0)).collect();
        x.extend([Vec3::new(-1.0, 0.0, 0.0), Vec3::new(10.0, 0.0, 0.0)]);
        let nl = brute_force(&x, &[1.0; 12], 10, 1.0, 0.5);
        assert_eq!(halo_rows(&nl, &[0, 5, 10], 10), vec![1, 1]);
        assert_eq!(halo_rows(&nl, &[0, 3, 6, 10], 10), vec![1, 2, 1]);
        // Radius 2.5: two rows deep on each side of a cut; one rank has no halo.
        let nl = brute_force(&x, &[1.0; 12], 10, 2.0, 0.5);
        assert_eq!(halo_rows(&nl, &[0, 5, 10], 10), vec![2, 2]);
        assert_eq!(halo_rows(&nl, &[0, 10], 10), vec![0]);
        // A rank of one row between two others: both sides, each row once.
        assert_eq!(halo_rows(&nl, &[0, 4, 5, 10], 10), vec![2, 4, 2]);
    }
}
