//! Two rubber rings colliding (Gray, Monaghan & Swift 2001), the classic test of the
//! tensile instability: `scenarios/verification/rubber_rings.toml`, run once as written (with the
//! Monaghan artificial stress) and once with `[sph] artificial_stress` removed.
//!
//! What is measured (docs/verification.md, "Rubber rings"), with `dx` the lattice spacing:
//! - contact: the smallest distance between a particle of one ring and one of the other, sampled
//!   through the run; the rings touch when it falls below `dx`;
//! - separation and integrity at the end: the connected components of the particles linked when
//!   closer than `1.5 dx` (the lattice neighbours are `dx` apart, the diagonal ones `1.41 dx`);
//!   intact rings that have bounced apart make exactly two components, each one whole ring;
//! - shape: the largest distance of a particle from its ring's centre-of-mass circle (the circle
//!   of mean radius 3.5 cm about the ring's centre of mass, in the ring's plane); 5 mm at the
//!   start, the half-width of the ring;
//! - clumping: the smallest distance between two particles of the same ring, over `dx`;
//! - the rebound: each ring's centre-of-mass velocity along x reverses sign;
//! - conservation: linear momentum (zero at the start) and the relative drift of `KE + IE`.
//!
//! `cargo test --release -p sph-cli --test cli rubber_rings:: -- --nocapture` prints the figures;
//! `RINGS_TRACE=1` also prints their history.

use sph_core::math::Vec3;
use sph_core::scenario::parse_scenario_file;
use sph_core::solver::Solver;
use std::path::PathBuf;
use std::time::Instant;

const MEAN_RADIUS: f64 = 0.035;

fn scenario(artificial_stress: bool) -> Solver {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/verification/rubber_rings.toml");
    let mut sc = parse_scenario_file(&path).unwrap_or_else(|e| panic!("{e}"));
    assert!(sc.artificial_stress.is_some(), "the scenario file should switch the artificial stress on");
    if !artificial_stress {
        sc.artificial_stress = None;
    }
    Solver::new(sc)
}

/// Union-find over the particles `idx`, linked when closer than `link`; returns the component
/// sizes, largest first.
fn components(x: &[Vec3], idx: &[usize], link: f64) -> Vec<usize> {
    let n = idx.len();
    let mut parent: Vec<usize> = (0..n).collect();
    fn find(p: &mut [usize], mut a: usize) -> usize {
        while p[a] != a {
            p[a] = p[p[a]];
            a = p[a];
        }
        a
    }
    let l2 = link * link;
    for a in 0..n {
        for b in a + 1..n {
            if (x[idx[a]] - x[idx[b]]).norm_squared() < l2 {
                let (ra, rb) = (find(&mut parent, a), find(&mut parent, b));
                if ra != rb {
                    parent[ra] = rb;
                }
            }
        }
    }
    let mut size = vec![0usize; n];
    for a in 0..n {
        let r = find(&mut parent, a);
        size[r] += 1;
    }
    let mut out: Vec<usize> = size.into_iter().filter(|&s| s > 0).collect();
    out.sort_unstable_by(|a, b| b.cmp(a));
    out
}

fn min_distance(x: &[Vec3], a: &[usize], b: &[usize]) -> f64 {
    let mut d2 = f64::INFINITY;
    for &i in a {
        for &j in b {
            d2 = d2.min((x[i] - x[j]).norm_squared());
        }
    }
    d2.sqrt()
}

fn min_self_distance(x: &[Vec3], a: &[usize]) -> f64 {
    let mut d2 = f64::INFINITY;
    for (k, &i) in a.iter().enumerate() {
        for &j in &a[k + 1..] {
            d2 = d2.min((x[i] - x[j]).norm_squared());
        }
    }
    d2.sqrt()
}

fn com(s: &Solver, idx: &[usize]) -> (Vec3, Vec3) {
    let p = &s.particles;
    let m: f64 = idx.iter().map(|&i| p.m[i]).sum();
    let x = idx.iter().fold(Vec3::zeros(), |a, &i| a + p.x[i] * p.m[i]) / m;
    let v = idx.iter().fold(Vec3::zeros(), |a, &i| a + p.v[i] * p.m[i]) / m;
    (x, v)
}

/// Largest radial distance (in the rings' x-y plane) of a particle from its ring's
/// centre-of-mass circle.
fn off_circle(s: &Solver, idx: &[usize]) -> f64 {
    let (c, _) = com(s, idx);
    idx.iter()
        .map(|&i| {
            let d = s.particles.x[i] - c;
            ((d.x * d.x + d.y * d.y).sqrt() - MEAN_RADIUS).abs()
        })
        .fold(0.0, f64::max)
}

