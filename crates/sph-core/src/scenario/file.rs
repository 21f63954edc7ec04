//! The scenario file as written by the user: serde types for the TOML, strict
//! (`deny_unknown_fields` everywhere; tagged tables are newtype variants around strict structs so
//! that a misspelt key inside them is still an error). `super::resolve` turns this into a checked
//! [`super::Scenario`].
//!
//! These types are also the source of the format's JSON Schema ([`super::schema`]) and of the key
//! tables of `docs/scenarios.md`, generated from it: each field's doc comment is its meaning, and
//! its `#[schemars(extend(...))]` gives the unit (`x-unit`), the default the reader applies
//! (`default`, from the same constants that `resolve` uses, or `x-default` in words when it is
//! computed) and the bounds that `resolve` checks (`minimum`, `exclusiveMinimum`, ...). A check
//! that JSON Schema cannot express (one key against another, a name defined elsewhere) is written
//! in the doc comment and made by `resolve` alone.

use crate::kernel::KernelKind;
use crate::math::Real;
use crate::neighbors::NeighbourSearch;
use schemars::JsonSchema;
use serde::Deserialize;

mod body;
mod material;
mod output;
mod viscosity;

pub use body::*;
pub use material::*;
pub use output::*;
pub use viscosity::*;

/// A 3-vector: exactly three numbers. (serde's `[T; 3]` stops after three elements, and the TOML
/// deserializer does not complain about the rest, so `[1.0, 2.0, 3.0, 4.0]` would pass.)
fn vec3<'de, D: serde::Deserializer<'de>>(d: D) -> Result<[Real; 3], D::Error> {
    let v = Vec::<Real>::deserialize(d)?;
    <[Real; 3]>::try_from(v.as_slice())
        .map_err(|_| serde::de::Error::invalid_length(v.len(), &"an array of 3 numbers [x, y, z]"))
}

fn opt_vec3<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Option<[Real; 3]>, D::Error> {
    vec3(d).map(Some)
}

/// A body's lattice spacing as written: one number (a cubic lattice) or `[dx, dy, dz]` (a box
/// lattice with a spacing per axis).
#[derive(Clone, Copy, Debug, PartialEq, JsonSchema)]
#[schemars(untagged)]
pub enum SpacingFile {
    /// The same spacing along every axis (m).
    Cubic(#[schemars(extend("exclusiveMinimum" = 0))] Real),
    /// A spacing per axis `[dx, dy, dz]` (m).
    PerAxis(#[schemars(extend("items" = { "type": "number", "exclusiveMinimum": 0 }))] [Real; 3]),
}

impl<'de> Deserialize<'de> for SpacingFile {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> serde::de::Visitor<'de> for V {
            type Value = SpacingFile;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a spacing in metres: a number, or [dx, dy, dz] for a box")
            }
            fn visit_f64<E: serde::de::Error>(self, v: f64) -> Result<SpacingFile, E> {
                Ok(SpacingFile::Cubic(v))
            }
            fn visit_i64<E: serde::de::Error>(self, v: i64) -> Result<SpacingFile, E> {
                Ok(SpacingFile::Cubic(v as Real))
            }
            fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<SpacingFile, E> {
                Ok(SpacingFile::Cubic(v as Real))
            }
            fn visit_seq<A: serde::de::SeqAccess<'de>>(self, mut seq: A) -> Result<SpacingFile, A::Error> {
                let mut v = Vec::new();
                while let Some(x) = seq.next_element::<Real>()? {
                    v.push(x);
                }
                <[Real; 3]>::try_from(v.as_slice())
                    .map(SpacingFile::PerAxis)
                    .map_err(|_| serde::de::Error::invalid_length(v.len(), &"an array of 3 spacings [dx, dy, dz]"))
            }
        }
        d.deserialize_any(V)
    }
}

