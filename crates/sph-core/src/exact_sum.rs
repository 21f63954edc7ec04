//! Exact, order-independent sums of `f64` terms (a Kulisch long accumulator).
//!
//! The energy accounts and every other sum over the particles must give the same bits on any
//! number of threads and, distributed over MPI ranks, on any number of ranks (docs/parallel.md).
//! A floating-point sum depends on the order of its additions; a sum in a fixed order needs every
//! term in one place. [`ExactSum`] needs neither: it
//! holds the sum exactly, as a fixed-point integer spanning the whole `f64` range (2^-1074 to
//! 2^1024, Kulisch & Miranker 1986), in 67 signed 64-bit limbs of 32-bit digits. Adding a term is
//! exact, so any order and any grouping of the terms give the same integer, and accumulators are
//! combined by adding their limbs: across threads with [`ExactSum::merge`], across ranks with an
//! integer `MPI_SUM` of [`ExactSum::limbs`]. The result is rounded once, to nearest (ties to
//! even), by [`ExactSum::value`]: the correctly rounded sum of the terms, except for results in
//! the subnormal range, where it may differ from it by one unit in the last place (it is still a
//! function of the exact sum alone). Non-finite terms make the sum NaN or infinite, as IEEE
//! addition would (+inf and -inf together give NaN).

/// Bits per digit of a limb.
const DIGIT: u32 = 32;
/// Limbs: 2098 bits (the `f64` range from 2^-1074 to 2^1024) in 32-bit digits, plus a carry limb.
pub const LIMBS: usize = 67;
/// Additions a limb absorbs before its carries must be propagated: each adds less than 2^32 in
/// magnitude, and an `i64` holds 2^63.
const ADDS_BEFORE_CARRY: u32 = 1 << 30;

/// An exact sum of `f64` terms (see the module documentation).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ExactSum {
    limbs: [i64; LIMBS],
    adds: u32,
    pos_inf: bool,
    neg_inf: bool,
    nan: bool,
}

impl Default for ExactSum {
    fn default() -> Self {
        ExactSum { limbs: [0; LIMBS], adds: 0, pos_inf: false, neg_inf: false, nan: false }
    }
}

impl ExactSum {
    /// The empty sum (zero).
    pub fn new() -> Self {
        Self::default()
    }

    /// Add `x` exactly.
    pub fn add(&mut self, x: f64) {
        if !x.is_finite() {
            match (x.is_nan(), x > 0.0) {
                (true, _) => self.nan = true,
                (false, true) => self.pos_inf = true,
                (false, false) => self.neg_inf = true,
            }
            return;
        }
        let bits = x.to_bits();
        let exp = ((bits >> 52) & 0x7ff) as u32;
        let frac = bits & ((1u64 << 52) - 1);
        // x = m 2^(s - 1074) with m < 2^53 and s = max(exp, 1) - 1 in 0..=2045.
        let (m, s) = if exp == 0 { (frac, 0) } else { (frac | (1u64 << 52), exp - 1) };
        if m == 0 {
            return;
        }
        if self.adds >= ADDS_BEFORE_CARRY {
            self.carry();
        }
        self.adds += 1;
        let k = (s / DIGIT) as usize;
        let shifted = (m as u128) << (s % DIGIT);
        let sign = if x < 0.0 { -1 } else { 1 };
        for d in 0..3 {
            let digit = ((shifted >> (DIGIT * d as u32)) & 0xffff_ffff) as i64;
            self.limbs[k + d] += sign * digit;
        }
    }

    /// Add every term of `xs`.
    pub fn extend(&mut self, xs: impl IntoIterator<Item = f64>) {
        for x in xs {
            self.add(x);
        }
    }

    /// Add the sum held by `other` (the sum of both sets of terms, exactly).
    pub fn merge(&mut self, other: &ExactSum) {
        let mut o = other.clone();
        o.carry();
        self.carry();
        for (a, b) in self.limbs.iter_mut().zip(&o.limbs) {
            *a += b;
        }
        self.adds = 1;
        self.pos_inf |= o.pos_inf;
        self.neg_inf |= o.neg_inf;
        self.nan |= o.nan;
    }

    /// Propagate the carries: every limb but the last in `0..2^32`, the last signed. The
    /// representation of a given sum is then unique.
    fn carry(&mut self) {
        for k in 0..LIMBS - 1 {
            let c = self.limbs[k] >> DIGIT; // floor division by 2^32
            self.limbs[k] -= c << DIGIT;
            self.limbs[k + 1] += c;
        }
        self.adds = 0;
    }

