//! Strict parsing and checking: TOML text -> [`ScenarioFile`] (serde) -> [`Scenario`].
//!
//! Syntax and type errors come from the TOML parser with a byte span, which is turned into a line
//! and a key path; unknown keys get a "did you mean" suggestion. Non-physical values are caught
//! here, each error naming its key path and the line where it stands.

//!
//! [`Ctx::resolve`] checks the sections in the order of `docs/scenarios.md`, each in a module of
//! its own: `[sph]` (settings), `[[material]]` (materials, damage), `[[body]]` (bodies),
//! `[[wall]]` (walls), `[output]`, `[measures]` and `[[probe]]` (outputs); `errors` locates the
//! parser's errors.

use super::file::ScenarioFile;
use super::locate::{KeyPath, Locator};
use super::Scenario;
use crate::error::ConfigError;
use crate::math::{Real, Vec3};

mod bodies;
mod damage;
mod errors;
mod materials;
mod outputs;
mod settings;
mod walls;

/// Default ceiling on the particle count, checked before anything is allocated.
pub const DEFAULT_MAX_PARTICLES: u64 = 50_000_000;

/// Read and resolve a scenario file.
pub fn parse_scenario_file(path: &std::path::Path) -> Result<Scenario, ConfigError> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| ConfigError {
        file: file.clone(),
        line: None,
        key: None,
        message: format!("cannot read the scenario: {e}"),
    })?;
    parse_scenario(&text, &file)
}

/// Resolve a scenario from its TOML text; `file` names it in error messages.
pub fn parse_scenario(text: &str, file: &str) -> Result<Scenario, ConfigError> {
    parse(text, file, true, None)
}

/// Like [`parse_scenario`], with a hard ceiling on the particle count that the scenario's own
/// `sph.max_particles` cannot raise: for untrusted input (the fuzz target uses it so that a
/// legitimately huge scene is refused instead of allocated).
pub fn parse_scenario_with_ceiling(text: &str, file: &str, ceiling: u64) -> Result<Scenario, ConfigError> {
    parse(text, file, true, Some(ceiling))
}

/// Like [`parse_scenario`], but a scenario without `[[body]]` is accepted: its bodies are added
/// afterwards with [`Scenario::add_custom_body`].
pub fn parse_scenario_without_bodies(text: &str, file: &str) -> Result<Scenario, ConfigError> {
    parse(text, file, false, None)
}

/// Deserialise any TOML text strictly with the scenario parser's located errors (file, line, key,
/// and a "did you mean" suggestion for a misspelt key); used for study files.
pub fn deserialize_located<T: serde::de::DeserializeOwned>(text: &str, file: &str) -> Result<T, ConfigError> {
    let ctx = Ctx { file: file.to_string(), loc: Locator::new(text), text, require_bodies: false, ceiling: None };
    toml::from_str(text).map_err(|e| ctx.locate_toml_error(&e))
}

fn parse(text: &str, file: &str, require_bodies: bool, ceiling: Option<u64>) -> Result<Scenario, ConfigError> {
    let ctx = Ctx { file: file.to_string(), loc: Locator::new(text), text, require_bodies, ceiling };
    let raw: ScenarioFile = toml::from_str(text).map_err(|e| ctx.locate_toml_error(&e))?;
    ctx.resolve(raw)
}

struct Ctx<'a> {
    file: String,
    loc: Locator,
    text: &'a str,
    require_bodies: bool,
    ceiling: Option<u64>,
}

type R<T> = Result<T, ConfigError>;

