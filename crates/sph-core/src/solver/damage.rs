//! The damage stage (docs/damage.md): each material's damage models drive one scalar damage `D`
//! per particle from the undamaged state, and the damaged stress (`p_D = (1 - D) p` in tension,
//! `S_D = (1 - D) S`) is what the pair pass sees. The pressure cut-off and Grady-Kipp act here,
//! on the state that the step's force evaluation sees; Johnson-Cook fracture acts in the
//! committing radial return, where the plastic strain increment is known
//! ([`BodyDamage::johnson_cook`]). Damage only changes inside a step (`dt > 0`): the evaluation
//! that starts a run, or a restart, leaves it as it is, so a resumed run has the same bits.

use super::Solver;
use crate::material::damage::{
    damaged_pressure, max_principal, young_modulus, CustomDamage, DamageInput, DamageModel, FlawSet, GradyKipp,
    JohnsonCookFracture, PressureCutOff,
};
use crate::material::{Eos, Material, StrengthModel};
use crate::math::{Real, Sym3};
use crate::par::{for_each_piece, GRAIN};
use crate::particles::Particles;
use crate::ranks::share_rows;
use crate::scenario::Scenario;
use crate::solver::rows::Column;

/// The damage constants of one body's material.
#[derive(Clone, Debug, Default)]
pub(crate) struct BodyDamage {
    cut_off: Option<PressureCutOff>,
    jc: Option<JohnsonCookFracture>,
    gk: Option<GradyKipp>,
    /// Users' laws, after the built-ins.
    custom: Vec<CustomDamage>,
    /// Young's modulus `E = 9KG/(3K+G)` (Pa), `K = rho0 c0^2` of the EOS at rest.
    young: Real,
    /// Crack speed `c_g = 0.4 c_l`, `c_l = sqrt((K + 4G/3)/rho0)` (m/s).
    crack_speed: Real,
    /// `(T_room, T_melt)` of a Johnson-Cook strength (K), for the homologous temperature.
    t_range: Option<(Real, Real)>,
}

impl BodyDamage {
    fn new(mat: &Material) -> BodyDamage {
        let mut b = BodyDamage::default();
        for m in &mat.damage {
            match m {
                DamageModel::PressureCutOff(c) => b.cut_off = Some(*c),
                DamageModel::JohnsonCook(j) => b.jc = Some(*j),
                DamageModel::GradyKipp(g) => b.gk = Some(*g),
                DamageModel::Custom(c) => b.custom.push(c.clone()),
            }
        }
        let rho0 = mat.rho0();
        let (_, c0) = mat.eos.eval(rho0, 0.0);
        let bulk = rho0 * c0 * c0;
        let shear = mat.strength.as_ref().map_or(0.0, |s| s.shear_modulus());
        b.young = if shear > 0.0 { young_modulus(bulk, shear) } else { 0.0 };
        b.crack_speed = 0.4 * ((bulk + 4.0 / 3.0 * shear) / rho0).sqrt();
        b.t_range = mat.strength.as_ref().and_then(|s| s.homologous_range());
        b
    }

    /// Johnson-Cook fracture of one particle after a committed plastic strain increment `d_eps`
    /// (`p_raw` the undamaged pressure, `von_mises` of the returned deviator, `edot` the
    /// effective strain rate, `t` the temperature): the new damage.
    pub(crate) fn johnson_cook(&self, d: Real, d_eps: Real, p_raw: Real, von_mises: Real, edot: Real, t: Real) -> Real {
        let Some(jc) = self.jc else { return d };
        let t_star = self.t_range.map_or(0.0, |(room, melt)| (t - room) / (melt - room));
        jc.update(d, d_eps, JohnsonCookFracture::triaxiality(p_raw, von_mises), edot, t_star)
    }
}

/// The damage state of a run beyond the particles' `D`: per-body constants, the Grady-Kipp flaws
/// (drawn again from their seeds on a restart) and the undamaged pressure of the last evaluation.
#[derive(Clone, Debug)]
pub(crate) struct DamageState {
    pub(crate) bodies: Vec<BodyDamage>,
    /// The flaws of every row of the run by global id (the serial row), on every rank, also on
    /// ranks that hold halos (their rows' damage reads them by global id); none without a
    /// Grady-Kipp body.
    flaws: FlawSet,
    /// Undamaged pressure of each real particle at the last evaluation (Pa).
    pub(crate) p_raw: Vec<Real>,
}

impl DamageState {
    /// `None` when no material has a damage model. The flaws of body `b` are drawn with the seed
    /// of its material's model plus `b`, so two bodies of one material get different flaws.
    pub(crate) fn new(sc: &Scenario, p: &Particles) -> Option<DamageState> {
        Self::with_masses(sc, &p.body_ranges, &p.m, p.n_real)
    }

    /// True when the scene draws flaws (a Grady-Kipp body), which read every row's mass.
    pub(crate) fn draws_flaws(sc: &Scenario) -> bool {
        sc.bodies.iter().any(|b| sc.materials[b.material].damage.iter().any(|m| matches!(m, DamageModel::GradyKipp(_))))
    }

