//! Whole-solver properties: conservation, determinism, and that a scene pays only for what it uses.

use crate::common;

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
        RECONSTRUCTED_VISCOSITY,
    ] {
        let mut s = solver(&common::collision(extra));
        let p0 = s.momentum();
        let scale: f64 = (0..s.n_particles()).map(|i| s.particles.m[i] * s.particles.v[i].norm()).sum();
        s.run(|_| true).expect("stable");
        assert!(s.clock.step > 20, "too few steps ({})", s.clock.step);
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
        common::collision("form = \"colagrossi_landrini\""),
        common::collision(SWITCHED_VISCOSITY),
        common::bar_on_wall(RECONSTRUCTED_VISCOSITY),
        pulled_bar(DAMAGE_MODELS[2], 100.0, 1e-6),
        pulled_bar(DAMAGE_MODELS[3], 100.0, 1e-6),
    ] {
        let a = run_on_threads(&text, 1);
        let b = run_on_threads(&text, 2);
        assert_eq!(a.clock.step, b.clock.step);
        let (pa, pb) = (&a.particles, &b.particles);
        for i in 0..pa.n_real {
            assert_eq!(pa.x[i], pb.x[i], "position of {i}");
            assert_eq!(pa.v[i], pb.v[i], "velocity of {i}");
            assert_eq!(pa.e[i].to_bits(), pb.e[i].to_bits(), "energy of {i}");
            assert_eq!(pa.rho[i].to_bits(), pb.rho[i].to_bits(), "density of {i}");
            assert_eq!(pa.h[i].to_bits(), pb.h[i].to_bits(), "h of {i}");
        }
        assert_eq!(pa.s, pb.s);
        assert_eq!(pa.damage, pb.damage);
        assert_eq!(pa.viscosity_multiplier, pb.viscosity_multiplier);
        assert_eq!(a.counters.pair_interactions, b.counters.pair_interactions);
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
        Stage::ViscositySwitch,
    ] {
        assert!(!s.plan.stages.contains(&st), "{st:?} should not run");
    }
    assert!(s.particles.viscosity_multiplier.is_none());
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

/// An elastic aluminium cube that starts on a ghost wall and moves away from it at 10 m/s.
fn cube_leaving_the_wall(unilateral: bool) -> String {
    format!(
        r#"
name = "cube_leaving"
end_time = 0.6e-6
[sph]
smoothing = {{ scheme = "constant", factor = 1.5 }}
viscosity = {{ alpha = 0.0, beta = 0.0 }}
[[material]]
name = "al"
eos = {{ type = "mie_gruneisen", rho0 = 2785.0, c0 = 5328.0, s = 1.338, gamma0 = 2.0 }}
strength = {{ type = "elastic_perfectly_plastic", shear_modulus = 28.6e9, yield_stress = 100e9 }}
[[body]]
name = "cube"
material = "al"
shape = {{ type = "box", min = [-1.5e-3, -1.5e-3, 0.0], max = [1.5e-3, 1.5e-3, 3.0e-3] }}
spacing = 0.5e-3
velocity = [0.0, 0.0, 10.0]
[[wall]]
type = "rigid_plane"
point = [0.0, 0.0, 0.0]
normal = [0.0, 0.0, 1.0]
unilateral = {unilateral}
"#
    )
}

/// A rigid wall cannot pull: a body leaving a `unilateral` wall keeps its momentum (the ghost
/// pairs go into tension at once and are released; measured +0.19 %), while a plain mirror (a
/// symmetry plane) holds it back (measured: 86 % of the momentum gone in 18 steps).
/// Bit-identical on 1 and 2 threads.
#[test]
fn a_unilateral_wall_does_not_hold_a_body_that_leaves() {
    let p0 = {
        let s = solver(&cube_leaving_the_wall(true));
        s.momentum().z
    };
    let free = run_on_threads(&cube_leaving_the_wall(true), 1);
    let glued = run_on_threads(&cube_leaving_the_wall(false), 1);
    let (pf, pg) = (free.momentum().z, glued.momentum().z);
    println!("momentum: initial {p0:e}, unilateral {pf:e}, mirror {pg:e} after {} steps", free.clock.step);
    assert!(free.clock.step > 10);
    // The released foot rings and may touch the wall again (a push is allowed): within 1 %.
    assert!((pf - p0).abs() < 1e-2 * p0, "the unilateral wall held the cube: {pf} vs {p0}");
    assert!(pg < 0.97 * p0, "the mirror wall should hold the cube back: {pg} vs {p0}");
    // Measured 1.6e-3: releasing a pair is a jump of the force, the trapezoid wall account lags.
    assert!(free.energy_drift().abs() < 5e-3, "drift {}", free.energy_drift());
    let two = run_on_threads(&cube_leaving_the_wall(true), 2);
    assert_eq!(free.particles.x, two.particles.x);
    assert_eq!(free.particles.v, two.particles.v);
    assert_eq!(free.energy().total.to_bits(), two.energy().total.to_bits());
}