    /// The limbs after carry propagation (for an integer `MPI_SUM` across ranks: the limb-wise
    /// sum of the accumulators of R ranks, R < 2^30, is the accumulator of all their terms; build
    /// it back with [`ExactSum::from_limbs`]). The flags of non-finite terms travel separately
    /// ([`ExactSum::non_finite`]).
    pub fn limbs(&self) -> [i64; LIMBS] {
        let mut c = self.clone();
        c.carry();
        c.limbs
    }

    /// An accumulator holding the sum whose limbs are `limbs` (of finite terms).
    pub fn from_limbs(limbs: [i64; LIMBS]) -> Self {
        let mut s = ExactSum { limbs, ..Self::default() };
        s.carry();
        s
    }

    /// The flags of the non-finite terms added: (+inf, -inf, NaN).
    pub fn non_finite(&self) -> [bool; 3] {
        [self.pos_inf, self.neg_inf, self.nan]
    }

    /// The sum rounded to the nearest `f64` (ties to even); `0.0` for an empty sum or one that
    /// cancels exactly.
    pub fn value(&self) -> f64 {
        match (self.nan || (self.pos_inf && self.neg_inf), self.pos_inf, self.neg_inf) {
            (true, _, _) => return f64::NAN,
            (false, true, _) => return f64::INFINITY,
            (false, _, true) => return f64::NEG_INFINITY,
            _ => {}
        }
        let mut c = self.clone();
        c.carry();
        let negative = c.limbs[LIMBS - 1] < 0;
        if negative {
            for l in c.limbs.iter_mut() {
                *l = -*l;
            }
            c.carry();
        }
        let magnitude = rounded_magnitude(&c.limbs);
        if negative {
            -magnitude
        } else {
            magnitude
        }
    }
}

/// The non-negative fixed-point number of carried `limbs` (digit k weighs 2^(32 k - 1074)),
/// rounded to the nearest `f64`: its top 128 bits as an integer, with a sticky bit for the rest,
/// converted once (`u128 as f64` rounds to nearest, ties to even) and scaled by a power of two.
fn rounded_magnitude(limbs: &[i64; LIMBS]) -> f64 {
    let Some(top) = limbs.iter().rposition(|&l| l != 0) else {
        return 0.0;
    };
    let low = top.saturating_sub(3);
    let mut x: u128 = 0;
    for k in (low..=top).rev() {
        x = (x << DIGIT) | limbs[k] as u128;
    }
    if limbs[..low].iter().any(|&l| l != 0) {
        x |= 1; // sticky: x has at least 97 significant bits, so this only breaks ties
    }
    scale(x as f64, DIGIT as i32 * low as i32 - 1074)
}

/// `v 2^e`, exact unless the result leaves the normal range.
fn scale(mut v: f64, mut e: i32) -> f64 {
    while e > 1000 {
        v *= 2f64.powi(1000);
        e -= 1000;
    }
    while e < -1000 {
        v *= 2f64.powi(-1000);
        e += 1000;
    }
    v * 2f64.powi(e)
}

