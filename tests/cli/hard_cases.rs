//! Hard cases stay numerically stable: vaporisation, the Mie-Grueneisen compression limit, spall, a
//! particle with no neighbours, particles a kilometre away, and two bodies touching at t = 0.
//!
//! Each case runs one of `scenarios/hard/*.toml` (coarse, a few seconds each in release) in
//! process, step by step, and asserts after every step that every value (x, v, rho, e, p, c, h
//! and S) is finite, and at the end that
//! - total linear momentum is conserved: `|P - P0| <= MOMENTUM_TOL * sum_i m_i |v_i|(0)` (the
//!   pair forces are antisymmetric; with the free-slip ghost walls of the slab cases only the
//!   components along the walls are conserved, and those are the ones checked there);
//! - the relative energy drift `Solver::energy_drift()` stays within the bound stated per case;
//! - the physics the case is about happened (its own assertions).
//!
//! `cargo test --release -p sph-cli --test cli hard_cases:: -- --nocapture` prints one `HARD` line per
//! case with the figures; docs/verification.md ("Hard cases") lists them. The file also checks
//! that a hard case gives the same bits on 1 and 2 threads, and that a run the health check stops
//! writes its last good state (`sph run`, exit code 1).

use sph_core::material::{Eos, EosModel, StrengthModel};
use sph_core::scenario::parse_scenario_file;
use sph_core::solver::Solver;
use std::path::Path;
use std::time::Instant;

/// Momentum tolerance relative to the initial `sum m |v|`: round-off of a few thousand steps.
const MOMENTUM_TOL: f64 = 1e-10;

fn solver(file: &str) -> Solver {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..").join(file);
    Solver::new(parse_scenario_file(&path).unwrap_or_else(|e| panic!("{e}")))
}

/// Panic naming the particle and the quantity if any value of the real particles is not finite.
fn assert_all_finite(s: &Solver) {
    let p = &s.particles;
    for i in 0..p.n_real {
        let vals = [
            ("x", p.x[i].norm()),
            ("v", p.v[i].norm()),
            ("rho", p.rho[i]),
            ("e", p.e[i]),
            ("p", p.p[i]),
            ("c", p.c[i]),
            ("h", p.h[i]),
        ];
        for (q, v) in vals {
            assert!(v.is_finite(), "step {}: particle {i} (body {}): {q} = {v}", s.clock.step, p.body[i]);
        }
        assert!(
            p.rho[i] > 0.0 && p.h[i] > 0.0 && p.c[i] > 0.0,
            "step {}: particle {i}: rho, h or c <= 0",
            s.clock.step
        );
        if let Some(sd) = &p.s {
            assert!(sd[i].is_finite(), "step {}: particle {i}: S not finite", s.clock.step);
        }
    }
}

fn momentum_scale(s: &Solver) -> f64 {
    let p = &s.particles;
    (0..p.n_real).map(|i| p.m[i] * p.v[i].norm()).sum()
}

/// Run to the end, checking every value after every step and calling `each` after each step.
/// Returns the wall-clock seconds.
fn run_checked(s: &mut Solver, mut each: impl FnMut(&Solver)) -> f64 {
    let t0 = Instant::now();
    assert_all_finite(s);
    while !s.finished() {
        s.step().unwrap_or_else(|e| panic!("{e}"));
        assert_all_finite(s);
        each(s);
    }
    t0.elapsed().as_secs_f64()
}

/// Momentum change relative to the initial `sum m |v|`, over the components in `axes`.
fn momentum_error(s: &Solver, p0: sph_core::math::Vec3, scale: f64, axes: &[usize]) -> f64 {
    let dp = s.momentum() - p0;
    axes.iter().map(|&k| dp[k] * dp[k]).sum::<f64>().sqrt() / scale
}

fn report(case: &str, s: &Solver, wall: f64, dp: f64, extra: &str) {
    println!(
        "HARD {case} | {} particles, {} steps, t = {:.3e} s | momentum error {dp:.2e} | energy drift {:+.3e} | {extra} | {wall:.2} s",
        s.n_particles(),
        s.clock.step,
        s.clock.time,
        s.energy_drift(),
    );
}