/// A contact at rest in pressure equilibrium (ideal gas, 8:1 density jump, equal particle
/// masses), far from any boundary: the exact answer is that nothing moves. With the
/// Colagrossi-Landrini form the light particles next to the interface stay within 25 % of their
/// density and 15 % of their sound speed over 6 steps; with the standard form they are blown off,
/// their continuity density collapses and the energy guard stops the run (docs/verification.md,
/// section 4).
fn contact_at_rest(form: &str) -> String {
    format!(
        r#"
name = "contact_at_rest"
end_time = 1.0
[sph]
form = "{form}"
smoothing = {{ scheme = "constant", factor = 1.5 }}
max_steps = 6
[[material]]
name = "dense"
eos = {{ type = "ideal_gas", gamma = 1.4, rho0 = 1.0 }}
[[material]]
name = "light"
eos = {{ type = "ideal_gas", gamma = 1.4, rho0 = 0.125 }}
[[body]]
name = "dense"
material = "dense"
shape = {{ type = "box", min = [-0.08, -0.08, -0.08], max = [0.08, 0.08, 0.0] }}
spacing = 0.01
internal_energy = 2.5e5
[[body]]
name = "light"
material = "light"
shape = {{ type = "box", min = [-0.08, -0.08, 0.0], max = [0.08, 0.08, 0.08] }}
spacing = 0.02
internal_energy = 2.0e6
"#
    )
}

/// `(largest |rho/0.125 - 1|, largest |v|)` of the light particles of the first layer at the
/// centre of the interface after 6 steps.
fn light_side_at_the_contact(form: &str) -> Option<(f64, f64)> {
    let mut s = solver(&contact_at_rest(form));
    // A run the energy guard stops has failed the test of the standard form.
    s.run(|_| true).ok()?;
    let p = &s.particles;
    let centre: Vec<usize> = p.body_ranges[1]
        .clone()
        .filter(|&i| p.x[i].x.abs() < 0.025 && p.x[i].y.abs() < 0.025 && p.x[i].z < 0.035)
        .collect();
    let z1 = centre.iter().map(|&i| p.x[i].z).fold(f64::INFINITY, f64::min);
    println!("{} light particles at the centre of the interface, first layer z = {z1}", centre.len());
    assert!(!centre.is_empty());
    let drho = centre.iter().map(|&i| (p.rho[i] / 0.125 - 1.0).abs()).fold(0.0, f64::max);
    let v = centre.iter().map(|&i| p.v[i].norm()).fold(0.0, f64::max);
    Some((drho, v))
}

#[test]
fn the_colagrossi_landrini_form_keeps_a_density_contact_at_rest() {
    let (drho, v) = light_side_at_the_contact("colagrossi_landrini").expect("stable");
    println!("Colagrossi-Landrini: light side at the contact |drho/rho| {drho:.3e}, |v| {v:.3e} m/s");
    // The light gas's sound speed is 1058 m/s. Measured: 0.155 and 95 m/s, the start-up transient
    // of the sharp jump between two lattices of different spacing.
    assert!(drho < 0.25 && v < 150.0, "Colagrossi-Landrini: |drho/rho| {drho}, |v| {v} m/s");
    // The standard form, same scene: the light side collapses and the energy guard stops the run.
    let standard = light_side_at_the_contact("standard");
    assert!(standard.is_none(), "the standard form should fail here: {standard:?}");
}

/// Every evolved field of two runs, bit for bit, and their neighbour lists.
fn assert_same_bits(a: &Solver, b: &Solver, what: &str) {
    assert_eq!(a.counters.rebuilds, b.counters.rebuilds, "{what}: rebuilds");
    assert_same_fields(a, b, what);
    assert_eq!(a.neighbour_list().to_csr(), b.neighbour_list().to_csr(), "{what}: neighbour lists");
}

