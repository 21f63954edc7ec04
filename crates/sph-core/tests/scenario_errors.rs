//! Bad input gives a clear error naming the file, the line and the key; never a panic.

mod common;

use sph_core::scenario::parse_scenario;

/// Replace `from` by `to` in the small bar scenario and return the error.
fn error_for(from: &str, to: &str) -> sph_core::ConfigError {
    let good = common::bar_on_wall("");
    assert!(good.contains(from), "test setup: `{from}` not in the scenario");
    let bad = good.replacen(from, to, 1);
    parse_scenario(&bad, "bad.toml").expect_err("should be rejected")
}

fn line_of(text: &str, needle: &str) -> usize {
    text.lines().position(|l| l.contains(needle)).expect("needle present") + 1
}

#[test]
fn misspelt_key_names_its_line_and_suggests_the_right_one() {
    let e = error_for("shear_modulus = 80e9", "sheer_modulus = 80e9");
    let text = common::bar_on_wall("");
    assert_eq!(e.file, "bad.toml");
    assert_eq!(e.line, Some(line_of(&text, "shear_modulus")));
    assert_eq!(e.key.as_deref(), Some("material[0].strength.sheer_modulus"));
    assert!(e.message.contains("did you mean `shear_modulus`"), "{e}");
    assert!(e
        .to_string()
        .starts_with(&format!("bad.toml:{}: key `material[0].strength.sheer_modulus`", e.line.unwrap())));
}

#[test]
fn misspelt_key_in_a_table_header_section() {
    let text = "name = \"x\"\nend_time = 1e-6\n[sph]\nkernal = \"cubic_spline\"\n";
    let e = parse_scenario(text, "t.toml").unwrap_err();
    assert_eq!(e.line, Some(4));
    assert_eq!(e.key.as_deref(), Some("sph.kernal"));
    assert!(e.message.contains("did you mean `kernel`"), "{e}");
}

#[test]
fn unknown_variant_is_named() {
    let e = error_for("type = \"johnson_cook\"", "type = \"johnson_cok\"");
    assert!(e.message.contains("johnson_cok") && e.message.contains("did you mean `johnson_cook`"), "{e}");
    assert!(e.line.is_some());
}

#[test]
fn undefined_material_is_named_with_a_suggestion() {
    let e = error_for("material = \"iron\"", "material = \"irn\"");
    assert_eq!(e.key.as_deref(), Some("body[0].material"));
    assert_eq!(e.line, Some(line_of(&common::bar_on_wall(""), "material = \"iron\"")));
    assert!(e.message.contains("no material named `irn`") && e.message.contains("did you mean `iron`"), "{e}");
}

#[test]
fn non_physical_values_are_refused_with_their_key() {
    let cases = [
        ("rho0 = 7890.0", "rho0 = -7890.0", "material[0].eos.rho0"),
        ("spacing = 0.5e-3", "spacing = 0.0", "body[0].spacing"),
        ("end_time = 2e-6", "end_time = -1.0", "end_time"),
        ("radius = 1.5e-3", "radius = -1.5e-3", "body[0].shape.radius"),
        ("t_melt = 1811.15", "t_melt = 100.0", "material[0].strength.t_melt"),
        ("r0 = 0.25e-3", "r0 = 0.0", "wall[0].repulsive.r0"),
        ("normal = [0.0, 0.0, 1.0]", "normal = [0.0, 0.0, 0.0]", "wall[0].normal"),
        ("min_pressure = -600e6", "min_pressure = 600e6", "material[0].eos.min_pressure"),
    ];
    for (from, to, key) in cases {
        let e = error_for(from, to);
        assert_eq!(e.key.as_deref(), Some(key), "{e}");
        let line = line_of(&common::bar_on_wall("").replacen(from, to, 1), to);
        assert_eq!(e.line, Some(line), "{e}");
    }
}

#[test]
fn courant_number_outside_zero_one_is_refused() {
    for c in ["0.0", "1.0", "1.5", "-0.2"] {
        let text = common::bar_on_wall(&format!("time_step = {{ scheme = \"cfl\", courant = {c} }}"));
        let e = parse_scenario(&text, "t.toml").unwrap_err();
        assert_eq!(e.key.as_deref(), Some("sph.time_step.courant"), "{e}");
        assert!(e.message.contains("(0, 1)"), "{e}");
        assert_eq!(e.line, Some(line_of(&text, "courant")));
    }
}

#[test]
fn wrong_types_and_syntax_errors_have_lines() {
    let e = error_for("spacing = 0.5e-3", "spacing = \"fine\"");
    assert!(e.message.contains("invalid type"), "{e}");
    assert_eq!(e.line, Some(line_of(&common::bar_on_wall(""), "spacing")));
    let e = error_for("end_time = 2e-6", "end_time = = 2e-6");
    assert_eq!(e.line, Some(line_of(&common::bar_on_wall(""), "end_time")));
}

#[test]
fn a_spacing_that_would_make_too_many_particles_is_refused_before_allocating() {
    let e = error_for("spacing = 0.5e-3", "spacing = 1e-8");
    assert_eq!(e.key.as_deref(), Some("body[0].spacing"));
    assert!(e.message.contains("particles"), "{e}");
}

#[test]
fn a_wall_through_a_body_is_refused() {
    let e = error_for("point = [0.0, 0.0, 0.0]", "point = [0.0, 0.0, 2e-3]");
    assert_eq!(e.key.as_deref(), Some("wall[0].point"));
    assert!(e.message.contains("cuts through body `bar`"), "{e}");
}

#[test]
fn missing_required_key_is_named() {
    let e = error_for("spacing = 0.5e-3\n", "");
    assert!(e.message.contains("missing field `spacing`"), "{e}");
    assert!(e.key.as_deref().is_some_and(|k| k.ends_with("spacing")), "{e}");
}
