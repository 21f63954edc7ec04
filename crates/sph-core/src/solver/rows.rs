//! Every column of the solver's state that a real row carries from step to step, so that a row
//! can move to another rank whole (the halo decomposition's migration, docs/parallel.md): the
//! particle fields, the rates (which hold the half-step state while a step runs), the
//! per-particle constants and the damage model's undamaged pressure. A column left out of
//! [`Solver::row_columns`] would arrive stale on its new rank and change the bits, which the
//! thread-rank tests compare with the serial run.

use super::Solver;
use crate::math::{Mat3, Real, Sym3, Vec3};
use crate::particles::Particles;

/// One per-row column, by value type.
pub(crate) enum Column<'a> {
    Real(&'a mut Vec<Real>),
    Vec3(&'a mut Vec<Vec3>),
    Sym3(&'a mut Vec<Sym3>),
    Mat3(&'a mut Vec<Mat3>),
    Index(&'a mut Vec<u32>),
}

/// Where a row of a new layout comes from: a row this rank holds, or a packed row received.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Source {
    Local(usize),
    Packed(usize),
}

impl Column<'_> {
    /// Values of one row.
    pub(crate) fn width(&self) -> usize {
        match self {
            Column::Real(_) | Column::Index(_) => 1,
            Column::Vec3(_) => 3,
            Column::Sym3(_) => 6,
            Column::Mat3(_) => 9,
        }
    }

    /// Append row `i`'s values to `out`.
    pub(crate) fn pack(&self, i: usize, out: &mut Vec<f64>) {
        match self {
            Column::Real(c) => out.push(c[i]),
            Column::Index(c) => out.push(f64::from(c[i])),
            Column::Vec3(c) => out.extend_from_slice(&[c[i].x, c[i].y, c[i].z]),
            Column::Sym3(c) => out.extend_from_slice(&c[i].components()),
            Column::Mat3(c) => out.extend_from_slice(c[i].as_slice()),
        }
    }

    /// Set row `i` from the first values of `v` (as [`Column::pack`] wrote them).
    pub(crate) fn set(&mut self, i: usize, v: &[f64]) {
        match self {
            Column::Real(c) => c[i] = v[0],
            Column::Index(c) => c[i] = v[0] as u32,
            Column::Vec3(c) => c[i] = Vec3::new(v[0], v[1], v[2]),
            Column::Sym3(c) => c[i] = Sym3::from_components(v),
            Column::Mat3(c) => c[i] = Mat3::from_column_slice(&v[..9]),
        }
    }

    /// The column of the new layout: row `k` from `sources[k]`, a packed row's values starting at
    /// `at` within it (rows of `width` values).
    pub(crate) fn assemble(&mut self, sources: &[Source], packed: &[f64], width: usize, at: usize) {
        let v = |k: usize| &packed[k * width + at..];
        match self {
            Column::Real(c) => rebuild(c, sources, |k| v(k)[0]),
            Column::Index(c) => rebuild(c, sources, |k| v(k)[0] as u32),
            Column::Vec3(c) => rebuild(c, sources, |k| Vec3::new(v(k)[0], v(k)[1], v(k)[2])),
            Column::Sym3(c) => rebuild(c, sources, |k| Sym3::from_components(v(k))),
            Column::Mat3(c) => rebuild(c, sources, |k| Mat3::from_column_slice(&v(k)[..9])),
        }
    }
}

fn rebuild<T: Copy>(c: &mut Vec<T>, sources: &[Source], packed: impl Fn(usize) -> T) {
    let new = sources
        .iter()
        .map(|s| match *s {
            Source::Local(i) => c[i],
            Source::Packed(k) => packed(k),
        })
        .collect();
    *c = new;
}

/// The particle fields' per-row columns (those present).
pub(crate) fn particle_columns(p: &mut Particles) -> Vec<Column<'_>> {
    let mut cols = vec![
        Column::Vec3(&mut p.x),
        Column::Vec3(&mut p.v),
        Column::Real(&mut p.m),
        Column::Real(&mut p.rho),
        Column::Real(&mut p.e),
        Column::Real(&mut p.h),
        Column::Real(&mut p.p),
        Column::Real(&mut p.c),
        Column::Index(&mut p.body),
    ];
    for col in [&mut p.eps_p, &mut p.sigma_eff, &mut p.damage, &mut p.temperature, &mut p.viscosity_multiplier] {
        cols.extend(col.as_mut().map(Column::Real));
    }
    cols.extend(p.s.as_mut().map(Column::Sym3));
    cols.extend(p.smoothing_tensor.as_mut().map(Column::Sym3));
    cols
}

/// Pack the rows `rows` of `cols` (`width` values a row) into `out`.
pub(crate) fn pack_rows(cols: &[Column<'_>], rows: impl Iterator<Item = usize>, out: &mut Vec<f64>) {
    for i in rows {
        for c in cols {
            c.pack(i, out);
        }
    }
}

/// Make `cols` the rows of `sources`; returns the width of a packed row.
pub(crate) fn assemble_columns(cols: &mut [Column<'_>], sources: &[Source], packed: &[f64]) -> usize {
    let width = width(cols);
    let mut at = 0;
    for c in cols.iter_mut() {
        c.assemble(sources, packed, width, at);
        at += c.width();
    }
    width
}

/// Values per packed row of `cols`.
pub(crate) fn width(cols: &[Column<'_>]) -> usize {
    cols.iter().map(Column::width).sum()
}

/// The real rows of `p` made those of `sources`, the ghost rows dropped, the bodies' ranges
/// found again (bodies are consecutive global ids, so consecutive local rows too).
pub(crate) fn finish_rows(p: &mut Particles, n: usize) {
    p.n_real = n;
    p.ghost_of.clear();
    p.set_ghosts(Vec::new());
    find_body_ranges(p);
}

/// The bodies' ranges of `p`'s rows found again from their bodies (consecutive global ids, so
/// consecutive local rows too).
pub(crate) fn find_body_ranges(p: &mut Particles) {
    for (b, range) in p.body_ranges.iter_mut().enumerate() {
        let lo = p.body.partition_point(|&x| (x as usize) < b);
        let hi = p.body.partition_point(|&x| (x as usize) <= b);
        *range = lo..hi;
    }
}

impl Solver {
    /// The per-row columns of the real rows (those present in this scene's plan).
    pub(crate) fn row_columns(&mut self) -> Vec<Column<'_>> {
        let n = self.particles.n_real;
        let (p, r, c, hs) = (&mut self.particles, &mut self.rates, &mut self.consts, &mut self.half_step);
        let mut cols = particle_columns(p);
        cols.push(Column::Real(&mut c.h0));
        // The rates where they are held: the plan's, after the first rebuild (the setup's first
        // rebuild comes before them, so that a rank holding halos never holds the whole run's).
        if r.a.len() >= n && n > 0 {
            cols.push(Column::Vec3(&mut r.a));
        }
        // The Benz `h^(n+1/2)` lives across the rebuild of a step.
        let (rates, optional) = (
            [&mut r.de, &mut r.dlnrho, &mut r.edot_eff, &mut r.divv, &mut r.balsara],
            [&mut c.volume0_number0, &mut hs.h_half],
        );
        for col in rates.into_iter().chain(optional) {
            if col.len() >= n && n > 0 {
                cols.push(Column::Real(col));
            }
        }
        // The deviatoric stress rate; the anisotropic smoothing's `A^(n+1/2)`, which lives across
        // the rebuild of a step, and its rate, which the next step's half kick reads (a rebuild
        // between steps: halos switched on, a resumed run).
        for col in [&mut r.ds, &mut hs.a_half] {
            if col.len() >= n && n > 0 {
                cols.push(Column::Sym3(col));
            }
        }
        for col in [&mut r.tensor_rate, &mut r.grad_v] {
            if col.len() >= n && n > 0 {
                cols.push(Column::Mat3(col));
            }
        }
        if let Some(d) = self.damage.as_mut() {
            cols.push(Column::Real(&mut d.p_raw));
        }
        cols
    }

    /// Values per packed row.
    pub(crate) fn row_width(&mut self) -> usize {
        width(&self.row_columns())
    }

    /// Append the real rows `rows`' values, column by column, to `out`.
    pub(crate) fn pack_row_values(&mut self, rows: impl Iterator<Item = usize>, out: &mut Vec<f64>) {
        pack_rows(&self.row_columns(), rows, out);
    }

    /// Make the real rows those of `sources` (rows held or packed rows received), in that
    /// order; the ghost rows are dropped (select them again after).
    pub(crate) fn assemble_rows(&mut self, sources: &[Source], packed: &[f64]) {
        assemble_columns(&mut self.row_columns(), sources, packed);
        finish_rows(&mut self.particles, sources.len());
    }
}
