//! The vectorised pair sums: one row per lane, as many rows at a time as the dispatched
//! instruction set has `f64` lanes ([`lanes`]). Step `m` of a group of
//! rows evaluates, in every lane, the pair of that lane's row with its `m`-th neighbour: the
//! neighbours are gathered from the pass's columns (no copy of them is made) into lane packs,
//! every term of [`crate::solver::terms`] is evaluated for the whole step in packed arithmetic
//! (one vector instruction per operation on 8, 4 or 2 lanes per register, as `pulp` dispatches),
//! and each lane's terms are added to that lane's sums with one packed addition per sum.
//!
//! **Bits.** Each lane does, operation for operation, the arithmetic of the scalar loop
//! ([`super::pass`]'s `pair_sum`, which calls the term functions; the packed forms below follow
//! them and cite them), there is no fused multiply-add (LLVM never contracts Rust's `a * b + c`),
//! and every sum of a row is still the sequential sum over its sorted neighbour row, one
//! neighbour per step. A pair outside the support, a pair released by a unilateral wall and a
//! lane whose row has run out of neighbours add `+0.0`, which leaves a sum that starts at `+0.0`
//! unchanged. So the row sums have the bits of the scalar loop on every instruction set, for any
//! grouping of rows and any thread count (tests: `vector_pass_*`). Only the artificial stress
//! (its `f^n` by `powi`/`powf`) stays on the scalar loop.
//!
//! Each row's list is first cut to the pairs inside the support (the scalar loop's test, in its
//! arithmetic), so the steps do not spend lanes on the pairs of the Verlet skin. A lane whose row
//! has run out of neighbours, and a padding lane of a short last group, points at its own row:
//! `r = 0` leaves the pair out.

use super::cols::Cols;
use super::pass::{PassInput, RowSums};
use crate::kernel::Kernel;
use crate::lanes::{lanes, F64s, Mask, Mat3s, Sym3s, Vec3s, MAX_LANES};
use crate::math::{Real, Sym3, Vec3};
use crate::neighbors::NeighbourList;
use pulp::{Simd, WithSimd};
use std::marker::PhantomData;

/// Terms of a pair added to its row (`a` 3, `drho`, `de_visc`, `de_dev`, `heat`, `de`,
/// `wall_power`, the pair count (1.0 per pair inside the support: an exact sum), then the terms
/// `t` of `L -= t`, 9 in column-major order, subtracted).
const NQ: usize = 19;
/// The first of the subtracted terms.
const L0: usize = 10;

/// The rows' own values, one row per lane.
struct Own<S: Simd> {
    x: Vec3s<S>,
    v: Vec3s<S>,
    h: F64s<S>,
    rho: F64s<S>,
    c: F64s<S>,
    pr: F64s<S>,
    sr: Sym3s<S>,
    e: F64s<S>,
    q: F64s<S>,
    bal: F64s<S>,
    si: Sym3s<S>,
    lv: Mat3s<S>,
}

/// A `Vec3` as an array.
#[inline(always)]
fn arr(v: &Vec3) -> [Real; 3] {
    [v.x, v.y, v.z]
}

/// The symmetric tensors `t[k]` of the lanes as a pack.
#[inline(always)]
fn sym3s<S: Simd>(simd: S, t: &[Sym3; MAX_LANES]) -> Sym3s<S> {
    let c = |f: fn(&Sym3) -> Real| F64s::from_fn(simd, |k| f(&t[k]));
    Sym3s { xx: c(|s| s.xx), yy: c(|s| s.yy), zz: c(|s| s.zz), xy: c(|s| s.xy), xz: c(|s| s.xz), yz: c(|s| s.yz) }
}

impl<S: Simd> Own<S> {
    /// The rows `rows` (one per lane), with their (damaged) deviatoric stresses `si`.
    #[inline(always)]
    fn gather<const STRENGTH: bool, const HEAT: bool, const BALSARA: bool, const RV: bool>(
        simd: S,
        cols: &Cols<'_>,
        rows: &[usize; MAX_LANES],
        si: &[Sym3; MAX_LANES],
    ) -> Own<S> {
        let nb = Nbr::gather::<STRENGTH, HEAT, BALSARA, RV>(simd, cols, rows);
        let si = sym3s(simd, si);
        let (x, v, h, rho, c, pr, sr, e, q, bal, lv) =
            (nb.x, nb.v, nb.h, nb.rho, nb.c, nb.pr, nb.sr, nb.e, nb.q, nb.bal, nb.lv);
        Own { x, v, h, rho, c, pr, sr, e, q, bal, si, lv }
    }
}

