//! Velocity probes (`[[probe]]` in a scenario, `probes.csv` in a run directory; docs/output.md).
//!
//! A probe is Lagrangian: the particles of one body whose initial positions lie inside a region
//! (a box or a sphere) at t = 0 form a fixed set, and at every energy-history record the probe
//! records the set's mass-weighted mean velocity (m/s) and mean position (m). The set is chosen
//! once, when the solver is built, and stored by particle index, so it follows the material
//! wherever it moves (the particle order never changes during a run).

use crate::math::{Real, Vec3};
use crate::particles::Particles;
use serde::{Deserialize, Serialize};
use std::ops::Range;

/// The region that selects a probe's particles at t = 0 (SI units, m).
#[derive(Clone, Debug, PartialEq)]
pub enum Region {
    /// The axis-aligned box `min <= x <= max` (closed: a point on a face is inside).
    Box {
        /// Lower corner (m).
        min: Vec3,
        /// Upper corner (m).
        max: Vec3,
    },
    /// The ball `|x - center| <= radius` (closed).
    Sphere {
        /// Centre (m).
        center: Vec3,
        /// Radius (m).
        radius: Real,
    },
}

impl Region {
    /// True when the point `x` (m) lies in the closed region.
    pub fn contains(&self, x: &Vec3) -> bool {
        match self {
            Region::Box { min, max } => (0..3).all(|k| x[k] >= min[k] && x[k] <= max[k]),
            Region::Sphere { center, radius } => (x - center).norm_squared() <= radius * radius,
        }
    }
}

/// A resolved `[[probe]]`: its name, the body it samples (index into the scenario's bodies) and
/// the region that selects the body's particles at t = 0.
#[derive(Clone, Debug, PartialEq)]
pub struct Probe {
    /// Name, unique among the probes (the `probe` column of `probes.csv`).
    pub name: String,
    /// Index of the sampled body in [`crate::scenario::Scenario::bodies`].
    pub body: usize,
    /// The selecting region.
    pub region: Region,
}

/// The indices of the points `x[range]` that lie in `region`, in increasing order: the
/// selection rule of a probe (applied to a body's row range at t = 0).
pub fn select(x: &[Vec3], range: Range<usize>, region: &Region) -> Vec<usize> {
    range.filter(|&i| region.contains(&x[i])).collect()
}

/// One record of a probe: the time (s), the members' mass-weighted mean velocity (m/s) and mean
/// position (m).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ProbeRecord {
    /// Simulated time (s).
    pub time: Real,
    /// Mass-weighted mean velocity `sum m_i v_i / sum m_i` (m/s).
    pub velocity: Vec3,
    /// Mass-weighted mean position `sum m_i x_i / sum m_i` (m).
    pub position: Vec3,
}

/// A probe during a run: its name, its fixed particle set and the records so far (carried through
/// checkpoints).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ProbeState {
    /// The probe's name.
    pub name: String,
    /// Row indices of the member particles (real rows, increasing; global ids, the serial
    /// rows, on ranks that hold halos).
    pub members: Vec<usize>,
    /// One record per energy-history record, in time order.
    pub records: Vec<ProbeRecord>,
}

impl ProbeState {
    /// The probe's state at t = 0: the members are the rows of its body whose position in `p`
    /// lies in its region (no record yet).
    pub fn new(probe: &Probe, p: &Particles) -> ProbeState {
        let members = select(&p.x, p.body_ranges[probe.body].clone(), &probe.region);
        ProbeState { name: probe.name.clone(), members, records: Vec::new() }
    }

    /// The members' mass-weighted mean velocity and position in `p` at `time`.
    ///
    /// Both means are taken about the first member's value, `q_ref + sum m_i (q_i - q_ref) / sum
    /// m_i`, summed in member order (deterministic, and independent of the thread count), which
    /// is the same mean with less cancellation and makes a set moving in one piece give its
    /// velocity exactly. An empty set gives NaN (the scenario reader refuses one).
    pub fn measure(&self, time: Real, p: &Particles) -> ProbeRecord {
        mean_of(time, self.members.iter().map(|&i| (p.m[i], p.v[i], p.x[i])))
    }

