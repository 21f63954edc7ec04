//! A checkpoint in parts, one per rank (docs/parallel.md): each part holds the whole checkpoint's
//! global state (clock, accounts, history, probes, walls) and, of every per-particle column, only
//! the real rows its rank owns; part 0 also holds the ghost rows. Joined in rank order the parts
//! give back the checkpoint one process would have written, bit for bit, so that a run resumes
//! from them on any number of ranks. Ranks holding halos write their parts from their own rows
//! without the ghost rows ([`Checkpoint::local_part`]), which the resumed run selects again.

use super::{Checkpoint, CHECKPOINT_FORMAT};
use crate::error::ConfigError;
use crate::particles::Particles;
use serde::{Deserialize, Serialize};
use std::ops::Range;

/// One rank's part of a [`Checkpoint`].
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct CheckpointPart {
    /// [`CHECKPOINT_FORMAT`].
    pub format: u32,
    /// This part's rank, and the number of parts.
    pub piece: usize,
    /// Number of parts (the ranks that wrote them).
    pub pieces: usize,
    /// The real rows (global ids) this part holds.
    pub rows: Range<usize>,
    /// Real particles of the whole checkpoint.
    pub n_real: usize,
    ck: Checkpoint,
}

/// Apply `$m` to every per-particle column of a checkpoint (a plain `Vec` column and an optional
/// one), named by its path in [`Checkpoint`]. Columns that are not per particle (the ghosts'
/// parents, the body ranges, walls, probes, the history) are not listed: every part has them whole.
macro_rules! row_columns {
    ($m:ident, $o:ident) => {
        $m!(particles.x);
        $m!(particles.v);
        $m!(particles.m);
        $m!(particles.rho);
        $m!(particles.e);
        $m!(particles.h);
        $m!(particles.p);
        $m!(particles.c);
        $o!(particles.s);
        $o!(particles.eps_p);
        $o!(particles.sigma_eff);
        $o!(particles.damage);
        $o!(particles.temperature);
        $o!(particles.viscosity_multiplier);
        $o!(particles.smoothing_tensor);
        $m!(particles.body);
        $m!(x_build);
        $m!(h_build);
        $m!(h0);
        $m!(a);
        $m!(dlnrho);
        $m!(de);
        $m!(ds);
        $m!(edot_eff);
        $m!(divv);
        $m!(balsara);
        $m!(tensor_rate);
        $m!(grad_v);
        $m!(volume0_number0);
    };
}

/// Rows `rows` of a column of `n_real` real rows (and any ghost rows after them, kept when
/// `tail`); an empty column (a quantity the scene does not have) stays empty.
pub(crate) fn cut<T: Clone>(v: &[T], rows: &Range<usize>, n_real: usize, tail: bool) -> Vec<T> {
    if v.is_empty() {
        return Vec::new();
    }
    assert!(v.len() >= n_real, "a per-particle column of {} rows for {n_real} particles", v.len());
    let mut out = v[rows.clone()].to_vec();
    if tail {
        out.extend_from_slice(&v[n_real..]);
    }
    out
}

/// [`cut`] of an optional column.
fn cut_optional<T: Clone>(v: &Option<Vec<T>>, rows: &Range<usize>, n_real: usize, tail: bool) -> Option<Vec<T>> {
    v.as_ref().map(|v| cut(v, rows, n_real, tail))
}

