//! What a run measures of its state: the energy record, momentum, the Taylor-bar and impact
//! measures (docs/physics.md#energy-accounts).

use super::Solver;
use crate::diagnostics::{relative_drift, taylor_extent, EnergyRecord, ImpactMeasures, TaylorExtent};
use crate::math::{Real, Vec3};

impl Solver {
    /// Current energy record.
    pub fn energy(&self) -> EnergyRecord {
        let p = &self.particles;
        // Exact sums, rounded once: the same bits however the particles are split.
        let [kinetic, internal] = self.own_sums(|i| [0.5 * p.m[i] * p.v[i].norm_squared(), p.m[i] * p.e[i]]);
        let a = &self.accounts;
        // Ghost work is accumulated; the repulsive particles' share is their potential, exact.
        let wall_work = a.wall_work + self.power.repulsive_potential;
        EnergyRecord {
            time: self.clock.time,
            step: self.clock.step,
            kinetic,
            internal,
            plastic_work: a.plastic_work,
            viscous_dissipation: a.viscous_dissipation,
            wall_work,
            total: kinetic + internal + wall_work,
        }
    }

    /// Relative drift of the conserved total since the start.
    pub fn energy_drift(&self) -> Real {
        let first = self.history.first().map_or(0.0, |r| r.total);
        relative_drift(first, self.energy().total)
    }

    /// Linear momentum of the real particles (kg m/s).
    pub fn momentum(&self) -> Vec3 {
        let p = &self.particles;
        let [x, y, z] = self.own_sums(|i| (p.v[i] * p.m[i]).into());
        Vec3::new(x, y, z)
    }

    /// Taylor-bar measures: `(L1/L0, R1/R0, extent)`, when the scenario asks for them.
    pub fn taylor_ratios(&self) -> Option<(Real, Real, TaylorExtent)> {
        let b = self.scenario.measures.taylor_body?;
        let init = self.records.initial_taylor?;
        let r = self.particles.body_ranges[b].clone();
        let w = &self.scenario.walls[0];
        let now = taylor_extent(
            &self.particles.x[r.clone()],
            &self.particles.m[r],
            &w.point,
            &w.normal,
            self.scenario.bodies[b].spacing,
        );
        Some((now.length / init.length, now.footprint_radius / init.footprint_radius, now))
    }

    /// Crater and debris-cloud measures, when the scenario asks for them.
    pub fn impact_measures(&self) -> Option<ImpactMeasures> {
        let frame = self.records.impact_frame?;
        let (plate, proj) = self.scenario.measures.impact?;
        let p = &self.particles;
        let pr = p.body_ranges[plate].clone();
        let jr = p.body_ranges[proj].clone();
        let mut m = frame.measure(&p.x[pr.clone()], &p.x[jr.clone()], &p.v[jr.clone()], &p.m[jr], &p.x[..p.n_real]);
        if let Some(d) = &p.damage {
            let intact: Vec<Vec3> = pr.filter(|&i| d[i] < 1.0).map(|i| p.x[i]).collect();
            m.crater_diameter_intact_mm = Some(frame.crater_diameter_mm(&intact));
        }
        Some(m)
    }

    pub(crate) fn record_energy(&mut self) {
        let rec = self.energy();
        self.history.push(rec);
        if self.holds_halo_only() {
            self.record_probes_over_ranks();
        } else {
            crate::probe::record_all(&mut self.probes, self.clock.time, &self.particles);
        }
        self.records.next_record = self.clock.time + self.scenario.energy_every;
    }
}