/// The neighbours of a step, gathered field by field from the columns (zero where the plan
/// leaves a column out).
struct Nbr<S: Simd> {
    x: Vec3s<S>,
    v: Vec3s<S>,
    h: F64s<S>,
    m: F64s<S>,
    rho: F64s<S>,
    c: F64s<S>,
    pr: F64s<S>,
    bal: F64s<S>,
    sr: Sym3s<S>,
    q: F64s<S>,
    e: F64s<S>,
    /// The lagged velocity gradients (zero when the reconstruction is off).
    lv: Mat3s<S>,
}

impl<S: Simd> Nbr<S> {
    #[inline(always)]
    fn gather<const STRENGTH: bool, const HEAT: bool, const BALSARA: bool, const RV: bool>(
        simd: S,
        cols: &Cols<'_>,
        idx: &[usize; MAX_LANES],
    ) -> Nbr<S> {
        let zero = F64s::splat(simd, 0.0);
        let g = |c: &[Real]| F64s::from_fn(simd, |k| c[idx[k]]);
        let x: [Vec3; MAX_LANES] =
            std::array::from_fn(|k| if k < lanes::<S>() { cols.x[idx[k]] } else { Vec3::zeros() });
        let v: [Vec3; MAX_LANES] =
            std::array::from_fn(|k| if k < lanes::<S>() { cols.v[idx[k]] } else { Vec3::zeros() });
        let vec3s = |a: &[Vec3; MAX_LANES]| Vec3s {
            x: F64s::from_fn(simd, |k| a[k].x),
            y: F64s::from_fn(simd, |k| a[k].y),
            z: F64s::from_fn(simd, |k| a[k].z),
        };
        let sr = if STRENGTH {
            let t: [Sym3; MAX_LANES] =
                std::array::from_fn(|k| if k < lanes::<S>() { cols.sr[idx[k]] } else { Sym3::ZERO });
            sym3s(simd, &t)
        } else {
            Sym3s { xx: zero, yy: zero, zz: zero, xy: zero, xz: zero, yz: zero }
        };
        Nbr {
            x: vec3s(&x),
            v: vec3s(&v),
            h: g(cols.h),
            m: g(cols.m),
            rho: g(cols.rho),
            c: g(cols.c),
            pr: g(cols.pr),
            bal: if BALSARA { g(cols.bal) } else { zero },
            sr,
            q: if HEAT { g(cols.q) } else { zero },
            e: if HEAT { g(cols.e) } else { zero },
            lv: Mat3s {
                m: if !RV {
                    [zero; 9]
                } else {
                    std::array::from_fn(|rc| F64s::from_fn(simd, |k| cols.grad_v[idx[k]][(rc / 3, rc % 3)]))
                },
            },
        }
    }
}

/// The sums of the rows `rows` (1 to [`lanes`]`::<S>()` of them; `own[k]` the deviatoric stress of row
/// `rows[k]`) into `out`, one row per lane, one neighbour per step: the bits of `pair_sum` (see
/// the module documentation). Const parameters as `pair_sum`'s (no artificial stress).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub(super) fn group_sums<
    S: Simd,
    K: Kernel,
    const STRENGTH: bool,
    const VISC: bool,
    const HEAT: bool,
    const GRADV: bool,
    const BALSARA: bool,
    const CL: bool,
    const RV: bool,
