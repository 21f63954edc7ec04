//! Hypervelocity impact (paper section 4) at a coarse resolution: the shipped impact scenarios
//! at coarse spacings must run to 20 us stably with Johnson-Cook strength, Johnson-Cook
//! fracture and the Morris-Monaghan viscosity switch acting, conserve momentum and energy, and meet the experiment's crater and debris figures. The paper-resolution figures are
//! in docs/impact.md (they take minutes, so they are not part of the suite).

use std::path::Path;
use std::process::Command;

/// A coarse resolution of the impact scenes: the plate's and the sphere's spacings and the height
/// of the sphere's centre.
struct Level {
    plate: &'static str,
    sphere: &'static str,
    center: &'static str,
}

/// Twice the paper's spacing, the sphere lifted so that one mean spacing still separates its
/// lowest particles from the plate's top layer.
const TWICE: Level = Level { plate: "1.3e-3", sphere: "1.25e-3", center: "5.6e-3" };

/// The 0.919 mm level of the convergence study (`studies/impact_convergence.toml`, sqrt(2) times
/// the paper's spacing), the coarsest at which its crater and l/w lie near the finest levels'
/// (docs/impact.md#resolution-convergence; at 1.30 mm they are 4 mm and 0.18 away).
const STUDY_0919: Level = Level { plate: "0.919e-3", sphere: "0.88365e-3", center: "5.3019e-3" };

fn coarse(angle_file: &str, out_name: &str) -> serde_json::Value {
    coarse_with(angle_file, out_name, &TWICE, &[])
}

/// [`coarse`] at a given level with further text replacements in the scenario.
fn coarse_with(angle_file: &str, out_name: &str, level: &Level, edits: &[(&str, &str)]) -> serde_json::Value {
    let repo = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let mut text = std::fs::read_to_string(repo.join(angle_file)).unwrap();
    for (from, to) in edits {
        assert!(text.contains(from), "{angle_file}: no `{from}`");
        text = text.replace(from, to);
    }
    let text = text
        .replace("spacing = 0.65e-3", &format!("spacing = {}", level.plate))
        .replace("spacing = 0.625e-3", &format!("spacing = {}", level.sphere))
        .replace("center = [0.0, 0.0, 5.0e-3]", &format!("center = [0.0, 0.0, {}]", level.center));
    let dir = std::env::temp_dir().join(format!("sph-impact-{}-{out_name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let f = dir.join("coarse.toml");
    std::fs::write(&f, text).unwrap();
    let st = Command::new(env!("CARGO_BIN_EXE_sph"))
        .args(["run", f.to_str().unwrap(), "--out", dir.join("out").to_str().unwrap(), "--force", "--quiet"])
        .output()
        .unwrap();
    assert!(st.status.success(), "{}", String::from_utf8_lossy(&st.stderr));
    let mut s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("out/summary.json")).unwrap()).unwrap();
    // Every value of the final state is finite (the health check also checked every step), and
    // the mass of each body is read back for the momentum checks.
    let csv = std::fs::read_to_string(dir.join("out/particles.csv")).unwrap();
    let mut body_mass = [0.0f64; 2];
    let mut rows = Vec::new();
    for line in csv.lines().skip(1) {
        let v: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
        assert!(v.iter().all(|x| x.is_finite()), "non-finite value in {line}");
        body_mass[v[1] as usize] += v[8];
        rows.push(v);
    }
    s["body_mass"] = serde_json::json!(body_mass);
    s["rows"] = serde_json::json!(rows);
    s
}

/// The final momentum equals the projectile's initial one (only the sphere, body 1, moves at the
/// start; there is no wall), to `tol` of its magnitude.
fn assert_momentum_conserved(s: &serde_json::Value, v0: [f64; 3], tol: f64) {
    let m = s["body_mass"][1].as_f64().unwrap();
    let p0: Vec<f64> = v0.iter().map(|v| m * v).collect();
    let norm = p0.iter().map(|p| p * p).sum::<f64>().sqrt();
    for k in 0..3 {
        let p = s["momentum_final"][k].as_f64().unwrap();
        assert!((p - p0[k]).abs() <= tol * norm, "momentum component {k}: {p} vs {}", p0[k]);
    }
}