/// The exact sum of `xs`, rounded once.
pub fn exact_sum(xs: impl IntoIterator<Item = f64>) -> f64 {
    let mut s = ExactSum::new();
    s.extend(xs);
    s.value()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Terms of every magnitude and sign, reproducible (a linear congruential generator).
    fn terms(n: usize, seed: u64) -> Vec<f64> {
        let mut state = seed;
        (0..n)
            .map(|_| {
                state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
                let mantissa = (state >> 11) as f64 / (1u64 << 53) as f64;
                let exponent = ((state >> 3) % 120) as i32 - 60;
                let sign = if state & 1 == 0 { 1.0 } else { -1.0 };
                sign * mantissa * 2f64.powi(exponent)
            })
            .collect()
    }

    /// Cancellation that a floating-point loop gets wrong: 1e100 + 1 - 1e100 is 1.
    #[test]
    fn catastrophic_cancellation_is_exact() {
        assert_eq!(exact_sum([1e100, 1.0, -1e100]), 1.0);
        assert_eq!(exact_sum([1e100, 1.0, -1e100].iter().copied().rev()), 1.0);
        // The doubles nearest 0.1, 0.2 and 0.3 sum to 2^-55 exactly (Python: Fraction arithmetic).
        assert_eq!(exact_sum([0.1, 0.2, -0.3]), 2f64.powi(-55));
        assert_eq!(exact_sum(std::iter::empty()), 0.0);
        assert_eq!(exact_sum([5e-324, 5e-324]), 1e-323);
        assert_eq!(exact_sum([f64::MAX, -f64::MAX, 1.5]), 1.5);
    }

    /// Integer-valued terms: the exact sum is known from integer arithmetic.
    #[test]
    fn matches_integer_arithmetic() {
        let ints: Vec<i64> = (0..5000).map(|i| (i * 7919 % 100_003) as i64 - 50_000).collect();
        let big: Vec<f64> = ints.iter().map(|&i| i as f64 * 2f64.powi(60)).collect();
        let expected: i128 = ints.iter().map(|&i| i as i128).sum();
        assert_eq!(exact_sum(big.iter().copied()), expected as f64 * 2f64.powi(60));
        let small: Vec<f64> = ints.iter().map(|&i| i as f64 * 2f64.powi(-1000)).collect();
        assert_eq!(exact_sum(small.iter().copied()), expected as f64 * 2f64.powi(-1000));
    }

    /// The value is the correctly rounded sum: the residual of the rounded sum against the
    /// terms is at most half a unit in its last place (checked exactly, with the accumulator).
    #[test]
    fn the_value_is_rounded_once_to_nearest() {
        for seed in 1..20 {
            let xs = terms(2000, seed);
            let s = exact_sum(xs.iter().copied());
            let mut residual = ExactSum::new();
            residual.extend(xs.iter().copied());
            residual.add(-s);
            let ulp = f64::from_bits(s.abs().to_bits() + 1) - s.abs();
            assert!(residual.value().abs() <= 0.5 * ulp, "seed {seed}: residual {} ulp {ulp}", residual.value());
        }
    }

    /// Any order and any grouping (threads, ranks) give the same bits.
    #[test]
    fn order_and_grouping_do_not_change_the_bits() {
        let xs = terms(10_000, 7);
        let forward = exact_sum(xs.iter().copied());
        let backward = exact_sum(xs.iter().rev().copied());
        let mut strided = ExactSum::new();
        for k in 0..7 {
            strided.extend(xs.iter().skip(k).step_by(7).copied());
        }
        assert_eq!(forward.to_bits(), backward.to_bits());
        assert_eq!(forward.to_bits(), strided.value().to_bits());
        for parts in [2, 3, 5] {
            let chunk = xs.len().div_ceil(parts);
            let mut total = ExactSum::new();
            let mut limb_sum = [0i64; LIMBS];
            for c in xs.chunks(chunk) {
                let mut part = ExactSum::new();
                part.extend(c.iter().copied());
                total.merge(&part);
                for (a, b) in limb_sum.iter_mut().zip(part.limbs()) {
                    *a += b; // what an integer MPI_SUM of the limbs does
                }
            }
            assert_eq!(total.value().to_bits(), forward.to_bits());
            assert_eq!(ExactSum::from_limbs(limb_sum).value().to_bits(), forward.to_bits());
        }
        let naive_forward: f64 = xs.iter().sum();
        let naive_backward: f64 = xs.iter().rev().sum();
        assert_ne!(naive_forward.to_bits(), naive_backward.to_bits(), "the terms should expose order dependence");
    }

    /// A limb filled to the bound the carry schedule allows takes one more addition without
    /// overflow: the carries are propagated first.
    #[test]
    fn carries_are_propagated_before_a_limb_can_overflow() {
        let mut s = ExactSum::new();
        s.limbs[40] = 1 << 62; // 2^62 2^(32 40 - 1074) = 2^268
        s.adds = ADDS_BEFORE_CARRY;
        s.add(2f64.powi(268));
        assert_eq!(s.value(), 2f64.powi(269));
        assert!(s.limbs().iter().take(LIMBS - 1).all(|&l| (0..1 << 32).contains(&l)));
    }

    /// Non-finite terms behave as in IEEE addition.
    #[test]
    fn non_finite_terms() {
        assert_eq!(exact_sum([1.0, f64::INFINITY]), f64::INFINITY);
        assert_eq!(exact_sum([1.0, f64::NEG_INFINITY]), f64::NEG_INFINITY);
        assert!(exact_sum([f64::INFINITY, f64::NEG_INFINITY]).is_nan());
        assert!(exact_sum([1.0, f64::NAN]).is_nan());
        assert_eq!(exact_sum([-2.5, 1.0]), -1.5);
        assert_eq!(exact_sum([-0.0]), 0.0);
    }
}
