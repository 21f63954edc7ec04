//! Scenarios built from Python: a TOML text or a dict, with custom bodies of explicit particles
//! (numpy arrays of positions, velocities, volumes or masses).

use crate::convert::{self, dict_error, DICT_FILE};
use crate::errors;
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};
use sph_core::math::{Real, Vec3};
use sph_core::scenario::{parse_scenario, parse_scenario_without_bodies, CustomParticles, Scenario};
use sph_core::ConfigError;

/// A scenario configuration: TOML text or a dict.
pub(crate) fn config_text(config: &Bound<'_, PyAny>) -> PyResult<(String, &'static str)> {
    if let Ok(s) = config.cast::<PyString>() {
        // to_cow, not to_str: the stable ABI of Python 3.9 (abi3) has no borrowed UTF-8 view.
        return Ok((s.to_cow()?.into_owned(), "<string>"));
    }
    if let Ok(d) = config.cast::<PyDict>() {
        let text = convert::dict_to_toml_text(d).map_err(|e| errors::config_error(config.py(), &e))?;
        return Ok((text, DICT_FILE));
    }
    Err(PyTypeError::new_err(format!(
        "config must be the TOML text of a scenario (str) or a dict, got {}",
        config.get_type().name()?
    )))
}

/// Parse, hiding line numbers for dict-built scenarios (they would point into generated text).
pub(crate) fn parse(text: &str, file: &str, bodies: bool) -> Result<Scenario, ConfigError> {
    let r = if bodies { parse_scenario(text, file) } else { parse_scenario_without_bodies(text, file) };
    r.map_err(|mut e| {
        if file == DICT_FILE {
            e.line = None;
        }
        e
    })
}

/// Rows of an `(N, 3)` array; a `(3,)` array is repeated `n` times when `n` is given.
fn vec3_rows(
    shape: &[usize],
    values: &[f64],
    n: Option<usize>,
    file: &str,
    key: &str,
) -> Result<Vec<Vec3>, ConfigError> {
    let rows = |v: &[f64]| v.chunks_exact(3).map(|c| Vec3::new(c[0], c[1], c[2])).collect::<Vec<_>>();
    match (shape, n) {
        ([_, 3], _) => Ok(rows(values)),
        ([3], Some(n)) => Ok(vec![Vec3::new(values[0], values[1], values[2]); n]),
        _ => Err(dict_error(
            file,
            key,
            format!("must have shape (N, 3){}, got {:?}", if n.is_some() { " or (3,)" } else { "" }, shape),
        )),
    }
}

/// A per-particle scalar column: shape `(N,)`, or a scalar repeated `n` times.
fn scalar_rows(shape: &[usize], values: Vec<f64>, n: usize, file: &str, key: &str) -> Result<Vec<Real>, ConfigError> {
    match shape {
        [] => Ok(vec![values[0]; n]),
        [_] => Ok(values),
        _ => Err(dict_error(file, key, format!("must have shape (N,) or be a scalar, got {shape:?}"))),
    }
}

/// One custom body described from Python.
pub(crate) struct BodySpec<'py> {
    /// Body name.
    pub name: String,
    /// Material name; optional when the scenario defines one material.
    pub material: Option<String>,
    /// (N, 3) positions, m.
    pub positions: Bound<'py, PyAny>,
    /// (N, 3) or (3,) velocities, m/s (default 0).
    pub velocities: Option<Bound<'py, PyAny>>,
    /// (N,) or scalar volumes, m^3.
    pub volumes: Option<Bound<'py, PyAny>>,
    /// (N,) or scalar masses, kg.
    pub masses: Option<Bound<'py, PyAny>>,
}

