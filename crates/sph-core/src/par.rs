//! Parallel loops over the particles that write several columns at once, and sums over the
//! particles with the bits of a sequential loop.
//!
//! The per-particle updates of a step (kicks, drift, equation of state, radial return) are
//! independent per particle but write several columns, some of them optional (`Option<Vec<_>>`).
//! [`for_each_piece`] cuts such a bundle of mutable columns ([`Rows`]: slices, optional columns
//! and tuples of them) into pieces of consecutive rows and runs a closure on each piece, in
//! parallel with `rayon::join`; each row is written by exactly one piece, so the result does not
//! depend on the number of threads.
//!
//! Floating-point sums are not associative, so a parallel reduction in floating point (rayon's
//! `sum`, or partial sums per chunk) would make the last bits of the energy accounts depend on
//! how the rows were cut among threads or ranks. The sums over the particles are therefore exact
//! ([`exact_sums`], [`crate::exact_sum::ExactSum`]): every term is added exactly and the sum is
//! rounded once, so any order and grouping of the terms, on any number of threads or ranks, gives
//! the same bits (the correctly rounded sum). [`ordered_blocks`] evaluates per-row terms in
//! parallel one block of [`BLOCK`] rows at a time into a scratch buffer and hands them over in
//! row order, so only a block of terms is ever stored.

use crate::exact_sum::ExactSum;
use rayon::prelude::*;
use std::ops::Range;

/// Rows per block of an ordered sum (the scratch of [`ordered_blocks`] holds one block of terms).
pub const BLOCK: usize = 1 << 16;

/// Rows per piece of [`for_each_piece`] for light per-row work (a few arithmetic operations per
/// column): small enough to balance two threads, large enough that the splitting costs nothing
/// next to the work of the rows.
pub const GRAIN: usize = 1024;

/// A bundle of mutable per-row columns that can be cut in two at a row.
pub trait Rows: Sized + Send {
    /// The rows before `mid` and the rows from `mid` on.
    fn split_rows(self, mid: usize) -> (Self, Self);
}

impl<T: Send> Rows for &mut [T] {
    fn split_rows(self, mid: usize) -> (Self, Self) {
        self.split_at_mut(mid)
    }
}

/// An absent optional column is absent in both halves.
impl<R: Rows> Rows for Option<R> {
    fn split_rows(self, mid: usize) -> (Self, Self) {
        match self {
            Some(r) => {
                let (a, b) = r.split_rows(mid);
                (Some(a), Some(b))
            }
            None => (None, None),
        }
    }
}

macro_rules! rows_tuple {
    ($($t:ident $x:ident $a:ident $b:ident),+) => {
        impl<$($t: Rows),+> Rows for ($($t,)+) {
            fn split_rows(self, mid: usize) -> (Self, Self) {
                let ($($x,)+) = self;
                $(let ($a, $b) = $x.split_rows(mid);)+
                (($($a,)+), ($($b,)+))
            }
        }
    };
}
rows_tuple!(A a a0 a1);
rows_tuple!(A a a0 a1, B b b0 b1);
rows_tuple!(A a a0 a1, B b b0 b1, C c c0 c1);
rows_tuple!(A a a0 a1, B b b0 b1, C c c0 c1, D d d0 d1);
rows_tuple!(A a a0 a1, B b b0 b1, C c c0 c1, D d d0 d1, E e e0 e1);
rows_tuple!(A a a0 a1, B b b0 b1, C c c0 c1, D d d0 d1, E e e0 e1, F f f0 f1);
rows_tuple!(A a a0 a1, B b b0 b1, C c c0 c1, D d d0 d1, E e e0 e1, F f f0 f1, G g g0 g1);
rows_tuple!(A a a0 a1, B b b0 b1, C c c0 c1, D d d0 d1, E e e0 e1, F f f0 f1, G g g0 g1, H h h0 h1);