/// (a) Aluminium sphere on an aluminium plate at 20 km/s with Tillotson: particles must reach the
/// hot expanded region (`rho < rho0` and `e > e_cv`, the branch with the exponentials) and stay
/// finite there. Energy bound 5 % (artificial viscosity at a 20 km/s shock with 1 mm particles).
#[test]
fn vaporising_impact_reaches_the_hot_expanded_branch() {
    let mut s = solver("scenarios/hard/vaporising_impact.toml");
    let EosModel::Tillotson(t) = s.scenario.materials[0].eos.clone() else { panic!("expected Tillotson") };
    let (p0, scale) = (s.momentum(), momentum_scale(&s));
    let mut hot_max = 0usize;
    let mut rho_min = f64::INFINITY;
    let mut e_max: f64 = 0.0;
    let wall = run_checked(&mut s, |s| {
        let p = &s.particles;
        let hot = (0..p.n_real).filter(|&i| p.rho[i] < t.rho0 && p.e[i] > t.e_cv).count();
        hot_max = hot_max.max(hot);
        for i in 0..p.n_real {
            rho_min = rho_min.min(p.rho[i]);
            e_max = e_max.max(p.e[i]);
        }
    });
    let dp = momentum_error(&s, p0, scale, &[0, 1, 2]);
    report(
        "vaporising_impact",
        &s,
        wall,
        dp,
        &format!("hot expanded (rho < rho0, e > e_cv) up to {hot_max} particles, rho_min {rho_min:.3e} kg/m^3, e_max {e_max:.3e} J/kg"),
    );
    assert!(hot_max >= 10, "only {hot_max} particles reached the hot expanded branch");
    assert!(e_max > 2.0 * t.e_cv, "e_max {e_max:e} J/kg: not vaporising");
    // The expanded states must have their EOS pressure finite and non-negative (p -> a rho e).
    let p = &s.particles;
    for i in 0..p.n_real {
        if p.rho[i] < t.rho0 && p.e[i] > t.e_cv {
            let (pe, ce) = t.eval(p.rho[i], p.e[i]);
            assert!(pe.is_finite() && pe >= 0.0 && ce.is_finite(), "particle {i}: p {pe}, c {ce}");
        }
    }
    assert!(dp < MOMENTUM_TOL, "momentum error {dp:e}");
    assert!(s.energy_drift().abs() < 0.05, "energy drift {:e}", s.energy_drift());
}

/// (b) Symmetric Al 2024 flyer-plate impact at 100 km/s: compression must approach the
/// Mie-Grueneisen limit `eta = 1/S` (`1 - S eta < 0.05`), particles must go past the limiter's cap
/// `ETA_CAP_FRACTION / S` (so the linear continuation is what is exercised), and pressure and
/// sound speed stay finite. Momentum along the walls (y, z). Energy bound 5 %.
#[test]
fn mie_gruneisen_compression_approaches_its_limit_and_stays_finite() {
    let mut s = solver("scenarios/hard/mg_extreme_compression.toml");
    let EosModel::MieGruneisen(mg) = s.scenario.materials[0].eos.clone() else { panic!("expected Mie-Grueneisen") };
    let (p0, scale) = (s.momentum(), momentum_scale(&s));
    let mut eta_max: f64 = 0.0;
    let mut p_max: f64 = 0.0;
    let mut c_max: f64 = 0.0;
    let mut beyond_cap = 0usize;
    let cap = sph_core::material::eos::ETA_CAP_FRACTION / mg.s;
    let wall = run_checked(&mut s, |s| {
        let p = &s.particles;
        let mut n_cap = 0;
        for i in 0..p.n_real {
            let eta = 1.0 - mg.rho0 / p.rho[i];
            eta_max = eta_max.max(eta);
            p_max = p_max.max(p.p[i]);
            c_max = c_max.max(p.c[i]);
            n_cap += usize::from(eta > cap);
        }
        beyond_cap = beyond_cap.max(n_cap);
    });
    let dp = momentum_error(&s, p0, scale, &[1, 2]);
    report(
        "mg_extreme_compression",
        &s,
        wall,
        dp,
        &format!(
            "eta_max {eta_max:.4} (1/S = {:.4}, cap {cap:.4}), 1 - S eta_max = {:.4}, up to {beyond_cap} particles past the cap, p_max {:.3e} Pa, c_max {c_max:.3e} m/s",
            1.0 / mg.s,
            1.0 - mg.s * eta_max,
            p_max
        ),
    );
    assert!(1.0 - mg.s * eta_max < 0.05, "compression eta_max {eta_max} stays far from the limit 1/S");
    assert!(beyond_cap > 0, "no particle reached the limiter's cap {cap}");
    assert!(p_max.is_finite() && c_max.is_finite());
    assert!(dp < MOMENTUM_TOL, "momentum error {dp:e}");
    assert!(s.energy_drift().abs() < 0.05, "energy drift {:e}", s.energy_drift());
}

