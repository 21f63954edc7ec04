//! `[sph.viscosity]` as written: the Monaghan-Gingold coefficients, the Balsara limiter, the
//! shock switch and the limited reconstruction.

use crate::math::Real;
use schemars::JsonSchema;
use serde::Deserialize;

/// `[sph.viscosity]`.
#[derive(Clone, Debug, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ViscosityFile {
    /// Linear (bulk) coefficient.
    #[schemars(extend("x-unit" = "-", "minimum" = 0))]
    pub alpha: Real,
    /// Quadratic (von Neumann-Richtmyer) coefficient.
    #[schemars(extend("x-unit" = "-", "minimum" = 0))]
    pub beta: Real,
    /// Balsara (1995) shear limiter: `Pi_ij` is multiplied by `(f_i + f_j)/2`,
    /// `f_i = abs(div v_i) / (abs(div v_i) + abs(curl v_i) + 1e-4 c_i/h_i)`, evaluated from the
    /// velocity gradient of the previous evaluation (lagged by one step).
    #[serde(default)]
    #[schemars(extend("default" = false))]
    pub balsara: Option<bool>,
    /// A shock switch that scales the viscosity per particle, tagged by `type`
    /// (docs/physics.md#viscosity-switch).
    #[serde(default)]
    #[schemars(extend("x-default" = "none"))]
    pub switch: Option<ViscositySwitchFile>,
    /// The velocity jump that `Pi_ij` sees: `"none"` (the default) takes `v_i - v_j`;
    /// `"van_leer"` takes the jump at the pair's midpoint, each velocity extrapolated there along
    /// its own gradient of the previous evaluation with a van Leer limiter (docs/physics.md#limited-reconstruction;
    /// Frontiere, Raskin & Owen 2017), so that a smooth flow is not damped and a front is.
    #[serde(default)]
    #[schemars(extend("x-default" = "none"))]
    pub reconstruction: Option<ReconstructionKind>,
}

/// `[sph.viscosity] reconstruction`.
#[derive(Clone, Copy, Debug, Default, Deserialize, JsonSchema, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum ReconstructionKind {
    /// The particles' own velocities.
    #[default]
    None,
    /// Linear reconstruction to the midpoint, limited by van Leer's limiter.
    VanLeer,
}

/// `[sph.viscosity.switch]`, tagged by `type`.
#[derive(Clone, Debug, Deserialize, JsonSchema)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum ViscositySwitchFile {
    /// Morris & Monaghan (1997): a per-particle multiplier `m_i` in `[min, 1]` of alpha and beta,
    /// raised by compression (`max(-div v, 0)`) and decaying to `min` over `h/(decay c)`. Adds the
    /// output field `viscosity_multiplier`.
    MorrisMonaghan(MorrisMonaghanFile),
}

/// The Morris-Monaghan switch's constants.
#[derive(Clone, Debug, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct MorrisMonaghanFile {
    /// Smallest multiplier, also the initial one (Morris & Monaghan's 0.1 by default).
    #[serde(default)]
    #[schemars(extend("x-unit" = "-", "default" = MorrisMonaghanFile::DEFAULT_MIN, "minimum" = 0, "exclusiveMaximum" = 1))]
    pub min: Option<Real>,
    /// Decay constant `l`: the multiplier relaxes to `min` over `h/(l c)`.
    #[serde(default)]
    #[schemars(extend("x-unit" = "-", "default" = MorrisMonaghanFile::DEFAULT_DECAY, "exclusiveMinimum" = 0))]
    pub decay: Option<Real>,
}

impl MorrisMonaghanFile {
    /// Default `min`.
    pub const DEFAULT_MIN: Real = 0.1;
    /// Default `decay`.
    pub const DEFAULT_DECAY: Real = 0.2;
}
