//! The stages of a time step: the closed set that the step loop matches on, their names as
//! `sph plan` prints them, and what each reads beyond its own rows.

/// One stage of a time step, in the order of a full list.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stage {
    /// Choose `dt`.
    TimeStep,
    /// Benz smoothing length: its half kick (before the half kick uses up the density rate) and,
    /// after the force pass, its final kick.
    SmoothingLengthBenz,
    /// Anisotropic smoothing tensor: its half kick and prediction before the evaluation, its final
    /// kick after it.
    SmoothingTensor,
    /// First half kick of the evolved fields (and their prediction).
    HalfKick,
    /// Monaghan-Lattanzio smoothing length, after each density update.
    SmoothingLengthMl,
    /// XSPH velocity of the drift (opt-in: `[sph] xsph`).
    Xsph,
    /// Move the particles.
    Drift,
    /// Rebuild the neighbour lists when the skin is used up.
    Neighbours,
    /// Refresh the mirror ghost rows.
    Ghosts,
    /// Shepard-normalised summation density.
    SummationDensity,
    /// Pressure and sound speed.
    Eos,
    /// Radial return of the predicted deviator (nothing committed).
    YieldProjection,
    /// Damage from the undamaged state, then the damaged pressure (docs/damage.md).
    Damage,
    /// Kernel-correction matrices `L_i` (opt-in: `[sph] kernel_gradient = "corrected"`).
    KernelCorrection,
    /// Artificial stress tensors `R_i` from the principal stresses (opt-in).
    ArtificialStress,
    /// The fused neighbour pass.
    ForcePass,
    /// The velocity gradient that drives the anisotropic smoothing tensor.
    SmoothingTensorRate,
    /// Deviatoric stress rate (fused into the row ends of the force pass).
    StressRate,
    /// Repulsive wall particles.
    RepulsiveWall,
    /// Coulomb friction of the walls' contact layers (opt-in: a wall's `friction`).
    WallFriction,
    /// Second half kick.
    FinalKick,
    /// Radial return, plastic strain and plastic work.
    RadialReturn,
    /// The new rates become the current ones.
    CommitRates,
    /// Morris-Monaghan viscosity multipliers from the new `div v` (opt-in).
    ViscositySwitch,
    /// Clock and energy accounts.
    EnergyAccounts,
    /// Health check of the new state.
    HealthCheck,
    /// Energy history and probes, when a record is due.
    EnergyRecord,
}

impl Stage {
    /// Stage name as printed by `sph plan`.
    pub fn name(self) -> &'static str {
        match self {
            Stage::TimeStep => "time_step",
            Stage::HalfKick => "half_kick",
            Stage::Xsph => "xsph",
            Stage::Drift => "drift",
            Stage::Neighbours => "neighbours",
            Stage::Ghosts => "ghosts",
            Stage::SummationDensity => "summation_density",
            Stage::SmoothingLengthMl => "smoothing_length",
            Stage::Eos => "eos",
            Stage::YieldProjection => "yield_projection",
            Stage::Damage => "damage",
            Stage::KernelCorrection => "kernel_correction",
            Stage::ArtificialStress => "artificial_stress",
            Stage::ForcePass => "force_pass",
            Stage::RepulsiveWall => "repulsive_wall",
            Stage::WallFriction => "wall_friction",
            Stage::StressRate => "stress_rate",
            Stage::SmoothingLengthBenz => "smoothing_length_benz",
            Stage::SmoothingTensor => "smoothing_tensor",
            Stage::SmoothingTensorRate => "smoothing_tensor_rate",
            Stage::FinalKick => "final_kick",
            Stage::RadialReturn => "radial_return",
            Stage::CommitRates => "commit_rates",
            Stage::ViscositySwitch => "viscosity_switch",
            Stage::EnergyAccounts => "energy_accounts",
            Stage::HealthCheck => "health_check",
            Stage::EnergyRecord => "energy_record",
        }
    }
}