/// The particles with only the real rows `rows` of every column (and the ghost rows after them
/// when `tail`), copied once: what [`Checkpoint::keep_rows`] keeps of a copy of them all. A
/// struct literal, so that a new column must be named here.
pub(crate) fn particle_rows(p: &Particles, rows: &Range<usize>, tail: bool) -> Particles {
    let n = p.n_real;
    Particles {
        n_real: n,
        x: cut(&p.x, rows, n, tail),
        v: cut(&p.v, rows, n, tail),
        m: cut(&p.m, rows, n, tail),
        rho: cut(&p.rho, rows, n, tail),
        e: cut(&p.e, rows, n, tail),
        h: cut(&p.h, rows, n, tail),
        p: cut(&p.p, rows, n, tail),
        c: cut(&p.c, rows, n, tail),
        s: cut_optional(&p.s, rows, n, tail),
        eps_p: cut_optional(&p.eps_p, rows, n, tail),
        sigma_eff: cut_optional(&p.sigma_eff, rows, n, tail),
        damage: cut_optional(&p.damage, rows, n, tail),
        temperature: cut_optional(&p.temperature, rows, n, tail),
        viscosity_multiplier: cut_optional(&p.viscosity_multiplier, rows, n, tail),
        smoothing_tensor: cut_optional(&p.smoothing_tensor, rows, n, tail),
        body: cut(&p.body, rows, n, tail),
        ghost_of: p.ghost_of.clone(),
        body_ranges: p.body_ranges.clone(),
    }
}

/// The rows `rows` (global ids) of a column joined from consecutive parts holding the rows
/// `parts_rows` (each part's real rows first; what follows them, part 0's ghost rows, is not
/// read). `None` when a part's column is shorter than its rows.
fn join_rows<T: Clone>(cols: &[&Vec<T>], parts_rows: &[Range<usize>], rows: &Range<usize>) -> Option<Vec<T>> {
    if cols.iter().all(|c| c.is_empty()) {
        return Some(Vec::new());
    }
    let mut out = Vec::with_capacity(rows.len());
    for (c, r) in cols.iter().zip(parts_rows) {
        if c.len() < r.len() {
            return None;
        }
        let (lo, hi) = (rows.start.max(r.start), rows.end.min(r.end));
        if lo < hi {
            out.extend_from_slice(&c[lo - r.start..hi - r.start]);
        }
    }
    Some(out)
}

/// The whole column joined from every part (rank order): every part's real rows, then part 0's
/// ghost rows. `None` when the parts disagree on its length.
fn join<T: Clone>(cols: &[&Vec<T>], rows: &[Range<usize>]) -> Option<Vec<T>> {
    if cols.iter().zip(rows).skip(1).any(|(c, r)| !c.is_empty() && c.len() != r.len()) {
        return None;
    }
    let n = rows.last().map_or(0, |r| r.end);
    let mut out = join_rows(cols, rows, &(0..n))?;
    if let Some(c) = cols.first().filter(|c| !c.is_empty()) {
        out.extend_from_slice(&c[rows[0].len()..]);
    }
    Some(out)
}

/// A column of the parts joined: whole ([`join`], `rows` `None`) or its rows `rows` ([`join_rows`]).
fn join_column<T: Clone>(cols: &[&Vec<T>], parts_rows: &[Range<usize>], rows: Option<&Range<usize>>) -> Option<Vec<T>> {
    match rows {
        None => join(cols, parts_rows),
        Some(r) => join_rows(cols, parts_rows, r),
    }
}

/// The parts (sorted by rank) are consecutive parts of one checkpoint (the same step, count and
/// particles, each rank once, their rows following each other) and hold the rows `rows`, or with
/// `rows` `None` are every part; else the message that says why not.
fn check_parts(parts: &[CheckpointPart], rows: Option<&Range<usize>>) -> Result<(), String> {
    let first = parts.first().ok_or("no checkpoint part")?;
    let (pieces, n_real, step, piece0) = (first.pieces, first.n_real, first.ck.step, first.piece);
    let start0 = if rows.is_none() { 0 } else { first.rows.start };
    // A part comes from `part` or `from_bytes`, both of this format.
    for (k, p) in parts.iter().enumerate() {
        if (p.piece, p.pieces, p.n_real, p.ck.step) != (piece0 + k, pieces, n_real, step) {
            return Err(format!(
                "part {} of {} (step {}) does not belong with part {piece0} of {pieces} (step {step})",
                p.piece, p.pieces, p.ck.step
            ));
        }
        let start = if k == 0 { start0 } else { parts[k - 1].rows.end };
        if p.rows.start != start {
            return Err(format!("part {} starts at row {}, not {start}", p.piece, p.rows.start));
        }
    }
    let last = parts[parts.len() - 1].rows.end;
    match rows {
        None if parts.len() != pieces || last != n_real => Err(format!("{} of {pieces} checkpoint parts", parts.len())),
        Some(r) if r.start < start0 || r.end > last => Err(format!(
            "parts {piece0} to {} hold rows {start0}..{last}, not {}..{}",
            piece0 + parts.len() - 1,
            r.start,
            r.end
        )),
        _ => Ok(()),
    }
}

