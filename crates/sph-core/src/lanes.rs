//! Packs of `f64` lanes for the vectorised pair pass ([`crate::solver::stages::force_pass`]):
//! one vector register of the `pulp::Simd` type `S` that `pulp::Arch::dispatch` picked at run
//! time, [`lanes`]`::<S>()` lanes wide: 8 with AVX-512 (`V4`), 4 with AVX2 (`V3`), 1 on the
//! baseline (`pulp::Scalar`). Every operation is one plain IEEE-754 operation per lane
//! (`+ - * /`, `sqrt`, comparisons, selects; no fused multiply-add, no reassociation), so each
//! lane's arithmetic is the scalar arithmetic and the bits of a lane do not depend on the
//! instruction set. The pass's sums never combine lanes (a lane is a row), so they do not depend
//! on the width either.

use pulp::Simd;
use std::ops::{Add, BitAnd, Div, Mul, Neg, Not, Sub};

/// The widest pack of any instruction set (AVX-512: 8 `f64`); the size of the lane buffers.
pub const MAX_LANES: usize = 8;

/// The lanes of a pack of `S`.
#[inline(always)]
pub const fn lanes<S: Simd>() -> usize {
    S::F64_LANES
}

/// One `f64` per lane.
#[derive(Clone, Copy, Debug)]
pub struct F64s<S: Simd> {
    s: S,
    r: S::f64s,
}

/// One boolean per lane (the result of a comparison).
#[derive(Clone, Copy, Debug)]
pub struct Mask<S: Simd> {
    s: S,
    r: S::m64s,
}

/// A 3-vector per lane, component-major.
#[derive(Clone, Copy, Debug)]
pub struct Vec3s<S: Simd> {
    /// x components.
    pub x: F64s<S>,
    /// y components.
    pub y: F64s<S>,
    /// z components.
    pub z: F64s<S>,
}

/// A symmetric tensor per lane, `(xx, yy, zz, xy, xz, yz)` as [`crate::math::Sym3`].
#[derive(Clone, Copy, Debug)]
pub struct Sym3s<S: Simd> {
    /// xx components.
    pub xx: F64s<S>,
    /// yy components.
    pub yy: F64s<S>,
    /// zz components.
    pub zz: F64s<S>,
    /// xy components.
    pub xy: F64s<S>,
    /// xz components.
    pub xz: F64s<S>,
    /// yz components.
    pub yz: F64s<S>,
}

/// A general 3x3 matrix per lane, `m[3 r + c]` its component `(r, c)`.
#[derive(Clone, Copy, Debug)]
pub struct Mat3s<S: Simd> {
    /// The components, row by row.
    pub m: [F64s<S>; 9],
}

impl<S: Simd> Mat3s<S> {
    /// `L v` in the order of [`crate::math::mat_vec`].
    #[inline(always)]
    pub fn mul_vec(&self, v: Vec3s<S>) -> Vec3s<S> {
        let m = &self.m;
        Vec3s {
            x: m[0] * v.x + m[1] * v.y + m[2] * v.z,
            y: m[3] * v.x + m[4] * v.y + m[5] * v.z,
            z: m[6] * v.x + m[7] * v.y + m[8] * v.z,
        }
    }
}

impl<S: Simd> F64s<S> {
    /// Every lane `v`.
    #[inline(always)]
    pub fn splat(s: S, v: f64) -> F64s<S> {
        F64s { s, r: s.splat_f64s(v) }
    }
    /// Lane `k` is `f(k)` (the gathers of the pass; `f` is called for the pack's lanes only).
    #[inline(always)]
    pub fn from_fn(s: S, mut f: impl FnMut(usize) -> f64) -> F64s<S> {
        let a: [f64; MAX_LANES] = std::array::from_fn(|k| if k < lanes::<S>() { f(k) } else { 0.0 });
        let (v, _) = S::as_simd_f64s(&a);
        F64s { s, r: v[0] }
    }
    /// The lanes, in the first [`lanes`]`::<S>()` entries.
    #[inline(always)]
    pub fn to_array(self) -> [f64; MAX_LANES] {
        let mut a = [0.0; MAX_LANES];
        let (v, _) = S::as_mut_simd_f64s(&mut a);
        v[0] = self.r;
        a
    }
    /// Every lane `v`, with this pack's instruction set.
    #[inline(always)]
    pub fn with(self, v: f64) -> F64s<S> {
        F64s::splat(self.s, v)
    }
    /// Correctly rounded square root per lane.
    #[inline(always)]
    pub fn sqrt(self) -> F64s<S> {
        F64s { s: self.s, r: self.s.sqrt_f64s(self.r) }
    }
    /// `self < o` per lane.
    #[inline(always)]
    pub fn lt(self, o: F64s<S>) -> Mask<S> {
        Mask { s: self.s, r: self.s.less_than_f64s(self.r, o.r) }
    }
    /// `self > o` per lane.
    #[inline(always)]
    pub fn gt(self, o: F64s<S>) -> Mask<S> {
        Mask { s: self.s, r: self.s.greater_than_f64s(self.r, o.r) }
    }
    /// `self >= o` per lane.
    #[inline(always)]
    pub fn ge(self, o: F64s<S>) -> Mask<S> {
        Mask { s: self.s, r: self.s.greater_than_or_equal_f64s(self.r, o.r) }
    }
    /// `self == o` per lane.
    #[inline(always)]
    pub fn eq(self, o: F64s<S>) -> Mask<S> {
        Mask { s: self.s, r: self.s.equal_f64s(self.r, o.r) }
    }
}