/// Add one custom body: arrays to columns, masses to volumes (`volume = mass / rho0`).
fn add_body(sc: &mut Scenario, spec: &BodySpec<'_>, key: &str) -> Result<(), ConfigError> {
    let file = sc.file.clone();
    let k = |sub: &str| format!("{key}.{sub}");
    let material = match &spec.material {
        Some(m) => m.clone(),
        None if sc.materials.len() == 1 => sc.materials[0].name.clone(),
        None => {
            let names: Vec<&str> = sc.materials.iter().map(|m| m.name.as_str()).collect();
            return Err(dict_error(
                &file,
                &k("material"),
                format!("name the material: the scenario defines {} ({})", names.len(), names.join(", ")),
            ));
        }
    };
    let (shape, values) = convert::float_array(&spec.positions, &file, &k("positions"))?;
    let x = vec3_rows(&shape, &values, None, &file, &k("positions"))?;
    let n = x.len();
    let v = match &spec.velocities {
        None => vec![Vec3::zeros(); n],
        Some(obj) => {
            let (shape, values) = convert::float_array(obj, &file, &k("velocities"))?;
            vec3_rows(&shape, &values, Some(n), &file, &k("velocities"))?
        }
    };
    let volume = match (&spec.volumes, &spec.masses) {
        (Some(_), Some(_)) => return Err(dict_error(&file, key, "give volumes or masses, not both")),
        (None, None) => return Err(dict_error(&file, key, "give the particle volumes (m^3) or masses (kg)")),
        (Some(obj), None) => {
            let (shape, values) = convert::float_array(obj, &file, &k("volumes"))?;
            scalar_rows(&shape, values, n, &file, &k("volumes"))?
        }
        (None, Some(obj)) => {
            let (shape, values) = convert::float_array(obj, &file, &k("masses"))?;
            let m = scalar_rows(&shape, values, n, &file, &k("masses"))?;
            if let Some(i) = m.iter().position(|mi| !(mi.is_finite() && *mi > 0.0)) {
                return Err(dict_error(
                    &file,
                    &k("masses"),
                    format!("particle {i}: mass must be positive, got {}", m[i]),
                ));
            }
            // An unknown material is reported by add_custom_body below; its rho0 is not needed then.
            let rho0 = sc.materials.iter().find(|mat| mat.name == material).map_or(1.0, |mat| mat.rho0());
            m.iter().map(|mi| mi / rho0).collect()
        }
    };
    sc.add_custom_body(&spec.name, &material, CustomParticles { x, v, volume })
}

/// The custom body of item `index` of `Simulation.from_bodies`, its keys checked.
pub(crate) fn body_spec<'py>(item: &Bound<'py, PyAny>, index: usize, file: &str) -> PyResult<BodySpec<'py>> {
    let py = item.py();
    let key = format!("bodies[{index}]");
    let d = item.cast::<PyDict>().map_err(|_| {
        PyTypeError::new_err(format!(
            "{key} must be a dict with keys name, material, positions, velocities, volumes or masses"
        ))
    })?;
    const KEYS: [&str; 6] = ["name", "material", "positions", "velocities", "volumes", "masses"];
    for (k, _) in d.iter() {
        let ks: String = k.extract().unwrap_or_default();
        if !KEYS.contains(&ks.as_str()) {
            let e = dict_error(file, &key, format!("unknown key `{ks}`, expected one of {}", KEYS.join(", ")));
            return Err(errors::config_error(py, &e));
        }
    }
    let get = |k: &str| -> PyResult<Option<Bound<'py, PyAny>>> { Ok(d.get_item(k)?.filter(|v| !v.is_none())) };
    let Some(positions) = get("positions")? else {
        return Err(errors::config_error(py, &dict_error(file, &key, "missing key `positions`")));
    };
    Ok(BodySpec {
        name: match get("name")? {
            Some(n) => n.extract()?,
            None => format!("body{index}"),
        },
        material: get("material")?.map(|m| m.extract()).transpose()?,
        positions,
        velocities: get("velocities")?,
        volumes: get("volumes")?,
        masses: get("masses")?,
    })
}

/// The scenario of `config` (TOML text or a dict, without bodies) with the custom `bodies` added.
pub(crate) fn scenario_with_bodies(
    py: Python<'_>,
    config: &Bound<'_, PyAny>,
    bodies: &[BodySpec<'_>],
) -> PyResult<Scenario> {
    let (text, file) = config_text(config)?;
    let mut sc = parse(&text, file, false).map_err(|e| errors::config_error(py, &e))?;
    for (i, spec) in bodies.iter().enumerate() {
        add_body(&mut sc, spec, &format!("bodies[{i}]")).map_err(|e| errors::config_error(py, &e))?;
    }
    if sc.bodies.is_empty() {
        return Err(errors::config_error(py, &dict_error(file, "", "the scenario has no body")));
    }
    Ok(sc)
}
