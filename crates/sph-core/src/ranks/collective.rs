//! Collectives built on [`Exchange::all_gather`] and [`Exchange::all_to_all`]: lists of any
//! length, gathered or sent rank to rank, exact sums merged across
//! the ranks, the extrema that decide the same thing on every rank. Values travel as `f64` bit
//! patterns (a copy: integers up to 2^64 and the exact sums' limbs arrive unchanged).

use super::Exchange;
use crate::exact_sum::{ExactSum, LIMBS};

/// Every rank's `local` list, whatever its length, in rank order (two all-gathers: the lengths,
/// then the values). A collective: every rank calls it.
pub fn gather_lists(ex: &dyn Exchange, local: &[f64]) -> Vec<Vec<f64>> {
    let size = ex.size();
    let mut lens = vec![0.0; size];
    ex.all_gather(&[local.len() as f64], &vec![1; size], &mut lens);
    let counts: Vec<usize> = lens.iter().map(|&l| l as usize).collect();
    let mut all = vec![0.0; counts.iter().sum()];
    ex.all_gather(local, &counts, &mut all);
    split(&all, &counts)
}

/// `values` cut into consecutive lists of `counts[k]` values.
fn split(values: &[f64], counts: &[usize]) -> Vec<Vec<f64>> {
    let mut at = 0;
    counts
        .iter()
        .map(|&c| {
            at += c;
            values[at - c..at].to_vec()
        })
        .collect()
}

/// Send `lists[q]` to rank `q`, for every rank, and receive what every rank sent to this one, in
/// rank order (two personal exchanges: the lengths, then the values). Each rank receives only
/// its own lists, so what it holds grows with what it is sent, not with the run. A collective:
/// every rank calls it, with one list per rank.
pub fn exchange_lists(ex: &dyn Exchange, lists: &[Vec<f64>]) -> Vec<Vec<f64>> {
    let size = ex.size();
    assert_eq!(lists.len(), size, "one list per rank");
    let send_counts: Vec<usize> = lists.iter().map(Vec::len).collect();
    let mut lens = vec![0.0; size];
    ex.all_to_all(&indices_as_values(send_counts.iter().copied()), &vec![1; size], &mut lens, &vec![1; size]);
    let recv_counts: Vec<usize> = lens.iter().map(|&l| l as usize).collect();
    let mut recv = vec![0.0; recv_counts.iter().sum()];
    ex.all_to_all(&lists.concat(), &send_counts, &mut recv, &recv_counts);
    split(&recv, &recv_counts)
}

/// [`exchange_lists`] of lists of indices (exact below 2^53).
pub fn exchange_index_lists(ex: &dyn Exchange, lists: &[Vec<usize>]) -> Vec<Vec<usize>> {
    let lists: Vec<Vec<f64>> = lists.iter().map(|l| indices_as_values(l.iter().copied())).collect();
    exchange_lists(ex, &lists).into_iter().map(|l| l.into_iter().map(|g| g as usize).collect()).collect()
}

/// A list of indices as values (exact below 2^53).
pub fn indices_as_values(ids: impl IntoIterator<Item = usize>) -> Vec<f64> {
    ids.into_iter().map(|i| i as f64).collect()
}

/// Replace each of this rank's accumulators by the merge of every rank's (an integer sum of
/// their limbs, [`ExactSum::limbs`], and the union of their non-finite flags): every rank then
/// holds the accumulator of all the ranks' terms, whose value has the bits of one process's sum.
pub fn merge_sums(ex: &dyn Exchange, sums: &mut [ExactSum]) {
    let width = LIMBS + 3;
    let mut local = Vec::with_capacity(width * sums.len());
    for s in sums.iter() {
        local.extend(s.limbs().iter().map(|&l| f64::from_bits(l as u64)));
        local.extend(s.non_finite().iter().map(|&f| f64::from(u8::from(f))));
    }
    let size = ex.size();
    let mut all = vec![0.0; local.len() * size];
    ex.all_gather(&local, &vec![local.len(); size], &mut all);
    for (k, s) in sums.iter_mut().enumerate() {
        let mut limbs = [0i64; LIMBS];
        let mut flags = [false; 3];
        for r in 0..size {
            let v = &all[r * local.len() + k * width..][..width];
            for (l, x) in limbs.iter_mut().zip(&v[..LIMBS]) {
                *l += x.to_bits() as i64;
            }
            for (f, x) in flags.iter_mut().zip(&v[LIMBS..]) {
                *f |= *x != 0.0;
            }
        }
        *s = ExactSum::from_limbs(limbs);
        for (f, x) in flags.iter().zip([f64::INFINITY, f64::NEG_INFINITY, f64::NAN]) {
            if *f {
                s.add(x);
            }
        }
    }
}

/// The largest of every rank's `x` (NaN if any rank's is NaN), the same on every rank.
pub fn max_over_ranks(ex: &dyn Exchange, x: f64) -> f64 {
    let size = ex.size();
    let mut all = vec![0.0; size];
    ex.all_gather(&[x], &vec![1; size], &mut all);
    all.iter().fold(f64::NEG_INFINITY, |m, &v| if m.is_nan() || v.is_nan() { f64::NAN } else { m.max(v) })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ranks::Threads;

    type Lists = Vec<Vec<f64>>;

    #[test]
    fn merged_sums_have_the_bits_of_one_sum_and_lists_arrive_whole_where_sent() {
        // Terms that cancel badly in floating point, cut unevenly among three ranks.
        let terms: Vec<f64> =
            (0..300).map(|i| ((i * 7919) % 1000) as f64 * 1e-3 + if i % 3 == 0 { 1e16 } else { -5e15 }).collect();
        let want = crate::exact_sum::exact_sum(terms.iter().copied());
        let cuts = [0, 17, 170, 300];
        let got: Vec<(f64, f64, Lists, Lists)> = std::thread::scope(|scope| {
            let runs: Vec<_> = Threads::group(3)
                .into_iter()
                .map(|ex| {
                    let terms = &terms;
                    scope.spawn(move || {
                        let r = ex.rank();
                        let mut s = [ExactSum::new(), ExactSum::new()];
                        s[0].extend(terms[cuts[r]..cuts[r + 1]].iter().copied());
                        if r == 1 {
                            s[1].add(f64::INFINITY);
                        }
                        merge_sums(&ex, &mut s);
                        let lists = gather_lists(&ex, &indices_as_values(0..r * 2));
                        // Rank r sends rank q the list [10 r + q; q + r].
                        let sent: Vec<Vec<f64>> = (0..3).map(|q| vec![(10 * r + q) as f64; q + r]).collect();
                        let got = exchange_lists(&ex, &sent);
                        (s[0].value(), s[1].value(), lists, got)
                    })
                })
                .collect();
            runs.into_iter().map(|h| h.join().expect("rank")).collect()
        });
        for (r, (sum, inf, lists, sent_here)) in got.into_iter().enumerate() {
            let from: Vec<Vec<f64>> = (0..3).map(|q| vec![(10 * q + r) as f64; q + r]).collect();
            assert_eq!(sent_here, from, "rank {r}");
            assert_eq!(sum.to_bits(), want.to_bits());
            assert_eq!(inf, f64::INFINITY);
            assert_eq!(lists, vec![vec![], vec![0.0, 1.0], vec![0.0, 1.0, 2.0, 3.0]]);
        }
    }
}