>(
    simd: S,
    inp: &PassInput<'_>,
    cols: &Cols<'_>,
    nl: &NeighbourList,
    rows: &[usize],
    own: &[Sym3],
    out: &mut [RowSums],
    inside: &mut [Vec<u32>; MAX_LANES],
) {
    let n = lanes::<S>();
    let lane_row: [usize; MAX_LANES] = std::array::from_fn(|k| rows[k.min(rows.len() - 1)]);
    let si: [Sym3; MAX_LANES] = std::array::from_fn(|k| own[k.min(rows.len() - 1)]);
    for (k, list) in inside.iter_mut().enumerate().take(n) {
        support_filter::<K>(inp, nl.row(lane_row[k]), lane_row[k], list);
    }
    let me = Own::gather::<STRENGTH, HEAT, BALSARA, RV>(simd, cols, &lane_row, &si);
    let steps = inside[..n].iter().map(|l| l.len()).max().unwrap_or(0);
    let mut acc = [me.h.with(0.0); NQ];
    for m in 0..steps {
        let idx: [usize; MAX_LANES] = std::array::from_fn(|k| inside[k].get(m).map_or(lane_row[k], |&j| j as usize));
        let nb = Nbr::gather::<STRENGTH, HEAT, BALSARA, RV>(simd, cols, &idx);
        // Rows are sorted with the ghosts after the real rows: most steps have no ghost lane.
        let terms = if idx[..n].iter().any(|&j| j >= inp.n_real) {
            let wall = ghost_normals(simd, inp, &idx);
            pair_terms::<S, K, STRENGTH, VISC, HEAT, GRADV, BALSARA, CL, RV, true>(inp, &me, &nb, wall)
        } else {
            let wall = (Vec3s::splat(simd, [0.0; 3]), Mask::from_array(simd, [false; MAX_LANES]));
            pair_terms::<S, K, STRENGTH, VISC, HEAT, GRADV, BALSARA, CL, RV, false>(inp, &me, &nb, wall)
        };
        let (sums, subtracted) = acc.split_at_mut(L0);
        for (s, t) in sums.iter_mut().zip(&terms[..L0]) {
            *s = *s + *t;
        }
        for (s, t) in subtracted.iter_mut().zip(&terms[L0..]) {
            *s = *s - *t;
        }
    }
    store(&acc.map(F64s::to_array), out);
}

/// The neighbours of row `i` inside the support, in list order, into `out`: the scalar loop's
/// test `!(r^2 >= (SUPPORT h_ij)^2 || r^2 == 0)` in its arithmetic. The steps then skip the
/// listed pairs beyond the support (a wide Verlet skin lists two or three times as many) as the
/// scalar loop does; the steps' own test of the same pairs keeps them all.
///
/// Branch-free: every entry is written and the length advances only for the pairs kept, so a
/// list whose skin pairs interleave with the support's costs no mispredicted branch per entry
/// (the branching form mispredicted about 0.54 times per pair of the normal impact, callgrind's
/// simulation; docs/performance.md).
#[inline(always)]
fn support_filter<K: Kernel>(inp: &PassInput<'_>, row: &[u32], i: usize, out: &mut Vec<u32>) {
    // Every entry up to `len` is written below, so only a longer row needs new (zeroed) slots.
    out.resize(row.len(), 0);
    let (xi, hi) = (inp.x[i], inp.h[i]);
    let mut len = 0;
    for &j in row {
        let r2 = (xi - inp.x[j as usize]).norm_squared();
        let rc = K::SUPPORT * (0.5 * (hi + inp.h[j as usize]));
        out[len] = j;
        len += usize::from(!((r2 >= rc * rc) | (r2 == 0.0)));
    }
    out.truncate(len);
}

/// Lane `k` of the accumulators into `out[k]`.
#[inline(always)]
fn store(acc: &[[Real; MAX_LANES]; NQ], out: &mut [RowSums]) {
    for (k, o) in out.iter_mut().enumerate() {
        let a = |q: usize| acc[q][k];
        let mut s = RowSums { a: Vec3::new(a(0), a(1), a(2)), pairs: a(9) as u32, ..RowSums::default() };
        (s.drho, s.de_visc, s.de_dev, s.heat, s.de, s.wall_power) = (a(3), a(4), a(5), a(6), a(7), a(8));
        for (q, l) in s.l.as_mut_slice().iter_mut().enumerate() {
            *l = a(L0 + q);
        }
        *o = s;
    }
}

/// The wall normals of a batch's lanes (zero for real neighbours; a symmetry plane's zero normal
/// never releases a pair) and which lanes are ghosts.
#[inline(always)]
fn ghost_normals<S: Simd>(s: S, inp: &PassInput<'_>, idx: &[usize; MAX_LANES]) -> (Vec3s<S>, Mask<S>) {
    let n = idx.map(|j| if j >= inp.n_real { arr(&inp.ghost_normal[j - inp.n_real]) } else { [0.0; 3] });
    let normal =
        Vec3s { x: F64s::from_fn(s, |k| n[k][0]), y: F64s::from_fn(s, |k| n[k][1]), z: F64s::from_fn(s, |k| n[k][2]) };
    (normal, Mask::from_array(s, idx.map(|j| j >= inp.n_real)))
}

