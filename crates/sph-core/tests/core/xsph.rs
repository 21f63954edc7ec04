//! XSPH (`[sph] xsph`, docs/physics.md#xsph; Monaghan 1989): the drift moves each particle with
//! `v_i + epsilon sum_j (m_j/rho_ij) (v_j - v_i) W_ij`, mirror rows included, while the momentum
//! keeps `v`.
//!
//! Each check compares one step with an answer computed here by brute force over every pair (and
//! every mirror image), independent of the solver's neighbour lists: a fluid cube at its reference
//! density, at rest, with no viscosity has zero rates in the state it is built in; its velocities are
//! set after that, so the step's half-step velocity and density are exactly the initial ones and
//! the drift's displacement is known. (A small block far away, flying at 1000 m/s, gives the health
//! check an initial energy to compare the set velocities' kinetic energy with.)

use sph_core::kernel::{CubicSpline, Kernel};
use sph_core::math::{Real, Vec3};
use sph_core::plan::Stage;
use sph_core::scenario::parse_scenario;
use sph_core::solver::Solver;

/// The one step (s).
const DT: Real = 1e-8;
/// The XSPH epsilon of the checks (Monaghan's usual 0.5).
const EPS: Real = 0.5;
/// Particle spacing (m) and the cube's edge in spacings.
const DX: Real = 1e-3;
const EDGE: usize = 6;

/// A 6 x 6 x 6 aluminium fluid cube at rest (no strength, no viscosity) and the far block, one step
/// of `DT`; with `wall` a mirror (free-slip) plane at z = 0 below the cube's lowest layer (at
/// z = dx/2).
fn cube(xsph: &str, wall: bool) -> String {
    let edge = EDGE as Real * DX;
    let wall =
        if wall { "[[wall]]\ntype = \"rigid_plane\"\npoint = [0.0, 0.0, 0.0]\nnormal = [0.0, 0.0, 1.0]\n" } else { "" };
    format!(
        r#"
name = "xsph_cube"
end_time = 1.0
[sph]
{xsph}
max_steps = 1
time_step = {{ scheme = "constant", dt = {DT} }}
viscosity = {{ alpha = 0.0, beta = 0.0 }}
[[material]]
name = "al"
eos = {{ type = "mie_gruneisen", rho0 = 2700.0, c0 = 5350.0, s = 1.34, gamma0 = 2.0 }}
[[body]]
name = "cube"
material = "al"
shape = {{ type = "box", min = [0.0, 0.0, 0.0], max = [{edge}, {edge}, {edge}] }}
spacing = {DX}
[[body]]
name = "far"
material = "al"
shape = {{ type = "box", min = [0.5, 0.0, 0.5], max = [0.502, 0.002, 0.502] }}
spacing = {DX}
velocity = [1000.0, 0.0, 0.0]
{wall}"#
    )
}

/// A velocity field that varies from particle to particle (m/s), so that XSPH has something to
/// smooth; `base` is added to every particle.
fn field(x: &Vec3, base: Vec3) -> Vec3 {
    let s = |a: Real| (a * 1e3).sin();
    base + Vec3::new(10.0 * s(1.3 * x.x + 2.1 * x.y), -7.0 * s(0.7 * x.z - 1.9 * x.x), 5.0 * s(2.3 * x.y + 0.4 * x.z))
}

/// What one step gives: the solver after it, the initial positions and velocities, the drift
/// velocities `(x1 - x0)/dt`.
struct Step {
    s: Solver,
    x0: Vec<Vec3>,
    v0: Vec<Vec3>,
    rho0: Vec<Real>,
    drift: Vec<Vec3>,
}

/// Build the scene, give the cube the velocity `v(x)` and take the step.
fn one_step(text: &str, v: impl Fn(&Vec3) -> Vec3) -> Step {
    let sc = parse_scenario(text, "xsph.toml").expect("valid scenario");
    let mut s = Solver::new(sc);
    let n = s.n_particles();
    let x0 = s.particles.x[..n].to_vec();
    for (vi, x) in s.particles.v.iter_mut().zip(&x0) {
        if x.x < 0.1 {
            *vi = v(x);
        }
    }
    let (v0, rho0) = (s.particles.v[..n].to_vec(), s.particles.rho[..n].to_vec());
    s.step().expect("one step");
    let drift = (0..n).map(|i| (s.particles.x[i] - x0[i]) / DT).collect();
    Step { s, x0, v0, rho0, drift }
}

/// The XSPH velocity of every particle by brute force from the state before the step: every other
/// particle, and with `mirror` every particle's image through z = 0 (velocity's z reversed), within
/// the support `2h`.
fn expected(st: &Step, mirror: bool) -> Vec<Vec3> {
    let (x0, v, rho) = (&st.x0, &st.v0, &st.rho0);
    let n = x0.len();
    let (m, h) = (&st.s.particles.m, st.s.particles.h[0]);
    let image = |y: &Vec3| Vec3::new(y.x, y.y, -y.z);
    (0..n)
        .map(|i| {
            let mut sum = Vec3::zeros();
            for j in 0..n {
                let mut add = |xj: Vec3, vj: Vec3| {
                    let r = (x0[i] - xj).norm();
                    if r < CubicSpline::SUPPORT * h {
                        sum += (vj - v[i]) * (m[j] / (0.5 * (rho[i] + rho[j])) * CubicSpline::w(r, h));
                    }
                };
                add(x0[j], v[j]);
                if mirror {
                    add(image(&x0[j]), image(&v[j]));
                }
            }
            v[i] + sum * EPS
        })
        .collect()
}

