//! Hypervelocity impact (paper section 4) at a coarse resolution: the shipped normal-impact
//! scenario with the spacings doubled (about 3,200 particles) must run to 20 us stably, conserve
//! momentum and energy, and give rough measures of the right size. The paper-resolution figures are
//! in docs/impact.md (they take minutes, so they are not part of the suite).

use std::path::Path;
use std::process::Command;

fn coarse(angle_file: &str, out_name: &str) -> serde_json::Value {
    let repo = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let text = std::fs::read_to_string(repo.join(angle_file)).unwrap();
    let text = text
        .replace("spacing = 0.65e-3", "spacing = 1.3e-3")
        .replace("spacing = 0.625e-3", "spacing = 1.25e-3")
        // Keep one mean spacing between the sphere's lowest particles and the plate's top layer.
        .replace("center = [0.0, 0.0, 5.0e-3]", "center = [0.0, 0.0, 5.6e-3]");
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
    for line in csv.lines().skip(1) {
        let v: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
        assert!(v.iter().all(|x| x.is_finite()), "non-finite value in {line}");
        body_mass[v[1] as usize] += v[8];
    }
    s["body_mass"] = serde_json::json!(body_mass);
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

#[test]
fn coarse_normal_impact_is_stable_and_roughly_right() {
    let s = coarse("scenarios/impact/normal.toml", "normal");
    let m = &s["measures"];
    println!(
        "coarse normal impact: {} particles, {} steps, drift {:+.2e}, measures {m}",
        s["particles"],
        s["steps"],
        s["energy"]["relative_drift"].as_f64().unwrap_or(f64::NAN)
    );
    assert!((s["end_time"].as_f64().unwrap() - 20e-6).abs() < 1e-12);
    assert!(s["energy"]["relative_drift"].as_f64().unwrap().abs() < 0.03);
    // Momentum: only the sphere moves at the start, along -z.
    let pz = s["momentum_final"][2].as_f64().unwrap();
    // 280 sphere particles of 1.25 mm lattice cells at 6.18 km/s.
    let p0 = -6180.0 * 2790.0 * (1.25e-3_f64).powi(3) * 280.0;
    assert!(((pz - p0) / p0).abs() < 1e-9, "pz {pz} vs {p0}");
    assert!(s["momentum_final"][0].as_f64().unwrap().abs() < 1e-9 * p0.abs());
    assert_momentum_conserved(&s, [0.0, 0.0, -6180.0], 1e-9);
    let d = m["crater_diameter_mm"].as_array().unwrap();
    let (without, with) = (d[0].as_f64().unwrap(), d[1].as_f64().unwrap());
    assert!((15.0..45.0).contains(&without), "crater {without} mm");
    assert!(with <= without + 1e-9, "the lip can only narrow the opening");
    assert!(m["debris_length_mm"].as_f64().unwrap() > 40.0);
    assert!(m["debris_width_mm"].as_f64().unwrap() > 15.0);
    assert!(m["crater_aspect"].as_f64().unwrap() < 1.5, "a normal impact makes a round hole");
    assert!(m["reflected_fraction"].as_f64().unwrap() < 0.2);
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
    assert!(s["energy"]["relative_drift"].as_f64().unwrap().abs() < 0.03);
    assert!((s["end_time"].as_f64().unwrap() - 20e-6).abs() < 1e-12);
    assert_momentum_conserved(&s, [5969.422, 0.0, -1599.502], 1e-9);
    assert!(
        m["reflected_fraction"].as_f64().unwrap() > 0.5,
        "the paper: at 15 degrees most of the sphere is reflected"
    );
}
