//! A run resumed from a checkpoint ends with the same bits as an uninterrupted one.

use crate::common;

use sph_core::plan::Stage;
use sph_core::scenario::parse_scenario;
use sph_core::solver::checkpoint::Checkpoint;
use sph_core::solver::Solver;

fn assert_same(a: &Solver, b: &Solver) {
    assert_eq!(a.clock.step, b.clock.step);
    assert_eq!(a.clock.time.to_bits(), b.clock.time.to_bits());
    assert_eq!(a.particles, b.particles);
    assert_eq!(a.history, b.history);
    assert_eq!(a.probes, b.probes);
    assert_eq!(a.counters.pair_interactions, b.counters.pair_interactions);
    assert_eq!(a.energy().total.to_bits(), b.energy().total.to_bits());
}

/// A probe on the last two layers of the bar of `common::bar_on_wall`.
const PROBE: &str = r#"
[[probe]]
name = "top"
body = "bar"
region = { type = "box", min = [-2e-3, -2e-3, 4e-3], max = [2e-3, 2e-3, 5e-3] }
"#;

#[test]
fn resume_gives_the_same_bits_as_an_uninterrupted_run() {
    for text in [
        // With a velocity probe on the bar's upper end: its records go through the checkpoint.
        common::bar_on_wall("viscosity = { alpha = 1.0, beta = 1.0, balsara = true }\nheat = { g1 = 0.1, g2 = 1.0 }")
            + PROBE,
        common::collision("smoothing = { scheme = \"benz\", factor = 1.5 }\ndensity = \"continuity\""),
        common::bar_on_wall("density = \"summation\"\nsmoothing = { scheme = \"monaghan_lattanzio\", factor = 1.2 }"),
        damaged_collision(),
        // Wall friction (stateless, but its wall goes through the checkpoint with its coefficient).
        common::bar_on_wall("").replace("repulsive = { r0 = 0.25e-3 }", "repulsive = { r0 = 0.25e-3 }\nfriction = 0.2"),
        // The corrected kernel gradient (a transient of each evaluation, recomputed on the resume),
        // with mirror ghosts.
        common::bar_on_wall("kernel_gradient = \"corrected\""),
        // XSPH (a transient of each step, recomputed on the resume), with mirror ghosts.
        common::bar_on_wall("xsph = 0.5"),
        // The limited reconstruction's lagged velocity gradients are state, mirrored on the ghosts.
        common::bar_on_wall("viscosity = { alpha = 1.0, beta = 1.0, reconstruction = \"van_leer\" }"),
        // The Morris-Monaghan multipliers are state: they go through the checkpoint.
        common::collision(
            "viscosity = { alpha = 1.0, beta = 1.0, switch = { type = \"morris_monaghan\", min = 0.05, decay = 0.15 } }",
        ),
    ] {
        let sc = parse_scenario(&text, "restart.toml").unwrap();
        let mut whole = Solver::new(sc.clone());
        whole.run(|_| true).unwrap();

        let mut first = Solver::new(sc);
        let half = whole.clock.step / 2;
        while first.clock.step < half {
            first.step().unwrap();
        }
        let bytes = first.checkpoint().to_bytes();
        drop(first);
        let ck = Checkpoint::from_bytes(&bytes, "ck.bin").unwrap();
        assert_eq!(ck.step, half);
        let mut resumed = Solver::from_checkpoint(ck).unwrap();
        resumed.run(|_| true).unwrap();
        assert_same(&whole, &resumed);
        if let Some(d) = &whole.particles.damage {
            assert!(d.iter().any(|&d| d > 0.0), "the damage scene was not damaged before the restart");
        }
        if let Some(m) = &whole.particles.viscosity_multiplier {
            assert!(m.iter().any(|&m| m > 0.05), "the multipliers never left their floor");
        }
        if text.contains("friction") {
            assert!(resumed.plan.stages.contains(&Stage::WallFriction), "the restored wall lost its friction");
            let mut free = Solver::new(parse_scenario(&common::bar_on_wall(""), "free.toml").unwrap());
            free.run(|_| true).unwrap();
            assert!(free.particles.v != whole.particles.v, "the friction did not act on the bar");
        }
        if text.contains("[[probe]]") {
            // The records on both sides of the checkpoint: the start, the half and the end.
            assert!(whole.probes[0].records.len() > 3 && !whole.probes[0].members.is_empty());
            assert_eq!(sph_core::probe::probes_csv(&whole.probes), sph_core::probe::probes_csv(&resumed.probes));
        }
    }
}

/// The water drop on the aluminium plate with all three damage models on the plate (the
/// Grady-Kipp flaws are drawn again from their seed on the restart).
fn damaged_collision() -> String {
    let text = common::collision("");
    let strength = "yield_stress = 300e6 }";
    assert!(text.contains(strength));
    text.replacen(
        strength,
        "yield_stress = 300e6 }\ndamage = [{ type = \"johnson_cook\", d1 = 0.13, d2 = 0.13, d3 = -1.5 }, \
         { type = \"pressure_cut_off\", spall_strength = 0.5e9 }, { type = \"grady_kipp\", k = 1e28, m = 6.0 }]",
        1,
    )
}

#[test]
fn a_damaged_checkpoint_is_refused_with_a_message() {
    let sc = parse_scenario(&common::bar_on_wall(""), "restart.toml").unwrap();
    let s = Solver::new(sc);
    let bytes = s.checkpoint().to_bytes();
    let e = Checkpoint::from_bytes(&bytes[..bytes.len() / 2], "ck.bin").unwrap_err();
    assert_eq!(e.file, "ck.bin");
    assert!(e.message.contains("checkpoint"), "{e}");
}
