//! Sorting one neighbour row into ascending index, the list's canonical order.
//!
//! A row holds a few hundred distinct indices that the grid scan produces in spatial order;
//! sorting them with `sort_unstable` was about a third of a rebuild of the normal impact.
//! [`sort_row`] is a least-significant-digit radix sort of the offsets from the row's smallest
//! index, one byte per digit: one pass counts every digit, then one stable scatter per digit. The
//! rows of a run need two digits (three beyond 65,536 indices between a row's smallest and
//! largest entry); short rows and rows of wider range fall back to `sort_unstable`. The result is
//! exactly the sorted row, so the lists and every run's bits are unchanged.

/// Rows shorter than this are sorted by `sort_unstable` directly.
const SHORT_ROW: usize = 64;

/// Bits per radix digit (256 buckets: their counts stay in L1 and cost less than a row).
const DIGIT: u32 = 8;

/// Rows whose range needs more digits than this are sorted by `sort_unstable`.
const MAX_DIGITS: u32 = 3;

/// Sort `row` ascending; `scratch` is reused between calls (no allocation once it has grown).
///
/// # Example
/// ```
/// use sph_core::neighbors::row_sort::sort_row;
/// let mut row: Vec<u32> = (0..300).map(|k| (k * 7919 + 13) % 1000).collect();
/// let mut expected = row.clone();
/// expected.sort_unstable();
/// sort_row(&mut row, &mut Vec::new());
/// assert_eq!(row, expected);
/// ```
pub fn sort_row(row: &mut [u32], scratch: &mut Vec<u32>) {
    let m = row.len();
    if m < SHORT_ROW {
        row.sort_unstable();
        return;
    }
    let (lo, hi) = row.iter().fold((u32::MAX, 0), |(lo, hi), &v| (lo.min(v), hi.max(v)));
    let bits = u32::BITS - (hi - lo).leading_zeros();
    let digits = bits.div_ceil(DIGIT).max(1);
    if digits > MAX_DIGITS {
        row.sort_unstable();
        return;
    }
    const B: usize = 1 << DIGIT;
    const MASK: u32 = (1 << DIGIT) - 1;
    // All digit histograms in one pass, then one stable scatter per digit, least significant
    // first (LSD radix sort of the offsets `v - lo`).
    let mut count = [[0u32; B]; MAX_DIGITS as usize];
    for &v in row.iter() {
        let o = v - lo;
        for (d, c) in count.iter_mut().enumerate().take(digits as usize) {
            c[((o >> (DIGIT * d as u32)) & MASK) as usize] += 1;
        }
    }
    scratch.clear();
    scratch.resize(m, 0);
    for (d, c) in count.iter_mut().enumerate().take(digits as usize) {
        let mut sum = 0;
        for k in c.iter_mut() {
            let n = *k;
            *k = sum;
            sum += n;
        }
        let shift = DIGIT * d as u32;
        // Even digits go from the row into the scratch buffer, odd ones back.
        let (src, dst): (&[u32], &mut [u32]) =
            if d % 2 == 0 { (&*row, &mut scratch[..]) } else { (&scratch[..], &mut *row) };
        for &v in src {
            let k = &mut c[(((v - lo) >> shift) & MASK) as usize];
            dst[*k as usize] = v;
            *k += 1;
        }
    }
    if digits % 2 == 1 {
        row.copy_from_slice(scratch);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rng(seed: &mut u64) -> u64 {
        *seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        *seed >> 33
    }

    fn check(mut row: Vec<u32>, scratch: &mut Vec<u32>) {
        let mut expected = row.clone();
        expected.sort_unstable();
        sort_row(&mut row, scratch);
        assert_eq!(row, expected);
    }

    /// Random rows of every length up to 600, narrow and wide ranges, clustered runs of
    /// consecutive indices (as a lattice gives), a few far outliers (ghosts), the extremes of
    /// `u32` and duplicates (never in a neighbour row, but the sort must not depend on that).
    #[test]
    fn equals_sort_unstable() {
        let mut seed = 5;
        let mut scratch = Vec::new();
        for m in 0..600usize {
            let range = [50u64, 1000, 30_000, 1 << 20, 1 << 32][m % 5];
            check((0..m).map(|_| (rng(&mut seed) % range) as u32).collect(), &mut scratch);
            // Runs of consecutive indices in spatial rather than index order.
            let mut row: Vec<u32> = Vec::new();
            while row.len() < m {
                let base = (rng(&mut seed) % 25_000) as u32;
                for k in 0..(1 + rng(&mut seed) % 9) as u32 {
                    row.push(base + k);
                }
            }
            row.truncate(m);
            match m % 3 {
                // A ghost far beyond the real indices: three digits.
                1 => row[0] = 4_000_000 + m as u32,
                // The whole range of u32: the fallback.
                2 if m > 2 => {
                    row[1] = u32::MAX;
                    row[2] = 0;
                }
                // Two digits.
                _ => {}
            }
            check(row, &mut scratch);
        }
        check(vec![7; 200], &mut scratch);
        check((0..200).rev().collect(), &mut scratch);
    }
}