/// The whole scenario file.
#[derive(Clone, Debug, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
#[schemars(title = "sph scenario", description = "A scenario of the `sph` solver (docs/scenarios.md). SI units.")]
pub struct ScenarioFile {
    /// Scenario name; the default output directory is `out/<name>/`. Must not be empty (or blank),
    /// must not contain `/` or `\`, must not be `.` or `..`.
    #[schemars(extend("pattern" = NAME_PATTERN, "not" = { "enum": [".", ".."] }))]
    pub name: String,
    /// Free text for the reader; not used by the solver.
    #[serde(default)]
    #[schemars(extend("x-default" = "none"))]
    pub description: Option<String>,
    /// Simulated end time.
    #[schemars(extend("x-unit" = "s", "exclusiveMinimum" = 0))]
    pub end_time: Real,
    /// Numerical method.
    #[serde(default)]
    #[schemars(extend("x-default" = "all defaults"))]
    pub sph: SphFile,
    /// Materials; at least one is required.
    #[serde(default)]
    #[schemars(!default, extend("minItems" = 1))]
    pub material: Vec<MaterialFile>,
    /// Bodies; at least one is required.
    #[serde(default)]
    #[schemars(!default, extend("minItems" = 1))]
    pub body: Vec<BodyFile>,
    /// Rigid walls; zero or more.
    #[serde(default)]
    #[schemars(extend("x-default" = "none"))]
    pub wall: Vec<WallFile>,
    /// Output options.
    #[serde(default)]
    #[schemars(extend("x-default" = "all defaults"))]
    pub output: OutputFile,
    /// Measures computed at the end of the run.
    #[serde(default)]
    #[schemars(extend("x-default" = "none"))]
    pub measures: MeasuresFile,
    /// Velocity probes written to `probes.csv`; zero or more.
    #[serde(default)]
    #[schemars(extend("x-default" = "none"))]
    pub probe: Vec<ProbeFile>,
}

/// A name that is not blank and holds no path separator (the scenario name names a directory).
const NAME_PATTERN: &str = r"^[^/\\]*[^\s/\\][^/\\]*$";

/// A name that is not blank.
pub(crate) const NOT_BLANK: &str = r"\S";

