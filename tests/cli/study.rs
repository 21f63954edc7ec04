//! `sph study`: a small study runs its cases (explicit, swept, with keys set and removed), writes
//! the report, the CSV and the plots, reuses unchanged cases, and refuses bad study files with the
//! file, line and key.

use std::path::{Path, PathBuf};
use std::process::Command;

fn sph() -> Command {
    Command::new(env!("CARGO_BIN_EXE_sph"))
}

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("sph-study-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

const BASE: &str = r#"
name = "small"
end_time = 2e-6
[sph]
time_step = { scheme = "constant", dt = 5e-8 }
[[material]]
name = "iron"
eos = { type = "mie_gruneisen", rho0 = 7890.0, c0 = 3630.0, s = 1.8, gamma0 = 1.81 }
strength = { type = "elastic_perfectly_plastic", shear_modulus = 80e9, yield_stress = 500e6 }
[[body]]
name = "bar"
material = "iron"
shape = { type = "cylinder", base = [0.0, 0.0, 0.0], axis = [0.0, 0.0, 1.0], radius = 1e-3, length = 4e-3 }
spacing = 0.5e-3
velocity = [0.0, 0.0, -200.0]
[[wall]]
type = "rigid_plane"
point = [0.0, 0.0, 0.0]
normal = [0.0, 0.0, 1.0]
[measures]
taylor = { body = "bar" }
"#;

const STUDY: &str = r#"
name = "small-study"
title = "A small study"
columns = ["length_ratio", "radius_ratio"]

[[group]]
name = "spacing"
base = "base.toml"
value_name = "spacing (mm)"
reference = { length_ratio = 0.9 }
finest = "fine"
[[group.case]]
label = "coarse"
value = 1.0
set = { "body.bar.spacing" = 1.0e-3 }
[[group.case]]
label = "medium"
value = 0.7
set = { "body.bar.spacing" = 0.7e-3 }
[[group.case]]
label = "fine"
value = 0.5

[[group]]
name = "kernel"
base = "base.toml"
sweep = { key = "sph.kernel", values = ["cubic_spline", "wendland_c2"] }

[[group]]
name = "no wall"
base = "base.toml"
[[group.case]]
label = "hydrodynamics only"
unset = ["material.iron.strength", "wall", "measures"]

[[plot]]
file = "cost.png"
title = "error against cost"
x = "wall_seconds"
y = ["vs_finest_length_ratio"]
groups = ["spacing"]
absolute = true
log_x = true
"#;

fn write_study(d: &Path, study: &str) -> PathBuf {
    std::fs::write(d.join("base.toml"), BASE).unwrap();
    let f = d.join("study.toml");
    std::fs::write(&f, study).unwrap();
    f
}

#[test]
fn a_study_writes_its_report_csv_and_plots_and_reuses_unchanged_cases() {
    let d = tmp("run");
    let f = write_study(&d, STUDY);
    let out = d.join("out");
    let run = || {
        sph().args(["study", f.to_str().unwrap(), "--out", out.to_str().unwrap(), "--threads", "1"]).output().unwrap()
    };
    let st = run();
    let err = String::from_utf8_lossy(&st.stderr);
    assert!(st.status.success(), "{err}");
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    for want in [
        "# A small study",
        "### spacing",
        "### kernel",
        "| wendland_c2 | ok |",
        "| hydrodynamics only | ok |",
        "L1/L0 error",
        "Observed order",
        "![error against cost](cost.png)",
    ] {
        assert!(report.contains(want), "report lacks `{want}`:\n{report}");
    }
    let csv = std::fs::read_to_string(out.join("results.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + 6, "{csv}");
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let rows: Vec<Vec<&str>> = csv.lines().skip(1).map(|l| l.split(',').collect()).collect();
    // The spacing changed the particle count: coarse < medium < fine.
    let particles: Vec<f64> = rows[..3].iter().map(|r| r[col("particles")].parse().unwrap()).collect();
    assert!(particles[0] < particles[1] && particles[1] < particles[2], "{particles:?}");
    // The error column is (L1/L0 - 0.9) / 0.9 of the same row.
    let lr: f64 = rows[0][col("length_ratio")].parse().unwrap();
    let e: f64 = rows[0][col("error_length_ratio")].parse().unwrap();
    assert!((e - (lr - 0.9) / 0.9).abs() < 1e-12);
    // The case without strength, wall or measures has no Taylor measure.
    assert_eq!(rows[5][col("length_ratio")], "");
    let png = std::fs::read(out.join("cost.png")).unwrap();
    assert_eq!(&png[1..4], b"PNG");
    let scenario = std::fs::read_to_string(out.join("spacing/coarse/scenario.toml")).unwrap();
    assert!(scenario.contains("spacing = 1.0e-3") || scenario.contains("spacing = 0.001"), "{scenario}");

    // Again: every case is reused, the report is the same but for its timings line.
    let st = run();
    let err = String::from_utf8_lossy(&st.stderr);
    assert!(st.status.success(), "{err}");
    assert_eq!(err.matches("reused").count(), 6, "{err}");
    let csv2 = std::fs::read_to_string(out.join("results.csv")).unwrap();
    assert_eq!(csv, csv2);
}

#[test]
fn bad_study_files_name_the_line_and_key_and_exit_2() {
    let d = tmp("bad");
    let cases: &[(&str, &str, &str)] = &[
        (STUDY.replacen("finest = \"fine\"", "finest = \"finer\"", 1).leak(), ":11:", "no case labelled `finer`"),
        (STUDY.replacen("value_name", "value_nam", 1).leak(), "value_nam", "did you mean `value_name`"),
        (
            STUDY.replacen("\"body.bar.spacing\" = 1.0e-3", "\"body.rod.spacing\" = 1.0e-3", 1).leak(),
            "group[0].case[0].label",
            "no entry of `body` is named `rod`",
        ),
        (
            STUDY.replacen("\"body.bar.spacing\" = 1.0e-3", "\"body.bar.spacing\" = -1.0e-3", 1).leak(),
            "body[0].spacing",
            "case spacing/coarse",
        ),
        (
            STUDY.replacen("base = \"base.toml\"", "base = \"missing.toml\"", 1).leak(),
            "group[0].base",
            "no scenario file",
        ),
        (STUDY.replacen("file = \"cost.png\"", "file = \"../cost.png\"", 1).leak(), "plot[0].file", "ending in .png"),
        (STUDY.replacen("label = \"medium\"", "label = \"coarse\"", 1).leak(), "appears twice", "group `spacing`"),
    ];
    for (k, (text, where_, what)) in cases.iter().enumerate() {
        let f = write_study(&d, text);
        let st = sph().args(["study", f.to_str().unwrap(), "--check"]).output().unwrap();
        let err = String::from_utf8_lossy(&st.stderr);
        assert_eq!(st.status.code(), Some(2), "case {k}: {err}");
        assert!(err.contains(where_) && err.contains(what), "case {k}: wanted `{where_}` and `{what}` in: {err}");
        assert!(!err.contains("panicked"), "case {k}: {err}");
    }
}

#[test]
fn the_studies_of_the_repository_are_valid() {
    for name in ["table3", "convergence", "knobs", "effects"] {
        let f = repo().join("studies").join(format!("{name}.toml"));
        let st = sph().args(["study", f.to_str().unwrap(), "--check"]).output().unwrap();
        assert!(st.status.success(), "{name}: {}", String::from_utf8_lossy(&st.stderr));
        let listing = String::from_utf8_lossy(&st.stdout);
        assert!(listing.contains("ok ("), "{listing}");
    }
}
