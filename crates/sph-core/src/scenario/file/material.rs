//! `[[material]]`: the equation of state, the strength model and the damage models as written.

use crate::math::Real;
use serde::Deserialize;

/// `[[material]]`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MaterialFile {
    /// Name, referenced by bodies.
    pub name: String,
    /// Equation of state.
    pub eos: EosFile,
    /// Strength model; absent for a fluid.
    #[serde(default)]
    pub strength: Option<StrengthFile>,
    /// Damage models (docs/damage.md): one table, or an array of tables that drive one damage
    /// variable together; absent: the material never fails.
    #[serde(default, deserialize_with = "one_or_many")]
    pub damage: Option<Vec<DamageFile>>,
}

/// Damage model tables, tagged by `type`.
#[derive(Clone, Debug, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum DamageFile {
    /// Spall: failure where the undamaged pressure falls below `-spall_strength`.
    PressureCutOff(PressureCutOffFile),
    /// Johnson-Cook (1985) fracture.
    JohnsonCook(JohnsonCookFractureFile),
    /// Grady-Kipp fragmentation with Weibull flaws (Benz & Asphaug 1994, 1995).
    GradyKipp(GradyKippFile),
}

/// `damage = { type = "pressure_cut_off", ... }`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PressureCutOffFile {
    /// Spall strength (Pa, positive): the largest tension carried.
    pub spall_strength: Real,
}

/// `damage = { type = "johnson_cook", ... }`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JohnsonCookFractureFile {
    /// `D1`.
    pub d1: Real,
    /// `D2`.
    pub d2: Real,
    /// `D3`.
    pub d3: Real,
    /// `D4` (default 0).
    #[serde(default)]
    pub d4: Option<Real>,
    /// `D5` (default 0; needs a strength model with temperature).
    #[serde(default)]
    pub d5: Option<Real>,
    /// Reference strain rate (1/s, default 1).
    #[serde(default)]
    pub rate_ref: Option<Real>,
}

/// `damage = { type = "grady_kipp", ... }`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GradyKippFile {
    /// Weibull coefficient `k` (flaws per m^3).
    pub k: Real,
    /// Weibull exponent `m`.
    pub m: Real,
    /// Seed of the flaw generator (default 1).
    #[serde(default)]
    pub seed: Option<u64>,
}

/// A table or an array of tables, read as a list.
fn one_or_many<'de, D, T>(d: D) -> Result<Option<Vec<T>>, D::Error>
where
    D: serde::Deserializer<'de>,
    T: serde::de::DeserializeOwned,
{
    struct V<T>(std::marker::PhantomData<T>);
    impl<'de, T: serde::de::DeserializeOwned> serde::de::Visitor<'de> for V<T> {
        type Value = Vec<T>;
        fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
            f.write_str("a damage table or an array of damage tables")
        }
        fn visit_map<A: serde::de::MapAccess<'de>>(self, map: A) -> Result<Vec<T>, A::Error> {
            Ok(vec![T::deserialize(serde::de::value::MapAccessDeserializer::new(map))?])
        }
        fn visit_seq<A: serde::de::SeqAccess<'de>>(self, mut seq: A) -> Result<Vec<T>, A::Error> {
            let mut out = Vec::new();
            while let Some(t) = seq.next_element()? {
                out.push(t);
            }
            Ok(out)
        }
    }
    d.deserialize_any(V(std::marker::PhantomData)).map(Some)
}

/// Equation of state tables, tagged by `type`.
#[derive(Clone, Debug, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum EosFile {
    /// Mie-Grueneisen.
    MieGruneisen(MieGruneisenFile),
    /// Tillotson.
    Tillotson(TillotsonFile),
    /// Ideal gas.
    IdealGas(IdealGasFile),
}

/// Mie-Grueneisen constants.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MieGruneisenFile {
    /// kg/m^3.
    pub rho0: Real,
    /// m/s.
    pub c0: Real,
    /// Hugoniot slope.
    pub s: Real,
    /// Grueneisen coefficient.
    pub gamma0: Real,
    /// Tensile cut-off (Pa, negative).
    #[serde(default)]
    pub min_pressure: Option<Real>,
}

/// Tillotson constants.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TillotsonFile {
    /// kg/m^3.
    pub rho0: Real,
    /// Dimensionless.
    pub a: Real,
    /// Dimensionless.
    pub b: Real,
    /// Pa.
    #[serde(rename = "A")]
    pub big_a: Real,
    /// Pa.
    #[serde(rename = "B")]
    pub big_b: Real,
    /// Dimensionless.
    pub alpha: Real,
    /// Dimensionless.
    pub beta: Real,
    /// J/kg.
    pub e0: Real,
    /// J/kg.
    pub e_iv: Real,
    /// J/kg.
    pub e_cv: Real,
    /// Pa.
    #[serde(default)]
    pub min_pressure: Option<Real>,
}

/// Ideal gas constants.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct IdealGasFile {
    /// Ratio of specific heats.
    pub gamma: Real,
    /// Reference density for lattice masses (kg/m^3).
    pub rho0: Real,
    /// Pa.
    #[serde(default)]
    pub min_pressure: Option<Real>,
}

/// Strength tables, tagged by `type`.
#[derive(Clone, Debug, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum StrengthFile {
    /// Constant yield stress.
    ElasticPerfectlyPlastic(EppFile),
    /// Johnson-Cook.
    JohnsonCook(JohnsonCookFile),
}

/// Elastic-perfectly-plastic constants.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EppFile {
    /// Pa.
    pub shear_modulus: Real,
    /// Pa.
    pub yield_stress: Real,
}

/// Johnson-Cook constants.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JohnsonCookFile {
    /// Pa.
    pub shear_modulus: Real,
    /// Pa.
    pub a: Real,
    /// Pa.
    pub b: Real,
    /// Hardening exponent.
    pub n: Real,
    /// Strain-rate coefficient.
    pub c: Real,
    /// Thermal exponent.
    pub m: Real,
    /// K.
    pub t_melt: Real,
    /// K (default 293.15).
    #[serde(default)]
    pub t_room: Option<Real>,
    /// K (default `t_room`).
    #[serde(default)]
    pub t_initial: Option<Real>,
    /// J/(kg K).
    pub cv: Real,
    /// 1/s (default 1).
    #[serde(default)]
    pub rate_ref: Option<Real>,
    /// 1/s (default 0.002... as the paper's Table 1).
    #[serde(default)]
    pub rate_min: Option<Real>,
}
