//! The rows a rank holds in the halo decomposition (docs/parallel.md, "Halo decomposition"): its
//! own rows and its halo (the other ranks' rows that its own rows' neighbour lists name), in
//! ascending global id, and who sends what to whom. Pure index bookkeeping, the same on every
//! rank from the same gathered lists.

use std::ops::Range;

/// This rank's rows and the plan of the exchange after every pair pass.
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct Layout {
    /// The global id of every local real row, ascending: a subsequence of the serial rows, so
    /// that a local row's neighbours, sorted by local index, are sorted by global id.
    pub(crate) gids: Vec<usize>,
    /// The local rows this rank owns (those of the global range `bounds[r]..bounds[r + 1]`,
    /// consecutive in local order too).
    pub(crate) own: Range<usize>,
    /// Number of real rows in the whole run.
    pub(crate) n_global: usize,
    /// The global row bounds of every rank when this layout was made.
    pub(crate) bounds: Vec<usize>,
    /// Local indices of the own rows that another rank holds in its halo, ascending: what this
    /// rank sends after every pass.
    pub(crate) export: Vec<usize>,
    /// Every rank's number of exported rows.
    pub(crate) export_counts: Vec<usize>,
    /// `(k, i)`: the `k`-th row of the gathered exports is this rank's halo row `i`.
    pub(crate) import: Vec<(usize, usize)>,
}

/// The rank owning global row `g` under `bounds`.
pub(crate) fn owner(bounds: &[usize], g: usize) -> usize {
    bounds.partition_point(|&b| b <= g) - 1
}

/// The local index of global row `g` in the ascending `gids`, if held.
pub(crate) fn local_of(gids: &[usize], g: usize) -> Option<usize> {
    gids.binary_search(&g).ok()
}

/// The exchange plan of a new layout: `halos[q]` the halo of every rank `q` (ascending global
/// ids), `bounds` the new cut, `gids` this rank's rows. Every rank exports the rows of its own
/// range that are in any other rank's halo, in ascending id; this rank imports, from the
/// concatenated exports, the rows of its halo.
pub(crate) fn exchange_plan(
    halos: &[Vec<usize>],
    bounds: &[usize],
    rank: usize,
    gids: &[usize],
) -> (Vec<usize>, Vec<usize>, Vec<(usize, usize)>) {
    let size = bounds.len() - 1;
    // Every rank's exported global ids: the union of the other ranks' halo rows in its range.
    let exports: Vec<Vec<usize>> = (0..size)
        .map(|r| {
            let mut e: Vec<usize> = halos
                .iter()
                .enumerate()
                .filter(|(q, _)| *q != r)
                .flat_map(|(_, h)| {
                    let lo = h.partition_point(|&g| g < bounds[r]);
                    let hi = h.partition_point(|&g| g < bounds[r + 1]);
                    h[lo..hi].iter().copied()
                })
                .collect();
            e.sort_unstable();
            e.dedup();
            e
        })
        .collect();
    let export: Vec<usize> =
        exports[rank].iter().map(|&g| local_of(gids, g).expect("an exported row is an own row")).collect();
    let mut import = Vec::new();
    let mut k = 0;
    for (r, e) in exports.iter().enumerate() {
        for &g in e {
            if r != rank {
                if let Some(i) = local_of(gids, g) {
                    import.push((k, i));
                }
            }
            k += 1;
        }
    }
    (export, exports.iter().map(Vec::len).collect(), import)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_exchange_plan_sends_each_halo_row_from_its_owner() {
        // Ten rows, three ranks: 0..3, 3..7, 7..10.
        let bounds = [0, 3, 7, 10];
        let halos = [vec![3, 4], vec![2, 7], vec![2, 6]];
        // Rank 1 holds 2..8.
        let gids: Vec<usize> = (2..8).collect();
        let (export, counts, import) = exchange_plan(&halos, &bounds, 1, &gids);
        // Rank 1 exports 3, 4 (rank 0's halo) and 6 (rank 2's).
        assert_eq!(export, vec![1, 2, 4]);
        // Exports: rank 0 sends [2], rank 1 [3, 4, 6], rank 2 [7].
        assert_eq!(counts, vec![1, 3, 1]);
        // Rank 1 takes row 2 (k 0, local 0) and row 7 (k 4, local 5).
        assert_eq!(import, vec![(0, 0), (4, 5)]);
        assert_eq!(owner(&bounds, 0), 0);
        assert_eq!(owner(&bounds, 3), 1);
        assert_eq!(owner(&bounds, 9), 2);
    }
}
