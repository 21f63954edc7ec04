//! Neighbour lists and mirror ghosts (docs/physics.md#neighbours): the lists are rebuilt only when
//! the Verlet skin is used up ([`super::verlet_skin`]), with the search the scenario names (the
//! cell grid by default, or kiddo kd-tree radius queries: the same sorted CSR rows); each rebuild
//! also selects the ghost rows of the walls within reach. The ghost stage refreshes the mirror rows
//! from their parents: `x, v` (free slip), `m, rho, p, e, h`, `S_g = R S R` (Libersky et al. 1993),
//! and the smoothing tensor `A_g = R A R` of anisotropic smoothing.

use crate::boundary;
use crate::math::Real;
use crate::scenario::SmoothingScheme;
use crate::solver::Solver;

/// Smoothing-length headroom of the neighbour lists for a variable `h` (see `list_support`).
pub const H_HEADROOM: Real = 0.1;

impl Solver {
    /// The neighbour stage: rebuild the lists when the skin is used up.
    pub(crate) fn neighbours_stage(&mut self) {
        if self.neighbours_stale() {
            self.rebuild_neighbours();
        }
    }

    /// The ghost stage: refresh the mirror rows from their parents.
    pub(crate) fn ghosts_stage(&mut self) {
        boundary::refresh_ghosts(&self.walls, &mut self.particles);
    }

    /// Search radius of particle `i` at a rebuild.
    fn reach(&self, i: usize) -> Real {
        self.list_support() * self.particles.h[i] + self.neighbours.skin
    }

    /// The kernel support widened by the smoothing-length headroom: with a variable `h` the lists
    /// are built for `h` up to `1 + H_HEADROOM` times its value at the build, so that growing `h`
    /// does not force a rebuild every few steps.
    pub(crate) fn list_support(&self) -> Real {
        let headroom = if self.scenario.smoothing.scheme == SmoothingScheme::Constant { 0.0 } else { H_HEADROOM };
        self.scenario.kernel.support() * (1.0 + headroom)
    }

    /// Rebuild the lists now, with a new selection of ghost rows.
    pub(crate) fn rebuild_neighbours(&mut self) {
        if self.ranks.as_ref().is_some_and(|rk| rk.halo) {
            self.rebuild_halo();
            return;
        }
        let ghosts = if self.plan.ghosts {
            boundary::select_ghosts(&self.walls, &self.particles, |i| self.reach(i))
        } else {
            Vec::new()
        };
        self.particles.set_ghosts(ghosts);
        boundary::refresh_ghosts(&self.walls, &mut self.particles);
        let n = self.particles.n_real;
        // In place: no second copy of the build state at the memory peak of a rebuild.
        let nb = &mut self.neighbours;
        nb.x_build.clear();
        nb.x_build.extend_from_slice(&self.particles.x[..n]);
        nb.h_build.clear();
        nb.h_build.extend_from_slice(&self.particles.h[..n]);
        self.lists_from_build_state();
        self.counters.rebuilds += 1;
    }

    /// Build the neighbour lists from the positions and smoothing lengths recorded at the last
    /// rebuild (`x_build`, `h_build`, and the ghost rows chosen then), so that a restart rebuilds
    /// exactly the lists of the uninterrupted run.
    ///
    /// On several ranks the rows are cut among the ranks first
    /// (`crate::ranks::Ranks::cut_for_build`), this rank lists only its own, and the ranks then
    /// share the lists' lengths (`crate::ranks::Ranks::after_build`).
    pub(crate) fn lists_from_build_state(&mut self) {
        let p = &self.particles;
        let support = self.list_support();
        let search = self.scenario.neighbour_search;
        let own = match self.ranks.as_mut() {
            Some(rk) => {
                rk.cut_for_build(p.n_real);
                rk.own()
            }
            None => 0..p.n_real,
        };
        let nb = &mut self.neighbours;
        let rows = (p.n_real, own);
        if p.ghost_of.is_empty() {
            nb.nl.rebuild_rows(search, &nb.x_build, &nb.h_build, rows, support, nb.skin);
        } else {
            let (x, h) = self.build_state_with_ghosts();
            let nb = &mut self.neighbours;
            nb.nl.rebuild_rows(search, &x, &h, rows, support, nb.skin);
        }
        if let Some(rk) = self.ranks.as_mut() {
            rk.after_build(&self.neighbours.nl);
        }
    }

    /// The positions and smoothing lengths of the last rebuild with the ghost rows appended.
    fn build_state_with_ghosts(&self) -> (Vec<crate::math::Vec3>, Vec<Real>) {
        let (p, nb) = (&self.particles, &self.neighbours);
        let mut x = nb.x_build.clone();
        let mut h = nb.h_build.clone();
        let frames = boundary::ghost_frames(&self.walls);
        for &(parent, f) in &p.ghost_of {
            x.push(frames[f as usize].image(&self.walls, &nb.x_build[parent as usize]));
            h.push(nb.h_build[parent as usize]);
        }
        (x, h)
    }
}