/// Every evolved field of two runs, bit for bit (their neighbour lists may differ).
fn assert_same_fields(a: &Solver, b: &Solver, what: &str) {
    assert_eq!(a.clock.step, b.clock.step, "{what}: steps");
    assert_eq!(a.counters.pair_interactions, b.counters.pair_interactions, "{what}: pair interactions");
    let (pa, pb) = (&a.particles, &b.particles);
    assert_eq!(pa.n_real, pb.n_real, "{what}: particles");
    let bits = |v: &sph_core::math::Vec3| [v.x.to_bits(), v.y.to_bits(), v.z.to_bits()];
    for i in 0..pa.n_real {
        assert_eq!(bits(&pa.x[i]), bits(&pb.x[i]), "{what}: position of {i}");
        assert_eq!(bits(&pa.v[i]), bits(&pb.v[i]), "{what}: velocity of {i}");
        assert_eq!(pa.e[i].to_bits(), pb.e[i].to_bits(), "{what}: energy of {i}");
        assert_eq!(pa.rho[i].to_bits(), pb.rho[i].to_bits(), "{what}: density of {i}");
        assert_eq!(pa.h[i].to_bits(), pb.h[i].to_bits(), "{what}: h of {i}");
    }
    // Real particles only: the ghosts (their parents' mirror images) are made for the particles
    // near a wall at each rebuild, so their number depends on the skin.
    assert_eq!(
        pa.s.as_ref().map(|s| &s[..pa.n_real]),
        pb.s.as_ref().map(|s| &s[..pb.n_real]),
        "{what}: deviatoric stress"
    );
    assert_eq!(a.energy().total.to_bits(), b.energy().total.to_bits(), "{what}: total energy");
}

/// A named scene: the scenario builder and the `[sph]` lines to add.
type Scene = (&'static str, fn(&str) -> String, &'static str);

/// Scenes whose lists are rebuilt with a variable `h`: the bar on the wall (ghost rows, repulsive
/// particles, strength) with Benz `h`, and the two-body collision with Monaghan-Lattanzio `h` and
/// summation density.
const VARIABLE_H_SCENES: [Scene; 2] = [
    ("bar, benz h", common::bar_on_wall, "smoothing = { scheme = \"benz\", factor = 1.5 }"),
    (
        "collision, ML h",
        common::collision,
        "density = \"summation\"\nsmoothing = { scheme = \"monaghan_lattanzio\", factor = 1.3 }",
    ),
];

/// The Verlet skin sets only when the lists are rebuilt and how long they are, never a result:
/// rows are kept in ascending index and the pass skips listed pairs outside the support, so runs
/// with a thin and a wide skin give the same bits (ghosts, repulsive particles, strength, Benz
/// `h`; the two-body collision with Monaghan-Lattanzio `h` and summation density).
#[test]
fn the_verlet_skin_changes_no_bit() {
    for (name, scene, extra) in VARIABLE_H_SCENES {
        let thin = run_on_threads(&scene(&format!("{extra}\nneighbour_skin = 0.02")), 2);
        let wide = run_on_threads(&scene(&format!("{extra}\nneighbour_skin = 0.8")), 2);
        assert!(thin.clock.step > 20, "{name}: too few steps ({})", thin.clock.step);
        assert!(
            thin.counters.rebuilds > 2 * wide.counters.rebuilds.max(1),
            "{name}: the skins should rebuild at different times ({} and {} rebuilds)",
            thin.counters.rebuilds,
            wide.counters.rebuilds
        );
        assert!(wide.neighbour_list().pairs() > thin.neighbour_list().pairs(), "{name}: lists of equal length");
        assert_same_fields(&thin, &wide, &format!("{name}, skin 0.02 against 0.8"));
    }
}

/// `[sph] neighbour_search = "kd_tree"` (kiddo's kd-tree) lists the same neighbours as the default
/// cell grid, so a run gives the same bits with either, on 1 and 2 threads: the bar on the wall
/// (ghost rows, repulsive particles, strength) with constant and with Benz variable `h`, and the
/// two-body collision with Monaghan-Lattanzio `h`.
#[test]
fn kd_tree_and_cell_grid_give_identical_bits() {
    use sph_core::scenario::NeighbourSearch;
    let constant_h: Scene = ("bar", common::bar_on_wall, "");
    for (name, scene, extra) in std::iter::once(constant_h).chain(VARIABLE_H_SCENES) {
        let grid = run_on_threads(&scene(&format!("{extra}\nneighbour_search = \"cell_grid\"")), 1);
        assert_eq!(grid.scenario.neighbour_search, NeighbourSearch::CellGrid);
        assert!(grid.counters.rebuilds > 1, "{name}: the lists were never rebuilt ({})", grid.counters.rebuilds);
        assert!(grid.clock.step > 20, "{name}: too few steps ({})", grid.clock.step);
        for threads in [1, 2] {
            let kd = run_on_threads(&scene(&format!("{extra}\nneighbour_search = \"kd_tree\"")), threads);
            assert_eq!(kd.scenario.neighbour_search, NeighbourSearch::KdTree);
            assert_same_bits(&grid, &kd, &format!("{name}, kd_tree on {threads} threads"));
        }
    }
}

