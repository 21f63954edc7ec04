//! The named parts of a [`super::Solver`]'s state besides the particle fields
//! ([`crate::particles::Particles`]) and the public clock and accounts.

use super::stages::force_pass::pass::PassOut;
use crate::diagnostics::{ImpactFrame, TaylorExtent};
use crate::math::{Mat3, Real, Sym3, Vec3};
use crate::neighbors::NeighbourList;

/// Rates of the real particles at the current state.
///
/// During a step the half kick consumes `a`, `de`, `dlnrho` and `ds`, and their slots hold the
/// half-step state that the final kick starts from instead: `v^(n+1/2)`, `e^(n+1/2)`,
/// `rho^(n+1/2)` and `S^(n+1/2)` (see [`super::stages::kick_drift`]); the new rates wait in
/// [`HalfStep::new_rates`] (and `ds` is refilled by the pass) until
/// [`crate::plan::Stage::CommitRates`]. No copy of the state is made for the half step.
#[derive(Clone, Debug, Default)]
pub(crate) struct Rates {
    /// Acceleration (m/s^2); `v^(n+1/2)` during a step.
    pub(crate) a: Vec<Vec3>,
    /// `de/dt` (W/kg); `e^(n+1/2)` during a step.
    pub(crate) de: Vec<Real>,
    /// `(drho/dt)/rho`: the logarithmic density rate (also drives the Benz h); `rho^(n+1/2)` during
    /// a step.
    pub(crate) dlnrho: Vec<Real>,
    /// Jaumann rate of the deviatoric stress (strength only); `S^(n+1/2)` during a step.
    pub(crate) ds: Vec<Sym3>,
    /// Effective strain rate (1/s) for the rate-dependent strength.
    pub(crate) edot_eff: Vec<Real>,
    /// `div v` of the previous evaluation, for the artificial heat's diffusivity (heat only).
    pub(crate) divv: Vec<Real>,
    /// Balsara factor of each real particle, from the previous evaluation (Balsara only).
    pub(crate) balsara: Vec<Real>,
    /// The Balsara factors being evaluated (the pass reads the previous ones).
    pub(crate) balsara_next: Vec<Real>,
    /// Velocity gradient `L_i` of each real particle from the previous evaluation, for the
    /// limited reconstruction of `Pi_ij` (`reconstruction = "van_leer"` only; zero before the first).
    pub(crate) grad_v: Vec<Mat3>,
    /// The velocity gradients being evaluated (the pass reads the previous ones).
    pub(crate) grad_v_next: Vec<Mat3>,
    /// The velocity gradient `L_i` that drives the smoothing tensor, `dA/dt = L A + A L^T`, of the
    /// last evaluation (anisotropic smoothing only).
    pub(crate) tensor_rate: Vec<Mat3>,
}

impl Rates {
    /// The rates of `n` rows at rest before the first evaluation: zeros, the Balsara factors 1;
    /// the columns the plan has no use for empty.
    pub(crate) fn at_rest(n: usize, plan: &crate::plan::Plan) -> Rates {
        Rates {
            a: vec![Vec3::zeros(); n],
            de: vec![0.0; n],
            dlnrho: vec![0.0; n],
            ds: if plan.strength { vec![Sym3::ZERO; n] } else { Vec::new() },
            edot_eff: vec![0.0; n],
            divv: if plan.heat { vec![0.0; n] } else { Vec::new() },
            balsara: if plan.balsara { vec![1.0; n] } else { Vec::new() },
            balsara_next: Vec::new(),
            grad_v: if plan.reconstruction { vec![Mat3::zeros(); n] } else { Vec::new() },
            grad_v_next: Vec::new(),
            tensor_rate: Vec::new(),
        }
    }
}

/// What lives only inside a step: the new rates until the final kick has used the old ones, the
/// Benz `h^(n+1/2)`, the artificial stress of the evaluation.
#[derive(Clone, Debug, Default)]
pub(crate) struct HalfStep {
    /// The new rates of the pass, until [`crate::plan::Stage::CommitRates`].
    pub(crate) new_rates: Vec<PassOut>,
    /// `h^(n+1/2)` during a step (Benz smoothing length only).
    pub(crate) h_half: Vec<Real>,
    /// The smoothing tensor `A^(n+1/2)` during a step (anisotropic smoothing only).
    pub(crate) a_half: Vec<Sym3>,
    /// Artificial stress `R` of every row of the evaluation (artificial stress only).
    pub(crate) art: Vec<Sym3>,
    /// Initial particle spacing of every row of the evaluation (artificial stress only).
    pub(crate) spacing: Vec<Real>,
    /// Kernel-correction matrix `L` of every row of the evaluation (`[sph] kernel_gradient =
    /// "corrected"` only).
    pub(crate) correction: Vec<Sym3>,
    /// The XSPH drift velocity of every real particle, from the XSPH stage to the drift (`[sph]
    /// xsph` only).
    pub(crate) xsph: Vec<Vec3>,
}

impl HalfStep {
    /// Give back the capacity beyond every buffer's length (the rows held became fewer). The new
    /// rates are dropped: a rebuild comes before the pass that fills them.
    pub(crate) fn shrink_to_fit(&mut self) {
        self.new_rates = Vec::new();
        for v in [&mut self.h_half, &mut self.spacing] {
            v.shrink_to_fit();
        }
        for v in [&mut self.a_half, &mut self.art, &mut self.correction] {
            v.shrink_to_fit();
        }
        self.xsph.shrink_to_fit();
    }
}

/// The neighbour lists and the state they were built at (the Verlet skin).
#[derive(Clone, Debug, Default)]
pub(crate) struct Neighbours {
    /// The lists.
    pub(crate) nl: NeighbourList,
    /// Positions of the real particles at the last rebuild.
    pub(crate) x_build: Vec<Vec3>,
    /// Smoothing lengths of the real particles at the last rebuild.
    pub(crate) h_build: Vec<Real>,
    /// The Verlet skin (m).
    pub(crate) skin: Real,
}

/// Constants of the run per body or per particle, fixed at the start.
#[derive(Clone, Debug, Default)]
pub(crate) struct Constants {
    /// Initial smoothing length of each real particle (m).
    pub(crate) h0: Vec<Real>,
    /// Shear modulus of each body (Pa; 0 for a fluid).
    pub(crate) body_shear: Vec<Real>,
    /// Density floor of each body (kg/m^3).
    pub(crate) rho_floor: Vec<Real>,
    /// Melting temperature of each body's strength model, when it has one (K).
    pub(crate) t_melt: Vec<Option<Real>>,
    /// Summation density: initial volume times initial number density of each real particle.
    pub(crate) volume0_number0: Vec<Real>,
}

/// The powers of the last evaluation, integrated into the accounts by the trapezoid rule.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Powers {
    /// Viscous heating (W).
    pub(crate) viscous: Real,
    /// Power of the ghost neighbours on the real particles (W).
    pub(crate) wall: Real,
    /// Potential energy of the repulsive wall particles (J), `sum m U(r)`.
    pub(crate) repulsive_potential: Real,
}

/// The scenario's measures' reference states and the time of the next energy record.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Records {
    /// The Taylor bar at the start.
    pub(crate) initial_taylor: Option<TaylorExtent>,
    /// The crater's frame of reference.
    pub(crate) impact_frame: Option<ImpactFrame>,
    /// Time of the next energy record (s).
    pub(crate) next_record: Real,
}
