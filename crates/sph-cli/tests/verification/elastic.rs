//! Sections 2 and 3: the longitudinal elastic wave speed; the elastic column hitting a rigid wall.

use super::*;

// ---------------------------------------------------------------------------------------------
// 2. Longitudinal elastic wave speed

/// Smoothed derivative of a sampled signal: `(f(t + w) - f(t - w)) / 2w` at every sample at
/// least `w` from both ends (linear interpolation between samples).
fn smoothed_rate(rec: &[(f64, f64)], w: f64) -> Vec<(f64, f64)> {
    let at = |t: f64| -> f64 {
        let k = rec.partition_point(|r| r.0 < t).clamp(1, rec.len() - 1);
        let (ta, fa) = rec[k - 1];
        let (tb, fb) = rec[k];
        fa + (fb - fa) * (t - ta) / (tb - ta)
    };
    let (t0, t1) = (rec[0].0, rec[rec.len() - 1].0);
    rec.iter()
        .filter(|r| r.0 - w >= t0 && r.0 + w <= t1)
        .map(|r| (r.0, (at(r.0 + w) - at(r.0 - w)) / (2.0 * w)))
        .collect()
}

/// Speed of the longitudinal elastic wave in one-dimensional strain.
///
/// Scenario layout (checked): body 0 a flyer moving at `+v` along z onto body 1, a target at rest,
/// same material (Mie-Grueneisen with strength, elastic throughout), the plane-strain slab of the
/// module docs. Exact: the front runs into the target at `c_L = sqrt((K + 4G/3)/rho0)`,
/// `K = rho0 c0^2` (the Mie-Grueneisen bulk modulus at the reference state), with the particle
/// velocity `v/2` behind it (equal impedances).
///
/// Measurement, in the centre band `|y| < 4 dx` of the target: the front position at each of 6
/// output times (`3/8 .. 8/8` of `end_time`), where the layer mean of `v_z` crosses `v/4` (half
/// the jump), scanning from the undisturbed end; the speed is the least-squares slope.
fn elastic_wave(file: &str) -> Vec<Check> {
    let mut s = load(file);
    let sc = &s.scenario;
    assert_eq!(sc.bodies.len(), 2, "{file}: flyer and target");
    assert_eq!(sc.bodies[0].material, sc.bodies[1].material, "{file}: one material");
    let (rho0, k, g) = elastic_constants(sc, 1);
    let cl = ((k + 4.0 * g / 3.0) / rho0).sqrt();
    let v = sc.bodies[0].velocity.z;
    assert!(sc.bodies[1].velocity.norm() == 0.0 && v > 0.0, "{file}: flyer moving +z onto a target at rest");
    // Elastic throughout: the 1D-strain von Mises stress 2 G eps = 2 G (v/2)/c_L stays below yield.
    if let Some(StrengthKind::ElasticPerfectlyPlastic(m)) = &sc.materials[sc.bodies[1].material].strength {
        assert!(2.0 * g * 0.5 * v / cl < 0.1 * m.yield_stress, "{file}: must stay elastic");
    } else {
        panic!("{file}: elastic-perfectly-plastic strength expected");
    }
    let dx = sc.bodies[1].spacing;
    let h = sc.smoothing.factor * dx;
    let tend = sc.end_time;
    let band = 4.0 * dx;
    let (tmin, tmax) = box_of(&sc.bodies[1].shape);
    assert!(0.5 * (tmax.y - tmin.y) - cl * tend - 2.0 * h > band, "{file}: the slab is too narrow for end_time");
    assert!(tmax.z - tmin.z > cl * tend + 4.0 * h, "{file}: the target is too short for end_time");

    let sel: Vec<usize> = s.particles.body_ranges[1].clone().filter(|&i| s.particles.x[i].y.abs() < band).collect();
    let z0: Vec<f64> = sel.iter().map(|&i| s.particles.x[i].z).collect();
    let (idx, n_layers) = layer_index(&z0, dx);
    let times: Vec<f64> = (3..=8).map(|k| tend * k as f64 / 8.0).collect();
    let snaps = run_with(&mut s, &times, |_| {});
    let mut t = Vec::new();
    let mut zs = Vec::new();
    for sn in &snaps {
        let l = layer_means(sn, &sel, &idx, n_layers);
        let pts: Vec<(f64, f64)> = l.iter().map(|e| (e.z, e.vz)).collect();
        zs.push(crossing_from_end(&pts, 0.25 * v).expect("a front in the target"));
        t.push(sn.t);
    }
    let c_sph = slope(&t, &zs);
    println!(
        "{file}: {} particles, {} steps; front at {:.3} mm at t = {:.4} us",
        s.n_particles(),
        s.clock.step,
        zs.last().expect("positions") * 1e3,
        t.last().expect("times") * 1e6
    );
    vec![Check::rel("longitudinal wave speed in 1D strain", cl, c_sph, "m/s", 0.02)]
}

#[test]
fn elastic_wave_speed_in_one_dimensional_strain() {
    report("elastic_wave_1d_strain", &elastic_wave("elastic_wave_1d_strain.toml"));
}

// ---------------------------------------------------------------------------------------------
// 3. Elastic column hitting the rigid wall