/// (c) Spall: a 1 mm flyer at 1 km/s on a 3 mm plate. Negative pressure must appear in the plate
/// and the plate must fail (the pressure cut-off's damage reaching 1) first near the spall plane one flyer
/// thickness from its back face (within half a flyer thickness of it, in the central part of the
/// slab that the lateral release has not reached), not at the impact face, and at about the time
/// the two release waves meet there, `t = gap/v + 4 d/c_L` (within 20 %), `c_L` the longitudinal
/// elastic speed `sqrt((rho0 C0^2 + 4G/3)/rho0)`. Momentum along the walls (y, z). Energy bound 2 %.
#[test]
fn spall_puts_the_plate_in_tension_and_fails_it_at_the_spall_plane() {
    let mut s = solver("scenarios/hard/spall.toml");
    let (p0, scale) = (s.momentum(), momentum_scale(&s));
    let plate = s.particles.body_ranges[1].clone();
    let min_p = match s.scenario.materials[0].damage.as_slice() {
        [sph_core::material::DamageModel::PressureCutOff(c)] => -c.spall_strength,
        other => panic!("the spall scene has one pressure cut-off, got {other:?}"),
    };
    // Plate back face and flyer thickness from the scenario geometry.
    let shape_z = |b: usize| match s.scenario.bodies[b].shape {
        sph_core::scenario::Shape::Box { min, max } => (min.z, max.z),
        _ => panic!("boxes expected"),
    };
    let (back, top) = shape_z(1);
    let (f_lo, f_hi) = shape_z(0);
    let d = f_hi - f_lo;
    let expected = back + d;
    let EosModel::MieGruneisen(mg) = s.scenario.materials[0].eos.clone() else { panic!("expected Mie-Grueneisen") };
    let g = s.scenario.materials[0].strength.as_ref().expect("strength").shear_modulus();
    let c_l = ((mg.rho0 * mg.c0 * mg.c0 + 4.0 / 3.0 * g) / mg.rho0).sqrt();
    let t_expected = (f_lo - top) / s.scenario.bodies[0].velocity.norm() + 4.0 * d / c_l;
    let mut p_min_plate: f64 = 0.0;
    let mut first_failures: Vec<f64> = Vec::new();
    let mut first_time = None;
    let wall = run_checked(&mut s, |s| {
        let p = &s.particles;
        for i in plate.clone() {
            p_min_plate = p_min_plate.min(p.p[i]);
        }
        if first_time.is_none() {
            let damage = p.damage.as_ref().expect("a damage model allocates the damage");
            let central: Vec<f64> =
                plate.clone().filter(|&i| damage[i] >= 1.0 && p.x[i].y.abs() < 2e-3).map(|i| p.x[i].z).collect();
            if !central.is_empty() {
                first_failures = central;
                first_time = Some(s.clock.time);
            }
        }
    });
    let damage = s.particles.damage.as_ref().unwrap();
    let n_failed = plate.clone().filter(|&i| damage[i] >= 1.0).count();
    let mean_z = first_failures.iter().sum::<f64>() / first_failures.len().max(1) as f64;
    let dp = momentum_error(&s, p0, scale, &[1, 2]);
    report(
        "spall",
        &s,
        wall,
        dp,
        &format!(
            "plate p_min {p_min_plate:.3e} Pa (limit {min_p:.1e}), {n_failed} plate particles failed; first central failure at t = {:.3e} s (expected {t_expected:.3e} s), {} particles at mean z {:.3e} m (spall plane expected at {expected:.3e} m)",
            first_time.unwrap_or(f64::NAN),
            first_failures.len(),
            mean_z
        ),
    );
    assert!(p_min_plate < 0.5 * min_p, "the plate never went into real tension (p_min {p_min_plate:e})");
    assert!(first_time.is_some(), "the plate did not fail in its centre");
    assert!((mean_z - expected).abs() < 0.5 * d, "first failure at z = {mean_z:e}, expected near {expected:e}");
    let t_fail = first_time.unwrap();
    assert!((t_fail - t_expected).abs() < 0.2 * t_expected, "first failure at t = {t_fail:e}, expected {t_expected:e}");
    assert!(dp < MOMENTUM_TOL, "momentum error {dp:e}");
    assert!(s.energy_drift().abs() < 0.02, "energy drift {:e}", s.energy_drift());
}

