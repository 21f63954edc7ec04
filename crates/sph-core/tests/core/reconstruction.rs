//! The viscosity's limited reconstruction (docs/physics.md#limited-reconstruction) in whole runs:
//! it acts, and the ghosts of a symmetry plane carry the mirrored velocity gradient.

use crate::common;
use crate::solver::RECONSTRUCTED_VISCOSITY;
use sph_core::math::Vec3;
use sph_core::scenario::{parse_scenario, parse_scenario_without_bodies, CustomParticles};
use sph_core::solver::Solver;

fn solver(text: &str) -> Solver {
    Solver::new(parse_scenario(text, "test.toml").expect("valid scenario"))
}

/// The limited reconstruction acts: the bar on the wall, the same but for it, dissipates less by
/// its viscosity (the smooth part of the flow is not damped: Frontiere, Raskin & Owen 2017) and
/// still conserves energy to the plain run's 5e-3; the plan lists the term. Fails when the option
/// does not reach the pass (the same dissipation) or the lagged gradient is never stored (no
/// reconstruction after the first evaluation: the same again).
#[test]
fn the_limited_reconstruction_damps_less_of_the_flow() {
    let mut plain = solver(&common::bar_on_wall("viscosity = { alpha = 1.0, beta = 1.0 }"));
    let mut limited = solver(&common::bar_on_wall(RECONSTRUCTED_VISCOSITY));
    assert!(limited.plan.pass_terms().iter().any(|(t, _)| t.contains("van Leer")));
    plain.run(|_| true).expect("stable");
    limited.run(|_| true).expect("stable");
    let (a, b) = (plain.energy().viscous_dissipation, limited.energy().viscous_dissipation);
    assert!(b < 0.9 * a && b > 0.0, "viscous dissipation {b:e} J with the reconstruction, {a:e} J without");
    let drift = limited.energy_drift().abs();
    assert!(drift < 5e-3, "energy drift {drift:e}");
}

/// An aluminium block `6 x 6 x 6` spacings in `x > 0` (and its mirror image in `x < 0` when
/// `mirrored`) in the smooth field `v = (k1 x z, 0, -k2 z + k3 x^2)`, symmetric about `x = 0`
/// and with shear across it (`dv_x/dz`, `dv_z/dx` odd in `x`), under the reconstructed viscosity;
/// without the image, a symmetry-plane ghost wall at `x = 0`.
fn block(mirrored: bool) -> Solver {
    let wall = "[[wall]]\ntype = \"rigid_plane\"\npoint = [0.0, 0.0, 0.0]\nnormal = [1.0, 0.0, 0.0]\nghosts = true\n";
    let text = format!(
        "name = \"block\"\nend_time = 1.0e-6\n[sph]\n{RECONSTRUCTED_VISCOSITY}\n[[material]]\nname = \"al\"\neos = {{ type = \"mie_gruneisen\", rho0 = 2790.0, c0 = 5350.0, s = 1.34, gamma0 = 2.0 }}\nstrength = {{ type = \"elastic_perfectly_plastic\", shear_modulus = 27.1e9, yield_stress = 300e6 }}\n{}",
        if mirrored { "" } else { wall }
    );
    let mut sc = parse_scenario_without_bodies(&text, "block.toml").expect("scenario");
    let dx = 0.5e-3;
    let mut x = Vec::new();
    for i in if mirrored { -6..6 } else { 0..6 } {
        for j in 0..6 {
            for k in 0..6 {
                x.push(Vec3::new(i as f64 + 0.5, j as f64, k as f64 - 2.5) * dx);
            }
        }
    }
    let v = x.iter().map(|p| Vec3::new(5e6 * p.x * p.z, 0.0, -1e4 * p.z + 3e6 * p.x * p.x)).collect();
    let n = x.len();
    sc.add_custom_body("block", "al", CustomParticles { x, v, volume: vec![dx * dx * dx; n] }).expect("body");
    Solver::new(sc)
}

/// A symmetry plane is the mirrored body: the half block on a ghost wall and the whole block
/// (both halves real) reach the same state in the half `x > 0`, to round-off (the sums run in
/// other orders), with the reconstruction acting across the plane. Fails when a ghost takes its
/// parent's velocity gradient unmirrored (`L` instead of `R L R^T`: the shear terms across the
/// plane change sign, and so does the limiter's verdict on those pairs).
#[test]
fn a_symmetry_plane_mirrors_the_reconstructions_gradient() {
    let (mut half, mut whole) = (block(false), block(true));
    assert!(half.particles.n_ghost() > 0);
    half.run(|_| true).expect("stable");
    whole.run(|_| true).expect("stable");
    assert!(half.clock.step > 20, "{} steps", half.clock.step);
    assert_eq!(half.clock.step, whole.clock.step);
    let (h, w) = (&half.particles, &whole.particles);
    let mut worst: f64 = 0.0;
    for i in 0..h.n_real {
        // The real half of the whole block, in the same order: rows 216.. are x > 0.
        let j = h.n_real + i;
        assert!((h.x[i] - w.x[j]).norm() < 1e-9, "position of {i}: {:?} against {:?}", h.x[i], w.x[j]);
        worst = worst.max((h.v[i] - w.v[j]).norm());
    }
    assert!(worst < 1e-8, "velocities differ by {worst:e} m/s");
    let moved: f64 = (0..h.n_real).map(|i| (h.v[i] - Vec3::zeros()).norm()).sum();
    assert!(moved > 1.0, "the block is at rest");
}
