//! A checkpoint encoded from the solver's columns in place: the bytes of [`super::Checkpoint`] and
//! of [`super::CheckpointPart`] (bincode writes a struct as its fields in order, a slice as a `Vec`) without
//! the copy of the rows that building them first takes, which was about 76 MB of a rank's peak
//! on the 2-rank 1e6 cube (docs/parallel.md). The mirrors below list the fields of those types
//! in their order; the tests compare the bytes with those of the owned types.

use super::CHECKPOINT_FORMAT;
use crate::math::Real;
use crate::particles::Particles;
use crate::solver::Solver;
use serde::ser::{SerializeSeq, Serializer};
use serde::Serialize;
use std::ops::Range;

/// The rows `rows` of a column, then its rows from `tail` on (the ghost rows) when given,
/// encoded as one `Vec`; an empty column (a quantity the scene does not have) stays empty.
struct Rows<'a, T> {
    v: &'a [T],
    rows: Range<usize>,
    tail: Option<usize>,
}

impl<T: Serialize> Serialize for Rows<'_, T> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let (head, tail) = match self.v.is_empty() {
            true => (&self.v[..0], &self.v[..0]),
            false => (&self.v[self.rows.clone()], self.tail.map_or(&self.v[..0], |t| &self.v[t..])),
        };
        let mut seq = s.serialize_seq(Some(head.len() + tail.len()))?;
        for x in head.iter().chain(tail) {
            seq.serialize_element(x)?;
        }
        seq.end()
    }
}

/// Which rows of the solver's columns an encoding takes.
#[derive(Clone)]
struct Cut {
    rows: Range<usize>,
    tail: Option<usize>,
}

impl Cut {
    fn of<'a, T>(&self, v: &'a [T]) -> Rows<'a, T> {
        Rows { v, rows: self.rows.clone(), tail: self.tail }
    }

    fn of_optional<'a, T>(&self, v: &'a Option<Vec<T>>) -> Option<Rows<'a, T>> {
        v.as_deref().map(|v| self.of(v))
    }
}

/// [`Particles`] in its field order (`n_real`, `ghost_of` and `body_ranges` those of the part).
#[derive(Serialize)]
struct EncodedParticles<'a> {
    n_real: usize,
    x: Rows<'a, crate::math::Vec3>,
    v: Rows<'a, crate::math::Vec3>,
    m: Rows<'a, Real>,
    rho: Rows<'a, Real>,
    e: Rows<'a, Real>,
    h: Rows<'a, Real>,
    p: Rows<'a, Real>,
    c: Rows<'a, Real>,
    s: Option<Rows<'a, crate::math::Sym3>>,
    eps_p: Option<Rows<'a, Real>>,
    sigma_eff: Option<Rows<'a, Real>>,
    damage: Option<Rows<'a, Real>>,
    temperature: Option<Rows<'a, Real>>,
    viscosity_multiplier: Option<Rows<'a, Real>>,
    smoothing_tensor: Option<Rows<'a, crate::math::Sym3>>,
    body: Rows<'a, u32>,
    ghost_of: &'a [(u32, u16)],
    body_ranges: &'a [Range<usize>],
}

impl<'a> EncodedParticles<'a> {
    fn new(
        p: &'a Particles,
        cut: &Cut,
        n_real: usize,
        ghost_of: &'a [(u32, u16)],
        body_ranges: &'a [Range<usize>],
    ) -> Self {
        EncodedParticles {
            n_real,
            x: cut.of(&p.x),
            v: cut.of(&p.v),
            m: cut.of(&p.m),
            rho: cut.of(&p.rho),
            e: cut.of(&p.e),
            h: cut.of(&p.h),
            p: cut.of(&p.p),
            c: cut.of(&p.c),
            s: cut.of_optional(&p.s),
            eps_p: cut.of_optional(&p.eps_p),
            sigma_eff: cut.of_optional(&p.sigma_eff),
            damage: cut.of_optional(&p.damage),
            temperature: cut.of_optional(&p.temperature),
            viscosity_multiplier: cut.of_optional(&p.viscosity_multiplier),
            smoothing_tensor: cut.of_optional(&p.smoothing_tensor),
            body: cut.of(&p.body),
            ghost_of,
            body_ranges,
        }
    }
}