impl Checkpoint {
    /// Rank `rank`'s part of the checkpoint, the real rows being cut among the ranks at `bounds`
    /// (`R + 1` row bounds, as `Solver::rank_rows` gives them). Consumes the checkpoint, so that
    /// only the part's rows are copied.
    pub fn part(self, bounds: &[usize], rank: usize) -> CheckpointPart {
        let rows = bounds[rank]..bounds[rank + 1];
        self.keep_rows(&rows, rank == 0).into_part(bounds, rank)
    }

    /// Rank `rank`'s part when `self` already holds only the part's columns
    /// ([`Checkpoint::part`] after the cut).
    pub(crate) fn into_part(self, bounds: &[usize], rank: usize) -> CheckpointPart {
        let n_real = self.particles.n_real;
        assert_eq!(bounds.last(), Some(&n_real), "the bounds cover the real particles");
        let rows = bounds[rank]..bounds[rank + 1];
        CheckpointPart { format: CHECKPOINT_FORMAT, piece: rank, pieces: bounds.len() - 1, rows, n_real, ck: self }
    }

    /// Rank `rank`'s part of the checkpoint of a run whose ranks hold only their own rows and
    /// their halo: `self` is that rank's checkpoint of its local rows, `local` the local rows
    /// holding its own rows `rows` (global ids) of the cut at `bounds`, `body_ranges` the whole
    /// run's. No part holds ghost rows: a run resumed from the joined parts selects them again
    /// from the build state, as the rebuild did, and refreshes them from their parents
    /// (`Solver::restore`); their values are not read before the next step refreshes them.
    #[cfg(test)]
    pub(crate) fn local_part(
        self,
        local: &Range<usize>,
        bounds: &[usize],
        rank: usize,
        body_ranges: Vec<Range<usize>>,
    ) -> CheckpointPart {
        self.keep_rows(local, false).into_local_part(bounds, rank, body_ranges)
    }

    /// [`Checkpoint::local_part`] when `self` already holds only the rank's own rows.
    pub(crate) fn into_local_part(
        self,
        bounds: &[usize],
        rank: usize,
        body_ranges: Vec<Range<usize>>,
    ) -> CheckpointPart {
        let n_real = *bounds.last().expect("bounds");
        let rows = bounds[rank]..bounds[rank + 1];
        let mut ck = self;
        assert_eq!(ck.particles.x.len(), rows.len(), "a rank's own rows are its rows of the cut");
        ck.particles.ghost_of = Vec::new();
        ck.particles.body_ranges = body_ranges;
        ck.particles.n_real = n_real;
        CheckpointPart { format: CHECKPOINT_FORMAT, piece: rank, pieces: bounds.len() - 1, rows, n_real, ck }
    }

    /// The checkpoint with only the real rows `rows` of every per-particle column (and the ghost
    /// rows after them when `tail`).
    pub(super) fn keep_rows(self, rows: &Range<usize>, tail: bool) -> Checkpoint {
        let n_real = self.particles.n_real;
        let mut ck = self;
        macro_rules! plain {
            ($($f:ident).+) => {
                ck.$($f).+ = cut(&ck.$($f).+, rows, n_real, tail)
            };
        }
        macro_rules! optional {
            ($($f:ident).+) => {
                ck.$($f).+ = ck.$($f).+.as_ref().map(|v| cut(v, rows, n_real, tail))
            };
        }
        row_columns!(plain, optional);
        ck
    }

    /// The checkpoint the parts were cut from: they must be every part of one checkpoint (the
    /// same step, count and particles, each rank once, their rows covering the particles in
    /// order). `origin` names the files in the error.
    pub fn join(parts: Vec<CheckpointPart>, origin: &str) -> Result<Checkpoint, ConfigError> {
        Self::join_parts(parts, None, origin)
    }

