//! The fused neighbour pass: one loop over each real particle's neighbours evaluates, from the
//! per-pair geometry computed once (`x_ij`, `r`, `h_ij`, `grad_i W_ij`), every term the plan
//! enables, each an `#[inline]` function of [`crate::solver::terms`]. The loop is generic over the
//! kernel and over which terms are fused (const generics), so the compiler emits one specialised
//! loop per combination and there is no virtual call or run-time branch on the configuration per
//! pair. The equations are in docs/physics.md ("Pair terms") and in each term's file.
//!
//! The sums are taken by the vectorised loop of `batch.rs` (one row per vector lane,
//! dispatched at run time to the widest instruction set) unless the artificial stress is on, which
//! keeps the scalar loop below (`pair_sum`); both give the same bits (docs/performance.md,
//! "Vectorised pair pass").

use super::batch;
pub use super::row_end::{Lagged, RowEnd, StrengthRows};
pub use super::totals::{PassSums, PassTotals, RowTerms};
use crate::kernel::anisotropic::{self, Ellipsoid};
use crate::kernel::Kernel;
use crate::math::{mat_vec, Mat3, Real, Sym3, Vec3};
use crate::neighbors::NeighbourList;
use crate::solver::stages::stress_rate;
use crate::solver::terms::{
    artificial_heat, artificial_stress, artificial_viscosity, colagrossi_landrini, continuity, energy,
    kernel_correction, momentum, unilateral_contact, velocity_gradient,
};
use std::ops::Range;

/// Read-only per-point inputs of the pass (ghost rows included).
pub struct PassInput<'a> {
    /// Positions.
    pub x: &'a [Vec3],
    /// Velocities.
    pub v: &'a [Vec3],
    /// Masses.
    pub m: &'a [Real],
    /// Densities.
    pub rho: &'a [Real],
    /// Smoothing lengths.
    pub h: &'a [Real],
    /// Sound speeds.
    pub c: &'a [Real],
    /// `p/rho^2`.
    pub p_rho2: &'a [Real],
    /// `(S - p I)/rho^2` (strength only, else empty).
    pub sigma_rho2: &'a [Sym3],
    /// Specific internal energy (heat only, else empty).
    pub e: &'a [Real],
    /// Artificial heat coefficient `q_i` (heat only, else empty).
    pub q: &'a [Real],
    /// Balsara (1995) shear-limiter factor `f_i` (Balsara only, else empty).
    pub balsara: &'a [Real],
    /// Artificial stress `R_i` (the units of `sigma/rho^2`, m^5/(kg s^2); artificial stress only,
    /// else empty).
    pub art: &'a [Sym3],
    /// Initial particle spacing `dp` of each row (m; artificial stress only, else empty).
    pub spacing: &'a [Real],
    /// Exponent `n` of `f_ij^n` (artificial stress only).
    pub art_exponent: Real,
    /// Wall normal (into the material) of every ghost row `n_real + k`, by `k`, for unilateral
    /// walls; zero for a symmetry-plane wall (its pairs are never released).
    pub ghost_normal: &'a [Vec3],
    /// Colagrossi & Landrini (2003) weights `rho_i/rho_j`, `rho_j/rho_i` on the stress terms
    /// (`[sph] form = "colagrossi_landrini"`), else 1 ([`colagrossi_landrini`]).
    pub colagrossi_landrini: bool,
    /// Damage `D` of every row (ghost rows their parent's; empty without damage): the deviatoric
    /// stress of row `i` acts as `(1 - D_i) S_i` (docs/damage.md). `sigma_rho2` and `art` are
    /// already built from the damaged stress; this scales the row's own `S_i` in the deviatoric
    /// power, so that the power pairs with the momentum term as without damage.
    pub damage: &'a [Real],
    /// Kernel-correction matrix `L` of every row (`[sph] kernel_gradient = "corrected"`, else
    /// empty): the pair exchanges take `(L_i + L_j)/2 grad_i W_ij`, the velocity gradient
    /// `L_i grad_i W_ij` ([`kernel_correction`]).
    pub correction: &'a [Sym3],
    /// Ellipsoid of every row's smoothing tensor (`[sph] smoothing = { scheme = "anisotropic" }`,
    /// else empty): the pair geometry takes the mean of the two ellipsoidal kernels' gradients and
    /// the pair's smoothing length along `x_ij` ([`anisotropic::pair`]).
    pub asph: &'a [Ellipsoid],
    /// Velocity gradient `L` of every row from the previous evaluation (ghost rows `R L R^T` of
    /// their parent's; `[sph.viscosity] reconstruction = "van_leer"` only, else empty): `Pi_ij`
    /// takes the limited reconstructed jump ([`artificial_viscosity::reconstructed_jump`]).
    pub grad_v: &'a [Mat3],
    /// Number of real rows; `j >= n_real` is a ghost.
    pub n_real: usize,
    /// Viscosity coefficients `(alpha, beta)`.
    pub alpha: Real,
    /// Quadratic viscosity coefficient.
    pub beta: Real,
}

