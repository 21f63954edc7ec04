//! Damage and failure models (docs/damage.md): a scalar damage `D` per particle, from 0 (intact)
//! to 1 (failed), that each model of a material's `damage` list drives, and one rule for what
//! damage does to the stress (Benz & Asphaug 1994, Icarus 107, 98, section 2.3):
//!
//! - tension is carried in proportion to what is left, `p_D = (1 - D) p` for `p < 0`, and
//!   compression in full, `p_D = p` for `p >= 0`;
//! - the deviatoric stress is carried in proportion, `S_D = (1 - D) S`.
//!
//! Failed material (`D = 1`) therefore carries no tension and no shear, but still carries
//! compression: a failed region closes up again and resists further compaction like a fluid.
//! The undamaged pressure `p` (what the equation of state gives) and the undamaged deviator `S`
//! (what the Jaumann rate and the radial return evolve) are the state each model tests; the
//! damaged `p_D`, `S_D` are what the momentum and energy equations see. Damage never heals.
//!
//! The models:
//! - [`PressureCutOff`]: spall where the undamaged pressure falls below `-spall_strength`;
//! - [`JohnsonCookFracture`]: cumulative plastic-strain damage (Johnson & Cook 1985);
//! - [`GradyKipp`]: tensile fragmentation from Weibull flaws (Grady & Kipp 1980, as Benz &
//!   Asphaug 1994, 1995 use it in SPH).

mod cut_off;
mod grady_kipp;
mod johnson_cook;

pub use cut_off::PressureCutOff;
pub use grady_kipp::{young_modulus, FlawSet, GradyKipp};
pub use johnson_cook::JohnsonCookFracture;

use crate::math::{Real, Sym3};
use std::sync::Arc;

/// What a damage law sees of one particle in the damage stage (the undamaged state).
#[derive(Clone, Copy, Debug)]
pub struct DamageInput {
    /// Undamaged pressure (Pa).
    pub pressure: Real,
    /// Undamaged total stress `-p I + S` (Pa).
    pub stress: Sym3,
    /// Time step (s).
    pub dt: Real,
    /// Kernel support radius `SUPPORT h` (m).
    pub support_radius: Real,
    /// The particle's global id: its row in one process (the setup's order), the same on any
    /// number of ranks and whichever rank holds the particle.
    pub particle: usize,
}

/// A damage law defined outside `sph-core` ([`DamageModel::Custom`]): it updates the particle's
/// damage `D` in the damage stage, after the built-in models of the material, once per step and
/// particle (`dt > 0`, `D < 1`). Damage never heals: a result below `d` or above 1 is clamped.
/// Calls come from several threads at once, in no fixed order. On several ranks each particle's
/// call is made by the rank that owns it at that step (which changes as the rows move between
/// ranks), the others taking the result: a law that keeps state of its own keeps it per process,
/// so give it the state as data read by `particle` (a table fixed at the setup) rather than
/// state written in `update`.
pub trait DamageLaw {
    /// The new damage from the current `d` and the undamaged state.
    fn update(&self, d: Real, input: &DamageInput) -> Real;
    /// A short name for plans and metadata.
    fn name(&self) -> &'static str {
        "custom"
    }
    /// The law's equation and source, for `sph plan`.
    fn equation(&self) -> &'static str {
        "a user's damage law"
    }
}

/// A user's damage law, shared.
#[derive(Clone)]
pub struct CustomDamage(pub Arc<dyn DamageLaw + Send + Sync>);

impl CustomDamage {
    /// Wrap a law.
    pub fn new(law: impl DamageLaw + Send + Sync + 'static) -> CustomDamage {
        CustomDamage(Arc::new(law))
    }
}

impl std::fmt::Debug for CustomDamage {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "CustomDamage({})", self.0.name())
    }
}

/// Two custom laws are equal when they are the same law.
impl PartialEq for CustomDamage {
    fn eq(&self, other: &Self) -> bool {
        Arc::ptr_eq(&self.0, &other.0)
    }
}

/// A damage model of a material (a material may name several; they drive one `D`).
#[derive(Clone, Debug, PartialEq)]
pub enum DamageModel {
    /// Tensile pressure cut-off (spall).
    PressureCutOff(PressureCutOff),
    /// Johnson-Cook fracture.
    JohnsonCook(JohnsonCookFracture),
    /// Grady-Kipp tensile fragmentation.
    GradyKipp(GradyKipp),
    /// A law defined outside `sph-core`.
    Custom(CustomDamage),
}