/// The terms of one step (each lane as one pass of `pair_sum`'s loop body for its row).
#[inline(always)]
fn pair_terms<
    S: Simd,
    K: Kernel,
    const STRENGTH: bool,
    const VISC: bool,
    const HEAT: bool,
    const GRADV: bool,
    const BALSARA: bool,
    const CL: bool,
    const RV: bool,
    const GHOSTS: bool,
>(
    inp: &PassInput<'_>,
    me: &Own<S>,
    nb: &Nbr<S>,
    (normal, ghost): (Vec3s<S>, Mask<S>),
) -> [F64s<S>; NQ] {
    let zero = me.h.with(0.0);
    let dx = me.x - nb.x;
    let r2 = dx.dot(dx);
    let hij = 0.5 * (me.h + nb.h);
    let rc = K::SUPPORT * hij;
    // `!(r2 >= rc^2 || r2 == 0)`, exactly as the scalar test (a NaN distance stays in).
    let inside = !r2.ge(rc * rc) & !r2.eq(zero);
    let r = r2.sqrt();
    let gw = dx.scale(K::dw_dr_lanes(r, hij) / r);
    let dv = me.v - nb.v;
    let vdotg = dv.dot(gw);
    let mj = nb.m;
    let eta2 = 0.01 * hij * hij;
    let pi_ij = if VISC { viscosity::<S, BALSARA, RV>(inp, me, nb, dv, dx, r2, eta2, hij) } else { zero };
    // colagrossi_landrini::weights
    let (wi, wj) = if CL { (me.rho / nb.rho, nb.rho / me.rho) } else { (zero.with(1.0), zero.with(1.0)) };
    let stress = Sym3s::weighted_sum(me.sr, wi, nb.sr, wj);
    // momentum::with_stress / momentum::pressure_only
    let da = if STRENGTH {
        stress.mul_vec(gw).scale(mj) - gw.scale(mj * pi_ij)
    } else {
        gw.scale(-mj * (me.pr * wi + nb.pr * wj + pi_ij))
    };
    let keep = if GHOSTS {
        // unilateral_contact::{normal_stress, normal_pressure, releases}
        let normal_stress = if STRENGTH { normal.dot(stress.mul_vec(normal)) } else { -(me.pr * wi + nb.pr * wj) };
        let released = normal_stress.gt(zero) & da.dot(normal).lt(zero);
        inside & !(ghost & released)
    } else {
        inside
    };
    // energy::pressure_work
    let de_pair = if CL { mj * (me.pr * wi + 0.5 * pi_ij) * vdotg } else { 0.5 * mj * (me.pr + nb.pr + pi_ij) * vdotg };
    let mut t = [zero; NQ];
    let mut de_wall = de_pair;
    (t[0], t[1], t[2]) = (keep.keep(da.x), keep.keep(da.y), keep.keep(da.z));
    t[3] = keep.keep(mj * wi * vdotg); // continuity::pair
    t[4] = keep.keep(0.5 * mj * pi_ij * vdotg); // artificial_viscosity::heating
    if GRADV {
        // velocity_gradient::accumulate, `l[(r, c)] -= (dv_r m_j/rho_j) gw_c`, column-major.
        let w = mj / nb.rho;
        let (d, g) = ([dv.x * w, dv.y * w, dv.z * w], [gw.x, gw.y, gw.z]);
        for (c, gc) in g.iter().enumerate() {
            for (rr, dr) in d.iter().enumerate() {
                t[L0 + 3 * c + rr] = keep.keep(*dr * *gc);
            }
        }
    }
    if STRENGTH {
        // energy::deviatoric_power
        let dev = -mj * wi * dv.dot(me.si.mul_vec(gw)) / (me.rho * me.rho);
        t[5] = keep.keep(dev);
        de_wall = de_wall + dev;
    }
    if HEAT {
        // artificial_heat::pair
        let qij = 0.5 * (me.q + nb.q);
        let rhoij = 0.5 * (me.rho + nb.rho);
        t[6] = keep.keep(2.0 * mj * qij * (me.e - nb.e) * dx.dot(gw) / (rhoij * (r2 + eta2)));
    }
    t[7] = keep.keep(de_pair);
    if GHOSTS {
        t[8] = (keep & ghost).keep(me.v.dot(da) + de_wall);
    }
    t[9] = inside.select(zero.with(1.0), zero);
    t
}