/// An aluminium bar in two halves (boxes of 4 x 4 x 10 particles at 0.5 mm) that move apart along
/// z at `v` each: the halves are one body of material (same material, in contact), so the plane
/// between them goes into tension `p = -rho0 c0 v` at once (1.5 GPa at 100 m/s). Mie-Grueneisen
/// Al 2024 (Steinberg 1996) with elastic-perfectly-plastic strength, the given damage table.
fn pulled_bar(damage: &str, v: f64, end_time: f64) -> String {
    format!(
        r#"
name = "pulled_bar"
end_time = {end_time:e}
[sph]
viscosity = {{ alpha = 1.0, beta = 1.0 }}
smoothing = {{ scheme = "constant", factor = 1.3 }}
time_step = {{ scheme = "constant", dt = 1e-8 }}
[[material]]
name = "al"
eos = {{ type = "mie_gruneisen", rho0 = 2785.0, c0 = 5328.0, s = 1.338, gamma0 = 2.0 }}
strength = {{ type = "elastic_perfectly_plastic", shear_modulus = 28.6e9, yield_stress = 300e6 }}
{damage}
[[body]]
name = "lower"
material = "al"
shape = {{ type = "box", min = [0.0, 0.0, -5e-3], max = [2e-3, 2e-3, 0.0] }}
spacing = 0.5e-3
velocity = [0.0, 0.0, {down:e}]
[[body]]
name = "upper"
material = "al"
shape = {{ type = "box", min = [0.0, 0.0, 0.0], max = [2e-3, 2e-3, 5e-3] }}
spacing = 0.5e-3
velocity = [0.0, 0.0, {v:e}]
"#,
        down = -v
    )
}

/// The damage tables the tests below run: each model alone, and two together.
const DAMAGE_MODELS: [&str; 4] = [
    "damage = { type = \"pressure_cut_off\", spall_strength = 0.5e9 }",
    "damage = { type = \"johnson_cook\", d1 = 0.13, d2 = 0.13, d3 = -1.5, d4 = 0.011 }",
    "damage = { type = \"grady_kipp\", k = 1.25e26, m = 6.0, seed = 3 }",
    "damage = [{ type = \"johnson_cook\", d1 = 0.13, d2 = 0.13, d3 = -1.5 }, { type = \"pressure_cut_off\", spall_strength = 0.5e9 }]",
];

/// Undisturbed material never fails: a bar at rest, 1000 steps, with each damage model, keeps
/// D = 0 everywhere (the defect this guards against: a cut-off at p <= 0 failed every particle at
/// rest, where the pressure is exactly 0).
#[test]
fn no_damage_model_fails_material_at_rest() {
    for model in DAMAGE_MODELS {
        let mut s = solver(&pulled_bar(model, 0.0, 1e-5));
        assert!(s.plan.stages.contains(&Stage::Damage), "{model}: the plan has no damage stage");
        s.run(|_| true).expect("stable");
        assert_eq!(s.clock.step, 1000, "{model}");
        let d = s.particles.damage.as_ref().expect("damage allocated");
        assert!(d.iter().all(|&d| d == 0.0), "{model}: material at rest was damaged");
    }
}