/// The sums of one row over its neighbours. They live only until the end of their row, which
/// turns them into the row's rates ([`force_pass`]): the velocity gradient of every particle is
/// stored only for the viscosity's limited reconstruction ([`Lagged`]).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(super) struct RowSums {
    /// Acceleration (m/s^2).
    pub(super) a: Vec3,
    /// Continuity rate (kg/m^3/s).
    pub(super) drho: Real,
    /// Pressure + viscosity part of `de/dt` (W/kg).
    pub(super) de: Real,
    /// Viscous heating part of `de/dt` (W/kg).
    pub(super) de_visc: Real,
    /// Deviatoric stress power per unit mass (W/kg, strength only).
    pub(super) de_dev: Real,
    /// Artificial heat `H_i` (W/kg).
    pub(super) heat: Real,
    /// Velocity gradient (strength or Balsara only).
    pub(super) l: Mat3,
    /// The ghost neighbours' share of the power per unit mass `v_i . a_i + de_i/dt` (W/kg).
    pub(super) wall_power: Real,
    /// Neighbour pairs inside the support.
    pub(super) pairs: u32,
}

/// The new rates of one real particle that the step still needs after the pass (the old ones
/// are kept until the final kick, so these are stored apart).
#[derive(Clone, Copy, Debug, Default)]
pub struct PassOut {
    /// Acceleration (m/s^2), without the repulsive walls' share.
    pub a: Vec3,
    /// Logarithmic density rate `(drho/dt)/rho` (1/s); `div v = -(drho/dt)/rho`.
    pub dlnrho: Real,
    /// `de/dt` (W/kg): pressure and viscous work, artificial heat and deviatoric power.
    pub de: Real,
}

/// Rows per piece of the pass: a row costs about a microsecond and a piece is the unit of work
/// stealing, so pieces are kept short (a thread waits at most about one piece at the end of a
/// block of rows).
const ROW_GRAIN: usize = 64;

/// Evaluate the pass for every real particle and finish each row's rates at the end of its row:
/// `out[i]` gets the acceleration, the logarithmic density rate and `de/dt`; with strength the
/// Jaumann stress rate ([`stress_rate`]) and the effective strain rate of the row are stored (and
/// `S` kicked, see [`RowEnd`]); with `balsara` the new Balsara factors
/// ([`artificial_viscosity::balsara_factor`]) go there (the pass reads the old ones). Returns the
/// totals (exact sums, rounded once). `STRENGTH`, `VISC`, `HEAT` select the fused terms; `GRADV`
/// computes the velocity gradient (always with strength, and for the Balsara switch); `BALSARA`
/// scales `Pi_ij` by `(f_i + f_j)/2`; `ART` adds the artificial stress.
///
/// Only the rows `rows` are evaluated (all the real rows `0..n_real` in a serial run; a rank's
/// own rows on several ranks, `crate::ranks`): their outputs are written at their row indices and
/// the totals are theirs; with `kept` their terms are also pushed there, in row order.
#[allow(clippy::too_many_arguments)]
pub fn force_pass<
    K: Kernel,
    const STRENGTH: bool,
    const VISC: bool,
    const HEAT: bool,
    const GRADV: bool,
    const BALSARA: bool,
    const ART: bool,
