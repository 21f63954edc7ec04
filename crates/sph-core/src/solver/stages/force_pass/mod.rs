//! The force-pass stage (docs/physics.md#pair-terms): the per-particle quotients the pair terms
//! read (`p/rho^2`, `sigma/rho^2` of the damaged stress, the artificial heat's diffusivity, the
//! Balsara factors of every row, ghosts included), then the fused pair pass ([`pass`]) picked for
//! the plan's terms, then what the next evaluation needs of it (`div v` for the artificial heat,
//! the new Balsara factors) and its totals. The artificial-stress stage before it builds `R_i`.

mod batch;
mod cols;
mod exchange;
pub mod pass;
mod row_end;
#[cfg(test)]
mod tests;
mod totals;

use super::StepCtx;
use crate::boundary;
use crate::kernel::{CubicSpline, Kernel, KernelKind, WendlandC2};
use crate::math::{Mat3, Real, Sym3, Vec3};
use crate::neighbors::NeighbourList;
use crate::par::GRAIN;
use crate::scenario::FormKind;
use crate::solver::terms::{artificial_heat, artificial_stress::artificial_stress_tensor};
use crate::solver::Solver;
use pass::{force_pass, PassInput, PassOut, PassTotals, RowEnd, StrengthRows};
use rayon::prelude::*;

/// The per-row quotients of one evaluation (ghost rows included; empty when the term is off).
struct Quotients {
    p_rho2: Vec<Real>,
    sigma_rho2: Vec<Sym3>,
    q: Vec<Real>,
    balsara: Vec<Real>,
    grad_v: Vec<Mat3>,
    ghost_normal: Vec<Vec3>,
}

impl Solver {
    /// The force-pass stage: the pass, then the rows' `div v` and Balsara factors for the next
    /// evaluation and the totals.
    pub(crate) fn force_pass_stage(&mut self, ctx: &mut StepCtx) {
        let totals = self.force_pass(ctx.end);
        ctx.evaluated = true;
        let n = self.particles.n_real;
        if self.plan.heat {
            // div v = -(drho/dt)/rho, for the next evaluation's artificial heat.
            let out = &self.half_step.new_rates;
            (self.rates.divv[..n].par_iter_mut().zip(out).with_min_len(GRAIN)).for_each(|(d, o)| *d = -o.dlnrho);
        }
        if self.plan.balsara {
            std::mem::swap(&mut self.rates.balsara, &mut self.rates.balsara_next);
        }
        if self.plan.reconstruction && ctx.end != RowEnd::SumsOnly {
            std::mem::swap(&mut self.rates.grad_v, &mut self.rates.grad_v_next);
        }
        self.counters.pair_interactions += totals.pairs;
        self.power.viscous = totals.viscous_power;
        self.power.wall = totals.wall_power;
    }

    /// The artificial-stress stage: `R` of every row (ghost rows from their mirrored stress, so
    /// that `R_g = M R M` follows) and the initial spacing of each row's body.
    pub(crate) fn artificial_stress_stage(&mut self) {
        let Some(a) = self.scenario.artificial_stress else { return };
        let row_damage = self.row_damage();
        let intact = |k: usize| if row_damage.is_empty() { 1.0 } else { 1.0 - row_damage[k] };
        let p = &self.particles;
        let s_rows = p.s.as_deref();
        self.half_step.art = (0..p.len())
            .into_par_iter()
            .map(|k| {
                let sigma = match s_rows {
                    Some(s) => s[k] * intact(k) - Sym3::isotropic(p.p[k]),
                    None => Sym3::isotropic(-p.p[k]),
                };
                artificial_stress_tensor(&sigma, p.rho[k], a.epsilon)
            })
            .collect();
        self.half_step.spacing =
            (0..p.len()).map(|k| self.scenario.bodies[p.body[self.parent(k)] as usize].spacing).collect();
    }

    /// The real row a row stands for (itself, or a ghost's parent).
    fn parent(&self, k: usize) -> usize {
        let p = &self.particles;
        if k < p.n_real {
            k
        } else {
            p.ghost_of[k - p.n_real].0 as usize
        }
    }