/// [`super::Checkpoint`] in its field order.
#[derive(Serialize)]
struct EncodedCheckpoint<'a> {
    format: u32,
    code_version: &'a str,
    scenario_source: &'a str,
    scenario_file: &'a str,
    time: Real,
    step: u64,
    particles: EncodedParticles<'a>,
    walls: Vec<crate::scenario::Wall>,
    x_build: Rows<'a, crate::math::Vec3>,
    h_build: Rows<'a, Real>,
    h0: Rows<'a, Real>,
    a: Rows<'a, crate::math::Vec3>,
    dlnrho: Rows<'a, Real>,
    de: Rows<'a, Real>,
    ds: Rows<'a, crate::math::Sym3>,
    edot_eff: Rows<'a, Real>,
    divv: Rows<'a, Real>,
    balsara: Rows<'a, Real>,
    tensor_rate: Rows<'a, crate::math::Mat3>,
    grad_v: Rows<'a, crate::math::Mat3>,
    volume0_number0: Rows<'a, Real>,
    viscous_power: Real,
    wall_power: Real,
    repulsive_potential: Real,
    dt: Real,
    dt_initial: Real,
    accounts: &'a super::Accounts,
    history: &'a [crate::diagnostics::EnergyRecord],
    probes: &'a [crate::probe::ProbeState],
    next_record: Real,
    pair_interactions: u64,
    rebuilds: u64,
    initial_taylor: &'a Option<crate::diagnostics::TaylorExtent>,
    impact_frame: &'a Option<crate::diagnostics::ImpactFrame>,
    timers: &'a super::StageTimers,
}

/// [`super::CheckpointPart`] in its field order.
#[derive(Serialize)]
struct EncodedPart<'a> {
    format: u32,
    piece: usize,
    pieces: usize,
    rows: Range<usize>,
    n_real: usize,
    ck: EncodedCheckpoint<'a>,
}

impl Solver {
    /// The rows `cut` of the solver's state as [`super::Checkpoint`] encodes them, the particles' own
    /// fields (`n_real`, `ghost_of`, `body_ranges`) given.
    fn rows_encoding<'a>(
        &'a self,
        cut: &Cut,
        n_real: usize,
        ghost_of: &'a [(u32, u16)],
        body_ranges: &'a [Range<usize>],
    ) -> EncodedCheckpoint<'a> {
        let (nb, r, c) = (&self.neighbours, &self.rates, &self.consts);
        EncodedCheckpoint {
            format: CHECKPOINT_FORMAT,
            code_version: crate::VERSION,
            scenario_source: &self.scenario.source,
            scenario_file: &self.scenario.file,
            time: self.clock.time,
            step: self.clock.step,
            particles: EncodedParticles::new(&self.particles, cut, n_real, ghost_of, body_ranges),
            walls: self.walls.iter().map(|w| w.wall.clone()).collect(),
            x_build: cut.of(&nb.x_build),
            h_build: cut.of(&nb.h_build),
            h0: cut.of(&c.h0),
            a: cut.of(&r.a),
            dlnrho: cut.of(&r.dlnrho),
            de: cut.of(&r.de),
            ds: cut.of(&r.ds),
            edot_eff: cut.of(&r.edot_eff),
            divv: cut.of(&r.divv),
            balsara: cut.of(&r.balsara),
            tensor_rate: cut.of(&r.tensor_rate),
            grad_v: cut.of(&r.grad_v),
            volume0_number0: cut.of(&c.volume0_number0),
            viscous_power: self.power.viscous,
            wall_power: self.power.wall,
            repulsive_potential: self.power.repulsive_potential,
            dt: self.clock.dt,
            dt_initial: self.clock.dt_initial,
            accounts: &self.accounts,
            history: &self.history,
            probes: &self.probes,
            next_record: self.records.next_record,
            pair_interactions: self.counters.pair_interactions,
            rebuilds: self.counters.rebuilds,
            initial_taylor: &self.records.initial_taylor,
            impact_frame: &self.records.impact_frame,
            timers: &self.counters.timers,
        }
    }

    /// Encode [`Solver::checkpoint`] into `w` from the solver's columns in place: the same bytes.
    pub fn write_checkpoint_to(&self, w: &mut dyn std::io::Write) -> std::io::Result<()> {
        let p = &self.particles;
        let cut = Cut { rows: 0..p.n_real, tail: Some(p.n_real) };
        super::serialize_into(w, &self.rows_encoding(&cut, p.n_real, &p.ghost_of, &p.body_ranges))
    }

    /// Encode [`Solver::checkpoint_part`] into `w` from the solver's columns in place (the same
    /// bytes), returning the part's rank; `None` (nothing written) when the solver has no part.
    pub fn write_checkpoint_part_to(&self, w: &mut dyn std::io::Write) -> Option<std::io::Result<usize>> {
        let (rank, bounds) = self.rank_rows()?;
        let rk = self.ranks.as_ref()?;
        let p = &self.particles;
        let rows = bounds[rank]..bounds[rank + 1];
        let (cut, n_real, ghost_of, body_ranges) = match rk.layout.as_ref() {
            None => {
                let tail = (rank == 0).then_some(p.n_real);
                (Cut { rows: rows.clone(), tail }, p.n_real, &p.ghost_of[..], &p.body_ranges[..])
            }
            Some(l) => (Cut { rows: l.own.clone(), tail: None }, l.n_global, &[][..], &rk.body_ranges[..]),
        };
        let pieces = bounds.len() - 1;
        let ck = self.rows_encoding(&cut, n_real, ghost_of, body_ranges);
        let part = EncodedPart { format: CHECKPOINT_FORMAT, piece: rank, pieces, rows, n_real: *bounds.last()?, ck };
        Some(super::serialize_into(w, &part).map(|_| rank))
    }
}