>(
    inp: &PassInput<'_>,
    nl: &NeighbourList,
    out: &mut Vec<PassOut>,
    strength: Option<StrengthRows<'_>>,
    lagged: Lagged<'_>,
    end: RowEnd,
    rows: Range<usize>,
    mut kept: Option<&mut Vec<RowTerms>>,
) -> PassTotals {
    let n = inp.n_real;
    debug_assert!(rows.end <= n);
    out.resize(n, PassOut::default());
    let (shear, body) = strength.as_ref().map_or((&[][..], &[][..]), |st| (st.shear, st.body));
    let mut strength = strength.map(|st| (st.s, st.ds, st.edot));
    let Lagged { mut balsara, mut grad_v } = lagged;
    let mut totals = PassSums::default();
    // The vectorised sums (every term but the artificial stress, the kernel correction and the
    // anisotropic kernels),
    // dispatched to the widest instruction set of the machine; the scalar loop otherwise.
    let vector = !ART && inp.correction.is_empty() && inp.asph.is_empty() && vectorised();
    let arch = pulp::Arch::new();
    crate::par::ordered_blocks_in(
        rows,
        RowTerms::default(),
        &mut totals,
        |range, terms: &mut [RowTerms]| {
            let lo = range.start;
            let st = strength
                .as_mut()
                .map(|(s, ds, edot)| (&mut s[range.clone()], &mut ds[range.clone()], &mut edot[range.clone()]));
            let bal = balsara.as_mut().map(|b| &mut b[range.clone()]);
            let gv = grad_v.as_mut().map(|g| &mut g[range.clone()]);
            let rows = (&mut out[range.clone()], terms, st, (bal, gv));
            crate::par::for_each_piece(rows, range.len(), ROW_GRAIN, &|start, (out, terms, st, (bal, gv))| {
                // The sums of the piece's rows first, then their ends: the pair loop stays compact.
                let mut sums = [RowSums::default(); ROW_GRAIN];
                let sums = &mut sums[..out.len()];
                let mut own = [Sym3::ZERO; ROW_GRAIN];
                for (k, o) in own[..out.len()].iter_mut().enumerate() {
                    *o = match (&st, STRENGTH) {
                        (Some((s, _, _)), true) if inp.damage.is_empty() => s[k],
                        (Some((s, _, _)), true) => s[k] * (1.0 - inp.damage[lo + start + k]),
                        _ => Sym3::ZERO,
                    };
                }
                let own = &own[..out.len()];
                if vector {
                    let rows = batch::Rows::<K, STRENGTH, VISC, HEAT, GRADV, BALSARA> {
                        inp,
                        nl,
                        first: lo + start,
                        own,
                        sums,
                        kernel: std::marker::PhantomData,
                    };
                    arch.dispatch(rows);
                } else {
                    scalar_rows::<K, STRENGTH, VISC, HEAT, GRADV, BALSARA, ART>(inp, nl, lo + start, own, sums);
                }
                let (mut st, mut bal, mut gv) = (st, bal, gv);
                let store = end != RowEnd::SumsOnly;
                for (k, o) in sums.iter().enumerate() {
                    let i = lo + start + k;
                    let si = match (&st, STRENGTH) {
                        (Some((s, _, _)), true) => s[k],
                        _ => Sym3::ZERO,
                    };
                    let mut de = o.de + o.heat;
                    if let (Some((s, ds, edot)), true) = (st.as_mut(), store) {
                        let (d, r, power) = stress_rate::row_rates(&si, &o.l, shear[body[i] as usize], o.de_dev);
                        de += power;
                        if let RowEnd::Kick(half) = end {
                            s[k] = ds[k] + d * half;
                        }
                        ds[k] = d;
                        edot[k] = r;
                    }
                    if let (Some(b), true) = (bal.as_mut(), store) {
                        // Balsara (1995), lagged by one step.
                        b[k] = artificial_viscosity::balsara_factor(&o.l, inp.c[i], inp.h[i]);
                    }
                    if let (Some(g), true) = (gv.as_mut(), store) {
                        // The limited reconstruction's gradient, lagged by one step.
                        g[k] = o.l;
                    }
                    out[k] = PassOut { a: o.a, dlnrho: o.drho / inp.rho[i], de };
                    terms[k] = RowTerms {
                        viscous_power: inp.m[i] * o.de_visc,
                        wall_power: inp.m[i] * o.wall_power,
                        pairs: o.pairs,
                    };
                }
            });
        },
        |t, r| {
            t.add(r);
            if let Some(k) = kept.as_mut() {
                k.push(*r);
            }
        },
    );
    totals.totals()
}