/// Each damage model acts: pulled apart at 100 m/s, the bar fails (D = 1) in the plane between
/// its halves and nowhere else (Grady-Kipp, whose cracks take about 0.5 us to grow while its
/// weakest flaws open at 150 MPa, lets the ringing bar fail elsewhere too, but less). With the cut-off the failed plane carries
/// no tension, so the halves separate: their gap grows, while the same bar without a damage model
/// holds together.
#[test]
fn each_damage_model_fails_the_bar_in_the_plane_between_its_halves() {
    let gap = |s: &Solver| {
        let p = &s.particles;
        let lo = p.body_ranges[0].clone().map(|i| p.x[i].z).fold(f64::MIN, f64::max);
        let hi = p.body_ranges[1].clone().map(|i| p.x[i].z).fold(f64::MAX, f64::min);
        hi - lo
    };
    let mut intact = solver(&pulled_bar("", 100.0, 3e-6));
    intact.run(|_| true).expect("stable");
    let intact_gap = gap(&intact);
    assert!(intact.particles.damage.is_none());
    for model in DAMAGE_MODELS {
        let mut s = solver(&pulled_bar(model, 100.0, 3e-6));
        s.run(|_| true).expect("stable");
        let p = &s.particles;
        let d = p.damage.as_ref().unwrap();
        let central = (0..p.n_real).filter(|&i| p.x[i].z.abs() < 1e-3).map(|i| d[i]).fold(0.0, f64::max);
        let ends = (0..p.n_real).filter(|&i| p.x[i].z.abs() > 4e-3).map(|i| d[i]).fold(0.0, f64::max);
        let far_failed = (0..p.n_real).filter(|&i| d[i] >= 1.0 && p.x[i].z.abs() > 1.5e-3).count();
        println!(
            "{model}: max D central {central:.3}, at the ends {ends:.3}, gap {:.3e} m (intact {intact_gap:.3e} m)",
            gap(&s)
        );
        assert!(central >= 1.0, "{model}: central D {central}");
        if model.contains("grady_kipp") {
            // Most damaged in the plane between the halves: mean D there over mean D elsewhere.
            let mean = |f: &dyn Fn(f64) -> bool| {
                let sel: Vec<f64> = (0..p.n_real).filter(|&i| f(p.x[i].z.abs())).map(|i| d[i]).collect();
                sel.iter().sum::<f64>() / sel.len() as f64
            };
            let (mid, rest) = (mean(&|z| z < 1e-3), mean(&|z| z > 1.5e-3));
            println!("  Grady-Kipp mean D: {mid:.3} between the halves, {rest:.3} elsewhere");
            assert!(mid > 2.0 * rest, "{model}: mean D {mid} between the halves, {rest} elsewhere");
        } else {
            assert_eq!(far_failed, 0, "{model}: failed particles away from the plane between the halves");
            assert_eq!(ends, 0.0, "{model}: damage {ends} at the ends");
        }
        // Johnson-Cook (plastic strain) and Grady-Kipp (crack growth) fail gradually; the
        // cut-off fails at once, and must have let the halves go by the end.
        if model.contains("pressure_cut_off") {
            // Free halves would open the gap by 2 v t = 0.6 mm; ask for at least half of it.
            assert!(gap(&s) > intact_gap + 0.3e-3, "{model}: the failed plane still holds the halves together");
        }
    }
}

/// The CFL step counts only the shear stiffness the material still has: a Johnson-Cook cube
/// whose initial temperature is above its melting point (yield stress zero) takes the bulk
/// sound speed's step, longer than the same cube solid by `sqrt(1 + 4G/(3 rho0 c0^2))`, and so
/// does the solid cube once failed (D = 1).
#[test]
fn the_time_step_uses_the_shear_stiffness_left() {
    let cube = |t_initial: f64| {
        format!(
            r#"
name = "cube"
end_time = 1e-7
[sph]
time_step = {{ scheme = "cfl", courant = 0.3 }}
[[material]]
name = "al"
eos = {{ type = "mie_gruneisen", rho0 = 2785.0, c0 = 5328.0, s = 1.338, gamma0 = 2.0 }}
strength = {{ type = "johnson_cook", shear_modulus = 28.6e9, a = 300e6, b = 426e6, n = 0.34, c = 0.015, m = 1.0, t_melt = 775.0, t_room = 293.0, t_initial = {t_initial:e}, cv = 875.0 }}
[[body]]
name = "cube"
material = "al"
shape = {{ type = "box", min = [0.0, 0.0, 0.0], max = [2e-3, 2e-3, 2e-3] }}
spacing = 0.5e-3
"#
        )
    };
    let dt = |t0: f64| {
        let mut s = solver(&cube(t0));
        s.step().expect("stable");
        s.clock.dt_initial
    };
    let (solid, molten) = (dt(300.0), dt(900.0));
    let want = (1.0 + 4.0 * 28.6e9 / (3.0 * 2785.0 * 5328.0 * 5328.0_f64)).sqrt();
    assert!((molten / solid - want).abs() < 1e-3 * want, "molten/solid dt {} vs {want}", molten / solid);

    // Failed material (D = 1 set by hand on the solid cube with a cut-off) takes the same bulk step.
    let mut s = solver(
        &cube(300.0)
            .replace("cv = 875.0 }", "cv = 875.0 }\ndamage = { type = \"pressure_cut_off\", spall_strength = 1e9 }"),
    );
    s.particles.damage.as_mut().expect("damage allocated").fill(1.0);
    s.step().expect("stable");
    assert!((s.clock.dt_initial / solid - want).abs() < 1e-3 * want, "failed/solid dt {}", s.clock.dt_initial / solid);
}

