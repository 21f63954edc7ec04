//! The rows a rank holds in the halo decomposition (docs/parallel.md, "Halo decomposition"): its
//! own rows and its halo (the other ranks' rows that its own rows' neighbour lists name), in
//! ascending global id, and who sends what to whom. Pure index bookkeeping: each rank groups its
//! halo rows by owner and asks the owners for them (`crate::ranks::exchange_lists`), which tells
//! each owner what to send whom.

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
    /// `export[q]`: the local indices of the own rows that rank `q` holds in its halo, ascending:
    /// what this rank sends rank `q` after every pass.
    pub(crate) export: Vec<Vec<usize>>,
    /// `import[o]`: the local indices of this rank's halo rows that rank `o` owns, ascending: what
    /// it receives from rank `o` after every pass, in that order.
    pub(crate) import: Vec<Vec<usize>>,
}

/// The rank owning global row `g` under `bounds`.
pub(crate) fn owner(bounds: &[usize], g: usize) -> usize {
    bounds.partition_point(|&b| b <= g) - 1
}

/// The local index of global row `g` in the ascending `gids`, if held.
pub(crate) fn local_of(gids: &[usize], g: usize) -> Option<usize> {
    gids.binary_search(&g).ok()
}

/// This rank's halo rows `gids[i]` (those outside the global range `own`) grouped by their owner
/// under `bounds`: for each owner `o`, the global ids to ask it for and the local indices they
/// fill (both ascending). The first half of the exchange plan of a layout.
pub(crate) fn halo_by_owner(
    gids: &[usize],
    own: &Range<usize>,
    bounds: &[usize],
) -> (Vec<Vec<usize>>, Vec<Vec<usize>>) {
    let size = bounds.len() - 1;
    let (mut asked, mut import) = (vec![Vec::new(); size], vec![Vec::new(); size]);
    for (i, &g) in gids.iter().enumerate().filter(|(_, g)| !own.contains(*g)) {
        let o = owner(bounds, g);
        asked[o].push(g);
        import[o].push(i);
    }
    (asked, import)
}

/// The second half: `wanted[q]`, the global ids rank `q` asked this rank for, as local indices of
/// this rank's rows `gids` (its own rows).
pub(crate) fn exports(gids: &[usize], wanted: &[Vec<usize>]) -> Vec<Vec<usize>> {
    wanted
        .iter()
        .map(|w| w.iter().map(|&g| local_of(gids, g).expect("a halo row is its owner's own")).collect())
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_exchange_plan_sends_each_halo_row_from_its_owner() {
        // Ten rows, three ranks: 0..3, 3..7, 7..10. Rank 1 holds 2..8: halo rows 2 (rank 0's)
        // and 7 (rank 2's).
        let bounds = [0, 3, 7, 10];
        let gids: Vec<usize> = (2..8).collect();
        let (asked, import) = halo_by_owner(&gids, &(3..7), &bounds);
        assert_eq!(asked, vec![vec![2], vec![], vec![7]]);
        assert_eq!(import, vec![vec![0], vec![], vec![5]]);
        // Rank 0 asked rank 1 for 3 and 4, rank 2 for 6: local rows 1, 2 and 4.
        assert_eq!(exports(&gids, &[vec![3, 4], vec![], vec![6]]), vec![vec![1, 2], vec![], vec![4]]);
        assert_eq!(owner(&bounds, 0), 0);
        assert_eq!(owner(&bounds, 3), 1);
        assert_eq!(owner(&bounds, 9), 2);
    }
}