/// The scalar sums of the rows `first..first + sums.len()`, `own[k]` the (damaged) deviatoric
/// stress of row `first + k` ([`pair_sum`], its form picked once per row).
#[allow(clippy::too_many_arguments)]
pub(super) fn scalar_rows<
    K: Kernel,
    const STRENGTH: bool,
    const VISC: bool,
    const HEAT: bool,
    const GRADV: bool,
    const BALSARA: bool,
    const ART: bool,
>(
    inp: &PassInput<'_>,
    nl: &NeighbourList,
    first: usize,
    own: &[Sym3],
    sums: &mut [RowSums],
) {
    for (k, o) in sums.iter_mut().enumerate() {
        // The form picks one of two loops per row, so that no pair selects its weights at run
        // time (see `pair_sum`).
        *o = if inp.colagrossi_landrini {
            pair_sum::<K, STRENGTH, VISC, HEAT, GRADV, BALSARA, ART, true>(inp, nl, first + k, own[k])
        } else {
            pair_sum::<K, STRENGTH, VISC, HEAT, GRADV, BALSARA, ART, false>(inp, nl, first + k, own[k])
        };
    }
}

/// Whether the pass takes the vectorised sums (`batch.rs`) where it can: yes, unless the
/// environment sets `SPH_SCALAR_PASS=1` (the scalar loop, for comparisons and benchmarks; both
/// give the same bits).
pub fn vectorised() -> bool {
    static SCALAR: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    !*SCALAR.get_or_init(|| std::env::var("SPH_SCALAR_PASS").is_ok_and(|v| v == "1"))
}

/// The sums of row `i` over its neighbours: the terms of [`crate::solver::terms`] composed on the
/// pair geometry, in the order (and with the arithmetic) that fixes the bits of every result.
///
/// `CL` is the Colagrossi-Landrini form (`inp.colagrossi_landrini`, which the caller branches on
/// once per row). It is a const parameter for speed, not for the arithmetic: with the form a run-time
/// flag inside the loop, LLVM speculated both weight divisions `rho_i/rho_j`, `rho_j/rho_i` into one
/// packed division and picked `(w_i, w_j)` with a bit-mask blend, which put the division's latency
/// on the path of every later term of every pair (6-10 % slower than the single loop of main, with
/// 0.7 % more instructions); with the flag known the standard form has no division there at all.
#[inline(always)]
pub(super) fn pair_sum<
    K: Kernel,
    const STRENGTH: bool,
    const VISC: bool,
    const HEAT: bool,
    const GRADV: bool,
    const BALSARA: bool,
    const ART: bool,
    const CL: bool,
