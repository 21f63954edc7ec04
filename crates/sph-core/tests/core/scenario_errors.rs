//! Bad input gives a clear error naming the file, the line and the key; never a panic.

use crate::common;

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
fn a_shape_far_too_thin_for_its_spacing_is_refused_before_allocating() {
    // The volume estimate (1e-12 m^3 / 1e-12) is one particle, but the lattice has at least one
    // layer per direction: 1 x 1e4 x 1e4 particles.
    let thin = "shape = { type = \"box\", min = [0.0, 0.0, 0.0], max = [1e-12, 1.0, 1.0] }\nspacing = 1e-4";
    let from = "shape = { type = \"cylinder\", base = [0.0, 0.0, 0.0], axis = [0.0, 0.0, 1.0], radius = 1.5e-3, length = 5e-3 }\nspacing = 0.5e-3";
    let e = error_for(from, thin);
    assert_eq!(e.key.as_deref(), Some("body[0].spacing"), "{e}");
    assert!(e.message.contains("particles"), "{e}");
}

#[test]
fn a_repulsive_patch_with_too_many_particles_is_refused() {
    let e = error_for("repulsive = { r0 = 0.25e-3 }", "repulsive = { r0 = 0.25e-3, spacing = 1e-8 }");
    assert_eq!(e.key.as_deref(), Some("wall[0].repulsive.spacing"), "{e}");
    assert!(e.message.contains("repulsive particles"), "{e}");
}