    /// Append the record of `p` at `time` ([`ProbeState::measure`]).
    pub fn record(&mut self, time: Real, p: &Particles) {
        let r = self.measure(time, p);
        self.records.push(r);
    }
}

/// The record at `time` of the members `(m, v, x)`, in member order: the mass-weighted means
/// about the first member's values of [`ProbeState::measure`] (NaN when there is none). A run on
/// ranks that hold halos gathers the members' values and gives the same bits.
pub fn mean_of(time: Real, members: impl Iterator<Item = (Real, Vec3, Vec3)>) -> ProbeRecord {
    let mut members = members.peekable();
    let Some(&(_, v_ref, x_ref)) = members.peek() else {
        let nan = Vec3::repeat(Real::NAN);
        return ProbeRecord { time, velocity: nan, position: nan };
    };
    let mut mass = 0.0;
    let mut dv = Vec3::zeros();
    let mut dx = Vec3::zeros();
    for (m, v, x) in members {
        mass += m;
        dv += (v - v_ref) * m;
        dx += (x - x_ref) * m;
    }
    ProbeRecord { time, velocity: v_ref + dv / mass, position: x_ref + dx / mass }
}

/// The probes of a scenario at t = 0 ([`ProbeState::new`] for each, in scenario order).
pub fn start(probes: &[Probe], p: &Particles) -> Vec<ProbeState> {
    probes.iter().map(|pr| ProbeState::new(pr, p)).collect()
}

/// Append a record of every probe at `time` (called with each energy-history record).
pub fn record_all(probes: &mut [ProbeState], time: Real, p: &Particles) {
    for pr in probes {
        pr.record(time, p);
    }
}

/// Column header of `probes.csv`.
pub const PROBES_HEADER: &str = "time_s,probe,vx_m_s,vy_m_s,vz_m_s,x_m,y_m,z_m";

