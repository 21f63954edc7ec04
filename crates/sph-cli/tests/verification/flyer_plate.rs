//! Section 1: symmetric flyer-plate impact: plateau pressure and shock speed against the Hugoniot.

use super::*;

// ---------------------------------------------------------------------------------------------
// 1. Symmetric flyer-plate impact

/// Plateau pressure and shock speed of a symmetric flyer-plate impact.
///
/// Scenario layout (checked): body 0 the flyer moving at `+v` along z, body 1 the target at rest,
/// same material (Mie-Grueneisen, no strength), a plane-strain slab as in the module docs.
/// Exact answer: `up = v/2`, `Us = c0 + s up`, `p = rho0 Us up`.
///
/// Measurement, in the centre band `|y| < 4 dx` of the target:
/// - shock position at each of 6 output times (`3/8 .. 8/8` of `end_time`): the z where the layer
///   mean of `v_z` crosses `up/2`, scanning from the undisturbed end; `Us` is the least-squares
///   slope of position against time;
/// - plateau pressure at `end_time`: the mean pressure of the band's particles whose layer lies at
///   least `3 h` ahead of the contact and at least `8 h` behind the shock position. With the
///   default viscosity (alpha = beta = 1) the SPH shock trails a decaying oscillation attached to
///   the front (+10% at 3 h behind the half-height point, -8% at 5.5 h, +2% at 8 h, below 1.5%
///   beyond 10 h, at 2 km/s); `8 h` keeps the mean clear of its first two lobes.
fn flyer_plate(file: &str) -> Vec<Check> {
    let mut s = load(file);
    let sc = &s.scenario;
    assert_eq!(sc.bodies.len(), 2, "{file}: flyer and target");
    assert!(sc.materials.iter().all(|m| m.strength.is_none()), "{file}: hydrodynamic case");
    let (rho0, c0, slope_s) = match &sc.materials[sc.bodies[1].material].eos {
        EosModel::MieGruneisen(m) => (m.rho0, m.c0, m.s),
        _ => panic!("{file}: Mie-Grueneisen target"),
    };
    assert_eq!(sc.bodies[0].material, sc.bodies[1].material, "{file}: symmetric impact");
    let v = sc.bodies[0].velocity.z;
    assert!(sc.bodies[1].velocity.norm() == 0.0 && v > 0.0, "{file}: flyer moving +z onto a target at rest");
    let up = 0.5 * v;
    let us = c0 + slope_s * up;
    let p_exact = rho0 * us * up;

    let dx = sc.bodies[1].spacing;
    let h = sc.smoothing.factor * dx;
    let tend = sc.end_time;
    let band = 4.0 * dx;
    // The lateral release from the free y faces runs at the sound speed of the shocked state: the
    // band plus the kernel support must stay clear of it.
    let (tmin, tmax) = box_of(&sc.bodies[1].shape);
    let half_width = 0.5 * (tmax.y - tmin.y);
    let rho_h = rho0 * us / (us - up);
    let (p_h, c_h) = sc.materials[sc.bodies[1].material].eos.eval(rho_h, 0.5 * up * up);
    assert!((p_h - p_exact).abs() < 1e-9 * p_exact, "{file}: the EOS reproduces its own Hugoniot");
    assert!(half_width - c_h * tend - 2.0 * h > band, "{file}: the slab is too narrow for end_time");
    assert!(tmax.z - tmin.z > us * tend + 4.0 * h, "{file}: the target is too short for end_time");

    let tr = s.particles.body_ranges[1].clone();
    let sel: Vec<usize> = tr.clone().filter(|&i| s.particles.x[i].y.abs() < band).collect();
    let z0: Vec<f64> = sel.iter().map(|&i| s.particles.x[i].z).collect();
    let (idx, n_layers) = layer_index(&z0, dx);
    let times: Vec<f64> = (3..=8).map(|k| tend * k as f64 / 8.0).collect();
    let snaps = run_with(&mut s, &times, |_| {});

    let mut t = Vec::new();
    let mut zs = Vec::new();
    for sn in &snaps {
        let l = layer_means(sn, &sel, &idx, n_layers);
        let pts: Vec<(f64, f64)> = l.iter().map(|e| (e.z, e.vz)).collect();
        let z = crossing_from_end(&pts, 0.5 * up).expect("a shock in the target");
        t.push(sn.t);
        zs.push(z);
    }
    let us_sph = slope(&t, &zs);

    let last = snaps.last().expect("snapshots");
    let l = layer_means(last, &sel, &idx, n_layers);
    let z_shock = *zs.last().expect("positions");
    let z_contact = l[0].z; // the target's first layer, next to the contact
    let plateau: Vec<&Layer> = l.iter().filter(|e| e.z > z_contact + 3.0 * h && e.z < z_shock - 8.0 * h).collect();
    assert!(plateau.len() >= 8, "{file}: only {} plateau layers; run longer", plateau.len());
    let w: f64 = plateau.iter().map(|e| e.n as f64).sum();
    let p_sph = plateau.iter().map(|e| e.p * e.n as f64).sum::<f64>() / w;
    let up_sph = plateau.iter().map(|e| e.vz * e.n as f64).sum::<f64>() / w;
    println!(
        "{file}: {} particles, {} steps; plateau over {} layers from z = {:.3} to {:.3} mm, shock at {:.3} mm, contact {:.3} mm",
        s.n_particles(),
        s.clock.step,
        plateau.len(),
        plateau[0].z * 1e3,
        plateau[plateau.len() - 1].z * 1e3,
        z_shock * 1e3,
        z_contact * 1e3
    );
    vec![
        Check::rel("plateau pressure", p_exact, p_sph, "Pa", 0.02),
        Check::rel("shock speed", us, us_sph, "m/s", 0.02),
        Check::rel("particle velocity (extra)", up, up_sph, "m/s", 0.02),
    ]
}

#[test]
fn flyer_plate_aluminium_1_km_s() {
    report("flyer_al_1kms", &flyer_plate("flyer_al_1kms.toml"));
}

#[test]
fn flyer_plate_aluminium_2_km_s() {
    report("flyer_al_2kms", &flyer_plate("flyer_al_2kms.toml"));
}

#[test]
fn flyer_plate_aluminium_4_km_s() {
    report("flyer_al_4kms", &flyer_plate("flyer_al_4kms.toml"));
}

#[test]
fn flyer_plate_aluminium_6_km_s() {
    report("flyer_al_6kms", &flyer_plate("flyer_al_6kms.toml"));
}

#[test]
fn flyer_plate_copper_500_m_s() {
    report("flyer_cu_500ms", &flyer_plate("flyer_cu_500ms.toml"));
}