/// (d) A one-particle body with no neighbours moves ballistically: its velocity, density and
/// energy do not change at all, its position is `x0 + v t` to round-off, nothing is NaN. Energy
/// bound 2 % (the small collision next to it).
#[test]
fn particle_without_neighbours_moves_ballistically() {
    let mut s = solver("scenarios/hard/isolated_particle.toml");
    let i = s.particles.body_ranges[2].start;
    assert_eq!(s.particles.body_ranges[2].len(), 1);
    let (x0, v0, rho0, e0) = (s.particles.x[i], s.particles.v[i], s.particles.rho[i], s.particles.e[i]);
    let (p0, scale) = (s.momentum(), momentum_scale(&s));
    let wall = run_checked(&mut s, |_| {});
    let p = &s.particles;
    let dx = (p.x[i] - (x0 + v0 * s.clock.time)).norm();
    let dp = momentum_error(&s, p0, scale, &[0, 1, 2]);
    report(
        "isolated_particle",
        &s,
        wall,
        dp,
        &format!("loner |x - (x0 + v0 t)| = {dx:.2e} m, |v - v0| = {:.2e} m/s", (p.v[i] - v0).norm()),
    );
    assert_eq!(p.v[i], v0, "velocity changed");
    assert_eq!(p.rho[i], rho0, "density changed");
    assert_eq!(p.e[i], e0, "energy changed");
    assert!(
        dx < 1e-12 * (x0.norm() + v0.norm() * s.clock.time),
        "position {:?} vs {:?}",
        p.x[i],
        x0 + v0 * s.clock.time
    );
    // The rest of the scene did collide.
    assert!(s.particles.body_ranges[0].clone().any(|k| s.particles.v[k].norm() > 10.0));
    assert!(dp < MOMENTUM_TOL, "momentum error {dp:e}");
    assert!(s.energy_drift().abs() < 0.02, "energy drift {:e}", s.energy_drift());
}

/// (e) A particle leaving a block at 1e5 m/s and another one 1 km away: the bounding box is a
/// kilometre across; the run must stay fast (neighbour rebuilds cheap, no memory blow-up) and
/// stable, and the far particle ballistic. Energy bound 2 %.
#[test]
fn particles_a_kilometre_away_do_not_break_the_neighbour_search() {
    let mut s = solver("scenarios/hard/runaway_particle.toml");
    let far = s.particles.body_ranges[2].start;
    let bullet = s.particles.body_ranges[1].start;
    let (xf0, vf0) = (s.particles.x[far], s.particles.v[far]);
    let (p0, scale) = (s.momentum(), momentum_scale(&s));
    let wall = run_checked(&mut s, |_| {});
    let p = &s.particles;
    let dp = momentum_error(&s, p0, scale, &[0, 1, 2]);
    let span = (p.x[far] - p.x[0]).norm();
    report(
        "runaway_particle",
        &s,
        wall,
        dp,
        &format!(
            "span {span:.3e} m, bullet at z = {:.3e} m with |v| = {:.4e} m/s, far |v - v0| = {:.2e}, {} rebuilds, dt {:.3e} s",
            p.x[bullet].z,
            p.v[bullet].norm(),
            (p.v[far] - vf0).norm(),
            s.counters.rebuilds,
            s.clock.dt
        ),
    );
    assert!(span > 999.0);
    assert_eq!(p.v[far], vf0);
    assert!((p.x[far] - (xf0 + vf0 * s.clock.time)).norm() < 1e-9 * xf0.norm());
    assert!(p.x[bullet].z > 10.0 * p.h[bullet], "the bullet did not leave the block");
    assert!(s.clock.step >= 300, "stopped after {} steps", s.clock.step);
    assert!(wall < 30.0, "took {wall} s");
    assert!(dp < MOMENTUM_TOL, "momentum error {dp:e}");
    assert!(s.energy_drift().abs() < 0.02, "energy drift {:e}", s.energy_drift());
}

