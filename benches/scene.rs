//! The benchmark scene, shared by `benches/solver.rs` and the `bench_report` example: a cube
//! lattice of Armco iron (Mie-Gruneisen EOS, Johnson-Cook strength, continuity density, cubic
//! spline, constant `h = 1.25` spacings, Monaghan-Gingold viscosity `alpha = beta = 1`, CFL step,
//! the default Verlet skin) with a velocity field of uniform compression plus a rigid rotation,
//! 200 m/s at the faces: every term of the solid right-hand side is active and the particles move
//! relative to each other, so the Verlet skin is used up every few steps.

#![allow(dead_code)]

use sph_core::math::Vec3;
use sph_core::scenario::parse_scenario;
use sph_core::solver::Solver;

/// Lattice spacing (m).
pub const SPACING: f64 = 0.5e-3;

/// The scenario text for a cube of `side^3` particles.
pub fn scene_text(side: usize) -> String {
    let l = side as f64 * SPACING;
    format!(
        r#"
name = "bench_cube"
end_time = 1.0
[sph]
kernel = "cubic_spline"
density = "continuity"
smoothing = {{ scheme = "constant", factor = 1.25 }}
viscosity = {{ alpha = 1.0, beta = 1.0 }}
time_step = {{ scheme = "cfl", courant = 0.3 }}
[[material]]
name = "armco_iron"
eos = {{ type = "mie_gruneisen", rho0 = 7890.0, c0 = 3630.0, s = 1.80, gamma0 = 1.81, min_pressure = -600e6 }}
strength = {{ type = "johnson_cook", shear_modulus = 80e9, a = 175e6, b = 380e6, n = 0.32, c = 0.060, m = 0.55, t_melt = 1811.15, t_room = 293.15, cv = 452.0, rate_ref = 1.0, rate_min = 0.002 }}
[[body]]
name = "cube"
material = "armco_iron"
shape = {{ type = "box", min = [0.0, 0.0, 0.0], max = [{l:e}, {l:e}, {l:e}] }}
spacing = {SPACING:e}
"#
    )
}

/// The side of the cube closest to `n` particles.
pub fn side_for(n: usize) -> usize {
    (n as f64).cbrt().round() as usize
}

/// A solver on a cube of about `n` particles with the velocity field set (the first evaluation,
/// at rest, has been done by `Solver::new`; the next step sees the motion).
pub fn cube(n: usize) -> Solver {
    let side = side_for(n);
    let sc = parse_scenario(&scene_text(side), "bench_cube.toml").expect("bench scene parses");
    let mut s = Solver::new(sc);
    let half = 0.5 * side as f64 * SPACING;
    let c = Vec3::new(half, half, half);
    let omega = Vec3::new(0.3, 0.5, 1.0).normalize();
    let p = &mut s.particles;
    for i in 0..p.n_real {
        let r = (p.x[i] - c) / half;
        p.v[i] = (-r * 0.5 + omega.cross(&r) * 0.5) * 200.0;
    }
    // The energy reference of the health check is the moving state.
    s.history = vec![s.energy()];
    s
}
