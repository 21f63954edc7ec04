//! Smoothing-length updates (docs/physics.md#smoothing-length), for the schemes that vary `h`:
//!
//! - Monaghan & Lattanzio (1985): `h_i = kappa (m_i/rho_i)^(1/3)`, after each density update
//!   (after the kicks with the continuity density, after the summation otherwise);
//! - Benz (1990): `dh/dt = -(1/3)(h/rho) drho/dt`, advanced like the density in logarithmic form,
//!   `h^(n+1/2) = h^n exp(dt/2 d ln rho/dt)^(-1/3)` before the half kick (which uses up the rate)
//!   and `h^(n+1) = h^(n+1/2) exp(dt/2 d ln rho/dt)^(-1/3)` with the new rate after the pass.
//!
//! Either keeps `h` within `[h0/r, h0 r]`, `r = max_ratio`.

use super::kick_drift::density_growth;
use super::StepCtx;
use crate::par::GRAIN;
use crate::scenario::SmoothingScheme;
use crate::solver::Solver;
use rayon::prelude::*;

impl Solver {
    /// Monaghan-Lattanzio `h` from the current densities, clamped.
    pub(crate) fn smoothing_length_ml(&mut self) {
        self.update_h_ml();
        self.clamp_h();
    }

    /// The Benz `h`: its half kick before the evaluation, its final kick after it (with the new
    /// rate), each clamped.
    pub(crate) fn smoothing_length_benz(&mut self, ctx: &StepCtx) {
        let (n, half) = (self.particles.n_real, ctx.half);
        let h = &mut self.particles.h[..n];
        if ctx.evaluated {
            let (out, h_half) = (&self.half_step.new_rates, &self.half_step.h_half);
            h.par_iter_mut().enumerate().with_min_len(GRAIN).for_each(|(i, h)| {
                *h = h_half[i] * density_growth(out[i].dlnrho * half).powf(-1.0 / 3.0);
            });
        } else {
            self.half_step.h_half.resize(n, 0.0);
            let dlnrho = &self.rates.dlnrho;
            (h.par_iter_mut().zip(&mut self.half_step.h_half[..n]).enumerate().with_min_len(GRAIN)).for_each(
                |(i, (h, h_half))| {
                    let hgrow = density_growth(dlnrho[i] * half).powf(-1.0 / 3.0);
                    let hh = *h * hgrow;
                    *h_half = hh;
                    *h = hh * hgrow;
                },
            );
        }
        self.clamp_h();
    }

    fn update_h_ml(&mut self) {
        let kappa = self.scenario.smoothing.factor;
        let p = &mut self.particles;
        let (m, rho) = (&p.m, &p.rho);
        p.h[..p.n_real].par_iter_mut().enumerate().with_min_len(GRAIN).for_each(|(i, h)| {
            *h = kappa * (m[i] / rho[i]).cbrt();
        });
    }

    fn clamp_h(&mut self) {
        if self.scenario.smoothing.scheme == SmoothingScheme::Constant {
            return;
        }
        let r = self.scenario.smoothing.max_ratio;
        let p = &mut self.particles;
        p.h[..p.n_real].par_iter_mut().zip(&self.consts.h0[..p.n_real]).with_min_len(GRAIN).for_each(|(h, &h0)| {
            *h = h.clamp(h0 / r, h0 * r);
        });
    }
}