    /// The per-row quotients of the pass.
    fn quotients(&self, row_damage: &[Real]) -> Quotients {
        let intact = |k: usize| if row_damage.is_empty() { 1.0 } else { 1.0 - row_damage[k] };
        let p = &self.particles;
        let n_all = p.len();
        let p_rho2 = (0..n_all).into_par_iter().with_min_len(GRAIN).map(|i| p.p[i] / (p.rho[i] * p.rho[i])).collect();
        let sigma_rho2 = match &p.s {
            Some(s) => (0..n_all)
                .into_par_iter()
                .with_min_len(GRAIN)
                .map(|i| (s[i] * intact(i) - Sym3::isotropic(p.p[i])) * (1.0 / (p.rho[i] * p.rho[i])))
                .collect(),
            None => Vec::new(),
        };
        let q = match &self.scenario.heat {
            Some(heat) => (0..n_all)
                .into_par_iter()
                .map(|k| {
                    let i = self.parent(k);
                    artificial_heat::diffusivity(heat.g1, heat.g2, p.h[i], p.c[i], self.rates.divv[i])
                })
                .collect(),
            None => Vec::new(),
        };
        // The per-row weight of `Pi_ij`, `(w_i + w_j)/2`: the Balsara factor times the
        // Morris-Monaghan multiplier, each when on (ones for the reconstruction alone, whose
        // pass is the weighted one for its velocity gradient).
        let multiplier = p.viscosity_multiplier.as_deref();
        let balsara = if self.plan.balsara || multiplier.is_some() || self.plan.reconstruction {
            let f = |i: usize| if self.plan.balsara { self.rates.balsara[i] } else { 1.0 };
            let m = |i: usize| multiplier.map_or(1.0, |m| m[i]);
            (0..n_all).into_par_iter().map(|k| self.parent(k)).map(|i| f(i) * m(i)).collect()
        } else {
            Vec::new()
        };
        // Unilateral walls (and corners with one) pass their normal; a zero normal never releases
        // a pair (symmetry plane).
        let frames = boundary::ghost_frames(&self.walls);
        let ghost_normal = p.ghost_of.iter().map(|&(_, f)| frames[f as usize].unilateral_normal).collect();
        // The lagged velocity gradient, a ghost's `R L R^T` of its parent's (the mirrored field's).
        let grad_v = if self.plan.reconstruction {
            let g = &self.rates.grad_v;
            let ghosts = p.ghost_of.iter().map(|&(i, f)| {
                let r = &frames[f as usize].linear;
                r * g[i as usize] * r.transpose()
            });
            g[..p.n_real].iter().copied().chain(ghosts).collect()
        } else {
            Vec::new()
        };
        Quotients { p_rho2, sigma_rho2, q, balsara, grad_v, ghost_normal }
    }