impl Ctx<'_> {
    /// An error at key `path`, with its line.
    fn err(&self, path: &KeyPath, message: impl Into<String>) -> ConfigError {
        ConfigError {
            file: self.file.clone(),
            line: self.loc.line(path),
            key: if path.0.is_empty() { None } else { Some(path.to_string()) },
            message: message.into(),
        }
    }

    fn positive(&self, path: &KeyPath, v: Real, what: &str) -> R<Real> {
        if v.is_finite() && v > 0.0 {
            Ok(v)
        } else {
            Err(self.err(path, format!("{what} must be a positive number, got {v}")))
        }
    }

    fn non_negative(&self, path: &KeyPath, v: Real, what: &str) -> R<Real> {
        if v.is_finite() && v >= 0.0 {
            Ok(v)
        } else {
            Err(self.err(path, format!("{what} must be zero or positive, got {v}")))
        }
    }

    fn finite(&self, path: &KeyPath, v: Real, what: &str) -> R<Real> {
        if v.is_finite() {
            Ok(v)
        } else {
            Err(self.err(path, format!("{what} must be finite, got {v}")))
        }
    }

    fn vec3(&self, path: &KeyPath, v: [Real; 3], what: &str) -> R<Vec3> {
        for (i, c) in v.iter().enumerate() {
            self.finite(&path.index(i), *c, what)?;
        }
        Ok(Vec3::new(v[0], v[1], v[2]))
    }

    fn direction(&self, path: &KeyPath, v: [Real; 3], what: &str) -> R<Vec3> {
        let d = self.vec3(path, v, what)?;
        // Far from 1, scaled by the largest component first: the norm of [1e200, 1e200, 0]
        // overflows (normalising would give a zero vector), that of [1e-200, 0, 0] underflows.
        let scale = d.amax();
        if (1e-100..1e100).contains(&d.norm()) {
            Ok(d.normalize())
        } else if scale > 0.0 {
            Ok((d / scale).normalize())
        } else {
            Err(self.err(path, format!("{what} must be a non-zero vector")))
        }
    }

    fn min_pressure(&self, path: &KeyPath, v: Option<Real>) -> R<Option<Real>> {
        match v {
            Some(p) if !(p.is_finite() && p <= 0.0) => Err(self.err(
                &path.key("min_pressure"),
                format!("min_pressure is a tensile cut-off and must be zero or negative (Pa), got {p}"),
            )),
            other => Ok(other),
        }
    }

    /// Check every section and resolve the names into a [`Scenario`].
    fn resolve(&self, raw: ScenarioFile) -> R<Scenario> {
        let root = KeyPath::root();
        if raw.name.trim().is_empty() {
            return Err(self.err(&root.key("name"), "the scenario name must not be empty"));
        }
        if raw.name.contains(['/', '\\']) || raw.name == "." || raw.name == ".." {
            return Err(self.err(
                &root.key("name"),
                "the scenario name names the output directory and must not contain path separators",
            ));
        }
        let end_time = self.positive(&root.key("end_time"), raw.end_time, "end_time (s)")?;
        let sph = self.sph_settings(&raw.sph)?;
        let materials = self.materials(&raw.material)?;
        let mut budget = self.budget(raw.sph.max_particles);
        let bodies = self.bodies(&raw.body, &materials, &mut budget)?;
        let walls = self.walls(&raw.wall, &bodies, &budget)?;
        let (energy_every, snapshot_every) = self.output(&raw.output, end_time)?;
        let measures = self.measures(&raw.measures, &bodies, &walls)?;
        let probes = self.probes(&raw.probe, &bodies)?;

        Ok(Scenario {
            name: raw.name,
            description: raw.description,
            end_time,
            kernel: raw.sph.kernel,
            density: raw.sph.density,
            form: raw.sph.form,
            kernel_gradient: raw.sph.kernel_gradient,
            smoothing: sph.smoothing,
            viscosity: sph.viscosity,
            time_step: sph.time_step,
            heat: sph.heat,
            artificial_stress: sph.artificial_stress,
            xsph: sph.xsph,
            skin_fraction: sph.skin_fraction,
            neighbour_search: raw.sph.neighbour_search,
            max_steps: raw.sph.max_steps,
            materials,
            bodies,
            walls,
            energy_every,
            snapshot_every,
            measures,
            probes,
            source: self.text.to_string(),
            file: self.file.clone(),
        })
    }
}

/// `x > limit`, and true for a NaN `x` (an estimate whose arithmetic overflowed).
fn exceeds(x: Real, limit: Real) -> bool {
    x.is_nan() || x > limit
}