/// `[sph]`: the numerical method.
#[derive(Clone, Debug, Deserialize, Default, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SphFile {
    /// `"cubic_spline"` (Monaghan & Lattanzio 1985, the paper's kernel) or `"wendland_c2"`
    /// (Wendland C2, free of the pairing instability). Both have support `2h`.
    #[serde(default)]
    pub kernel: KernelKind,
    /// `"continuity"`: `drho_i/dt = sum_j m_j v_ij . grad_i W_ij` (paper Eq. 1a). `"summation"`:
    /// Shepard-normalised summation `rho_i = sum_j m_j W_ij / sum_j V_j W_ij` over neighbours of the
    /// same material, self term included, with the volumes `V_j = V0_j n0_j / n_j` from the number
    /// density `n = sum W` now and at the start (exactly `rho0` at the start; follows compression;
    /// see `crates/sph-core/src/solver/pass.rs`).
    #[serde(default)]
    pub density: DensityKind,
    /// Form of the pair terms. `"standard"`: `sigma_i/rho_i^2 + sigma_j/rho_j^2` and
    /// `drho_i/dt = sum_j m_j v_ij . grad_i W_ij` (Libersky et al. 1993, the paper).
    /// `"colagrossi_landrini"`: `(sigma_i + sigma_j)/(rho_i rho_j)`,
    /// `drho_i/dt = rho_i sum_j (m_j/rho_j) v_ij . grad_i W_ij`,
    /// `de_i/dt = sum_j m_j (p_i/(rho_i rho_j) + Pi_ij/2) v_ij . grad_i W_ij` plus the deviatoric
    /// power with `m_j/(rho_i rho_j)` weights (Colagrossi & Landrini 2003): a uniform pressure
    /// exerts no force across a density jump, for contacts with a density contrast (the Sod tube,
    /// docs/verification.md).
    #[serde(default)]
    pub form: FormKind,
    /// Kernel gradient of the pair terms. `"standard"`: `grad_i W_ij` (the paper).
    /// `"corrected"`: the Randles & Libersky (1996) normalisation `L_i = B_i^-1`,
    /// `B_i = -sum_j V_j grad_i W_ij (x) x_ij`, exact for linear fields near free surfaces: the
    /// velocity gradient takes `L_i grad_i W_ij`, the conservation equations the antisymmetric
    /// `(L_i + L_j)/2 grad_i W_ij` (Bonet & Lok 1999), so that momentum and energy stay conserved
    /// (docs/physics.md#kernel-gradient-correction). An extra neighbour loop per evaluation, and the
    /// scalar pair loop.
    #[serde(default)]
    pub kernel_gradient: KernelGradient,
    /// XSPH (Monaghan 1989) with this `epsilon` in [0, 1]: the particles move with the velocity
    /// smoothed over their neighbours, `dx_i/dt = v_i + epsilon sum_j (m_j/rho_ij) (v_j - v_i) W_ij`
    /// (`rho_ij = (rho_i + rho_j)/2`), while momentum, energy and the continuity equation keep `v`;
    /// it damps the interpenetration of neighbouring particles and conserves momentum
    /// (docs/physics.md#xsph). 0 or absent: no XSPH. An extra neighbour loop per step.
    #[serde(default)]
    #[schemars(extend("x-unit" = "fraction", "x-default" = "absent: no XSPH", "minimum" = 0, "maximum" = 1))]
    pub xsph: Option<Real>,
    /// Smoothing-length scheme, see below.
    #[serde(default)]
    #[schemars(extend("x-default" = "constant, factor 1.2"))]
    pub smoothing: Option<SmoothingFile>,
    /// Monaghan-Gingold artificial viscosity, see below.
    #[serde(default)]
    #[schemars(extend("x-default" = "alpha = beta = 1"))]
    pub viscosity: Option<ViscosityFile>,
    /// Time-step control, see below.
    #[serde(default)]
    #[schemars(extend("x-default" = "CFL, courant 0.3"))]
    pub time_step: Option<TimeStepFile>,
    /// Monaghan (1995) artificial heat, see below.
    #[serde(default)]
    #[schemars(extend("x-default" = "absent: no artificial heat"))]
    pub heat: Option<HeatFile>,
    /// Monaghan (2000) / Gray, Monaghan & Swift (2001) artificial stress against the tensile
    /// instability, see below.
    #[serde(default)]
    #[schemars(extend("x-default" = "absent: no artificial stress"))]
    pub artificial_stress: Option<ArtificialStressFile>,
    /// Verlet skin of the neighbour lists as a fraction of the support radius: skin =
    /// `neighbour_skin * support * min h0` (`support` = 2 for both kernels, `h0` the initial `h`).
    /// The lists are rebuilt when particle motion or growth of `h` uses the skin up.
    #[serde(default)]
    #[schemars(extend("x-unit" = "fraction", "default" = SphFile::DEFAULT_NEIGHBOUR_SKIN, "minimum" = 0, "maximum" = 2))]
    pub neighbour_skin: Option<Real>,
    /// How the neighbour lists are searched: `"cell_grid"` (a uniform cell grid, the faster) or
    /// `"kd_tree"` (kiddo's immutable kd-tree with radius queries, the paper's tree search). Both
    /// list exactly the same pairs (the same exact distance test, sorted rows), so the results are
    /// bit-identical with either; only the rebuild time differs (docs/performance.md).
    #[serde(default)]
    pub neighbour_search: NeighbourSearch,
    /// Hard limit on the number of steps; the run stops there (the summary's `end_time` is the
    /// time reached). Any non-negative integer; 0 takes no step.
    #[serde(default)]
    #[schemars(extend("x-unit" = "steps", "x-default" = "unlimited"))]
    pub max_steps: Option<u64>,
    /// Largest particle count accepted, checked before anything is allocated: the running sum of
    /// `volume / spacing^3` over the bodies must not exceed it; the error points at the `spacing`
    /// of the body that crosses the limit.
    #[serde(default)]
    #[schemars(extend("x-unit" = "particles", "default" = super::resolve::DEFAULT_MAX_PARTICLES))]
    pub max_particles: Option<u64>,
}

