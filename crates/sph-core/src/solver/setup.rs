//! The particles at the start of a run: every body's lattice points (or custom points) at rest
//! in their material's reference state, with the fields the plan asks for, the whole run's or a
//! range of its rows (a rank's share, laid out without the other rows: docs/parallel.md, "The
//! setup").

use super::state::Records;
use crate::diagnostics::{taylor_extent, ImpactFrame};
use crate::math::{Real, Sym3, Vec3};
use crate::particles::Particles;
use crate::plan::Plan;
use crate::scenario::Scenario;
use std::borrow::Cow;
use std::ops::Range;

/// The particles of the rows `rows` (global ids: the bodies' rows one after another; rows past
/// the last are not there) at `t = 0`: mass `rho0 V`, density `rho0`, the body's velocity and
/// internal energy, `h0 = factor V^(1/3)` (V the particle's volume); every stress and history
/// field zero. Returns them, their initial smoothing lengths and every body's range of global
/// ids; the particles' own body ranges are those of the rows held. `counts` are the bodies'
/// numbers of particles ([`row_counts`]).
pub(crate) fn build_rows(
    scenario: &Scenario,
    plan: &Plan,
    counts: &[usize],
    rows: Range<usize>,
) -> (Particles, Vec<Real>, Vec<Range<usize>>) {
    let mut p = Particles { s: None, ..Default::default() };
    let mut h0 = Vec::new();
    let mut global = Vec::with_capacity(scenario.bodies.len());
    for (b, (body, &count)) in scenario.bodies.iter().zip(counts).enumerate() {
        let first = global.last().map_or(0, |r: &Range<usize>| r.end);
        let ids = first..first + count;
        let local = |i: usize| i.clamp(ids.start, ids.end) - ids.start;
        let held = local(rows.start)..local(rows.end).max(local(rows.start));
        global.push(ids);
        let rho0 = scenario.materials[body.material].rho0();
        let start = p.x.len();
        let factor = scenario.smoothing.factor;
        let mut push = |x: Vec3, v: Vec3, volume: Real| {
            let hb = factor * volume.cbrt();
            p.x.push(x);
            p.v.push(v);
            p.m.push(rho0 * volume);
            p.rho.push(rho0);
            p.e.push(body.internal_energy);
            p.h.push(hb);
            p.body.push(b as u32);
            h0.push(hb);
        };
        match &body.custom {
            Some(c) => held.for_each(|k| push(c.x[k], c.v[k], c.volume[k])),
            None if held.is_empty() => {}
            None => {
                let volume = body.cell_volume();
                body.lattice_rows_in(count, held).into_iter().for_each(|x| push(x, body.velocity, volume));
            }
        }
        p.body_ranges.push(start..p.x.len());
    }
    let n = p.x.len();
    p.n_real = n;
    add_fields(&mut p, scenario, plan, &h0);
    (p, h0, global)
}

/// Every body's number of particles, counted without laying them out
/// ([`crate::scenario::Body::row_count`]).
pub(crate) fn row_counts(scenario: &Scenario) -> Vec<usize> {
    scenario.bodies.iter().map(|b| b.row_count()).collect()
}

/// The fields of `p`'s rows besides the state at rest, as the plan asks for them: pressure and
/// sound speed, the stress and history of strength, temperature, damage, the viscosity switch's
/// multipliers (at their floor: material at rest has no shock) and the anisotropic smoothing
/// tensor (`A0 = h0^2 I`, spherical kernels at the start).
fn add_fields(p: &mut Particles, scenario: &Scenario, plan: &Plan, h0: &[Real]) {
    let n = p.n_real;
    p.p = vec![0.0; n];
    p.c = vec![0.0; n];
    if plan.strength {
        p.s = Some(vec![Sym3::ZERO; n]);
        p.eps_p = Some(vec![0.0; n]);
        p.sigma_eff = Some(vec![0.0; n]);
    }
    if plan.fields.temperature {
        p.temperature = Some(vec![0.0; n]);
    }
    if plan.fields.damage {
        p.damage = Some(vec![0.0; n]);
    }
    if let Some(switch) = scenario.viscosity.and_then(|v| v.switch) {
        p.viscosity_multiplier = Some(vec![switch.min; n]);
    }
    if scenario.smoothing.scheme == crate::scenario::SmoothingScheme::Anisotropic {
        p.smoothing_tensor = Some(h0.iter().map(|h| Sym3::isotropic(h * h)).collect());
    }
}

/// A body's rows at the start, whole and in order (the serial rows): what the measures'
/// reference states read.
pub(crate) struct BodyRows<'a> {
    /// Positions (m).
    pub x: Cow<'a, [Vec3]>,
    /// Velocities (m/s).
    pub v: Cow<'a, [Vec3]>,
    /// Masses (kg).
    pub m: Cow<'a, [Real]>,
}

impl<'a> BodyRows<'a> {
    /// The rows `range` of `p`, borrowed.
    pub fn of(p: &'a Particles, range: Range<usize>) -> BodyRows<'a> {
        let (x, v, m) = (&p.x[range.clone()], &p.v[range.clone()], &p.m[range]);
        BodyRows { x: Cow::Borrowed(x), v: Cow::Borrowed(v), m: Cow::Borrowed(m) }
    }
}

/// The measures' reference states at `t = 0` from `rows_of(b)`, body `b`'s rows whole (asked for
/// only for the bodies the measures name, in the same order on every rank): the Taylor bar's
/// initial extent against the first wall, and the impact's frame (the plate's box, the
/// projectile's centre of mass and velocity, mass-weighted in row order).
pub(crate) fn records_at_start<'a>(sc: &Scenario, rows_of: impl Fn(usize) -> BodyRows<'a>) -> Records {
    let initial_taylor = sc.measures.taylor_body.map(|b| {
        let (rows, w) = (rows_of(b), &sc.walls[0]);
        taylor_extent(&rows.x, &rows.m, &w.point, &w.normal, sc.bodies[b].spacing)
    });
    let impact_frame = sc.measures.impact.and_then(|(plate, proj)| {
        let crate::scenario::Shape::Box { min, max } = sc.bodies[plate].shape else { return None };
        let r = rows_of(proj);
        let mass: Real = r.m.iter().sum();
        let x0 = r.x.iter().zip(r.m.iter()).fold(Vec3::zeros(), |a, (x, m)| a + x * *m) / mass;
        let v0 = r.v.iter().zip(r.m.iter()).fold(Vec3::zeros(), |a, (v, m)| a + v * *m) / mass;
        Some(ImpactFrame::new(min, max, sc.bodies[plate].spacing, x0, v0))
    });
    Records { initial_taylor, impact_frame, next_record: 0.0 }
}