#[test]
fn a_direction_with_huge_or_tiny_components_is_normalised() {
    for normal in ["[0.0, 1e200, 1e300]", "[0.0, 0.0, 5e-324]"] {
        let text = common::bar_on_wall("").replacen("normal = [0.0, 0.0, 1.0]", &format!("normal = {normal}"), 1);
        let sc = parse_scenario(&text, "t.toml").unwrap_or_else(|e| panic!("{normal}: {e}"));
        let n = sc.walls[0].normal;
        assert!((n.norm() - 1.0).abs() < 1e-12 && n.z > 0.99, "{normal}: {n:?}");
    }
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

/// A corpus of malformed scenarios: replacements `(from, to, key, words)` in the small bar-on-wall
/// scenario (`common::bar_on_wall("")`), each refused by the reader with `key` named and a message
/// holding `words`. `schema::` checks that the JSON Schema refuses them too.
pub(crate) const MALFORMED: &[(&str, &str, &str, &str)] = &[
    ("name = \"small_bar\"", "name = \"\"", "name", "empty"),
    ("name = \"small_bar\"", "name = \"a/b\"", "name", "path separators"),
    ("end_time = 2e-6", "end_time = 0.0", "end_time", "positive"),
    ("end_time = 2e-6", "end_time = \"soon\"", "end_time", "invalid type"),
    ("end_time = 2e-6", "end_tme = 2e-6", "end_tme", "did you mean `end_time`"),
    ("[sph]", "[sph]\nkernel = \"gaussian\"", "sph.kernel", "gaussian"),
    ("[sph]", "[sph]\ndensity = \"sumation\"", "sph.density", "did you mean `summation`"),
    ("[sph]", "[sph]\nsmoothing = { scheme = \"benz\", factor = -1.0 }", "sph.smoothing.factor", "positive"),
    ("[sph]", "[sph]\nsmoothing = { scheme = \"benz\", max_ratio = 0.5 }", "sph.smoothing.max_ratio", "at least 1"),
    ("[sph]", "[sph]\nviscosity = { alpha = -1.0, beta = 1.0 }", "sph.viscosity.alpha", "zero or positive"),
    ("[sph]", "[sph]\ntime_step = { scheme = \"constant\", dt = 0.0 }", "sph.time_step.dt", "positive"),
    (
        "[sph]",
        "[sph]\nviscosity = { alpha = 1.0, beta = 1.0, switch = { type = \"morris_monaghan\", min = 1.0 } }",
        "sph.viscosity.switch.min",
        "[0, 1)",
    ),
    (
        "[sph]",
        "[sph]\nviscosity = { alpha = 1.0, beta = 1.0, switch = { type = \"morris_monaghan\", decay = 0.0 } }",
        "sph.viscosity.switch.decay",
        "positive",
    ),
    (
        "[sph]",
        "[sph]\nviscosity = { alpha = 1.0, beta = 1.0, switch = { type = \"cullen\" } }",
        "sph.viscosity.switch",
        "unknown variant",
    ),
    (
        "[sph]",
        "[sph]\nviscosity = { alpha = 0.0, beta = 0.0 }\ntime_step = { scheme = \"cfl\", viscous = true }",
        "sph.time_step.viscous",
        "viscosity is off",
    ),
    ("[sph]", "[sph]\nkernel_gradient = \"renormalised\"", "sph.kernel_gradient", "unknown variant"),
    ("[sph]", "[sph]\ntime_step = { scheme = \"constant\" }", "dt", "missing field `dt`"),
    ("[sph]", "[sph]\nheat = { g1 = 0.1 }", "g2", "missing field `g2`"),
    ("[sph]", "[sph]\nneighbour_skin = 5.0", "sph.neighbour_skin", "[0, 2]"),
    ("[sph]", "[sph]\nxsph = 1.5", "sph.xsph", "[0, 1]"),
    ("[sph]", "[sph]\nneighbour_search = \"kd-tree\"", "sph.neighbour_search", "did you mean `kd_tree`"),
    ("[sph]", "[sph]\nneighbour_search = \"octree\"", "sph.neighbour_search", "cell_grid"),
    ("[sph]", "[sph]\nneighbour_search = 3", "sph.neighbour_search", "wanted string"),
    ("[sph]", "[sph]\nneighbour_serch = \"kd_tree\"", "sph.neighbour_serch", "did you mean `neighbour_search`"),
    ("[sph]", "[sph]\nartificial_stress = { epsilon = 0.0 }", "sph.artificial_stress.epsilon", "positive"),
    (
        "[sph]",
        "[sph]\nartificial_stress = { epsilon = -0.3, exponent = 4 }",
        "sph.artificial_stress.epsilon",
        "positive",
    ),
    (
        "[sph]",
        "[sph]\nartificial_stress = { epsilon = 0.3, exponent = 0.5 }",
        "sph.artificial_stress.exponent",
        "at least 1",
    ),
    (
        "[sph]",
        "[sph]\nartificial_stress = { epsilon = 0.3, exponnt = 4 }",
        "sph.artificial_stress.exponnt",
        "did you mean `exponent`",
    ),
    ("length = 5e-3", "length = 5e-3, inner_radius = 1.5e-3", "body[0].shape.inner_radius", "smaller than radius"),
    ("length = 5e-3", "length = 5e-3, inner_radius = -1e-3", "body[0].shape.inner_radius", "zero or positive"),
    ("[sph]", "[sph]\nmax_particles = -3", "sph.max_particles", "invalid"),
    ("c0 = 3630.0", "c0 = 0.0", "material[0].eos.c0", "positive"),
    ("s = 1.8", "s = -1.8", "material[0].eos.s", "zero or positive"),
    ("type = \"mie_gruneisen\"", "type = \"mie_gruneissen\"", "material[0].eos", "did you mean `mie_gruneisen`"),
    ("cv = 452.0", "cv = 0.0", "material[0].strength.cv", "positive"),
    ("a = 175e6", "a = -175e6", "material[0].strength.a", "zero or positive"),
    ("m = 0.55", "m = 0.0", "material[0].strength.m", "positive"),
    ("n = 0.32, ", "", "n", "missing field `n`"),
    (", min_pressure = -600e6 }", " }\ntensile_failure = true", "material[0]", "unknown field `tensile_failure`"),
    (
        "cv = 452.0 }",
        "cv = 452.0 }\ndamage = { type = \"pressure_cut_off\", spall_strength = 1e9 }",
        "material[0].eos.min_pressure",
        "must not clamp its pressure",
    ),
    (
        ", min_pressure = -600e6 }",
        " }\ndamage = { type = \"pressure_cut_off\", spall_strength = -1e9 }",
        "material[0].damage.spall_strength",
        "positive",
    ),
    (
        ", min_pressure = -600e6 }",
        " }\ndamage = { type = \"pressure_cutoff\", spall_strength = 1e9 }",
        "material[0].damage",
        "did you mean `pressure_cut_off`",
    ),
    (
        ", min_pressure = -600e6 }",
        " }\ndamage = { type = \"grady_kipp\", k = 1e30, m = 9.0, sed = 3 }",
        "material[0].damage.sed",
        "did you mean `seed`",
    ),
    (
        ", min_pressure = -600e6 }",
        " }\ndamage = [{ type = \"johnson_cook\", d1 = 0.1, d2 = 0.1, d3 = -1.5 }, { type = \"johnson_cook\", d1 = 0.1, d2 = 0.1, d3 = -1.5 }]",
        "material[0].damage[1].type",
        "named twice",
    ),
    ("radius = 1.5e-3", "radius = 1e-9", "body[0].shape", "no particle"),
    ("length = 5e-3", "length = -5e-3", "body[0].shape.length", "positive"),
    ("axis = [0.0, 0.0, 1.0], radius", "axis = [0.0, 0.0, 0.0], radius", "body[0].shape.axis", "non-zero"),
    ("type = \"cylinder\"", "type = \"cone\"", "body[0].shape", "cone"),
    ("velocity = [0.0, 0.0, -300.0]", "velocity = [0.0, -300.0]", "body[0].velocity", "invalid length"),
    ("velocity = [0.0, 0.0, -300.0]", "velocity = [0.0, 0.0, -300.0, 1.0]", "body[0].velocity", "invalid length"),
    ("normal = [0.0, 0.0, 1.0]", "normal = [0.0, 0.0, 1.0, 0.0]", "wall[0].normal", "invalid length"),
    (
        "velocity = [0.0, 0.0, -300.0]",
        "velocity = [0.0, 0.0, -300.0]\ninternal_energy = -1.0",
        "body[0].internal_energy",
        "zero or positive",
    ),
    (
        "velocity = [0.0, 0.0, -300.0]",
        "velocity = [0.0, 0.0, -300.0]\nrotation = { axis = [0.0, 0.0, 0.0], degrees = 10.0 }",
        "body[0].rotation.axis",
        "non-zero",
    ),
    ("type = \"rigid_plane\"", "type = \"rigid_sphere\"", "wall[0].type", "rigid_sphere"),
    (
        "repulsive = { r0 = 0.25e-3 }",
        "repulsive = { r0 = 0.25e-3, n1 = 2, n2 = 4 }",
        "wall[0].repulsive.n1",
        "n1 > n2",
    ),
    ("repulsive = { r0 = 0.25e-3 }", "ghosts = false", "wall[0]", "does nothing"),
    (
        "repulsive = { r0 = 0.25e-3 }",
        "repulsive = { r0 = 0.25e-3 }\nfriction = -0.1",
        "wall[0].friction",
        "friction coefficient",
    ),
    ("taylor = { body = \"bar\" }", "taylor = { body = \"rod\" }", "measures.taylor.body", "no body named `rod`"),
    (
        "taylor = { body = \"bar\" }",
        "impact = { plate = \"bar\", projectile = \"bar\" }",
        "measures.impact.plate",
        "box",
    ),
];

/// Each case of the corpus of malformed scenarios must be refused with its key named and a line,
/// and the message must say what is wrong.
#[test]
fn corpus_of_malformed_scenarios() {
    let cases = MALFORMED;
    assert!(cases.len() >= 30);
    let good = common::bar_on_wall("");
    for (from, to, key, words) in cases {
        assert!(good.contains(from), "setup: `{from}` not in the scenario");
        let bad = good.replacen(from, to, 1);
        let e = parse_scenario(&bad, "corpus.toml").expect_err(&format!("`{to}` should be refused"));
        let text = e.to_string();
        assert!(e.key.as_deref().is_some_and(|k| k.contains(key)), "`{to}`: key {:?} should name {key}: {text}", e.key);
        assert!(e.line.is_some(), "`{to}`: no line: {text}");
        assert!(text.contains(words), "`{to}`: message lacks `{words}`: {text}");
        assert!(text.starts_with("corpus.toml:"), "{text}");
    }
}

/// `[sph] neighbour_search`: a bad value is refused with the file, its line, the key and the
/// closest variant; the two good values and the default resolve into the scenario.
#[test]
fn neighbour_search_is_parsed_and_a_bad_value_names_file_line_and_key() {
    use sph_core::scenario::NeighbourSearch;
    let text = common::bar_on_wall("neighbour_search = \"kdtree\"");
    let e = parse_scenario(&text, "search.toml").expect_err("`kdtree` is not a search");
    assert_eq!(e.file, "search.toml");
    assert_eq!(e.line, Some(line_of(&text, "neighbour_search")));
    assert_eq!(e.key.as_deref(), Some("sph.neighbour_search"));
    assert!(e.message.contains("did you mean `kd_tree`"), "{e}");
    assert!(e.to_string().starts_with(&format!("search.toml:{}: key `sph.neighbour_search`", e.line.unwrap())), "{e}");
    for (value, search) in [("cell_grid", NeighbourSearch::CellGrid), ("kd_tree", NeighbourSearch::KdTree)] {
        let text = common::bar_on_wall(&format!("neighbour_search = \"{value}\""));
        assert_eq!(parse_scenario(&text, "ok.toml").expect("valid").neighbour_search, search);
    }
    let default = parse_scenario(&common::bar_on_wall(""), "ok.toml").expect("valid");
    assert_eq!(default.neighbour_search, NeighbourSearch::CellGrid);
}

/// A spacing per axis `[dx, dy, dz]` is for boxes only, needs three positive numbers, and gives a
/// box lattice with cells of `dx dy dz` and the mean spacing `(dx dy dz)^(1/3)`.
#[test]
fn a_spacing_per_axis_is_checked() {
    // The bar is a cylinder: one spacing only.
    let e = error_for("spacing = 0.5e-3", "spacing = [0.5e-3, 0.5e-3, 0.25e-3]");
    assert_eq!(e.key.as_deref(), Some("body[0].spacing"), "{e}");
    assert!(e.message.contains("needs a box shape"), "{e}");
    assert_eq!(e.line, Some(line_of(&common::bar_on_wall(""), "spacing")));
    let cylinder = "shape = { type = \"cylinder\", base = [0.0, 0.0, 0.0], axis = [0.0, 0.0, 1.0], radius = 1.5e-3, length = 5e-3 }\nspacing = 0.5e-3";
    let cube = |spacing: &str| {
        format!(
            "shape = {{ type = \"box\", min = [-1e-3, -1e-3, 0.0], max = [1e-3, 1e-3, 4e-3] }}\nspacing = {spacing}"
        )
    };
    for (spacing, word) in
        [("[0.5e-3, -0.5e-3, 0.25e-3]", "positive"), ("[0.5e-3, 0.5e-3]", "3 spacings"), ("\"fine\"", "invalid type")]
    {
        let e = error_for(cylinder, &cube(spacing));
        assert!(e.message.contains(word), "{spacing}: {e}");
        assert_eq!(e.line, Some(line_of(&common::bar_on_wall(""), "spacing")), "{spacing}: {e}");
    }
    let good = common::bar_on_wall("").replacen(cylinder, &cube("[0.5e-3, 0.5e-3, 0.25e-3]"), 1);
    let sc = parse_scenario(&good, "box.toml").expect("a box with a spacing per axis");
    let b = &sc.bodies[0];
    assert_eq!(b.lattice_spacing, sph_core::math::Vec3::new(0.5e-3, 0.5e-3, 0.25e-3));
    assert!((b.spacing - (0.5e-3f64 * 0.5e-3 * 0.25e-3).cbrt()).abs() < 1e-15);
    let pts = b.lattice();
    assert_eq!(pts.len(), 4 * 4 * 16);
    let mut z: Vec<f64> = pts.iter().map(|p| p.z).collect();
    z.sort_by(f64::total_cmp);
    z.dedup();
    assert_eq!(z.len(), 16);
    assert!(z.windows(2).all(|w| (w[1] - w[0] - 0.25e-3).abs() < 1e-15), "layers dz apart: {z:?}");
}

/// `[measures] fragments`: a body name that does not exist, a body listed twice, an empty list and
/// a link factor that is not a positive finite number are refused with the key and its line; the
/// defaults are every body and a factor of 1.5, the link length 1.5 times the largest spacing.
#[test]
fn fragments_measure_is_checked() {
    let with = |table: &str| {
        common::collision("").replacen("[[body]]", &format!("[measures]\nfragments = {table}\n[[body]]"), 1)
    };
    let cases = [
        ("{ bodies = [\"plate\", \"rock\"] }", "measures.fragments.bodies[1]", "no body named `rock`"),
        ("{ bodies = [\"drop\", \"drop\"] }", "measures.fragments.bodies[1]", "listed twice"),
        ("{ bodies = [] }", "measures.fragments.bodies", "at least one body"),
        ("{ link_factor = 0.0 }", "measures.fragments.link_factor", "positive"),
        ("{ link_factor = -1.5 }", "measures.fragments.link_factor", "positive"),
        ("{ link_factor = inf }", "measures.fragments.link_factor", "positive"),
        ("{ link_factr = 1.5 }", "measures.fragments.link_factr", "did you mean `link_factor`"),
    ];
    for (table, key, words) in cases {
        let text = with(table);
        let e = parse_scenario(&text, "frag.toml").expect_err(table);
        assert_eq!(e.key.as_deref(), Some(key), "{table}: {e}");
        assert_eq!(e.line, Some(line_of(&text, "fragments = ")), "{table}: {e}");
        assert!(e.message.contains(words), "{table}: {e}");
    }
    let sc = parse_scenario(&with("{}"), "frag.toml").expect("defaults");
    let f = sc.measures.fragments.as_ref().expect("asked for");
    assert_eq!((f.body_indices(sc.bodies.len()), f.link_factor), (vec![0, 1], 1.5));
    assert!((f.link_length(&sc.bodies) - 0.75e-3).abs() < 1e-18);
    let sc = parse_scenario(&with("{ bodies = [\"drop\"], link_factor = 2 }"), "frag.toml").expect("one body");
    let f = sc.measures.fragments.as_ref().expect("asked for");
    assert_eq!((f.body_indices(sc.bodies.len()), f.link_factor), (vec![1], 2.0));
    assert!(parse_scenario(&common::collision(""), "frag.toml").unwrap().measures.fragments.is_none());
}

/// `[[probe]]`: an unknown body (with a suggestion), a region that holds no particle of the body
/// at t = 0, a name used twice, a bad region and a misspelt key are refused, each naming the file,
/// the line and the key; a good probe resolves to its body and region.
#[test]
fn probes_are_checked_with_file_line_and_key() {
    let probe = |name: &str, body: &str, region: &str| {
        format!("\n[[probe]]\nname = \"{name}\"\nbody = \"{body}\"\nregion = {region}\n")
    };
    let rear = "{ type = \"box\", min = [-2e-3, -2e-3, 4e-3], max = [2e-3, 2e-3, 5e-3] }";
    let good = common::bar_on_wall("") + &probe("rear", "bar", rear);
    let sc = parse_scenario(&good, "probe.toml").expect("a good probe");
    assert_eq!(sc.probes.len(), 1);
    assert_eq!((sc.probes[0].name.as_str(), sc.probes[0].body), ("rear", 0));

    let cases: Vec<(String, &str, &str, &str)> = vec![
        (probe("rear", "barr", rear), "probe[0].body", "body = \"barr\"", "no body named `barr`; did you mean `bar`?"),
        (
            probe("far", "bar", "{ type = \"sphere\", center = [0.0, 0.0, 1.0], radius = 1e-3 }"),
            "probe[0].region",
            "region = ",
            "probe `far` selects no particle",
        ),
        (probe("rear", "bar", rear) + &probe("rear", "bar", rear), "probe[1].name", "name = \"rear\"", "defined twice"),
        (
            probe("r", "bar", "{ type = \"sphere\", center = [0.0, 0.0, 0.0], radius = -1e-3 }"),
            "probe[0].region.radius",
            "region = ",
            "positive",
        ),
        (
            probe("r", "bar", "{ type = \"box\", min = [0.0, 0.0, 0.0], max = [1e-3, -1e-3, 1e-3] }"),
            "probe[0].region.max[1]",
            "region = ",
            "max > min",
        ),
        (
            probe("r", "bar", "{ type = \"box\", min = [0.0, 0.0, 0.0], maxx = [1e-3, 1e-3, 1e-3] }"),
            "probe[0].region.maxx",
            "region = ",
            "did you mean `max`",
        ),
        (probe("r", "bar", "{ type = \"cube\" }"), "probe[0].region.type", "region = ", "cube"),
        (probe("r", "bar", rear).replace("body =", "bodi ="), "probe[0].bodi", "bodi = ", "did you mean `body`"),
    ];
    for (extra, key, line_text, words) in cases {
        let text = common::bar_on_wall("") + &extra;
        let e = parse_scenario(&text, "probe.toml").expect_err(&format!("should be refused: {extra}"));
        assert_eq!(e.file, "probe.toml");
        assert_eq!(e.key.as_deref(), Some(key), "{e}");
        // The last probe table's line holding the key (the second `name` for the duplicate).
        let want = text.lines().enumerate().filter(|(_, l)| l.contains(line_text)).last().expect("line present").0 + 1;
        assert_eq!(e.line, Some(want), "{e}");
        assert!(e.message.contains(words), "{e}");
        assert!(e.to_string().starts_with(&format!("probe.toml:{want}: key `{key}`")), "{e}");
    }
}