/// (f) Aluminium and iron blocks sharing a face at t = 0, driven together at 500 m/s: no gap, no
/// approach, different densities across the face. The aluminium must be stopped and pushed back
/// (momentum transferred to the iron), everything finite. Energy bound 2 %.
#[test]
fn bodies_touching_at_start_interact_stably() {
    let mut s = solver("scenarios/hard/touching_bodies.toml");
    let (p0, scale) = (s.momentum(), momentum_scale(&s));
    let wall = run_checked(&mut s, |_| {});
    let p = &s.particles;
    let iron = p.body_ranges[0].clone();
    let piron: f64 = iron.clone().map(|i| p.m[i] * p.v[i].z).sum();
    let dp = momentum_error(&s, p0, scale, &[0, 1, 2]);
    let rho_max_ratio = (0..p.n_real)
        .map(|i| p.rho[i] / s.scenario.materials[s.scenario.bodies[p.body[i] as usize].material].rho0())
        .fold(0.0, f64::max);
    report(
        "touching_bodies",
        &s,
        wall,
        dp,
        &format!("iron z momentum {piron:.3e} kg m/s of initial {:.3e}; max rho/rho0 {rho_max_ratio:.4}", p0.z),
    );
    assert!(piron / p0.z > 0.3, "little momentum reached the iron ({piron:e} of {:e})", p0.z);
    assert!(rho_max_ratio < 1.2, "unphysical compression at the face: rho/rho0 = {rho_max_ratio}");
    assert!(dp < MOMENTUM_TOL, "momentum error {dp:e}");
    assert!(s.energy_drift().abs() < 0.02, "energy drift {:e}", s.energy_drift());
}

/// A constant time step far above the CFL limit (an iron block hit at 500 m/s, `dt = 2e-7 s`, about
/// 4 times the CFL step of 5.4e-8 s) goes unstable within a few steps (step 5: total energy grows).
const UNSTABLE: &str = r#"
name = "unstable"
end_time = 1e-5
[sph]
time_step = { scheme = "constant", dt = 2e-7 }
smoothing = { scheme = "benz", factor = 1.5 }
[[material]]
name = "iron"
eos = { type = "mie_gruneisen", rho0 = 7890.0, c0 = 3630.0, s = 1.8, gamma0 = 1.81 }
strength = { type = "elastic_perfectly_plastic", shear_modulus = 80e9, yield_stress = 500e6 }
[[body]]
name = "block"
material = "iron"
shape = { type = "box", min = [-1.5e-3, -1.5e-3, -1.5e-3], max = [1.5e-3, 1.5e-3, 0.0] }
spacing = 0.5e-3
[[body]]
name = "striker"
material = "iron"
shape = { type = "box", min = [-1e-3, -1e-3, 0.5e-3], max = [1e-3, 1e-3, 1.5e-3] }
spacing = 0.5e-3
velocity = [0.0, 0.0, -500.0]
[output]
every = 1e-6
"#;