impl SphFile {
    /// Default `neighbour_skin`.
    pub const DEFAULT_NEIGHBOUR_SKIN: Real = 0.15;
}

/// Density approach (paper Eq. 1a or Shepard-normalised summation).
#[derive(Clone, Copy, Debug, Deserialize, Default, PartialEq, Eq, serde::Serialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum DensityKind {
    /// `drho/dt = sum m_j v_ij . grad W` (paper Eq. 1a).
    #[default]
    Continuity,
    /// `rho_i = sum m_j W_ij / sum (m_j/rho_j) W_ij`.
    Summation,
}

/// Form of the pair terms of the conservation equations (`[sph] form`).
#[derive(Clone, Copy, Debug, Deserialize, Default, PartialEq, Eq, serde::Serialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum FormKind {
    /// Libersky et al. (1993), the paper's Eqs. 1-2: `sigma_i/rho_i^2 + sigma_j/rho_j^2`,
    /// `drho_i/dt = sum m_j v_ij . grad W`.
    #[default]
    Standard,
    /// Colagrossi & Landrini (2003), for density jumps: `(sigma_i + sigma_j)/(rho_i rho_j)`,
    /// `drho_i/dt = rho_i sum (m_j/rho_j) v_ij . grad W` (see `solver::pass`).
    ColagrossiLandrini,
}

/// Kernel gradient of the pair terms (`[sph] kernel_gradient`).
#[derive(Clone, Copy, Debug, Deserialize, Default, PartialEq, Eq, serde::Serialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum KernelGradient {
    /// `grad_i W_ij` (the paper).
    #[default]
    Standard,
    /// Randles & Libersky (1996) normalised, symmetrised for conservation (Bonet & Lok 1999).
    Corrected,
}

/// `[sph.smoothing]`.
#[derive(Clone, Debug, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SmoothingFile {
    /// `"constant"`: `h` stays `h0`. `"monaghan_lattanzio"`: `h_i = factor (m_i/rho_i)^(1/3)`
    /// (Monaghan & Lattanzio 1985; the paper's "varied", Table 3 footnote c), updated after every
    /// step (continuity) or after every density summation (summation). `"benz"`:
    /// `dh_i/dt = -(1/3)(h_i/rho_i) drho_i/dt` (Benz 1990), integrated with the other fields.
    /// `"anisotropic"`: a smoothing tensor `A_i` per particle (ASPH; Shapiro et al. 1996, Owen et
    /// al. 1998), ellipsoidal kernels advected with the flow, `dA_i/dt = L_i A_i + A_i L_i^T` from
    /// `A_i = h0^2 I` (docs/physics.md#anisotropic-smoothing).
    pub scheme: SmoothingScheme,
    /// Initial `h0 = factor * spacing` of every particle of a body (the body's own spacing); for
    /// `monaghan_lattanzio` also the `kappa` of the formula. Since the mass is `rho0 spacing^3`,
    /// `factor = 1.0` means one particle per `h` initially for every scheme.
    #[serde(default)]
    #[schemars(extend("x-unit" = "-", "default" = SmoothingFile::DEFAULT_FACTOR, "exclusiveMinimum" = 0))]
    pub factor: Option<Real>,
    /// Bound on `h` for `benz` and `monaghan_lattanzio`: `h` is clamped to
    /// `[h0/max_ratio, h0*max_ratio]`; for `anisotropic`, every semi-axis of the smoothing tensor
    /// is. Ignored for `constant`.
    #[serde(default)]
    #[schemars(extend("x-unit" = "-", "default" = SmoothingFile::DEFAULT_MAX_RATIO, "minimum" = 1))]
    pub max_ratio: Option<Real>,
}

impl SmoothingFile {
    /// Default `factor` (also without a `[sph.smoothing]` table).
    pub const DEFAULT_FACTOR: Real = 1.2;
    /// Default `max_ratio`.
    pub const DEFAULT_MAX_RATIO: Real = 4.0;
}