/// The probe records as CSV: the header, then for each record time (in order) one row per probe
/// (in scenario order); values in the shortest form that reads back to the same 64-bit float.
pub fn probes_csv(probes: &[ProbeState]) -> String {
    let mut out = String::from(PROBES_HEADER);
    out.push('\n');
    let n = probes.iter().map(|p| p.records.len()).max().unwrap_or(0);
    for k in 0..n {
        for pr in probes {
            if let Some(r) = pr.records.get(k) {
                out.push_str(&format!(
                    "{:e},{},{:e},{:e},{:e},{:e},{:e},{:e}\n",
                    r.time, pr.name, r.velocity.x, r.velocity.y, r.velocity.z, r.position.x, r.position.y, r.position.z
                ));
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::parse_scenario;
    use crate::solver::Solver;

    /// Real particles of one body with the given positions, velocities and masses.
    fn particles(x: Vec<Vec3>, v: Vec<Vec3>, m: Vec<Real>) -> Particles {
        let n = x.len();
        Particles {
            n_real: n,
            x,
            v,
            m,
            body: vec![0; n],
            body_ranges: std::iter::once(0..n).collect(),
            ..Default::default()
        }
    }

    #[test]
    fn regions_are_closed_and_select_in_row_order() {
        let b = Region::Box { min: Vec3::new(0.0, 0.0, 0.0), max: Vec3::new(1.0, 1.0, 1.0) };
        assert!(b.contains(&Vec3::new(1.0, 0.0, 0.5)));
        assert!(!b.contains(&Vec3::new(1.0 + 1e-12, 0.5, 0.5)));
        let s = Region::Sphere { center: Vec3::zeros(), radius: 2.0 };
        assert!(s.contains(&Vec3::new(0.0, 2.0, 0.0)));
        assert!(!s.contains(&Vec3::new(1.5, 1.5, 0.0)));
        let x: Vec<Vec3> = (0..6).map(|k| Vec3::new(0.5 * k as Real, 0.5, 0.5)).collect();
        assert_eq!(select(&x, 1..6, &b), vec![1, 2]);
        assert_eq!(select(&x, 0..6, &s), vec![0, 1, 2, 3]);
    }

    #[test]
    fn the_mean_is_mass_weighted() {
        let p = particles(
            vec![Vec3::new(0.0, 0.0, 0.0), Vec3::new(4.0, 0.0, 0.0)],
            vec![Vec3::new(1.0, 0.0, -2.0), Vec3::new(5.0, 3.0, 2.0)],
            vec![3.0, 1.0],
        );
        let pr = ProbeState { name: "a".into(), members: vec![0, 1], records: Vec::new() };
        let r = pr.measure(2.5, &p);
        assert_eq!(r.time, 2.5);
        assert_eq!(r.velocity, Vec3::new(2.0, 0.75, -1.0));
        assert_eq!(r.position, Vec3::new(1.0, 0.0, 0.0));
        let empty = ProbeState { name: "e".into(), members: Vec::new(), records: Vec::new() };
        assert!(empty.measure(0.0, &p).velocity.x.is_nan());
    }

    /// A free body in uniform motion: the probe records its velocity exactly, at t = 0 and at
    /// every energy record, and a mean position that moves with it.
    #[test]
    fn a_body_in_uniform_motion_gives_exactly_its_velocity() {
        let text = r#"
name = "drift"
end_time = 2e-6
[output]
energy_every = 0.5e-6
[[material]]
name = "al"
eos = { type = "mie_gruneisen", rho0 = 2785.0, c0 = 5328.0, s = 1.338, gamma0 = 2.0 }
strength = { type = "elastic_perfectly_plastic", shear_modulus = 28.6e9, yield_stress = 290e6 }
[[body]]
name = "cube"
material = "al"
shape = { type = "box", min = [0.0, 0.0, 0.0], max = [4e-3, 4e-3, 4e-3] }
spacing = 1e-3
velocity = [12.5, -3.0, 250.0]
[[probe]]
name = "corner"
body = "cube"
region = { type = "box", min = [2e-3, 2e-3, 2e-3], max = [4e-3, 4e-3, 4e-3] }
[[probe]]
name = "ball"
body = "cube"
region = { type = "sphere", center = [0.0, 0.0, 0.0], radius = 1.7e-3 }
"#;
        let sc = parse_scenario(text, "drift.toml").unwrap();
        let v = Vec3::new(12.5, -3.0, 250.0);
        let mut s = Solver::new(sc);
        assert_eq!(s.probes.len(), 2);
        assert_eq!(s.probes[0].members.len(), 8, "the 2 x 2 x 2 particles of the upper corner");
        assert_eq!(s.probes[1].members.len(), 4, "(0.5, 0.5, 0.5) mm and its three neighbours at 1.66 mm");
        let x0 = s.probes[0].measure(0.0, &s.particles).position;
        assert!((x0 - Vec3::repeat(3e-3)).norm() < 1e-15, "{x0:?}");
        s.run(|_| true).unwrap();
        for pr in &s.probes {
            assert_eq!(pr.records.len(), s.history.len(), "{}: one record per energy record", pr.name);
            for (r, e) in pr.records.iter().zip(&s.history) {
                assert_eq!(r.time, e.time);
                assert_eq!(r.velocity, v, "{} at t = {:e}", pr.name, r.time);
            }
        }
        let last = s.probes[0].records.last().unwrap();
        assert_eq!(last.time, s.clock.time);
        assert!((last.position - (x0 + v * s.clock.time)).norm() < 1e-12, "{:?}", last.position);
        let csv = probes_csv(&s.probes);
        let mut lines = csv.lines();
        assert_eq!(lines.next(), Some(PROBES_HEADER));
        assert_eq!(lines.count(), 2 * s.history.len());
        assert!(csv.lines().nth(2).unwrap().starts_with("0e0,ball,1.25e1,-3e0,2.5e2,"), "{csv}");
    }
}