/// The step runs the plan: every stage the plan lists executes, in the printed order, and only
/// those, for scenes that exercise every optional stage.
#[test]
fn the_printed_plan_is_the_executed_order() {
    for text in [
        common::bar_on_wall(""),
        common::bar_on_wall("smoothing = { scheme = \"benz\", factor = 1.2 }"),
        common::bar_on_wall("artificial_stress = { epsilon = 0.3, exponent = 4 }"),
        common::collision("density = \"summation\"\nsmoothing = { scheme = \"monaghan_lattanzio\", factor = 1.3 }"),
        common::collision(
            "smoothing = { scheme = \"monaghan_lattanzio\", factor = 1.3 }\nheat = { g1 = 0.1, g2 = 1.0 }",
        ),
    ] {
        let mut s = solver(&text);
        // The initial evaluation runs the plan's evaluation stages.
        assert_eq!(s.executed_stages(), &s.plan.stages[s.plan.evaluation_range()]);
        s.step().expect("stable");
        assert_eq!(s.executed_stages(), &s.plan.stages[..]);
        // The printed plan numbers the same stages in the same order.
        let printed: Vec<String> = (s.plan.to_string().lines())
            .skip_while(|l| *l != "stages:")
            .skip(1)
            .map(|l| l.split_whitespace().nth(1).unwrap_or("").to_string())
            .collect();
        let executed: Vec<&str> = s.executed_stages().iter().map(|st| st.name()).collect();
        assert_eq!(printed, executed);
    }
}

/// A stage the plan leaves out does not run: without the health check an energy gained from
/// nowhere goes through, without the EOS the pressure is never evaluated, without the repulsive wall the bar
/// falls through it.
#[test]
fn a_stage_left_out_of_the_plan_does_not_run() {
    let mut s = solver(&common::bar_on_wall(""));
    s.particles.e[0] += 1e7;
    assert_eq!(s.step().unwrap_err().quantity, "total_energy", "the health check should stop it");
    let mut s = solver(&common::bar_on_wall(""));
    s.plan.stages.retain(|st| *st != Stage::HealthCheck);
    s.particles.e[0] += 1e7;
    s.step().expect("no health check, no failure");
    assert!(!s.executed_stages().contains(&Stage::HealthCheck));

    let mut s = solver(&common::bar_on_wall(""));
    s.plan.stages.retain(|st| *st != Stage::Eos);
    s.particles.p.iter_mut().for_each(|p| *p = 1234.5);
    s.step().expect("stable");
    assert!(s.particles.p[..s.n_particles()].iter().all(|&p| p == 1234.5), "the EOS ran");

    let run_min_z = |drop_wall: bool| {
        let mut s = solver(&common::bar_on_wall(""));
        if drop_wall {
            s.plan.stages.retain(|st| *st != Stage::RepulsiveWall);
        }
        s.run(|_| true).expect("stable");
        (0..s.n_particles()).map(|i| s.particles.x[i].z).fold(f64::INFINITY, f64::min)
    };
    assert!(run_min_z(true) < run_min_z(false), "the repulsive wall acted without its stage");
}

#[path = "../../examples/custom_eos.rs"]
#[allow(dead_code)]
mod custom_eos;