    /// The fused pair pass over the current state, the end of each row as `end` says
    /// ([`pass::force_pass`]): the new rates go to `new_rates`, the deviatoric ones to their
    /// slots, the new Balsara factors to `balsara_next`.
    pub(crate) fn force_pass(&mut self, end: RowEnd) -> PassTotals {
        let row_damage = self.row_damage();
        let qt = self.quotients(&row_damage);
        let asph = self.particles.smoothing_tensor.as_deref().map(super::smoothing_tensor::ellipsoids);
        let p = &mut self.particles;
        let (art, spacing) = (&self.half_step.art, &self.half_step.spacing);
        let visc = self.scenario.viscosity.unwrap_or(crate::scenario::Viscosity::plain(0.0, 0.0));
        let inp = PassInput {
            x: &p.x,
            v: &p.v,
            m: &p.m,
            rho: &p.rho,
            h: &p.h,
            c: &p.c,
            p_rho2: &qt.p_rho2,
            sigma_rho2: &qt.sigma_rho2,
            e: &p.e,
            q: &qt.q,
            balsara: &qt.balsara,
            art: if self.plan.artificial_stress.is_some() { art } else { &[] },
            spacing: if self.plan.artificial_stress.is_some() { spacing } else { &[] },
            art_exponent: self.scenario.artificial_stress.map_or(0.0, |a| a.exponent),
            ghost_normal: &qt.ghost_normal,
            colagrossi_landrini: self.scenario.form == FormKind::ColagrossiLandrini,
            damage: &row_damage,
            correction: if self.plan.kernel_correction { &self.half_step.correction } else { &[] },
            asph: asph.as_deref().unwrap_or(&[]),
            grad_v: &qt.grad_v,
            n_real: p.n_real,
            alpha: visc.alpha,
            beta: visc.beta,
        };
        let pl = &self.plan;
        let weighted = pl.balsara || pl.fields.viscosity_switch || pl.reconstruction;
        let flags = (pl.strength, pl.viscosity, pl.heat, weighted, pl.artificial_stress.is_some());
        let n = p.n_real;
        let r = &mut self.rates;
        let strength = p.s.as_mut().map(|s| StrengthRows {
            s: &mut s[..n],
            ds: &mut r.ds[..n],
            edot: &mut r.edot_eff[..n],
            shear: &self.consts.body_shear,
            body: &p.body,
        });
        let balsara = if pl.balsara {
            r.balsara_next.resize(n, 0.0);
            Some(&mut r.balsara_next[..n])
        } else {
            None
        };
        let grad_v = if pl.reconstruction {
            r.grad_v_next.resize(n, Mat3::zeros());
            Some(&mut r.grad_v_next[..n])
        } else {
            None
        };
        let lagged = pass::Lagged { balsara, grad_v };
        // On several ranks, this rank's rows only, their terms kept for the gather.
        let mut ranks = self.ranks.take();
        let own = match ranks.as_mut() {
            Some(rk) => {
                rk.terms.clear();
                rk.pass_rows()
            }
            None => 0..n,
        };
        let kept = ranks.as_mut().map(|rk| &mut rk.terms);
        let (rows, nl, out) = ((strength, lagged, end, own, kept), &self.neighbours.nl, &mut self.half_step.new_rates);
        let totals = match self.scenario.kernel {
            KernelKind::CubicSpline => run_pass::<CubicSpline>(flags, &inp, nl, out, rows),
            KernelKind::WendlandC2 => run_pass::<WendlandC2>(flags, &inp, nl, out, rows),
        };
        let totals = match ranks.as_mut() {
            Some(rk) if rk.layout.is_some() => self.exchange_halo(rk),
            Some(rk) => self.gather_pass(rk),
            None => totals,
        };
        self.ranks = ranks;
        totals
    }
}

/// What the pass writes besides the rates: the deviatoric rows, the new Balsara factors, what the
/// end of a row does, which rows are evaluated and where their totals' terms are kept.
type PassRows<'a> =
    (Option<StrengthRows<'a>>, pass::Lagged<'a>, RowEnd, std::ops::Range<usize>, Option<&'a mut Vec<pass::RowTerms>>);

/// Pick the monomorphised pass for the plan's flags
/// `(strength, viscosity, heat, balsara, artificial stress)`; `rows` are the rows' deviatoric
/// state, the new Balsara factors, what the end of a row does, the rows evaluated and where their
/// terms are kept ([`PassRows`]).
fn run_pass<K: Kernel>(
    flags: (bool, bool, bool, bool, bool),
    inp: &PassInput<'_>,
    nl: &NeighbourList,
    out: &mut Vec<PassOut>,
    rows: PassRows<'_>,
) -> PassTotals {
    let (st, bal, end, own, kept) = rows;
    macro_rules! pick {
        ($($s:literal $v:literal $h:literal $b:literal),*) => {
            match flags {
                $(
                    ($s, $v, $h, $b, false) => force_pass::<K, $s, $v, $h, { $s || $b }, $b, false>(inp, nl, out, st, bal, end, own, kept),
                    ($s, $v, $h, $b, true) => force_pass::<K, $s, $v, $h, { $s || $b }, $b, true>(inp, nl, out, st, bal, end, own, kept),
                )*
            }
        };
    }
    pick!(
        true true true true, true true true false, true true false true, true true false false,
        true false true true, true false true false, true false false true, true false false false,
        false true true true, false true true false, false true false true, false true false false,
        false false true true, false false true false, false false false true, false false false false
    )
}
