//! Radial return and plastic work (docs/physics.md#radial-return; paper Eqs. 3-4; Wilkins 1984):
//! where the von Mises stress `sigma* = sqrt(3/2 S:S)` of the trial deviator exceeds the yield
//! stress `Y` of the body's [`crate::material::StrengthModel`], `S <- S Y/sigma*`, with the
//! effective plastic strain increment `d eps_p = (sigma* - Y)/(3G)` and the plastic work
//! `dW_p = 1/2 (sigma_n+1 + sigma_n) d eps_p m/rho^(n+1/2)`. The temperature the yield stress
//! sees is the model's own ([`crate::material::StrengthModel::temperature`]).
//!
//! Two stages use it: [`crate::plan::Stage::YieldProjection`] keeps the predicted deviator of the
//! evaluation on the yield surface (nothing committed); [`crate::plan::Stage::RadialReturn`] after
//! the final kick commits the plastic strain, the plastic work and the Johnson-Cook fracture
//! damage (docs/damage.md).

use crate::exact_sum::ExactSum;
use crate::material::{StrengthKind, StrengthModel, StrengthState};
use crate::math::{Real, Sym3};
use crate::par::{for_each_piece, ordered_blocks, GRAIN};
use crate::solver::Solver;

impl Solver {
    /// The committing radial return, after the final kick: it needs `rho^(n+1/2)`, still in the
    /// slot of the density rate.
    pub(crate) fn radial_return_commit(&mut self) {
        let rho_half = std::mem::take(&mut self.rates.dlnrho);
        self.radial_return(Some(&rho_half));
        self.rates.dlnrho = rho_half;
    }

    /// Radial return; with the half-step densities it also commits the plastic strain and the
    /// plastic work of paper Eqs. 3-4, without them it only projects a predicted deviator.
    pub(crate) fn radial_return(&mut self, rho_half: Option<&[Real]>) {
        // The plastic work counts the rows this rank owns (all rows in one process).
        let own = self.own_rows();
        let p = &mut self.particles;
        let n = p.n_real;
        let (Some(s), Some(eps), Some(seff)) = (p.s.as_mut(), p.eps_p.as_mut(), p.sigma_eff.as_mut()) else {
            return;
        };
        // Each body's strength model (`None`: no strength).
        let models: Vec<Option<&StrengthKind>> =
            (self.scenario.bodies.iter()).map(|b| self.scenario.materials[b.material].strength.as_ref()).collect();
        let (e, m, body, edot) = (&p.e, &p.m, &p.body, &self.rates.edot_eff);
        let fracture = self.damage.as_ref();
        // One particle; returns its plastic work (0 when nothing is committed).
        let update = |i: usize,
                      s: &mut Sym3,
                      eps: &mut Real,
                      seff: &mut Real,
                      damage: Option<&mut Real>,
                      t: Option<&mut Real>| {
            let Some(model) = models[body[i] as usize] else { return 0.0 };
            // Failed material (D = 1) carries no deviatoric stress, for good. Its elastic energy
            // is already in `e`.
            if damage.as_deref().is_some_and(|d| *d >= 1.0) {
                *s = Sym3::ZERO;
                *seff = 0.0;
                return 0.0;
            }
            let temperature = model.temperature(e[i]).unwrap_or(0.0);
            if let Some(t) = t {
                *t = temperature;
            }
            let state = StrengthState { plastic_strain: *eps, strain_rate: edot[i], temperature };
            let (d_eps, _trial) = model.return_map(s, &state);
            match rho_half {
                Some(rho_half) => {
                    let new = s.von_mises();
                    let work = 0.5 * (new + *seff) * d_eps * m[i] / rho_half[i];
                    *eps += d_eps;
                    *seff = new;
                    if let (Some(d), Some(f)) = (damage, fracture) {
                        let bd = &f.bodies[body[i] as usize];
                        *d = bd.johnson_cook(*d, d_eps, f.p_raw[i], new, edot[i], temperature);
                    }
                    work
                }
                None => 0.0,
            }
        };
        // The plastic work of the step is an exact sum, rounded once (`crate::exact_sum`).
        let (mut damage, mut temperature) = (p.damage.as_deref_mut(), p.temperature.as_deref_mut());
        let mut work = ExactSum::new();
        ordered_blocks(
            n,
            0.0,
            &mut work,
            |range, terms: &mut [Real]| {
                let lo = range.start;
                let rows = (
                    &mut s[range.clone()],
                    &mut eps[range.clone()],
                    &mut seff[range.clone()],
                    damage.as_deref_mut().map(|f| &mut f[range.clone()]),
                    temperature.as_deref_mut().map(|t| &mut t[range.clone()]),
                    terms,
                );
                for_each_piece(rows, range.len(), GRAIN, &|start, (s, eps, seff, mut damage, mut t, terms)| {
                    for k in 0..s.len() {
                        let damage = damage.as_deref_mut().map(|f| &mut f[k]);
                        let t = t.as_deref_mut().map(|t| &mut t[k]);
                        let i = lo + start + k;
                        let w = update(i, &mut s[k], &mut eps[k], &mut seff[k], damage, t);
                        terms[k] = if own.contains(&i) { w } else { 0.0 };
                    }
                });
            },
            |w, t| w.add(*t),
        );
        self.merge_own_sums(std::slice::from_mut(&mut work));
        self.accounts.plastic_work += work.value();
    }
}
