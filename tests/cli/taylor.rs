//! Taylor-bar validation (paper section 3, Table 4): the two standard cases run to 60 us through
//! `sph run`, and their ratios must be at least as close to the experiment as the paper's SPH:
//! iron |L1/L0 - 0.780| <= 0.064 and |R1/R0 - 1.80| <= 0.10; copper |L1/L0 - 0.638| <= 0.058 and
//! |R1/R0 - 1.78| <= 0.10; energy drift <= 2%. A tighter band around our own reference figures
//! (measured with these scenario files, docs/validation.md) catches silent changes of the solver.

use std::path::Path;
use std::process::Command;

struct Case {
    file: &'static str,
    length: (f64, f64),
    radius: (f64, f64),
    ours: (f64, f64),
}

fn run(case: &Case) {
    let repo = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let out = std::env::temp_dir().join(format!("sph-taylor-{}-{}", std::process::id(), case.file.replace('/', "_")));
    let st = Command::new(env!("CARGO_BIN_EXE_sph"))
        .args(["run", repo.join(case.file).to_str().unwrap(), "--out", out.to_str().unwrap(), "--force", "--quiet"])
        .output()
        .unwrap();
    assert!(st.status.success(), "{}", String::from_utf8_lossy(&st.stderr));
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let l = s["measures"]["length_ratio"].as_f64().unwrap();
    let r = s["measures"]["radius_ratio"].as_f64().unwrap();
    let drift = s["energy"]["relative_drift"].as_f64().unwrap();
    println!(
        "{}: L1/L0 = {l:.4} (experiment {}), R1/R0 = {r:.4} (experiment {}), drift {drift:+.2e}, {} steps, {:.1} s, {:.3e} pairs/s",
        case.file, case.length.0, case.radius.0, s["steps"], s["wall_seconds"].as_f64().unwrap(), s["pair_interactions_per_second"].as_f64().unwrap()
    );
    assert!((s["end_time"].as_f64().unwrap() - 60e-6).abs() < 1e-12);
    assert!((l - case.length.0).abs() <= case.length.1, "{}: L1/L0 = {l}", case.file);
    assert!((r - case.radius.0).abs() <= case.radius.1, "{}: R1/R0 = {r}", case.file);
    assert!(drift.abs() <= 0.02, "{}: drift {drift}", case.file);
    assert!((l - case.ours.0).abs() <= 0.01, "{}: L1/L0 = {l} moved from the reference {}", case.file, case.ours.0);
    assert!((r - case.ours.1).abs() <= 0.03, "{}: R1/R0 = {r} moved from the reference {}", case.file, case.ours.1);
}

#[test]
fn iron_case_7_matches_the_experiment() {
    run(&Case {
        file: "scenarios/taylor/case07_iron.toml",
        length: (0.780, 0.064),
        radius: (1.80, 0.10),
        ours: (0.7476, 1.7587),
    });
}

#[test]
fn copper_case_14_matches_the_experiment() {
    run(&Case {
        file: "scenarios/taylor/case14_copper.toml",
        length: (0.638, 0.058),
        radius: (1.78, 0.10),
        ours: (0.6788, 1.8445),
    });
}