>(
    inp: &PassInput<'_>,
    nl: &NeighbourList,
    i: usize,
    si: Sym3,
) -> RowSums {
    let xi = inp.x[i];
    let vi = inp.v[i];
    let hi = inp.h[i];
    let rhoi = inp.rho[i];
    let ci = inp.c[i];
    let pri = inp.p_rho2[i];
    let sri = if STRENGTH { inp.sigma_rho2[i] } else { Sym3::ZERO };
    let (ei, qi) = if HEAT { (inp.e[i], inp.q[i]) } else { (0.0, 0.0) };
    let (ri, dpi) = if ART { (inp.art[i], inp.spacing[i]) } else { (Sym3::ZERO, 0.0) };
    let n_int = artificial_stress::integer_exponent(inp.art_exponent);
    let li = inp.correction.get(i);
    let ellipsoid = inp.asph.get(i);
    let li_v = inp.grad_v.get(i);
    let mut o = RowSums::default();
    for &j in nl.row(i) {
        let j = j as usize;
        let dx = xi - inp.x[j];
        let r2 = dx.norm_squared();
        // The spherical kernel of h_ij, or the two ellipsoidal kernels (a branch per row).
        let (r, hij, gw) = match ellipsoid {
            None => {
                let hij = 0.5 * (hi + inp.h[j]);
                let rc = K::SUPPORT * hij;
                if r2 >= rc * rc || r2 == 0.0 {
                    continue;
                }
                let r = r2.sqrt();
                (r, hij, dx * (K::dw_dr(r, hij) / r))
            }
            Some(el) => {
                let r = r2.sqrt();
                let Some((gw, hij)) = anisotropic::pair::<K>(el, &inp.asph[j], &dx, r) else { continue };
                (r, hij, gw)
            }
        };
        o.pairs += 1;
        // The corrected gradients when on (a branch the predictor always gets right).
        let (gw, gw_own) = match li {
            Some(li) => kernel_correction::pair_gradients(li, &inp.correction[j], gw),
            None => (gw, gw),
        };
        let dv = vi - inp.v[j];
        let vdotg = dv.dot(&gw);
        let mj = inp.m[j];
        let rhoj = inp.rho[j];
        let eta2 = 0.01 * hij * hij;
        let mut pi_ij = 0.0;
        if VISC {
            // An approaching pair, and with the reconstruction one whose midpoint jump approaches
            // too (so that the viscous heating stays positive).
            let vx = dv.dot(&dx);
            let vx = match li_v {
                Some(li_v) if vx < 0.0 => {
                    let (di, dj) = (mat_vec(li_v, &dx), mat_vec(&inp.grad_v[j], &dx));
                    artificial_viscosity::reconstructed_jump(dv, dx, di, dj).dot(&dx)
                }
                _ => vx,
            };
            if vx < 0.0 {
                let (ab, c, rho) = ((inp.alpha, inp.beta), (ci, inp.c[j]), (rhoi, rhoj));
                pi_ij = artificial_viscosity::monaghan_gingold(vx, r2, eta2, hij, ab, c, rho);
                if BALSARA {
                    pi_ij *= artificial_viscosity::balsara_weight(inp.balsara[i], inp.balsara[j]);
                }
            }
        }
        let (wi, wj) = colagrossi_landrini::weights(CL, rhoi, rhoj);
        let prj = inp.p_rho2[j];
        let mut da = if STRENGTH {
            momentum::with_stress(momentum::pair_stress(sri, inp.sigma_rho2[j], wi, wj), gw, mj, pi_ij)
        } else {
            momentum::pressure_only(pri, prj, wi, wj, gw, mj, pi_ij)
        };
        if j >= inp.n_real {
            let n = inp.ghost_normal[j - inp.n_real];
            let normal_stress = if STRENGTH {
                unilateral_contact::normal_stress(n, &momentum::pair_stress(sri, inp.sigma_rho2[j], wi, wj))
            } else {
                unilateral_contact::normal_pressure(pri, prj, wi, wj)
            };
            if unilateral_contact::releases(normal_stress, da, n) {
                continue;
            }
        }
        let mut de_pair = energy::pressure_work(CL, mj, pri, prj, wi, pi_ij, vdotg);
        if ART {
            let (dp, n) = ((dpi, inp.spacing[j]), (n_int, inp.art_exponent));
            let t = artificial_stress::force::<K>(r, hij, dp, n, ri, inp.art[j], gw, mj);
            da += t;
            de_pair -= artificial_stress::work(dv, t);
        }
        let mut de_wall = de_pair;
        o.a += da;
        o.drho += continuity::pair(mj, wi, vdotg);
        o.de_visc += artificial_viscosity::heating(mj, pi_ij, vdotg);
        if GRADV {
            velocity_gradient::accumulate(&mut o.l, dv, gw_own, mj, rhoj);
        }
        if STRENGTH {
            let dev = energy::deviatoric_power(mj, wi, dv, &si, gw, rhoi);
            o.de_dev += dev;
            de_wall += dev;
        }
        if HEAT {
            o.heat += artificial_heat::pair(mj, (qi, inp.q[j]), (ei, inp.e[j]), (rhoi, rhoj), dx, gw, r2, eta2);
        }
        o.de += de_pair;
        if j >= inp.n_real {
            o.wall_power += vi.dot(&da) + de_wall;
        }
    }
    o
}