    /// The rows `rows` (global ids) of the checkpoint the parts were cut from, without its ghost
    /// rows (`particles.n_real` the rows held, `ghost_of` empty, the bodies' ranges the whole
    /// run's): the parts must be consecutive parts of one checkpoint holding those rows.
    pub(super) fn join_rows(
        parts: Vec<CheckpointPart>,
        rows: Range<usize>,
        origin: &str,
    ) -> Result<Checkpoint, ConfigError> {
        Self::join_parts(parts, Some(rows), origin)
    }

    /// [`Checkpoint::join`] (`rows` `None`) or [`Checkpoint::join_rows`].
    fn join_parts(
        mut parts: Vec<CheckpointPart>,
        rows: Option<Range<usize>>,
        origin: &str,
    ) -> Result<Checkpoint, ConfigError> {
        let err = |message: String| ConfigError { file: origin.to_string(), line: None, key: None, message };
        parts.sort_by_key(|p| p.piece);
        check_parts(&parts, rows.as_ref()).map_err(err)?;
        let n_real = parts[0].n_real;
        let parts_rows: Vec<Range<usize>> = parts.iter().map(|p| p.rows.clone()).collect();
        // Part 0's checkpoint becomes the joined one, column by column (no copy of the part).
        let mut rest = parts;
        let mut ck = rest.remove(0).ck;
        let bad = |name: &str| err(format!("the parts disagree on the length of `{name}`"));
        macro_rules! plain {
            ($($f:ident).+) => {
                let cols: Vec<_> = std::iter::once(&ck.$($f).+).chain(rest.iter().map(|p| &p.ck.$($f).+)).collect();
                let joined = join_column(&cols, &parts_rows, rows.as_ref());
                ck.$($f).+ = joined.ok_or_else(|| bad(stringify!($($f).+)))?;
            };
        }
        macro_rules! optional {
            ($($f:ident).+) => {
                let all = std::iter::once(&ck.$($f).+).chain(rest.iter().map(|p| &p.ck.$($f).+));
                let cols: Option<Vec<_>> = all.clone().map(Option::as_ref).collect();
                let joined = match cols {
                    Some(cols) => Some(join_column(&cols, &parts_rows, rows.as_ref()).ok_or_else(|| bad(stringify!($($f).+)))?),
                    None if all.clone().all(Option::is_none) => None,
                    None => return Err(bad(stringify!($($f).+))),
                };
                ck.$($f).+ = joined;
            };
        }
        row_columns!(plain, optional);
        ck.particles.n_real = rows.as_ref().map_or(n_real, |r| r.len());
        if rows.is_some() {
            ck.particles.ghost_of = Vec::new();
        }
        Ok(ck)
    }
}

impl CheckpointPart {
    /// The step of the checkpoint this is a part of.
    pub fn step(&self) -> u64 {
        self.ck.step
    }

    /// Encode (bincode).
    pub fn to_bytes(&self) -> Vec<u8> {
        bincode::serialize(self).expect("a checkpoint part always serialises")
    }

    /// Encode into `w` as it goes, the bytes of [`CheckpointPart::to_bytes`] without holding
    /// them all in memory.
    pub fn write_to(&self, w: &mut dyn std::io::Write) -> std::io::Result<()> {
        super::serialize_into(w, self)
    }

    /// Decode, refusing other formats. `origin` names the file in the error.
    pub fn from_bytes(bytes: &[u8], origin: &str) -> Result<CheckpointPart, ConfigError> {
        let err = |message: String| ConfigError { file: origin.to_string(), line: None, key: None, message };
        let p: CheckpointPart =
            bincode::deserialize(bytes).map_err(|e| err(format!("not a readable sph checkpoint part: {e}")))?;
        if p.format != CHECKPOINT_FORMAT {
            return Err(err(format!("checkpoint format {} is not the supported {}", p.format, CHECKPOINT_FORMAT)));
        }
        Ok(p)
    }
}