/// `Pi_ij` of the step, zero for receding pairs, times the Balsara weight when on
/// (artificial_viscosity::{monaghan_gingold, balsara_weight}).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn viscosity<S: Simd, const BALSARA: bool, const RV: bool>(
    inp: &PassInput<'_>,
    me: &Own<S>,
    nb: &Nbr<S>,
    dv: Vec3s<S>,
    dx: Vec3s<S>,
    r2: F64s<S>,
    eta2: F64s<S>,
    hij: F64s<S>,
) -> F64s<S> {
    let vx0 = dv.dot(dx);
    let vx = if !RV {
        vx0
    } else {
        // artificial_viscosity::{van_leer, reconstructed_jump}
        let (di, dj) = (me.lv.mul_vec(dx), nb.lv.mul_vec(dx));
        let (gi, gj) = (dx.dot(di), dx.dot(dj));
        let (prod, sum) = (gi * gj, gi + gj);
        let zero = prod.with(0.0);
        let phi = prod.gt(zero).select(4.0 * prod / (sum * sum), zero);
        let half_phi = 0.5 * phi;
        // Only where the pair approaches too (`pair_sum`'s guard).
        vx0.lt(zero).select((dv - (di + dj).scale(half_phi)).dot(dx), vx0)
    };
    let phi = hij * vx / (r2 + eta2);
    let mut pi = (-inp.alpha * 0.5 * (me.c + nb.c) * phi + inp.beta * phi * phi) / (0.5 * (me.rho + nb.rho));
    if BALSARA {
        pi = pi * (0.5 * (me.bal + nb.bal));
    }
    vx.lt(vx.with(0.0)).keep(pi)
}

/// The vectorised sums of the rows `first..first + sums.len()` as a `pulp` operation:
/// `pulp::Arch::new().dispatch(rows)` runs it compiled for the widest instruction set of the
/// machine, `rows.with_simd(pulp::Scalar::new())` for the baseline; the bits are the same.
pub(super) struct Rows<
    'a,
    K,
    const STRENGTH: bool,
    const VISC: bool,
    const HEAT: bool,
    const GRADV: bool,
    const BALSARA: bool,
> {
    /// The pass's inputs.
    pub inp: &'a PassInput<'a>,
    /// The neighbour lists.
    pub nl: &'a NeighbourList,
    /// The first row.
    pub first: usize,
    /// The (damaged) deviatoric stress `S_i` of each row (zero without strength).
    pub own: &'a [Sym3],
    /// The sums, one per row.
    pub sums: &'a mut [RowSums],
    /// The kernel.
    pub kernel: PhantomData<K>,
}

impl<K: Kernel, const STRENGTH: bool, const VISC: bool, const HEAT: bool, const GRADV: bool, const BALSARA: bool>
    WithSimd for Rows<'_, K, STRENGTH, VISC, HEAT, GRADV, BALSARA>
{
    type Output = ();

    #[inline(always)]
    fn with_simd<S: Simd>(self, simd: S) {
        let (inp, nl) = (self.inp, self.nl);
        let cols = Cols::new::<STRENGTH, HEAT, BALSARA>(inp);
        let n = lanes::<S>();
        let mut inside: [Vec<u32>; MAX_LANES] = Default::default();
        for (g, (out, own)) in self.sums.chunks_mut(n).zip(self.own.chunks(n)).enumerate() {
            let first = self.first + g * n;
            let rows: [usize; MAX_LANES] = std::array::from_fn(|k| first + k);
            let rows = &rows[..out.len()];
            // The form and the reconstruction pick one of four loops per group, as the scalar
            // pass picks its form per row: the default loops carry nothing of the reconstruction.
            macro_rules! sums {
                ($cl:literal, $rv:literal) => {
                    group_sums::<S, K, STRENGTH, VISC, HEAT, GRADV, BALSARA, $cl, $rv>(
                        simd,
                        inp,
                        &cols,
                        nl,
                        rows,
                        own,
                        out,
                        &mut inside,
                    )
                };
            }
            match (inp.colagrossi_landrini, !inp.grad_v.is_empty()) {
                (true, true) => sums!(true, true),
                (true, false) => sums!(true, false),
                (false, true) => sums!(false, true),
                (false, false) => sums!(false, false),
            }
        }
    }
}