fn max_norm(a: &[Vec3]) -> Real {
    a.iter().map(|v| v.norm()).fold(0.0, Real::max)
}

/// Without a wall: the drift velocity is the brute-force XSPH velocity to rounding (1e-9 of the
/// largest velocity; the correction itself is over a tenth of it, so a drift with `v` alone, as with
/// the stage disconnected, fails by about 1e8 times the tolerance), the plain run drifts with `v`,
/// and the centre of mass moves as without XSPH (the pair term's antisymmetry).
#[test]
fn xsph_drifts_with_the_smoothed_velocity_and_keeps_the_centre_of_mass() {
    let base = Vec3::new(0.0, 0.0, 20.0);
    let st = one_step(&cube(&format!("xsph = {EPS}"), false), |x| field(x, base));
    let want = expected(&st, false);
    let Step { s, x0, v0: v, drift, .. } = st;
    assert!(s.plan.stages.contains(&Stage::Xsph));
    let cube_v: Vec<Vec3> = v.iter().zip(&x0).filter(|(_, x)| x.x < 0.1).map(|(v, _)| *v).collect();
    let scale = max_norm(&cube_v);
    let err = drift.iter().zip(&want).map(|(a, b)| (a - b).norm()).fold(0.0, Real::max) / scale;
    let correction = want.iter().zip(&v).map(|(a, b)| (a - b).norm()).fold(0.0, Real::max) / scale;
    println!("xsph: max |drift - expected| = {err:.2e} of max |v|; largest correction {correction:.3} of it");
    assert!(correction > 0.1, "the field gives XSPH too little to do: {correction}");
    assert!(err < 1e-9, "drift velocity off the brute-force XSPH velocity by {err:e} of max |v|");

    let Step { s: plain, drift: plain_drift, .. } = one_step(&cube("", false), |x| field(x, base));
    assert!(!plain.plan.stages.contains(&Stage::Xsph));
    let err_plain = plain_drift.iter().zip(&v).map(|(a, b)| (a - b).norm()).fold(0.0, Real::max) / scale;
    assert!(err_plain < 1e-9, "plain drift off v by {err_plain:e}");

    let m = &s.particles.m;
    let in_cube = |k: &usize| x0[*k].x < 0.1;
    let centre = |d: &[Vec3]| (0..x0.len()).filter(in_cube).fold(Vec3::zeros(), |acc, k| acc + d[k] * m[k]);
    let (cx, cp) = (centre(&drift), centre(&plain_drift));
    let mass: Real = (0..x0.len()).filter(in_cube).map(|k| m[k]).sum();
    println!("centre-of-mass velocity: xsph {:?}, plain {:?}", cx / mass, cp / mass);
    assert!((cx - cp).norm() / mass < 1e-9 * scale, "XSPH moved the centre of mass: {:?} against {:?}", cx, cp);
}

/// Against a mirror wall: a cube falling at 30 m/s onto the plane. Its velocity is uniform, so XSPH
/// changes nothing among the real particles; only the mirror rows (moving up at 30 m/s) slow the
/// particles within the support of the wall. Checked against the brute force with the images; the
/// layers farther than the support from the wall drift at exactly `v`, the lowest layer at least 10 %
/// slower (a stage that left the mirror rows out would drift every particle at `v`).
#[test]
fn xsph_sees_the_mirror_rows_of_a_wall() {
    let down = |_: &Vec3| Vec3::new(0.0, 0.0, -30.0);
    let st = one_step(&cube(&format!("xsph = {EPS}"), true), down);
    let want = expected(&st, true);
    let Step { s, x0, v0: v, drift, .. } = st;
    let err = drift.iter().zip(&want).map(|(a, b)| (a - b).norm()).fold(0.0, Real::max) / 30.0;
    assert!(err < 1e-9, "drift velocity off the brute-force XSPH velocity with images by {err:e} of |v|");
    let support = CubicSpline::SUPPORT * s.particles.h[0];
    for ((x, d), v) in x0.iter().zip(&drift).zip(&v) {
        if x.z >= support {
            assert!((d - v).norm() < 1e-9 * 30.0, "at z = {:e}: drift {d:?}, far from the wall", x.z);
        } else if x.z < DX {
            assert!(d.z > -0.9 * 30.0, "at z = {:e}: drift {d:?} not slowed by the wall", x.z);
        }
    }
}

/// Bad input: epsilon outside [0, 1] is an error naming the key.
#[test]
fn xsph_epsilon_outside_the_unit_interval_is_rejected() {
    for bad in ["-0.1", "1.5", "nan"] {
        let e = parse_scenario(&cube(&format!("xsph = {bad}"), false), "xsph.toml").expect_err(bad);
        let msg = e.to_string();
        assert!(msg.contains("sph.xsph") && msg.contains("[0, 1]"), "{bad}: {msg}");
    }
    let zero = parse_scenario(&cube("xsph = 0.0", false), "xsph.toml").expect("0 is no XSPH");
    assert_eq!(zero.xsph, None);
}
