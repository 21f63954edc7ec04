//! `[output]`, `[measures]` and `[[probe]]` as written.

use super::{BoxFile, SphereFile};
use crate::math::Real;
use serde::Deserialize;

/// `[output]`.
#[derive(Clone, Debug, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct OutputFile {
    /// Interval of the energy history (s, default `end_time / 500`).
    #[serde(default)]
    pub energy_every: Option<Real>,
    /// Interval of the HDF5 snapshots (s); absent: only the final state is written.
    #[serde(default)]
    pub every: Option<Real>,
}

/// `[measures]`: which scenario measures to compute.
#[derive(Clone, Debug, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct MeasuresFile {
    /// Taylor-bar ratios of the named body against the named wall (index, default 0).
    #[serde(default)]
    pub taylor: Option<TaylorMeasureFile>,
    /// Crater and debris-cloud measures of a projectile hitting a box plate.
    #[serde(default)]
    pub impact: Option<ImpactMeasureFile>,
    /// Fragment analysis at the end of the run (`crate::fragments`): the connected components of
    /// the particles of the named bodies, `fragments = {}` for every body with the defaults.
    #[serde(default)]
    pub fragments: Option<FragmentsMeasureFile>,
}

/// Fragment analysis options: two particles are linked when their distance is at most
/// `link_factor` times the largest initial spacing of the bodies analysed and neither is fully
/// damaged; the fragments are the connected components of the links.
#[derive(Clone, Debug, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct FragmentsMeasureFile {
    /// Link length as a multiple of the largest initial lattice spacing of `bodies` (1, default
    /// 1.5; positive and finite).
    #[serde(default)]
    pub link_factor: Option<Real>,
    /// Names of the bodies analysed together (default: every body; at least one, each once).
    #[serde(default)]
    pub bodies: Option<Vec<String>>,
}

/// Impact measure options.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ImpactMeasureFile {
    /// The plate body (a box).
    pub plate: String,
    /// The projectile body.
    pub projectile: String,
}

/// Taylor-bar measure options.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TaylorMeasureFile {
    /// Body to measure.
    pub body: String,
}

/// `[[probe]]`: a Lagrangian velocity probe, the particles of `body` inside `region` at t = 0
/// (written to `probes.csv`).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ProbeFile {
    /// Name, unique among the probes (required): the `probe` column of `probes.csv`.
    pub name: String,
    /// Name of the `[[body]]` whose particles are sampled (required).
    pub body: String,
    /// The region that selects the particles at t = 0 (required), tagged by `type`.
    pub region: RegionFile,
}

/// A probe's selecting region, tagged by `type`.
#[derive(Clone, Debug, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum RegionFile {
    /// The closed axis-aligned box `min <= x <= max` (m; `min` and `max` required, `max > min`).
    Box(BoxFile),
    /// The closed ball of `center` (m, required) and `radius` (m, required, positive).
    Sphere(SphereFile),
}
