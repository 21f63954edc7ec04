//! The setup of a run on ranks holding halos: rank `r` of `R` lays out only the rows
//! `even_bounds(n, R)[r]..[r + 1]` of the `n` rows ([`crate::solver::setup::build_rows`], which
//! generates a range of a body's lattice in bisection order without the rest), and the first
//! rebuild of the halo decomposition brings each rank its halo from the ranks that laid it out,
//! as after a resume from each rank's rows of a checkpoint (`crate::solver::checkpoint::rows`).
//! That first cut is the cut of equal weights, the even cut itself, so the rows stay where they
//! were laid out and only the halos travel.
//!
//! What the setup reads of the whole run is reduced over the ranks, with one process's bits: the
//! smallest `h0` (the Verlet skin) and a repulsive wall's reach are extrema; the probes' members
//! are each rank's members, in rank order; the flaws of a Grady-Kipp body are drawn from every
//! row's mass (a column for a moment, as at a resume); and the measures' reference states (the
//! Taylor bar's initial extent, the impact's frame) read the rows of the bodies they name,
//! gathered for a moment in row order.

use super::super::setup::{build_rows, records_at_start, BodyRows};
use super::super::stages::verlet_skin::skin_length;
use super::super::state::{Neighbours, Rates};
use super::super::{constants, damage::DamageState, Solver};
use crate::boundary::WallState;
use crate::math::{Real, Vec3};
use crate::particles::Particles;
use crate::plan::Plan;
use crate::probe::{select, ProbeState};
use crate::ranks::layout::Layout;
use crate::ranks::{even_bounds, gather_lists, indices_as_values, max_over_ranks, Exchange, Ranks};
use crate::scenario::Scenario;
use std::borrow::Cow;
use std::ops::Range;

impl Solver {
    /// A run of bodies of `counts` particles on the ranks of `exchange` (more than one, and no
    /// more than the particles) holding halos from the start, each rank laying out only its
    /// share of the rows (the module documentation). A collective.
    pub(crate) fn holding_share(scenario: Scenario, exchange: Box<dyn Exchange>, counts: &[usize]) -> Solver {
        let (size, rank) = (exchange.size(), exchange.rank());
        let plan = Plan::new(&scenario);
        let bounds = even_bounds(counts.iter().sum(), size);
        let share = bounds[rank]..bounds[rank + 1];
        let (p, h0, body_ranges) = build_rows(&scenario, &plan, counts, share.clone());
        let ex = &*exchange;
        let damage = damage_over_ranks(ex, &scenario, &body_ranges, &p.m[..p.n_real]);
        let walls: Vec<WallState> = (scenario.walls.iter())
            .map(|w| WallState::reaching(w.clone(), max_over_ranks(ex, WallState::reach(w, &p.x))))
            .collect();
        let records = records_at_start(&scenario, |b| gathered_body(ex, &p, b));
        let probes = probes_at_start(ex, &scenario, &p, share.start);
        let neighbours = Neighbours { skin: skin_over_ranks(ex, &scenario, &h0), ..Default::default() };
        let consts = constants(&scenario, h0);
        let mut s = Solver::assemble(scenario, plan, p, walls, neighbours, consts, Rates::default(), records, damage);
        s.probes = probes;
        s.ranks = Some(Ranks::holding_share(exchange, share, bounds, body_ranges));
        s.start()
    }
}

impl Ranks {
    /// The ranks of a run holding halos in which this rank holds the rows `share` (global ids,
    /// its share of the cut `bounds`) and nothing else, as laid out at the setup or read at a
    /// resume: its first rebuild is a halo rebuild from them. `body_ranges` are every body's
    /// global ids.
    pub(crate) fn holding_share(
        exchange: Box<dyn Exchange>,
        share: Range<usize>,
        bounds: Vec<usize>,
        body_ranges: Vec<Range<usize>>,
    ) -> Ranks {
        let (size, n, n_global) = (exchange.size(), share.len(), bounds[bounds.len() - 1]);
        let mut rk = Ranks::new(exchange);
        (rk.body_ranges, rk.halo, rk.laid_out) = (body_ranges, true, n);
        let none = vec![Vec::new(); size];
        rk.layout =
            Some(Layout { gids: share.collect(), own: 0..n, n_global, bounds, export: none.clone(), import: none });
        rk
    }
}

/// The Verlet skin of a run whose ranks hold the initial smoothing lengths `h0` between them:
/// that of the smallest over the ranks (a collective).
pub(crate) fn skin_over_ranks(ex: &dyn Exchange, sc: &Scenario, h0: &[Real]) -> Real {
    let h_min = h0.iter().copied().fold(Real::INFINITY, Real::min);
    skin_length(sc, &[-max_over_ranks(ex, -h_min)])
}

/// The damage state of a run whose ranks hold the masses `m` of their rows between them (in rank
/// order): the Grady-Kipp flaws are drawn from every row's mass, gathered for a moment and given
/// back (a collective when the scene draws flaws).
pub(crate) fn damage_over_ranks(
    ex: &dyn Exchange,
    sc: &Scenario,
    body_ranges: &[Range<usize>],
    m: &[Real],
) -> Option<DamageState> {
    let masses = match DamageState::draws_flaws(sc) {
        true => gather_lists(ex, m).concat(),
        false => Vec::new(),
    };
    DamageState::with_masses(sc, body_ranges, &masses, m.len())
}

/// Values sent per row of a gathered body: `x`, `v`, `m`.
const PER_ROW: usize = 7;

/// Body `b`'s rows whole, in row order: every rank's rows of it, gathered (a collective).
fn gathered_body<'a>(ex: &dyn Exchange, p: &Particles, b: usize) -> BodyRows<'a> {
    let local: Vec<f64> = (p.body_ranges[b].clone())
        .flat_map(|i| {
            let (x, v) = (p.x[i], p.v[i]);
            [x.x, x.y, x.z, v.x, v.y, v.z, p.m[i]]
        })
        .collect();
    let all = gather_lists(ex, &local).concat();
    let rows = all.chunks_exact(PER_ROW);
    BodyRows {
        x: Cow::Owned(rows.clone().map(|r| Vec3::new(r[0], r[1], r[2])).collect()),
        v: Cow::Owned(rows.clone().map(|r| Vec3::new(r[3], r[4], r[5])).collect()),
        m: Cow::Owned(rows.map(|r| r[6]).collect()),
    }
}

/// The probes at `t = 0` ([`ProbeState::new`]): each probe's members are the rows of its body in
/// its region, found by each rank among its rows (the local row `i` being the global id
/// `first + i`) and gathered in rank order, so in increasing global id (a collective).
fn probes_at_start(ex: &dyn Exchange, sc: &Scenario, p: &Particles, first: usize) -> Vec<ProbeState> {
    (sc.probes.iter())
        .map(|pr| {
            let local = select(&p.x, p.body_ranges[pr.body].clone(), &pr.region);
            let all = gather_lists(ex, &indices_as_values(local.into_iter().map(|i| first + i))).concat();
            let members = all.into_iter().map(|g| g as usize).collect();
            ProbeState { name: pr.name.clone(), members, records: Vec::new() }
        })
        .collect()
}