/// A character picture of the particles in the x-y plane (for `RINGS_TRACE`): `a`/`b` the rings.
fn picture(x: &[Vec3], rings: &[Vec<usize>; 2]) -> String {
    let (w, hgt, half_x, half_y) = (100usize, 36usize, 0.10, 0.09);
    let mut g = vec![vec![' '; w]; hgt];
    for (k, ring) in rings.iter().enumerate() {
        for &i in ring {
            let c = ((x[i].x + half_x) / (2.0 * half_x) * w as f64).floor();
            let r = ((half_y - x[i].y) / (2.0 * half_y) * hgt as f64).floor();
            if c >= 0.0 && r >= 0.0 && (c as usize) < w && (r as usize) < hgt {
                g[r as usize][c as usize] = if k == 0 { 'a' } else { 'b' };
            }
        }
    }
    g.into_iter().map(|l| l.into_iter().collect::<String>() + "\n").collect()
}

#[derive(Debug)]
#[allow(dead_code)] // every field is printed (Debug), not all are asserted on
struct Outcome {
    /// Smallest inter-ring distance over the run, over dx.
    closest: f64,
    /// Time of the closest approach (s).
    t_closest: f64,
    /// Inter-ring distance at the end, over dx.
    gap_end: f64,
    /// Component sizes of all particles at the end, largest first.
    all_components: Vec<usize>,
    /// Component sizes of each ring alone at the end.
    ring_components: [Vec<usize>; 2],
    /// Ring sizes.
    ring_sizes: [usize; 2],
    /// Largest distance from the centre-of-mass circle at the end, and over the run (m).
    off_circle_end: f64,
    off_circle_max: f64,
    /// Smallest same-ring particle distance at the end, over dx.
    clump_end: f64,
    /// Centre-of-mass x velocities of the rings at the start and the end (m/s).
    vx_start: [f64; 2],
    vx_end: [f64; 2],
    /// |P| at the end over sum m |v| at the start.
    momentum_error: f64,
    /// Relative drift of KE + IE.
    energy_drift: f64,
    /// Kinetic energy at the end over the start.
    kinetic_ratio: f64,
    all_finite: bool,
    steps: u64,
    seconds: f64,
}

fn run(artificial_stress: bool) -> Outcome {
    let started = Instant::now();
    let trace = std::env::var_os("RINGS_TRACE").is_some();
    let mut s = scenario(artificial_stress);
    let dx = s.scenario.bodies[0].spacing;
    let rings: [Vec<usize>; 2] =
        [s.particles.body_ranges[0].clone().collect(), s.particles.body_ranges[1].clone().collect()];
    let vx_start = [com(&s, &rings[0]).1.x, com(&s, &rings[1]).1.x];
    let scale: f64 = (0..s.n_particles()).map(|i| s.particles.m[i] * s.particles.v[i].norm()).sum();
    let ke0 = s.energy().kinetic;
    let sample = 5e-5;
    let mut next = 0.0;
    let mut closest = f64::INFINITY;
    let mut t_closest = 0.0;
    let mut off_circle_max: f64 = 0.0;
    let result = s.run(|s| {
        if s.clock.time >= next {
            next += sample;
            let x = &s.particles.x;
            let d = min_distance(x, &rings[0], &rings[1]) / dx;
            if d < closest {
                closest = d;
                t_closest = s.clock.time;
            }
            let oc = off_circle(s, &rings[0]).max(off_circle(s, &rings[1]));
            off_circle_max = off_circle_max.max(oc);
            if trace {
                let (v0, v1) = (com(s, &rings[0]).1.x, com(s, &rings[1]).1.x);
                println!(
                    "t = {:.3e} s  gap/dx = {d:.3}  vx = ({v0:+.3}, {v1:+.3}) m/s  off-circle = {:.2} mm  clump/dx = {:.3}  drift = {:+.2e}",
                    s.clock.time,
                    oc * 1e3,
                    min_self_distance(x, &rings[0]) / dx,
                    s.energy_drift()
                );
                if (s.clock.time / 1e-3).fract() < sample / 1e-3 {
                    print!("{}", picture(x, &rings));
                }
            }
        }
        true
    });
    let all_finite = result.is_ok();
    if let Err(e) = &result {
        println!("run stopped: {e}");
    }
    let p = &s.particles;
    let n = p.n_real;
    let all: Vec<usize> = (0..n).collect();
    let link = 1.5 * dx;
    let out = Outcome {
        closest,
        t_closest,
        gap_end: min_distance(&p.x, &rings[0], &rings[1]) / dx,
        all_components: components(&p.x, &all, link),
        ring_components: [components(&p.x, &rings[0], link), components(&p.x, &rings[1], link)],
        ring_sizes: [rings[0].len(), rings[1].len()],
        off_circle_end: off_circle(&s, &rings[0]).max(off_circle(&s, &rings[1])),
        off_circle_max,
        clump_end: min_self_distance(&p.x, &rings[0]).min(min_self_distance(&p.x, &rings[1])) / dx,
        vx_start,
        vx_end: [com(&s, &rings[0]).1.x, com(&s, &rings[1]).1.x],
        momentum_error: s.momentum().norm() / scale,
        energy_drift: s.energy_drift(),
        kinetic_ratio: s.energy().kinetic / ke0,
        all_finite: all_finite
            && (0..n).all(|i| {
                p.x[i].iter().all(|c| c.is_finite())
                    && p.v[i].iter().all(|c| c.is_finite())
                    && p.rho[i].is_finite()
                    && p.e[i].is_finite()
                    && p.p[i].is_finite()
            })
            && p.s.as_ref().is_some_and(|s| s[..n].iter().all(|t| t.is_finite())),
        steps: s.clock.step,
        seconds: started.elapsed().as_secs_f64(),
    };
    println!("artificial stress {}: {out:#?}", if artificial_stress { "on" } else { "off" });
    out
}