/// Smoothing length schemes.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq, serde::Serialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum SmoothingScheme {
    /// Fixed `h`.
    Constant,
    /// `h = kappa (m/rho)^(1/3)` (Monaghan & Lattanzio 1985).
    MonaghanLattanzio,
    /// `dh/dt = -(1/3)(h/rho) drho/dt` (Benz 1990).
    Benz,
    /// A smoothing tensor per particle (adaptive SPH; Owen et al. 1998): ellipsoidal kernels whose
    /// axes follow the local deformation, `dA/dt = L A + A L^T` from `A0 = h0^2 I`.
    Anisotropic,
}

/// `[sph.time_step]`, tagged by `scheme`.
#[derive(Clone, Debug, Deserialize, JsonSchema)]
#[serde(tag = "scheme", rename_all = "snake_case")]
pub enum TimeStepFile {
    /// Fixed step.
    Constant(ConstantDtFile),
    /// CFL-varied step (Libersky-Petschek).
    Cfl(CflFile),
}

/// Fixed time step.
#[derive(Clone, Debug, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ConstantDtFile {
    /// Length of every step.
    #[schemars(extend("x-unit" = "s", "exclusiveMinimum" = 0))]
    pub dt: Real,
}

/// CFL time step `dt = C min h/(c + |v|)`.
#[derive(Clone, Debug, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct CflFile {
    /// Courant number of the varied step (Libersky-Petschek, the paper's footnote d):
    /// `dt = courant * min_i min(h_i / (c_i + abs(v_i)), sqrt(h_i / abs(a_i)))` over the real
    /// particles (the second term is Monaghan's force criterion), with the longitudinal speed
    /// `c_i = sqrt(c^2 + 4G/(3 rho))` for a material with strength (not for failed material).
    #[serde(default)]
    #[schemars(extend("x-unit" = "-", "default" = CflFile::DEFAULT_COURANT, "exclusiveMinimum" = 0, "exclusiveMaximum" = 1))]
    pub courant: Option<Real>,
    /// Add the artificial viscosity's signal speed to the first denominator:
    /// `h_i / (c_i + abs(v_i) + 1.2 (alpha c_s,i + beta h_i abs(div v_i)))` (Monaghan 1992, as Liu &
    /// Liu 2003 write it), `c_s` the EOS sound speed the viscosity uses. Refused when the viscosity
    /// is off.
    #[serde(default)]
    #[schemars(extend("default" = false))]
    pub viscous: Option<bool>,
}

impl CflFile {
    /// Default Courant number (also without a `[sph.time_step]` table).
    pub const DEFAULT_COURANT: Real = 0.3;
}

/// `[sph.heat]`: artificial heat coefficients.
#[derive(Clone, Debug, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct HeatFile {
    /// Linear coefficient (typical 0.1).
    #[schemars(extend("x-unit" = "-", "minimum" = 0))]
    pub g1: Real,
    /// Quadratic coefficient (typical 1.0).
    #[schemars(extend("x-unit" = "-", "minimum" = 0))]
    pub g2: Real,
}

/// `[sph.artificial_stress]`: artificial stress coefficients.
#[derive(Clone, Debug, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ArtificialStressFile {
    /// Fraction of the tensile principal stress (Gray et al.: 0.3).
    #[serde(default)]
    #[schemars(extend("x-unit" = "-", "default" = ArtificialStressFile::DEFAULT_EPSILON, "exclusiveMinimum" = 0))]
    pub epsilon: Option<Real>,
    /// Exponent `n` of `f_ij^n` (Gray et al.: 4).
    #[serde(default)]
    #[schemars(extend("x-unit" = "-", "default" = ArtificialStressFile::DEFAULT_EXPONENT, "minimum" = 1))]
    pub exponent: Option<Real>,
}

impl ArtificialStressFile {
    /// Default `epsilon`.
    pub const DEFAULT_EPSILON: Real = 0.3;
    /// Default `exponent`.
    pub const DEFAULT_EXPONENT: Real = 4.0;
}