/// A user's EOS and strength law defined outside the crate (examples/custom_eos.rs) drive the
/// unchanged solver: the sound speed at rest is the user's `sqrt(K0/rho0)`, not the placeholder
/// Mie-Grueneisen `c0`; the pressure of the evaluation is the user's; the yield stress is the
/// user's (no particle's von Mises stress above `Y0 + H eps_p`, and it is above the placeholder's
/// yield stress somewhere); the temperature field is the model's `T0 + e/C_v`.
#[test]
fn a_user_eos_and_strength_law_run_through_the_solver() {
    use std::sync::atomic::Ordering;
    let (eos, strength) = custom_eos::models();
    let (k0, rho0, n) = (eos.k0, eos.rho0, eos.n);
    let (y0, hardening, t0, cv) = (strength.y0, strength.hardening, strength.t0, strength.cv);
    let calls = eos.calls.clone();
    let sc = parse_scenario(custom_eos::SCENE, "custom.toml").unwrap();
    let mut s = Solver::new(custom_eos::with_user_models(sc, eos, strength));
    let c_rest = (k0 / rho0).sqrt();
    assert!(s.particles.c[..s.n_particles()].iter().all(|&c| c == c_rest), "the sound speed is not the user's");
    assert!(calls.load(Ordering::Relaxed) > 0);
    s.run(|_| true).expect("stable");
    assert!(s.clock.step > 10);
    let p = &s.particles;
    let (eps, seff, t) = (p.eps_p.as_ref().unwrap(), p.sigma_eff.as_ref().unwrap(), p.temperature.as_ref().unwrap());
    let mut above_placeholder = false;
    for i in 0..s.n_particles() {
        assert!(seff[i] <= (y0 + hardening * eps[i]) * (1.0 + 1e-12), "particle {i} above the user's yield");
        above_placeholder |= seff[i] > 90e6;
        assert_eq!(t[i], t0 + p.e[i] / cv, "particle {i}: temperature not the model's");
    }
    assert!(above_placeholder, "the placeholder's yield stress held");
    assert!(s.energy().plastic_work > 0.0);
    // The pressure the last evaluation used is the user's at some density: invert it.
    let rho_of = |pr: f64| rho0 * (pr * n / k0 + 1.0).powf(1.0 / n);
    assert!((0..s.n_particles()).any(|i| (rho_of(p.p[i]) - rho0).abs() > 1.0), "no compression seen");
    let c_expect = |i: usize| (k0 / rho0 * (rho_of(p.p[i]) / rho0).powf(n - 1.0)).sqrt();
    for i in 0..s.n_particles() {
        assert!((p.c[i] - c_expect(i)).abs() < 1e-6 * c_expect(i), "particle {i}: c is not Murnaghan's");
    }
}

/// A damage law defined outside the crate drives the particles' damage through the damage stage.
#[test]
fn a_user_damage_law_runs_in_the_damage_stage() {
    use sph_core::material::damage::{CustomDamage, DamageInput, DamageLaw, DamageModel};
    struct FailFirst;
    impl DamageLaw for FailFirst {
        fn update(&self, d: f64, input: &DamageInput) -> f64 {
            if input.particle == 0 {
                1.0
            } else {
                d
            }
        }
    }
    let mut sc = parse_scenario(&common::bar_on_wall(""), "test.toml").unwrap();
    sc.materials[0].damage.push(DamageModel::Custom(CustomDamage::new(FailFirst)));
    let mut s = Solver::new(sc);
    assert!(s.plan.stages.contains(&Stage::Damage));
    s.step().expect("stable");
    let d = s.particles.damage.as_ref().expect("a damage field");
    assert_eq!(d[0], 1.0);
    assert!(d[1..s.n_particles()].iter().all(|&d| d == 0.0));
    assert_eq!(s.particles.s.as_ref().unwrap()[0], sph_core::math::Sym3::ZERO, "failed material keeps shear");
}

/// The viscosity of the jump at the pairs' midpoints, van Leer-limited.
pub const RECONSTRUCTED_VISCOSITY: &str = "viscosity = { alpha = 1.0, beta = 1.0, reconstruction = \"van_leer\" }";

/// The Balsara-limited viscosity with the Morris-Monaghan switch (floor 0.1).
const SWITCHED_VISCOSITY: &str =
    "viscosity = { alpha = 1.0, beta = 1.0, balsara = true, switch = { type = \"morris_monaghan\", min = 0.1 } }";