impl Outcome {
    /// Both rings whole (each one connected piece) and apart (the particles make exactly two
    /// components, no inter-ring pair within 1.5 dx).
    fn intact_and_apart(&self) -> bool {
        self.all_components.len() == 2
            && (0..2).all(|k| self.ring_components[k] == vec![self.ring_sizes[k]])
            && self.gap_end > 1.5
    }
}

/// With the artificial stress the rings touch, bounce and separate whole. Measured
/// (docs/verification.md): closest approach 0.45 dx at 4.2 ms, apart from 18.5 ms, at 20 ms two
/// components of 1644 particles, gap 2.71 dx, largest distance from the centre-of-mass circle
/// 6.6 mm (5 mm at the start), rebound at 3.74 m/s (0.49 of the approach speed), momentum error
/// 4.5e-16, energy drift 4.1e-5.
#[test]
fn rings_bounce_apart_intact_with_artificial_stress() {
    let o = run(true);
    assert!(o.all_finite, "a value became non-finite");
    assert!(o.closest < 1.0, "the rings never touched (closest {:.3} dx)", o.closest);
    assert!(o.vx_start[0] > 0.0 && o.vx_start[1] < 0.0);
    assert!(o.vx_end[0] < 0.0 && o.vx_end[1] > 0.0, "the rings did not rebound: vx {:?}", o.vx_end);
    assert_eq!(o.all_components.len(), 2, "components at the end: {:?}", o.all_components);
    for k in 0..2 {
        assert_eq!(o.ring_components[k], vec![o.ring_sizes[k]], "ring {k} is not one piece");
    }
    assert!(o.gap_end > 1.5, "the rings have not separated (gap {:.3} dx)", o.gap_end);
    assert!(o.intact_and_apart());
    assert!(o.off_circle_end < 0.010, "a particle strayed {:.2} mm from its ring's circle", o.off_circle_end * 1e3);
    assert!(o.momentum_error < 1e-12, "momentum error {:e}", o.momentum_error);
    assert!(o.energy_drift.abs() < 1e-3, "energy drift {:e}", o.energy_drift);
}

/// Without it the tensile instability shows: the rings interpenetrate (closest 0.005 dx), stick
/// together (one component of 3228 particles at 20 ms) and tear (ring pieces of 1611 + 30 + 2 + 1
/// and 1614 + 30 particles; smallest same-ring distance 0.27 dx against 0.65 dx with it). The
/// same measures as above must fail here, which shows that the test can fail.
#[test]
fn rings_stick_and_tear_without_artificial_stress() {
    let o = run(false);
    assert!(o.all_finite, "a value became non-finite");
    assert!(o.momentum_error < 1e-12, "momentum error {:e}", o.momentum_error);
    assert!(o.energy_drift.abs() < 1e-3, "energy drift {:e}", o.energy_drift);
    assert!(!o.intact_and_apart(), "without artificial stress the rings came out whole and apart: {o:?}");
    assert!(
        (0..2).any(|k| o.ring_components[k].len() > 1),
        "no ring tore without artificial stress: {:?}",
        o.ring_components
    );
}