    /// [`DamageState::new`] from the whole run's body ranges and masses (`masses` may be empty
    /// when the scene draws no flaws, [`DamageState::draws_flaws`]) for `rows` real rows held.
    pub(crate) fn with_masses(
        sc: &Scenario,
        body_ranges: &[std::ops::Range<usize>],
        masses: &[Real],
        rows: usize,
    ) -> Option<DamageState> {
        if sc.materials.iter().all(|m| m.damage.is_empty()) {
            return None;
        }
        let bodies: Vec<BodyDamage> = sc.bodies.iter().map(|b| BodyDamage::new(&sc.materials[b.material])).collect();
        let mut flaws = FlawSet::empty_rows(0);
        // Without a Grady-Kipp body nothing reads the flaws: no flaw rows at all.
        let with_flaws = if Self::draws_flaws(sc) { body_ranges } else { &[] };
        for (b, range) in with_flaws.iter().enumerate() {
            match bodies[b].gk {
                Some(g) => {
                    let rho0 = sc.materials[sc.bodies[b].material].rho0();
                    let volume: Real = masses[range.clone()].iter().map(|m| m / rho0).sum();
                    let g = GradyKipp { seed: g.seed.wrapping_add(b as u64), ..g };
                    flaws.append(&g.flaws(range.len(), volume));
                }
                None => flaws.append(&FlawSet::empty_rows(range.len())),
            }
        }
        Some(DamageState { bodies, flaws, p_raw: vec![0.0; rows] })
    }
}

impl Solver {
    /// The damage stage, after the EOS and the predicted radial return: with `dt > 0` each
    /// particle's damage is updated from its undamaged pressure and stress (cut-off,
    /// Grady-Kipp, then users' laws), then its pressure becomes the damaged one. Per particle,
    /// so the result does not depend on the number of threads (nor on the ranks: a row's flaws
    /// are its global id's). A user's law is called once per step and particle, told its global
    /// id: on several ranks by the rank that owns the particle ([`Solver::summed_rows`]), the
    /// other ranks holding it taking its damage from there.
    pub(crate) fn damage_stage(&mut self, dt: Real) {
        let (owned, on_ranks) = (self.summed_rows(), self.ranks.is_some());
        let p = &mut self.particles;
        let gids = self.ranks.as_ref().and_then(|rk| rk.layout.as_ref()).map(|l| l.gids.as_slice());
        let gid = |i: usize| gids.map_or(i, |g| g[i]);
        let (Some(ds), Some(d)) = (self.damage.as_mut(), p.damage.as_mut()) else { return };
        let users = dt > 0.0 && ds.bodies.iter().any(|b| !b.custom.is_empty());
        let n = p.n_real;
        let support = self.scenario.kernel.support();
        ds.p_raw[..n].copy_from_slice(&p.p[..n]);
        let (bodies, flaws) = (&ds.bodies, &ds.flaws);
        let (s, h, body) = (p.s.as_deref(), &p.h, &p.body);
        for_each_piece((&mut d[..n], &mut p.p[..n]), n, GRAIN, &|start, (d, pr)| {
            for k in 0..d.len() {
                let i = start + k;
                let bd = &bodies[body[i] as usize];
                if dt > 0.0 && d[k] < 1.0 {
                    if let Some(c) = bd.cut_off {
                        d[k] = c.update(d[k], pr[k]);
                    }
                    if let (Some(g), true) = (bd.gk, bd.young > 0.0) {
                        let sigma = s.map_or(Sym3::isotropic(-pr[k]), |s| s[i] - Sym3::isotropic(pr[k]));
                        let eps = max_principal(&sigma) / bd.young;
                        // The flaws of the row's global id (the row itself in one process).
                        let row_flaws = flaws.row(gid(i));
                        d[k] = g.update(d[k], eps, row_flaws, dt, bd.crack_speed, support * h[i]);
                    }
                    for law in bd.custom.iter().filter(|_| owned.contains(&i)) {
                        let stress = s.map_or(Sym3::isotropic(-pr[k]), |s| s[i] - Sym3::isotropic(pr[k]));
                        let (support_radius, particle) = (support * h[i], gid(i));
                        let input = DamageInput { pressure: pr[k], stress, dt, support_radius, particle };
                        d[k] = law.0.update(d[k], &input).clamp(d[k], 1.0);
                    }
                }
                pr[k] = damaged_pressure(pr[k], d[k]);
            }
        });
        if users && on_ranks {
            // The damage of the rows other ranks own, then their damaged pressure from it.
            share_rows(self.ranks.as_mut(), Column::Real(d));
            for ((p, &raw), &d) in p.p[..n].iter_mut().zip(&ds.p_raw[..n]).zip(&d[..n]) {
                *p = damaged_pressure(raw, d);
            }
        }
    }

    /// Damage of row `k` of the pass (ghost rows take their parent's), 0 without damage.
    pub(crate) fn row_damage(&self) -> Vec<Real> {
        let p = &self.particles;
        let Some(d) = p.damage.as_ref() else { return Vec::new() };
        (0..p.len()).map(|k| if k < p.n_real { d[k] } else { d[p.ghost_of[k - p.n_real].0 as usize] }).collect()
    }
}
