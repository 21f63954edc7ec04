//! Equation of state (docs/physics.md#equations-of-state): pressure and sound speed of every real
//! particle, `p_i, c_i = EOS_b(rho_i, e_i)`, per body over its contiguous slice of rows through
//! the body's [`crate::material::Eos`] (a built-in model, or a user's through
//! [`crate::material::EosModel::Custom`]: one dynamic call per slice, none per particle for the
//! built-ins).

use crate::material::Eos;
use crate::par::{for_each_piece, GRAIN};
use crate::solver::Solver;

impl Solver {
    /// The EOS stage.
    pub(crate) fn eos_stage(&mut self) {
        let p = &mut self.particles;
        for (b, range) in p.body_ranges.iter().enumerate() {
            let eos = &self.scenario.materials[self.scenario.bodies[b].material].eos;
            let r = range.clone();
            let (rho, e) = (&p.rho[r.clone()], &p.e[r.clone()]);
            for_each_piece((&mut p.p[r.clone()], &mut p.c[r.clone()]), r.len(), GRAIN, &|start, (pr, c)| {
                let end = start + pr.len();
                eos.eval_slice(&rho[start..end], &e[start..end], pr, c);
            });
        }
    }
}
