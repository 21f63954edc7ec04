//! Velocity probes ([`crate::probe`]) on ranks that hold halos: a probe's members are global ids
//! (the serial rows, chosen at the setup from the whole layout), each owned by one rank at a time.

use super::Solver;
use crate::math::Vec3;
use crate::probe::mean_of;
use crate::ranks::gather_lists;

/// Values sent per member: probe, member index, `m`, `v`, `x`.
const PER_MEMBER: usize = 9;

impl Solver {
    /// Append every probe's record at this time: each rank sends the masses, velocities and
    /// positions of the members it owns, and every rank takes the means over all of them in
    /// member order ([`mean_of`]), as one process does ([`crate::probe::ProbeState::measure`]):
    /// the serial bits on every rank. A collective (a few values per member).
    pub(crate) fn record_probes_over_ranks(&mut self) {
        let rk = self.ranks.as_ref().expect("ranks");
        let l = rk.layout.as_ref().expect("halo layout");
        let (lo, hi) = (l.bounds[rk.exchange.rank()], l.bounds[rk.exchange.rank() + 1]);
        let p = &self.particles;
        let mut local = Vec::new();
        for (a, pr) in self.probes.iter().enumerate() {
            for (k, &g) in pr.members.iter().enumerate().filter(|(_, &g)| (lo..hi).contains(&g)) {
                // The own rows hold the global range lo..hi in order.
                let i = l.own.start + (g - lo);
                debug_assert_eq!(l.gids[i], g);
                let (v, x) = (p.v[i], p.x[i]);
                local.extend_from_slice(&[a as f64, k as f64, p.m[i], v.x, v.y, v.z, x.x, x.y, x.z]);
            }
        }
        let lists = gather_lists(&*rk.exchange, &local);
        let mut values: Vec<Vec<&[f64]>> = self.probes.iter().map(|pr| vec![&[][..]; pr.members.len()]).collect();
        for v in lists.iter().flat_map(|l| l.chunks_exact(PER_MEMBER)) {
            values[v[0] as usize][v[1] as usize] = &v[2..];
        }
        let time = self.clock.time;
        for (pr, vals) in self.probes.iter_mut().zip(&values) {
            let members = vals.iter().map(|v| (v[0], Vec3::new(v[1], v[2], v[3]), Vec3::new(v[4], v[5], v[6])));
            pr.records.push(mean_of(time, members));
        }
    }
}
