//! Repulsive wall particles (docs/physics.md#repulsive-wall; Monaghan 1994): each wall's virtual
//! particles push a real particle within `r0` with the Lennard-Jones-like force per unit mass
//! `f(r) = D ((r0/r)^n1 - (r0/r)^n2) x/r^2`; their potential `sum m U(r)` is the wall's share of
//! the energy account, exact rather than integrated.

use crate::boundary;
use crate::par::GRAIN;
use crate::solver::Solver;
use rayon::prelude::*;

impl Solver {
    /// The repulsive-wall stage: add the walls' acceleration to the new rates and take their
    /// potential (an exact sum).
    pub(crate) fn repulsive_wall_stage(&mut self) {
        let n = self.particles.n_real;
        let rep = boundary::repulsive_pass(&self.walls, &self.particles.x[..n]);
        let m = &self.particles.m;
        let out = &mut self.half_step.new_rates;
        out.par_iter_mut().zip(&rep).with_min_len(GRAIN).for_each(|(o, (ar, _))| o.a += ar);
        let [potential] = self.own_sums(|i| [m[i] * rep[i].1]);
        self.power.repulsive_potential = potential;
    }
}