impl DamageModel {
    /// A short name for plans and metadata.
    pub fn name(&self) -> &'static str {
        match self {
            DamageModel::PressureCutOff(_) => "pressure_cut_off",
            DamageModel::JohnsonCook(_) => "johnson_cook",
            DamageModel::GradyKipp(_) => "grady_kipp",
            DamageModel::Custom(c) => c.0.name(),
        }
    }

    /// The model's equation and source, for `sph plan`.
    pub fn equation(&self) -> &'static str {
        match self {
            DamageModel::Custom(c) => c.0.equation(),
            DamageModel::PressureCutOff(_) => "D = 1 where p < -sigma_spall (spall cut-off)",
            DamageModel::JohnsonCook(_) => {
                "dD = d eps_p / eps_f, eps_f = [D1 + D2 exp(D3 sigma*)][1 + D4 ln eps_dot*][1 + D5 T*] \
                 (Johnson & Cook 1985)"
            }
            DamageModel::GradyKipp(_) => {
                "d(D^1/3)/dt = c_g / R_s once eps > eps_min, D <= n_act / n_flaws, Weibull flaws \
                 eps_j = (j / (k V))^(1/m) (Grady & Kipp 1980; Benz & Asphaug 1994, 1995)"
            }
        }
    }
}

/// The damaged pressure `p_D = (1 - D) p` in tension (`p < 0`), `p` in compression (Benz &
/// Asphaug 1994, section 2.3).
#[inline]
pub fn damaged_pressure(p: Real, d: Real) -> Real {
    if p < 0.0 {
        (1.0 - d) * p
    } else {
        p
    }
}

/// The damaged deviatoric stress `S_D = (1 - D) S` (Benz & Asphaug 1994, section 2.3).
#[inline]
pub fn damaged_deviator(s: &Sym3, d: Real) -> Sym3 {
    *s * (1.0 - d)
}

/// The largest principal value of a symmetric tensor (for the total stress `-p I + S`: the
/// largest principal tension when positive). Closed form of the cubic's largest root
/// (trigonometric solution); a pure function. Near a double root the arc cosine loses half the
/// digits: the error is below about `1e-7` of the tensor's norm, far below any flaw threshold's
/// resolution.
pub fn max_principal(t: &Sym3) -> Real {
    let q = (t.xx + t.yy + t.zz) / 3.0;
    let p1 = t.xy * t.xy + t.xz * t.xz + t.yz * t.yz;
    let (a, b, c) = (t.xx - q, t.yy - q, t.zz - q);
    let p2 = a * a + b * b + c * c + 2.0 * p1;
    if p2 <= 0.0 {
        return q;
    }
    let p = (p2 / 6.0).sqrt();
    // det((T - q I) / p) / 2, clamped to [-1, 1] against round-off.
    let det = a * (b * c - t.yz * t.yz) - t.xy * (t.xy * c - t.yz * t.xz) + t.xz * (t.xy * t.yz - b * t.xz);
    let r = (det / (2.0 * p * p * p)).clamp(-1.0, 1.0);
    q + 2.0 * p * (r.acos() / 3.0).cos()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::{Mat3, Vec3};

    /// Damage scales tension and shear but never compression.
    #[test]
    fn damage_scales_tension_and_shear_only() {
        assert_eq!(damaged_pressure(-2e9, 0.25), -1.5e9);
        assert_eq!(damaged_pressure(3e9, 0.9), 3e9);
        assert_eq!(damaged_pressure(-2e9, 1.0), 0.0);
        let s = Sym3 { xx: 2.0, yy: -1.0, zz: -1.0, xy: 0.5, xz: 0.0, yz: 0.25 };
        assert_eq!(damaged_deviator(&s, 0.5), s * 0.5);
    }

    /// The closed-form largest eigenvalue agrees with nalgebra's symmetric eigen-decomposition
    /// on rotated diagonal tensors, and on a multiple root.
    #[test]
    fn max_principal_matches_an_eigen_decomposition() {
        let rot = crate::scenario::geometry::rotation(Vec3::new(0.3, -1.0, 0.7), 41.0);
        let m = rot.matrix();
        for d in [[3e6, -1e6, -5e6], [-1.0, -2.0, -3.0], [2.0, 2.0, -7.0], [4.0, 4.0, 4.0]] {
            let t = Sym3::sym_part(&(m * Mat3::from_diagonal(&Vec3::new(d[0], d[1], d[2])) * m.transpose()));
            let want = d.iter().cloned().fold(Real::NEG_INFINITY, Real::max);
            let got = max_principal(&t);
            let norm = d.iter().map(|x| x * x).sum::<Real>().sqrt();
            assert!((got - want).abs() <= 1e-7 * norm, "{d:?}: {got} vs {want}");
        }
    }
}