/// Run `f(start, piece)` on consecutive pieces of at most `grain` of the `len` rows of `rows`
/// (every column of `rows` has `len` rows, or is an absent optional column), in parallel;
/// `start` is the index of the piece's first row. Every row belongs to exactly one piece. A piece
/// is the unit of work stealing, so a thread may wait up to one piece's time at the end: rows
/// that cost microseconds want a smaller `grain` than [`GRAIN`].
pub fn for_each_piece<R: Rows>(rows: R, len: usize, grain: usize, f: &(impl Fn(usize, R) + Sync)) {
    fn go<R: Rows>(rows: R, start: usize, len: usize, grain: usize, f: &(impl Fn(usize, R) + Sync)) {
        if len <= grain.max(1) {
            f(start, rows);
        } else {
            let mid = len / 2;
            let (a, b) = rows.split_rows(mid);
            rayon::join(|| go(a, start, mid, grain, f), || go(b, start + mid, len - mid, grain, f));
        }
    }
    go(rows, 0, len, grain, f)
}

/// An ordered reduction over the rows `0..n`, one block of [`BLOCK`] rows at a time (the scratch
/// starts as copies of `blank`): `fill(range, scratch)` writes the terms of the rows in `range` into `scratch` (resized to the block's length;
/// typically in parallel, and it may update those rows as it goes), then `add(acc, term)` is
/// called on each term in row order. The result has the bits of the sequential loop
/// `for i in 0..n { add(acc, term(i)) }` whatever the number of threads.
pub fn ordered_blocks<T: Clone + Send, A>(
    n: usize,
    blank: T,
    acc: &mut A,
    fill: impl FnMut(Range<usize>, &mut [T]),
    add: impl FnMut(&mut A, &T),
) {
    ordered_blocks_in(0..n, blank, acc, fill, add)
}

/// [`ordered_blocks`] over the rows `rows` only (blocks of [`BLOCK`] rows from `rows.start`):
/// `add` sees the terms of `rows` in row order.
pub fn ordered_blocks_in<T: Clone + Send, A>(
    rows: Range<usize>,
    blank: T,
    acc: &mut A,
    mut fill: impl FnMut(Range<usize>, &mut [T]),
    mut add: impl FnMut(&mut A, &T),
) {
    let n = rows.end;
    let mut scratch = vec![blank; BLOCK.min(rows.len())];
    for lo in rows.step_by(BLOCK) {
        let hi = (lo + BLOCK).min(n);
        let terms = &mut scratch[..hi - lo];
        fill(lo..hi, terms);
        for t in terms.iter() {
            add(acc, t);
        }
    }
}

/// The `K` sums `sum_i term(i)[k]` over `0..n`, each exact and rounded once to the nearest `f64`
/// ([`ExactSum`]): the terms are evaluated and accumulated in parallel pieces and the pieces'
/// accumulators merged, and the result has the same bits for any number of threads (and for any
/// split of the rows among ranks whose accumulators are merged). An empty sum, or one that cancels
/// exactly, is `+0.0`.
pub fn exact_sums<const K: usize>(n: usize, term: impl Fn(usize) -> [f64; K] + Sync) -> [f64; K] {
    exact_accumulators(n, term).map(|s| s.value())
}

/// The exact accumulators of [`exact_sums`], before rounding: what a rank merges with the other
/// ranks' (limb by limb, [`crate::ranks::merge_sums`]) when each holds only some of the rows.
pub fn exact_accumulators<const K: usize>(n: usize, term: impl Fn(usize) -> [f64; K] + Sync) -> [ExactSum; K] {
    let blank = || std::array::from_fn::<ExactSum, K, _>(|_| ExactSum::new());
    // One accumulator per block of rows, added to in place: a `fold` that passes the K
    // accumulators (about 560 bytes each) by value per row made this the integration's largest
    // cost on the 1e6 cube.
    (0..n.div_ceil(GRAIN))
        .into_par_iter()
        .map(|b| {
            let mut acc = blank();
            for i in b * GRAIN..n.min((b + 1) * GRAIN) {
                for (a, t) in acc.iter_mut().zip(term(i)) {
                    a.add(t);
                }
            }
            acc
        })
        .reduce(blank, |mut a, b| {
            for (a, b) in a.iter_mut().zip(&b) {
                a.merge(b);
            }
            a
        })
}

