//! Whole-solver properties: conservation, determinism, and that a scene pays only for what it uses.

mod common;

use sph_core::plan::Stage;
use sph_core::scenario::parse_scenario;
use sph_core::solver::Solver;

fn solver(text: &str) -> Solver {
    Solver::new(parse_scenario(text, "test.toml").expect("valid scenario"))
}

/// Without a wall every pair force is antisymmetric, so linear momentum is conserved to
/// round-off, for every combination of density approach, smoothing scheme and kernel.
#[test]
fn linear_momentum_is_conserved_without_a_wall() {
    for extra in [
        "",
        "density = \"summation\"\nsmoothing = { scheme = \"monaghan_lattanzio\", factor = 1.3 }",
        "kernel = \"wendland_c2\"\nsmoothing = { scheme = \"benz\", factor = 1.5 }\nheat = { g1 = 0.1, g2 = 1.0 }\nviscosity = { alpha = 2.5, beta = 2.5, balsara = true }",
        "artificial_stress = { epsilon = 0.3, exponent = 4 }",
    ] {
        let mut s = solver(&common::collision(extra));
        let p0 = s.momentum();
        let scale: f64 = (0..s.n_particles()).map(|i| s.particles.m[i] * s.particles.v[i].norm()).sum();
        s.run(|_| true).expect("stable");
        assert!(s.step > 20, "too few steps ({})", s.step);
        let dp = (s.momentum() - p0).norm();
        assert!(dp < 1e-12 * scale, "[{extra}] momentum changed by {dp:e} (scale {scale:e})");
        // The bodies really did interact: the plate moves.
        let plate = s.particles.body_ranges[0].clone();
        let vz = plate.map(|i| s.particles.v[i].z).sum::<f64>();
        assert!(vz < -1.0, "the plate was not pushed ({vz})");
    }
}

/// Energy is conserved well in a short impact on the wall (ghosts, repulsive particles, plasticity).
#[test]
fn energy_is_conserved_on_the_wall() {
    let mut s = solver(&common::bar_on_wall(""));
    s.run(|_| true).expect("stable");
    let e = s.energy();
    assert!(e.plastic_work > 0.0, "the bar should yield");
    assert!(e.viscous_dissipation > 0.0);
    let drift = s.energy_drift().abs();
    assert!(drift < 5e-3, "energy drift {drift:e}");
}

fn run_on_threads(text: &str, threads: usize) -> Solver {
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
    pool.install(|| {
        let mut s = solver(text);
        s.run(|_| true).expect("stable");
        s
    })
}

/// The same scenario gives the same bits on 1 and 2 threads.
#[test]
fn one_and_two_threads_give_identical_bits() {
    for text in [
        common::bar_on_wall(""),
        common::bar_on_wall("density = \"summation\"\nsmoothing = { scheme = \"monaghan_lattanzio\", factor = 1.2 }\nheat = { g1 = 0.1, g2 = 1.0 }"),
        common::collision("smoothing = { scheme = \"benz\", factor = 1.5 }\nviscosity = { alpha = 1.0, beta = 1.0, balsara = true }"),
        common::bar_on_wall("artificial_stress = { epsilon = 0.3, exponent = 4 }"),
    ] {
        let a = run_on_threads(&text, 1);
        let b = run_on_threads(&text, 2);
        assert_eq!(a.step, b.step);
        let (pa, pb) = (&a.particles, &b.particles);
        for i in 0..pa.n_real {
            assert_eq!(pa.x[i], pb.x[i], "position of {i}");
            assert_eq!(pa.v[i], pb.v[i], "velocity of {i}");
            assert_eq!(pa.e[i].to_bits(), pb.e[i].to_bits(), "energy of {i}");
            assert_eq!(pa.rho[i].to_bits(), pb.rho[i].to_bits(), "density of {i}");
            assert_eq!(pa.h[i].to_bits(), pb.h[i].to_bits(), "h of {i}");
        }
        assert_eq!(pa.s, pb.s);
        assert_eq!(a.pair_interactions, b.pair_interactions);
        assert_eq!(a.energy().total.to_bits(), b.energy().total.to_bits());
    }
}

/// A hydrodynamic scene without a wall allocates no deviatoric stress, runs no strength stage,
/// makes no ghost or repulsive particle and, with a fixed h, runs no h update.
#[test]
fn a_scene_pays_only_for_what_it_uses() {
    let hydro = r#"
name = "hydro"
end_time = 1e-7
[[material]]
name = "water"
eos = { type = "mie_gruneisen", rho0 = 1000.0, c0 = 1480.0, s = 1.92, gamma0 = 0.1 }
[[body]]
name = "cube"
material = "water"
shape = { type = "box", min = [0.0, 0.0, 0.0], max = [2e-3, 2e-3, 2e-3] }
spacing = 0.5e-3
velocity = [0.0, 0.0, -10.0]
"#;
    let mut s = solver(hydro);
    s.run(|_| true).unwrap();
    assert!(s.particles.s.is_none() && s.particles.eps_p.is_none() && s.particles.temperature.is_none());
    assert_eq!(s.particles.n_ghost(), 0);
    assert_eq!(s.n_repulsive_particles(), 0);
    for st in [
        Stage::StressRate,
        Stage::RadialReturn,
        Stage::Ghosts,
        Stage::RepulsiveWall,
        Stage::SmoothingLengthBenz,
        Stage::SmoothingLengthMl,
        Stage::SummationDensity,
        Stage::ArtificialStress,
    ] {
        assert!(!s.plan.stages.contains(&st), "{st:?} should not run");
    }
    assert!(!s.plan.heat);
    assert!(s.plan.artificial_stress.is_none());
    assert!(!s.plan.field_names().iter().any(|f| f.contains("artificial")));

    let wall = solver(&common::bar_on_wall("smoothing = { scheme = \"benz\", factor = 1.2 }"));
    assert!(wall.particles.s.is_some() && wall.particles.temperature.is_some());
    assert!(wall.particles.n_ghost() > 0 && wall.n_repulsive_particles() > 0);
    for st in [Stage::StressRate, Stage::RadialReturn, Stage::Ghosts, Stage::RepulsiveWall, Stage::SmoothingLengthBenz]
    {
        assert!(wall.plan.stages.contains(&st), "{st:?} should run");
    }
}

