//! What the ranks share after the pass (docs/parallel.md): the outputs of a row's pass (the new
//! rates, the deviatoric state and rates, the new Balsara factor) and the row's terms of the
//! totals. With every row on every rank they are gathered for every row; with halos each rank
//! sends the outputs of its rows that other ranks hold, and the totals are merged exactly.

use super::pass::{self, PassOut, PassTotals};
use crate::math::{Mat3, Sym3, Vec3};
use crate::ranks::{merge_sums, Ranks};
use crate::solver::Solver;

impl Solver {
    /// Values of one row's pass outputs.
    fn output_width(&self) -> usize {
        5 + if self.particles.s.is_some() { 13 } else { 0 }
            + usize::from(self.plan.balsara)
            + if self.plan.reconstruction { 9 } else { 0 }
    }

    /// Append row `i`'s pass outputs.
    fn pack_outputs(&self, i: usize, out: &mut Vec<f64>) {
        let (o, r) = (&self.half_step.new_rates[i], &self.rates);
        out.extend_from_slice(&[o.a.x, o.a.y, o.a.z, o.dlnrho, o.de]);
        if let Some(s) = self.particles.s.as_deref() {
            out.extend_from_slice(&s[i].components());
            out.extend_from_slice(&r.ds[i].components());
            out.push(r.edot_eff[i]);
        }
        if self.plan.balsara {
            out.push(r.balsara_next[i]);
        }
        if self.plan.reconstruction {
            out.extend_from_slice(r.grad_v_next[i].as_slice());
        }
    }

    /// Set row `i`'s pass outputs from `v` (as [`Solver::pack_outputs`] wrote them).
    fn unpack_outputs(&mut self, i: usize, v: &[f64]) {
        self.half_step.new_rates[i] = PassOut { a: Vec3::new(v[0], v[1], v[2]), dlnrho: v[3], de: v[4] };
        let r = &mut self.rates;
        let mut at = 5;
        if let Some(s) = self.particles.s.as_deref_mut() {
            s[i] = Sym3::from_components(&v[at..at + 6]);
            r.ds[i] = Sym3::from_components(&v[at + 6..at + 12]);
            r.edot_eff[i] = v[at + 12];
            at += 13;
        }
        if self.plan.balsara {
            r.balsara_next[i] = v[at];
            at += 1;
        }
        if self.plan.reconstruction {
            r.grad_v_next[i] = Mat3::from_column_slice(&v[at..at + 9]);
        }
    }

    /// After the pass on ranks holding every row: every rank's rows of the outputs and of the
    /// totals' terms, gathered into every rank's columns; the totals are exact sums, so they are
    /// those of one process.
    pub(super) fn gather_pass(&mut self, rk: &mut Ranks) -> PassTotals {
        let n = self.particles.n_real;
        let width = self.output_width() + 3;
        rk.local.clear();
        for (k, i) in rk.own().enumerate() {
            self.pack_outputs(i, &mut rk.local);
            let t = &rk.terms[k];
            rk.local.extend_from_slice(&[t.viscous_power, t.wall_power, t.pairs as f64]);
        }
        rk.gather_rows(width);
        let mut totals = pass::PassSums::default();
        for (i, v) in rk.all.chunks_exact(width).enumerate().take(n) {
            self.unpack_outputs(i, v);
            let t = &v[width - 3..];
            totals.add(&pass::RowTerms { viscous_power: t[0], wall_power: t[1], pairs: t[2] as u32 });
        }
        totals.totals()
    }

    /// After the pass on ranks holding halos: the outputs of the rows other ranks hold in their
    /// halos, each owner sending each rank its rows only (a personal exchange), and the totals
    /// of the own rows merged across the ranks.
    pub(super) fn exchange_halo(&mut self, rk: &mut Ranks) -> PassTotals {
        let t0 = std::time::Instant::now();
        let width = self.output_width();
        rk.receive_halo_rows(width, |i, out| self.pack_outputs(i, out));
        let l = rk.layout.as_ref().expect("a halo layout");
        for (&i, v) in l.import.iter().flatten().zip(rk.all.chunks_exact(width)) {
            self.unpack_outputs(i, v);
        }
        let mut sums = pass::PassSums::default();
        for t in &rk.terms {
            sums.add(t);
        }
        let (mut powers, pairs) = sums.into_parts();
        merge_sums(&*rk.exchange, &mut powers);
        let size = rk.exchange.size();
        let mut every = vec![0.0; size];
        rk.exchange.all_gather(&[pairs as f64], &vec![1; size], &mut every);
        rk.seconds += t0.elapsed().as_secs_f64();
        PassTotals {
            viscous_power: powers[0].value(),
            wall_power: powers[1].value(),
            pairs: every.iter().sum::<f64>() as u64,
        }
    }
}