/// `f(i)` for every row `i` of `rows` and `fill` for the other rows of `0..n`, in parallel pieces:
/// a per-row sum over the neighbour lists, which a rank evaluates for the rows it lists only
/// (the others take their owners' values: `crate::ranks::Ranks::share_rows`).
pub fn map_rows<T: Copy + Send + Sync>(
    n: usize,
    rows: std::ops::Range<usize>,
    fill: T,
    f: impl Fn(usize) -> T + Sync,
) -> Vec<T> {
    (0..n).into_par_iter().with_min_len(GRAIN).map(|i| if rows.contains(&i) { f(i) } else { fill }).collect()
}

/// Make `dst` a copy of `src`, in parallel pieces when the lengths agree (a buffer refilled every
/// step), else with `Vec::clone_from` (which reuses `dst`'s allocation when it can).
pub fn copy_into<T: Copy + Send + Sync>(dst: &mut Vec<T>, src: &[T]) {
    if dst.len() == src.len() {
        dst.par_chunks_mut(GRAIN).zip(src.par_chunks(GRAIN)).for_each(|(d, s)| d.copy_from_slice(s));
    } else {
        dst.clear();
        dst.extend_from_slice(src);
    }
}

/// [`copy_into`] for optional columns.
pub fn copy_option_into<T: Copy + Send + Sync>(dst: &mut Option<Vec<T>>, src: &Option<Vec<T>>) {
    match (dst.as_mut(), src) {
        (Some(d), Some(s)) => copy_into(d, s),
        _ => dst.clone_from(src),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every row is visited once, with its own index, however the rows are cut; optional columns
    /// follow the cuts or stay absent.
    #[test]
    fn pieces_cover_every_row_once() {
        let n = 5 * GRAIN + 17;
        let mut a = vec![0usize; n];
        let mut b = vec![0u32; n];
        let mut none: Option<&mut [f64]> = None;
        for_each_piece((a.as_mut_slice(), Some(b.as_mut_slice()), none.take()), n, GRAIN, &|start, (a, b, c)| {
            assert!(c.is_none());
            let b = b.unwrap();
            for k in 0..a.len() {
                a[k] = start + k;
                b[k] += 1;
            }
        });
        assert!(a.iter().enumerate().all(|(i, &v)| v == i));
        assert!(b.iter().all(|&v| v == 1));
    }

    /// The exact sums are the correctly rounded sums, the same bits in a pool of any size, and
    /// differ from a floating-point loop where that loop rounds.
    #[test]
    fn exact_sums_are_the_same_on_any_thread_count() {
        let n = 3 * GRAIN + 123;
        let big = |i: usize| match i % 4 {
            0 => 1e100,
            2 => -1e100,
            _ => 1.0,
        };
        let term = |i: usize| [((i as f64) * 0.37).sin() * 1e3, 1.0 / (1.0 + i as f64), big(i)];
        let serial = exact_sums(n, term);
        for threads in [1, 2, 3] {
            let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
            let par = pool.install(|| exact_sums(n, term));
            assert_eq!(par.map(f64::to_bits), serial.map(f64::to_bits));
        }
        // +-1e100 between the ones: the loop loses every one added to 1e100, the exact sum none.
        assert_eq!(serial[2], (0..n).filter(|i| i % 2 == 1).count() as f64);
        let looped = (0..n).fold(0.0, |s, i| s + big(i));
        assert_ne!(looped, serial[2]);
        // Terms that cancel exactly give +0.0.
        assert_eq!(exact_sums(4, |i| [if i % 2 == 0 { 0.1 } else { -0.1 }])[0].to_bits(), 0.0f64.to_bits());
    }
}