/// The normal impact at the study's 0.919 mm level (about 20,000 particles) on a plate widened to
/// 64 x 64 mm, so that plate material lies beyond two crater radii: Johnson-Cook strength acts
/// (plastic work reported and positive), the viscosity switch acts (the viscous dissipation is
/// half the constant viscosity's), Johnson-Cook fracture acts (part of the mass failed, the debris
/// in fragments), the plate beyond two crater radii from the axis is not failed, energy is
/// conserved within 1 %, and the crater and the debris cloud's l/w lie in the experiment's ranges
/// (27.5-34.5 mm, Hiermaier et al. 1997; l/w 1.25-1.50 around the experiment's 1.39). (The
/// paper-resolution figures, run by hand, are in docs/impact.md.) Without strength the plastic
/// work is zero; without fracture the debris holds together in tension (l/w 2.17 at twice the
/// paper's spacing, docs/impact.md); with the constant viscosity the crater is 27.4 mm at this
/// spacing on the 40 mm plate, below the range.
#[test]
fn coarse_normal_impact_meets_the_experiment_with_strength_and_fracture_acting() {
    let s = coarse_with(
        "scenarios/impact/normal.toml",
        "normal",
        &STUDY_0919,
        &[("[-20e-3, -20e-3, -4e-3]", "[-32e-3, -32e-3, -4e-3]"), ("[20e-3, 20e-3, 0.0]", "[32e-3, 32e-3, 0.0]")],
    );
    let m = &s["measures"];
    let drift = s["energy"]["relative_drift"].as_f64().unwrap();
    let work = s["energy"]["plastic_work_final"].as_f64().unwrap();
    let failed = s["damage"]["failed_mass_fraction"].as_f64().unwrap();
    println!("coarse normal impact: {} particles, {} steps, drift {drift:+.2e}, plastic work {work:.1} J, failed mass {failed:.3}, measures {m}", s["particles"], s["steps"]);
    assert!((s["end_time"].as_f64().unwrap() - 20e-6).abs() < 1e-12);
    assert!(drift.abs() < 0.01, "energy drift {drift}");
    assert_momentum_conserved(&s, [0.0, 0.0, -6180.0], 1e-9);
    // Strength acted: the sphere's kinetic energy is 28.3 kJ; the plastic work is of order 1 %.
    assert!(work > 50.0, "plastic work {work} J: Johnson-Cook strength did not act");
    assert!((0.05..0.95).contains(&failed), "failed mass fraction {failed}");
    // The Morris-Monaghan switch acted: outside the shocks the viscosity decays to 0.1 of alpha,
    // beta, so it dissipates 16 % of the initial energy at this spacing (4.4 kJ of 28.0), where
    // the constant alpha = beta = 2.5 dissipates 30 % (8.4 kJ on the 40 mm plate,
    // docs/impact.md#resolution-convergence).
    let viscous = s["energy"]["viscous_dissipation_final"].as_f64().unwrap();
    let e0 = s["energy"]["initial"].as_f64().unwrap();
    assert!(viscous > 0.0 && viscous < 0.23 * e0, "viscous dissipation {viscous} J of {e0} J: the switch did not act");
    let crater = m["crater_diameter_mm"][0].as_f64().unwrap();
    println!("crater of the plate material not failed: {} mm (reported, not asserted)", m["crater_diameter_intact_mm"]);
    assert!((27.5..=34.5).contains(&crater), "crater {crater} mm (experiment 27.5-34.5)");
    let ratio = m["debris_ratio"].as_f64().unwrap();
    assert!((1.25..=1.50).contains(&ratio), "debris l/w {ratio} (target 1.25-1.50)");
    assert!(m["crater_aspect"].as_f64().unwrap() < 1.5, "a normal impact makes a round hole");
    assert!(m["fragments"]["count"].as_u64().unwrap() > 10, "the debris is in fragments");
    // The plate beyond two crater radii from the axis (plate particles still within a spacing of
    // the plate's slab, -4 mm < z < 0, so that ejecta thrown out there do not count): never
    // failed. Its Johnson-Cook damage is the plastic strain the decaying shock leaves in the
    // plate (about 1.5 % at 30 mm), D = eps_p / eps_f: below 0.2, against 1 everywhere in a run
    // whose failure test fires at rest.
    let far = 2.0 * 0.5 * crater * 1e-3;
    let dx: f64 = STUDY_0919.plate.parse().unwrap();
    let (mut n_far, mut d_far) = (0, 0.0f64);
    for row in &s["rows"].as_array().unwrap()[..] {
        let v: Vec<f64> = row.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
        if v[1] == 0.0 && v[2].hypot(v[3]) > far && (-4e-3 - dx..dx).contains(&v[4]) {
            n_far += 1;
            d_far = d_far.max(v[16]);
        }
    }
    println!("plate beyond {:.1} mm: {n_far} particles, largest damage {d_far}", far * 1e3);
    assert!(n_far > 100, "too little plate beyond two crater radii ({n_far}) for the check");
    assert!(d_far < 0.2, "plate material beyond two crater radii was damaged to {d_far}");
}

#[test]
fn coarse_grazing_impact_reflects_most_of_the_sphere() {
    let s = coarse("scenarios/impact/oblique15.toml", "oblique15");
    let m = &s["measures"];
    println!(
        "coarse 15-degree impact: {} steps, drift {:+.2e}, measures {m}",
        s["steps"],
        s["energy"]["relative_drift"].as_f64().unwrap_or(f64::NAN)
    );
    assert!(s["energy"]["relative_drift"].as_f64().unwrap().abs() < 0.01);
    assert!((s["end_time"].as_f64().unwrap() - 20e-6).abs() < 1e-12);
    assert_momentum_conserved(&s, [5969.422, 0.0, -1599.502], 1e-9);
    assert!(s["energy"]["plastic_work_final"].as_f64().unwrap() > 10.0, "Johnson-Cook strength did not act");
    assert!(s["damage"]["failed_mass_fraction"].as_f64().unwrap() > 0.0, "Johnson-Cook fracture did not act");
    assert!(
        m["reflected_fraction"].as_f64().unwrap() > 0.5,
        "the paper: at 15 degrees most of the sphere is reflected"
    );
}