impl<S: Simd> Mask<S> {
    /// Lane `k` of `a` where the mask is set, else of `b`.
    #[inline(always)]
    pub fn select(self, a: F64s<S>, b: F64s<S>) -> F64s<S> {
        F64s { s: self.s, r: self.s.select_f64s(self.r, a.r, b.r) }
    }
    /// `a` where set, else `+0.0` (a term left out of a sum: `s + 0.0 == s` for every sum that
    /// starts at `+0.0`, so leaving a lane out this way keeps the sequential sum's bits).
    #[inline(always)]
    pub fn keep(self, a: F64s<S>) -> F64s<S> {
        self.select(a, a.with(0.0))
    }
    /// The mask of an array of booleans (the first [`lanes`]`::<S>()` entries).
    #[inline(always)]
    pub fn from_array(s: S, a: [bool; MAX_LANES]) -> Mask<S> {
        let ones = F64s::from_fn(s, |k| if a[k] { 1.0 } else { 0.0 });
        ones.gt(F64s::splat(s, 0.0))
    }
    /// The number of lanes set.
    #[inline(always)]
    pub fn count(self) -> u32 {
        let ones = self.select(F64s::splat(self.s, 1.0), F64s::splat(self.s, 0.0)).to_array();
        ones.iter().map(|&v| v as u32).sum()
    }
}

impl<S: Simd> BitAnd for Mask<S> {
    type Output = Mask<S>;
    #[inline(always)]
    fn bitand(self, o: Mask<S>) -> Mask<S> {
        Mask { s: self.s, r: self.s.and_m64s(self.r, o.r) }
    }
}

impl<S: Simd> Not for Mask<S> {
    type Output = Mask<S>;
    #[inline(always)]
    fn not(self) -> Mask<S> {
        Mask { s: self.s, r: self.s.not_m64s(self.r) }
    }
}

macro_rules! binop {
    ($tr:ident, $f:ident, $simd:ident) => {
        impl<S: Simd> $tr for F64s<S> {
            type Output = F64s<S>;
            #[inline(always)]
            fn $f(self, o: F64s<S>) -> F64s<S> {
                F64s { s: self.s, r: self.s.$simd(self.r, o.r) }
            }
        }
        impl<S: Simd> $tr<f64> for F64s<S> {
            type Output = F64s<S>;
            #[inline(always)]
            fn $f(self, o: f64) -> F64s<S> {
                F64s { s: self.s, r: self.s.$simd(self.r, self.s.splat_f64s(o)) }
            }
        }
        impl<S: Simd> $tr<F64s<S>> for f64 {
            type Output = F64s<S>;
            #[inline(always)]
            fn $f(self, o: F64s<S>) -> F64s<S> {
                F64s { s: o.s, r: o.s.$simd(o.s.splat_f64s(self), o.r) }
            }
        }
    };
}
binop!(Add, add, add_f64s);
binop!(Sub, sub, sub_f64s);
binop!(Mul, mul, mul_f64s);
binop!(Div, div, div_f64s);

impl<S: Simd> Neg for F64s<S> {
    type Output = F64s<S>;
    #[inline(always)]
    fn neg(self) -> F64s<S> {
        F64s { s: self.s, r: self.s.neg_f64s(self.r) }
    }
}

impl<S: Simd> Vec3s<S> {
    /// Every lane `v`.
    #[inline(always)]
    pub fn splat(s: S, v: [f64; 3]) -> Vec3s<S> {
        Vec3s { x: F64s::splat(s, v[0]), y: F64s::splat(s, v[1]), z: F64s::splat(s, v[2]) }
    }
    /// `a * s` per component.
    #[inline(always)]
    pub fn scale(self, s: F64s<S>) -> Vec3s<S> {
        Vec3s { x: self.x * s, y: self.y * s, z: self.z * s }
    }
    /// `(x x' + y y') + z z'`: nalgebra's order for `Vector3::dot` (and `norm_squared`).
    #[inline(always)]
    pub fn dot(self, o: Vec3s<S>) -> F64s<S> {
        self.x * o.x + self.y * o.y + self.z * o.z
    }
}