/// A run the health check stops: exit code 1, stderr names step, time, particle, body and
/// quantity; the final outputs (particles.csv, summary.json, the last snapshot) are the last good
/// state, all finite, at the failing step minus one; the failed state is in particles_failed.csv.
#[test]
fn unstable_run_exits_1_and_writes_the_last_good_state() {
    let dir = std::env::temp_dir().join(format!("sph-hard-unstable-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let f = dir.join("unstable.toml");
    std::fs::write(&f, UNSTABLE).unwrap();
    let out = dir.join("out");
    let st = std::process::Command::new(env!("CARGO_BIN_EXE_sph"))
        .args(["run", f.to_str().unwrap(), "--out", out.to_str().unwrap(), "--quiet", "--threads", "1"])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&st.stderr);
    println!("HARD unstable_run | stderr:\n{err}");
    assert_eq!(st.status.code(), Some(1), "{err}");
    assert!(!err.contains("panicked"), "{err}");
    // "simulation unstable at step N (t = T s): particle I of body `B`: QUANTITY = V (REASON)"
    let after = |key: &str| err.split(key).nth(1).map(|r| r.split([' ', ')', ':']).next().unwrap_or("").to_string());
    let failed_step: u64 = after("unstable at step ").expect("names the step").parse().expect("step number");
    let particle: usize = after("): particle ").expect("names the particle").parse().expect("particle index");
    assert!(err.contains("(t = ") && err.contains("of body `"), "time and body: {err}");
    let quantity = err.split("`: ").nth(1).and_then(|r| r.split(" = ").next()).expect("names the quantity");
    assert!(!quantity.is_empty());
    assert!(failed_step >= 2, "failed at step {failed_step}: too early to test the last good state");
    assert!(err.contains("last good state") && err.contains(&format!("step {}", failed_step - 1)), "{err}");
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["status"], "failed");
    assert_eq!(summary["final_state"], "last_good");
    assert_eq!(summary["steps"].as_u64(), Some(failed_step - 1));
    assert_eq!(summary["failed_step"].as_u64(), Some(failed_step));
    assert!((summary["end_time"].as_f64().unwrap() - (failed_step - 1) as f64 * 2e-7).abs() < 1e-15);
    // The last good state: every value finite, density, h and sound speed positive.
    let csv = std::fs::read_to_string(out.join("particles.csv")).unwrap();
    let n = summary["particles"].as_u64().unwrap() as usize;
    assert!(particle < n);
    assert_eq!(csv.lines().count(), n + 1);
    for line in csv.lines().skip(1) {
        let cols: Vec<f64> = line.split(',').map(|c| c.parse::<f64>().unwrap()).collect();
        assert!(cols.iter().all(|c| c.is_finite()), "non-finite value in the last good state: {line}");
        assert!(cols[9] > 0.0 && cols[12] > 0.0 && cols[13] > 0.0, "rho, h, c must be positive: {line}");
    }
    // The last snapshot is the last good state too.
    let snaps = sph_io::list_snapshots(&out).unwrap();
    let last = sph_io::read_header(snaps.last().unwrap()).unwrap();
    assert_eq!(last.step, failed_step - 1);
    // The failed state is kept for diagnosis and shows the offending particle.
    let failed = std::fs::read_to_string(out.join("particles_failed.csv")).unwrap();
    assert_eq!(failed.lines().count(), n + 1);
    assert_ne!(failed, csv);
}

/// The vaporising impact (vapour, density limiter, neighbour rebuilds) gives the same bits on 1
/// and 2 threads.
#[test]
fn hard_case_is_bit_identical_on_one_and_two_threads() {
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        pool.install(|| {
            let mut s = solver("scenarios/hard/vaporising_impact.toml");
            s.run(|_| true).unwrap_or_else(|e| panic!("{e}"));
            s
        })
    };
    let (a, b) = (run(1), run(2));
    assert_eq!(a.clock.step, b.clock.step);
    let (pa, pb) = (&a.particles, &b.particles);
    for i in 0..pa.n_real {
        assert_eq!(pa.x[i], pb.x[i], "x of particle {i}");
        assert_eq!(pa.v[i], pb.v[i], "v of particle {i}");
        assert_eq!(pa.rho[i].to_bits(), pb.rho[i].to_bits(), "rho of particle {i}");
        assert_eq!(pa.e[i].to_bits(), pb.e[i].to_bits(), "e of particle {i}");
    }
    assert_eq!(a.energy().total.to_bits(), b.energy().total.to_bits());
}