/// Elastic column hitting a rigid wall in 1D strain.
///
/// Scenario layout (checked): one body moving at `-v0` along z onto the wall `z = 0`, in the
/// square duct or the plane-strain slab of the module docs. Exact: contact time `2 L / c_L`,
/// `c_L = sqrt((K + 4G/3)/rho0)`, rebound at `+v0`.
///
/// Measurement on the whole duct, or on the slab's centre band `|y| < 4 dx`, whose momentum only
/// the wall changes (the release from the free y faces does not reach it before `end_time`,
/// checked): its mean velocity
/// `v(t)` after every step; the wall's deceleration `a(t) = dv/dt`, smoothed over
/// `+-0.02 (2L/c_L)`; the plateau `a0`, the least-squares slope of `v(t)` over the middle half of
/// the contact; the contact time, from `t = 0` (the column touches the wall at the start) to the
/// time `a(t)` falls through `a0/2` after the plateau (the half-height width of the force pulse);
/// the rebound speed, `v` at `end_time`, after the force has gone back to zero (checked).
fn column_on_wall(file: &str) -> Vec<Check> {
    let mut s = load(file);
    let sc = &s.scenario;
    assert_eq!(sc.bodies.len(), 1, "{file}: one column");
    let (rho0, k, g) = elastic_constants(sc, 0);
    let cl = ((k + 4.0 * g / 3.0) / rho0).sqrt();
    let v0 = -sc.bodies[0].velocity.z;
    assert!(v0 > 0.0, "{file}: the column moves towards the wall z = 0");
    let (bmin, bmax) = box_of(&sc.bodies[0].shape);
    assert!(bmin.z == 0.0, "{file}: the column starts on the wall");
    let length = bmax.z - bmin.z;
    let tc = 2.0 * length / cl;
    let dx = sc.bodies[0].spacing;
    let h = sc.smoothing.factor * dx;
    let band = 4.0 * dx;
    let tend = sc.end_time;
    assert!(tend > 1.2 * tc, "{file}: end_time must leave time after the rebound");
    let duct = in_duct(sc, bmin, bmax);
    if !duct {
        assert!(0.5 * (bmax.y - bmin.y) - cl * tend - 2.0 * h > band, "{file}: the slab is too narrow for end_time");
    }

    let sel: Vec<usize> = (0..s.n_particles()).filter(|&i| duct || s.particles.x[i].y.abs() < band).collect();
    let mut rec: Vec<(f64, f64)> = vec![(0.0, -v0)];
    run_with(&mut s, &[], |s| {
        let v = sel.iter().map(|&i| s.particles.v[i].z).sum::<f64>() / sel.len() as f64;
        rec.push((s.clock.time, v));
    });
    let mid: Vec<&(f64, f64)> = rec.iter().filter(|r| r.0 > 0.25 * tc && r.0 < 0.75 * tc).collect();
    let a0 = slope(&mid.iter().map(|r| r.0).collect::<Vec<_>>(), &mid.iter().map(|r| r.1).collect::<Vec<_>>());
    let force = smoothed_rate(&rec, 0.02 * tc);
    let k_end = force.iter().rposition(|f| f.1 > 0.5 * a0).expect("a force pulse");
    assert!(k_end + 1 < force.len(), "{file}: the force never fell below half its plateau");
    let (fa, fb) = (force[k_end], force[k_end + 1]);
    let t_contact = fa.0 + (fb.0 - fa.0) * (0.5 * a0 - fa.1) / (fb.1 - fa.1);
    let v_end = rec.last().expect("steps").1;
    let late: Vec<&(f64, f64)> = force.iter().filter(|f| f.0 > t_contact + 0.1 * tc).collect();
    let pull = late.iter().map(|f| -f.1).fold(0.0, f64::max);
    // Where the band's kinetic energy went: the centre-of-mass part and the vibration.
    let p = &s.particles;
    let m: f64 = sel.iter().map(|&i| p.m[i]).sum();
    let vc = sel.iter().map(|&i| p.m[i] * p.v[i]).fold(Vec3::zeros(), |a, b| a + b) / m;
    let ke_vib: f64 = sel.iter().map(|&i| 0.5 * p.m[i] * (p.v[i] - vc).norm_squared()).sum();
    let ke0 = 0.5 * m * v0 * v0;
    println!(
        "{file}: {} particles, {} steps; plateau deceleration {:.4e} m/s^2 (1D: c_L v0 / L = {:.4e}); after the pulse the wall pulls with up to {:.2} a0; band kinetic energy at the end: centre of mass {:.3}, vibration {:.3} of the initial",
        s.n_particles(),
        s.clock.step,
        a0,
        cl * v0 / length,
        pull / a0,
        0.5 * m * vc.norm_squared() / ke0,
        ke_vib / ke0
    );
    let checks =
        vec![Check::rel("contact time", tc, t_contact, "s", 0.03), Check::rel("rebound speed", v0, v_end, "m/s", 0.02)];
    report(file, &checks);
    assert!(!late.is_empty() && pull < 0.01 * a0, "{file}: the wall still pulls on the column after the contact");
    checks
}

/// The column in a square duct (whole cross-section measured), 240 particles along L, CFL 0.15
/// (without viscosity CFL 0.3 lets the total energy grow 10 % in 700 steps). The rebound error
/// falls with the spacing, -5.5 / -2.9 / -1.5 / -0.84 % at L = 30 / 60 / 120 / 240 dx, the
/// contact time -4.2 / -2.7 / -2.0 / -1.8 % (docs/verification.md, section 3). The rebound speed
/// is the column's centre-of-mass velocity after the force pulse (the wall is asserted not to
/// pull after it), the quantity the 1D theory gives.
#[test]
fn elastic_column_on_rigid_wall() {
    column_on_wall("elastic_column_wall.toml");
}