impl<S: Simd> Add for Vec3s<S> {
    type Output = Vec3s<S>;
    /// `a + b` per component.
    #[inline(always)]
    fn add(self, b: Vec3s<S>) -> Vec3s<S> {
        Vec3s { x: self.x + b.x, y: self.y + b.y, z: self.z + b.z }
    }
}

impl<S: Simd> Sub for Vec3s<S> {
    type Output = Vec3s<S>;
    /// `a - b` per component.
    #[inline(always)]
    fn sub(self, b: Vec3s<S>) -> Vec3s<S> {
        Vec3s { x: self.x - b.x, y: self.y - b.y, z: self.z - b.z }
    }
}

impl<S: Simd> Sym3s<S> {
    /// `a * wa + b * wb` per component ([`crate::solver::terms::momentum::pair_stress`]).
    #[inline(always)]
    pub fn weighted_sum(a: Sym3s<S>, wa: F64s<S>, b: Sym3s<S>, wb: F64s<S>) -> Sym3s<S> {
        Sym3s {
            xx: a.xx * wa + b.xx * wb,
            yy: a.yy * wa + b.yy * wb,
            zz: a.zz * wa + b.zz * wb,
            xy: a.xy * wa + b.xy * wb,
            xz: a.xz * wa + b.xz * wb,
            yz: a.yz * wa + b.yz * wb,
        }
    }
    /// `S v` in the order of [`crate::math::Sym3::mul_vec`].
    #[inline(always)]
    pub fn mul_vec(&self, v: Vec3s<S>) -> Vec3s<S> {
        Vec3s {
            x: self.xx * v.x + self.xy * v.y + self.xz * v.z,
            y: self.xy * v.x + self.yy * v.y + self.yz * v.z,
            z: self.xz * v.x + self.yz * v.y + self.zz * v.z,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A packed binary operation and its scalar counterpart.
    type Op<S> = (fn(F64s<S>, F64s<S>) -> F64s<S>, fn(f64, f64) -> f64);

    /// The same result: the same bits, or both NaN. IEEE 754-2019 (section 6.3) leaves the sign of
    /// a NaN result unspecified and Rust does not fix a NaN's bits either: `-0.0 / 0.0` is x86's
    /// default NaN (sign bit set) from one instruction and `f64::NAN` (sign bit clear) from
    /// another, or from the compiler's constant folding.
    fn same(r: f64, want: f64) -> bool {
        r.to_bits() == want.to_bits() || (r.is_nan() && want.is_nan())
    }

    /// Each lane's arithmetic is the scalar arithmetic, bit for bit, for awkward inputs too
    /// (signed zeros, subnormals, infinities; a NaN result is a NaN, [`same`]).
    fn check<S: Simd>(s: S) {
        let a = [1.0, -0.0, 3e-310, f64::INFINITY, f64::NAN, 0.1, -7.5, 1e300];
        let b = [3.0, 0.0, -2.0, 2.0, 1.0, 0.2, 0.0, 1e-300];
        let n = lanes::<S>();
        for off in 0..MAX_LANES / n {
            let (a, b) = (&a[off * n..], &b[off * n..]);
            let (fa, fb) = (F64s::from_fn(s, |k| a[k]), F64s::from_fn(s, |k| b[k]));
            let ops: [Op<S>; 4] = [
                (|a, b| a + b, |a, b| a + b),
                (|a, b| a - b, |a, b| a - b),
                (|a, b| a * b, |a, b| a * b),
                (|a, b| a / b, |a, b| a / b),
            ];
            for (packed, scalar) in ops {
                let r = packed(fa, fb).to_array();
                for (k, (r, (a, b))) in r.iter().zip(a.iter().zip(b)).take(n).enumerate() {
                    let want = scalar(*a, *b);
                    assert!(
                        same(*r, want),
                        "lane {k}: {r:e} ({:#x}) for {want:e} ({:#x})",
                        r.to_bits(),
                        want.to_bits()
                    );
                }
            }
            let m = fa.lt(fb);
            assert_eq!(m.count(), (0..n).filter(|&k| a[k] < b[k]).count() as u32);
            let kept = m.keep(fa).to_array();
            for (kept, (a, b)) in kept.iter().zip(a.iter().zip(b)).take(n) {
                let want = if a < b { *a } else { 0.0 };
                assert_eq!(kept.to_bits(), want.to_bits());
            }
            assert_eq!((!m & m).count(), 0);
            let r = fb.sqrt().to_array();
            assert!((0..n).filter(|&k| b[k] >= 0.0).all(|k| r[k].to_bits() == b[k].sqrt().to_bits()));
        }
    }

    #[test]
    fn lanes_do_the_scalar_arithmetic() {
        check(pulp::Scalar::new());
        struct Op;
        impl pulp::WithSimd for Op {
            type Output = ();
            fn with_simd<S: Simd>(self, s: S) {
                check(s)
            }
        }
        pulp::Arch::new().dispatch(Op);
    }
}