/// The Morris-Monaghan switch acts, and only where it should: the multipliers start at their floor
/// 0.1, stay there in the part of the bar the impact has not reached (above 4 mm at 0.25 us, when
/// the elastic wave at about 5.9 km/s has travelled 1.5 mm from the wall, and the kernel's reach
/// of two smoothing lengths adds 1.2 mm: within 1e-4), rise in the compression
/// at the wall (above 0.12: there `div v ~ -v/(3 h) ~ -1.7e5 /s` against the decay rate
/// `l c/h ~ 1.2e6 /s`, an equilibrium near 0.2 that the front, passing in about `h/c`, leaves no
/// time to reach), and the viscous dissipation of the whole impact falls below half that of
/// the same viscosity without the switch. Fails if the multipliers are not evolved (they stay at
/// 0.1), not applied to `Pi_ij` (the dissipation does not fall), or driven by anything but
/// compression (the top rises).
#[test]
fn the_viscosity_switch_acts_where_the_material_is_compressed() {
    let mut plain = solver(&common::bar_on_wall("viscosity = { alpha = 1.0, beta = 1.0, balsara = true }"));
    let mut switched = solver(&common::bar_on_wall(SWITCHED_VISCOSITY));
    assert!(switched.plan.stages.contains(&Stage::ViscositySwitch));
    assert!(switched.plan.field_names().iter().any(|f| f == "viscosity_multiplier"));
    let floor = |s: &Solver| s.particles.viscosity_multiplier.clone().expect("allocated");
    assert!(floor(&switched).iter().all(|&m| m == 0.1));
    let mut highest: f64 = 0.0;
    while switched.clock.time < 0.25e-6 {
        switched.step().unwrap();
        highest = highest.max(floor(&switched).iter().cloned().fold(0.0, f64::max));
    }
    let (m, p) = (floor(&switched), &switched.particles);
    let top: Vec<f64> = (0..p.n_real).filter(|&i| p.x[i].z > 4e-3).map(|i| m[i]).collect();
    assert!(!top.is_empty());
    // Within 1e-4 of the floor: the discrete pass carries an exponentially small precursor two
    // smoothing lengths per step ahead of the wave (about 3e-7 here).
    assert!(top.iter().all(|&m| (m - 0.1).abs() < 1e-4), "undisturbed material: {top:?}");
    assert!(highest > 0.12, "the compression at the wall should raise the multiplier, got {highest}");
    assert!(m.iter().all(|&m| (0.1..=1.0).contains(&m)));
    plain.run(|_| true).unwrap();
    switched.run(|_| true).unwrap();
    let (vp, vs) = (plain.energy().viscous_dissipation, switched.energy().viscous_dissipation);
    println!("viscous dissipation: constant {vp:.4e} J, switched {vs:.4e} J; highest multiplier {highest:.3}");
    assert!(vs < 0.5 * vp, "viscous dissipation {vs} J with the switch, {vp} J without");
    assert!(switched.energy_drift().abs() < 5e-3, "drift {}", switched.energy_drift());
}

/// The viscous CFL condition is connected: with `viscous = true` the first step of the bar on
/// the wall is that of `h/(c_L + |v| + 1.2 (alpha c + beta h |div v|))`, at most
/// `(c_L + |v|)/(c_L + |v| + 1.2 alpha c)` of the plain CFL step (alpha = beta = 3 here: about a
/// third of it), and no shorter than a fifth of it. Fails if the key is ignored.
#[test]
fn the_viscous_cfl_condition_shortens_the_step_by_the_viscous_signal_speed() {
    let visc = "viscosity = { alpha = 3.0, beta = 3.0 }\n";
    let mut plain = solver(&common::bar_on_wall(&format!("{visc}time_step = {{ scheme = \"cfl\", courant = 0.3 }}")));
    let mut viscous = solver(&common::bar_on_wall(&format!(
        "{visc}time_step = {{ scheme = \"cfl\", courant = 0.3, viscous = true }}"
    )));
    plain.step().unwrap();
    viscous.step().unwrap();
    let (dt_plain, dt_viscous) = (plain.clock.dt_initial, viscous.clock.dt_initial);
    // The particle that sets the plain step: the bound of the ratio with its own speeds.
    let p = &plain.particles;
    let g = 80e9;
    let (c_l, c) = (p.c.iter().map(|&c| (c * c + 4.0 * g / (3.0 * 7890.0)).sqrt()).fold(0.0, f64::max), p.c[0]);
    let bound = (c_l + 300.0) / (c_l + 300.0 + 1.2 * 3.0 * c);
    println!(
        "dt plain {dt_plain:.4e} s, viscous {dt_viscous:.4e} s, ratio {:.4}, bound {bound:.4}",
        dt_viscous / dt_plain
    );
    assert!(dt_viscous <= dt_plain * bound * 1.05, "ratio {} above {bound}", dt_viscous / dt_plain);
    assert!(dt_viscous >= 0.2 * dt_plain, "ratio {}", dt_viscous / dt_plain);
}
