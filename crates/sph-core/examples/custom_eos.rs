//! A user's equation of state and strength law, defined outside `sph-core`, running through the
//! unchanged solver from the Rust API: `cargo run --release -p sph-core --example custom_eos`.
//!
//! - [`Murnaghan`]: `p = (K0/n) ((rho/rho0)^n - 1)`, `c^2 = dp/drho = (K0/rho0) (rho/rho0)^(n-1)`
//!   (Murnaghan 1944; no dependence on `e`, so no `dp/de` term in `c^2`);
//! - [`LinearHardening`]: `Y = Y0 + H eps_p` with the library's radial return, and a temperature
//!   `T = T0 + e/C_v` (not used by `Y`, reported in the temperature field), to show that the
//!   solver takes it from the model.
//!
//! A scenario is read from TOML with built-in models as placeholders, and the material's models
//! are replaced by the user's ([`with_user_models`]); the TOML keeps working for the rest of the
//! scene (bodies, walls, output).

use sph_core::material::{CustomEos, CustomStrength, Eos, EosModel, StrengthKind, StrengthModel, StrengthState};
use sph_core::math::Real;
use sph_core::scenario::{parse_scenario, Scenario};
use sph_core::solver::Solver;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;

/// The Murnaghan equation of state; `calls` counts the slices it evaluated.
#[derive(Debug, Default)]
pub struct Murnaghan {
    /// Reference density (kg/m^3).
    pub rho0: Real,
    /// Bulk modulus at rest (Pa).
    pub k0: Real,
    /// Its pressure derivative `n = dK/dp`.
    pub n: Real,
    /// Slices evaluated (to show that the solver calls it).
    pub calls: Arc<AtomicUsize>,
}

impl Eos for Murnaghan {
    fn eval(&self, rho: Real, _e: Real) -> (Real, Real) {
        let x = rho / self.rho0;
        let p = self.k0 / self.n * (x.powf(self.n) - 1.0);
        let c = (self.k0 / self.rho0 * x.powf(self.n - 1.0)).sqrt();
        (p, c)
    }
    fn rho0(&self) -> Real {
        self.rho0
    }
    fn name(&self) -> &'static str {
        "murnaghan"
    }
    fn eval_slice(&self, rho: &[Real], e: &[Real], p: &mut [Real], c: &mut [Real]) {
        self.calls.fetch_add(1, Ordering::Relaxed);
        for k in 0..rho.len() {
            (p[k], c[k]) = self.eval(rho[k], e[k]);
        }
    }
}

/// Linear isotropic hardening, `Y = Y0 + H eps_p`, with a temperature `T = T0 + e/C_v`.
#[derive(Debug, Default)]
pub struct LinearHardening {
    /// Shear modulus (Pa).
    pub shear_modulus: Real,
    /// Initial yield stress (Pa).
    pub y0: Real,
    /// Hardening modulus (Pa).
    pub hardening: Real,
    /// Initial temperature (K).
    pub t0: Real,
    /// Specific heat (J/(kg K)).
    pub cv: Real,
}

impl StrengthModel for LinearHardening {
    fn shear_modulus(&self) -> Real {
        self.shear_modulus
    }
    fn yield_stress(&self, state: &StrengthState) -> Real {
        self.y0 + self.hardening * state.plastic_strain
    }
    fn needs_temperature(&self) -> bool {
        true
    }
    fn temperature(&self, e: Real) -> Option<Real> {
        Some(self.t0 + e / self.cv)
    }
    fn name(&self) -> &'static str {
        "linear_hardening"
    }
}

/// A copper-like bar on a rigid wall, with built-in models the user's replace.
pub const SCENE: &str = r#"
name = "custom_models"
end_time = 1.5e-6
[[material]]
name = "user"
eos = { type = "mie_gruneisen", rho0 = 8930.0, c0 = 3940.0, s = 1.49, gamma0 = 2.0 }
strength = { type = "elastic_perfectly_plastic", shear_modulus = 46e9, yield_stress = 90e6 }
[[body]]
name = "bar"
material = "user"
shape = { type = "cylinder", base = [0.0, 0.0, 0.0], axis = [0.0, 0.0, 1.0], radius = 1.5e-3, length = 5e-3 }
spacing = 0.5e-3
velocity = [0.0, 0.0, -200.0]
[[wall]]
type = "rigid_plane"
point = [0.0, 0.0, 0.0]
normal = [0.0, 0.0, 1.0]
"#;

/// The scene with material 0's models replaced by the user's.
pub fn with_user_models(mut scenario: Scenario, eos: Murnaghan, strength: LinearHardening) -> Scenario {
    let m = &mut scenario.materials[0];
    m.eos = EosModel::Custom(CustomEos::new(eos));
    m.strength = Some(StrengthKind::Custom(CustomStrength::new(strength)));
    scenario
}

/// The models of the example.
pub fn models() -> (Murnaghan, LinearHardening) {
    let eos = Murnaghan { rho0: 8930.0, k0: 137e9, n: 5.0, calls: Arc::default() };
    let strength = LinearHardening { shear_modulus: 46e9, y0: 120e6, hardening: 1e9, t0: 293.0, cv: 383.0 };
    (eos, strength)
}

fn main() {
    let (eos, strength) = models();
    let calls = eos.calls.clone();
    let scenario = with_user_models(parse_scenario(SCENE, "custom.toml").expect("valid scene"), eos, strength);
    let mut solver = Solver::new(scenario);
    solver.run(|_| true).expect("stable");
    let p = &solver.particles;
    let p_max = p.p[..p.n_real].iter().cloned().fold(Real::NEG_INFINITY, Real::max);
    let eps_max = p.eps_p.as_ref().map_or(0.0, |e| e[..p.n_real].iter().cloned().fold(0.0, Real::max));
    println!(
        "{} steps; EOS slices evaluated {}; peak pressure {:.3e} Pa; peak plastic strain {:.4}; plastic work {:.3e} J",
        solver.clock.step,
        calls.load(Ordering::Relaxed),
        p_max,
        eps_max,
        solver.energy().plastic_work
    );
}