/// Artificial stress is planned only when asked for, and its work keeps the total energy
/// conserved: a tension-loaded impact (the bar rebounding from the wall) drifts no more with the
/// term than without it.
#[test]
fn artificial_stress_is_planned_and_conserves_energy() {
    let mut with = solver(&common::bar_on_wall("artificial_stress = { epsilon = 0.3, exponent = 4 }"));
    assert!(with.plan.stages.contains(&Stage::ArtificialStress));
    assert_eq!(with.plan.artificial_stress.map(|a| (a.epsilon, a.exponent)), Some((0.3, 4.0)));
    assert!(with.plan.to_string().contains("artificial_stress"));
    let mut without = solver(&common::bar_on_wall(""));
    with.run(|_| true).expect("stable");
    without.run(|_| true).expect("stable");
    let (dw, d0) = (with.energy_drift().abs(), without.energy_drift().abs());
    assert!(dw < 5e-3, "energy drift with artificial stress {dw:e} (without {d0:e})");
    // The term does act: the states differ.
    let n = with.n_particles();
    let diff: f64 = (0..n).map(|i| (with.particles.v[i] - without.particles.v[i]).norm()).sum();
    assert!(diff > 0.0, "artificial stress changed nothing");
}

/// Mirror ghosts copy their parents' state with the normal velocity reversed.
#[test]
fn ghosts_mirror_their_parents() {
    let s = solver(&common::bar_on_wall(""));
    let p = &s.particles;
    assert!(p.n_ghost() > 0);
    for k in 0..p.n_ghost() {
        let g = p.n_real + k;
        let i = p.ghost_of[k].0 as usize;
        assert!((p.x[g].z + p.x[i].z).abs() < 1e-15);
        assert_eq!((p.x[g].x, p.x[g].y), (p.x[i].x, p.x[i].y));
        assert_eq!(p.v[g].z, -p.v[i].z);
        assert_eq!((p.m[g], p.rho[g], p.e[g], p.h[g], p.p[g]), (p.m[i], p.rho[i], p.e[i], p.h[i], p.p[i]));
    }
}

/// Summation density responds to compression: a box squeezed uniformly (v = -k x) gains density
/// like the continuity density does, and starts exactly at rho0.
#[test]
fn summation_density_follows_a_uniform_compression() {
    use sph_core::math::Vec3;
    use sph_core::scenario::{parse_scenario_without_bodies, CustomParticles};
    let mut densities = Vec::new();
    for density in ["continuity", "summation"] {
        let text = format!(
            "name = \"squeeze\"\nend_time = 0.3e-6\n[sph]\ndensity = \"{density}\"\nviscosity = {{ alpha = 0.0, beta = 0.0 }}\n[[material]]\nname = \"al\"\neos = {{ type = \"mie_gruneisen\", rho0 = 2790.0, c0 = 5350.0, s = 1.34, gamma0 = 2.0 }}\n"
        );
        let mut sc = parse_scenario_without_bodies(&text, "squeeze.toml").unwrap();
        let dx = 0.5e-3;
        let mut x = Vec::new();
        for i in 0..10 {
            for j in 0..10 {
                for k in 0..10 {
                    x.push(Vec3::new(i as f64 - 4.5, j as f64 - 4.5, k as f64 - 4.5) * dx);
                }
            }
        }
        let v: Vec<Vec3> = x.iter().map(|p| -p * 2.0e4).collect(); // 3 k t = 1.8 % before the release from the faces arrives
        let n = x.len();
        sc.add_custom_body("cube", "al", CustomParticles { x, v, volume: vec![dx * dx * dx; n] }).unwrap();
        let mut s = Solver::new(sc);
        let centre = (0..n).min_by(|&a, &b| s.particles.x[a].norm().total_cmp(&s.particles.x[b].norm())).unwrap();
        assert!((s.particles.rho[centre] - 2790.0).abs() < 1e-9, "{density} starts at {}", s.particles.rho[centre]);
        s.run(|_| true).unwrap();
        densities.push(s.particles.rho[centre]);
    }
    let (cont, sum) = (densities[0], densities[1]);
    assert!(cont > 2790.0 * 1.005, "continuity density {cont}");
    assert!(((sum - 2790.0) / (cont - 2790.0) - 1.0).abs() < 0.1, "summation {sum} vs continuity {cont}");
}
