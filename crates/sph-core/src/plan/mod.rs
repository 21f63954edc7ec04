//! The plan: which stages a scene runs, in order, and which fields it allocates. The planner
//! reads the resolved scenario and switches effects on only when the scene calls for them: a scene
//! without strength runs no strength stage and allocates no deviatoric stress; a scene without a
//! wall makes no ghost or repulsive particles; no artificial heat unless asked; a fixed `h` runs no
//! `h` update; no artificial stress tensor unless `[sph] artificial_stress` is given.
//! `sph plan FILE.toml` prints it.
//!
//! Stages are a closed set (an enum), so the step loop is a plain `match`
//! (`solver::stages::Solver::run_stage`): [`Plan::stages`] is the list that
//! [`crate::solver::Solver::step`] executes, in its order, and what `sph plan` prints. The pair
//! loops inside the stages are monomorphised over the kernel and the fused terms (see
//! `solver::stages::force_pass::pass`). A stage that is needed before and after the force pass
//! (the smoothing length with the continuity density, the Benz `h`) appears twice.

use crate::kernel::KernelKind;
use crate::material::DamageModel;
use crate::neighbors::NeighbourSearch;
use crate::particles::Fields;
use crate::scenario::{ArtificialStress, DensityKind, KernelGradient, Scenario, SmoothingScheme, TimeStep};
use std::fmt;

mod stage;
pub use stage::Stage;

/// The resolved plan of a scene.
#[derive(Clone, Debug, PartialEq)]
pub struct Plan {
    /// Stages of one step, in order.
    pub stages: Vec<Stage>,
    /// Optional fields allocated.
    pub fields: Fields,
    /// Kernel.
    pub kernel: KernelKind,
    /// Any material has a strength model.
    pub strength: bool,
    /// Artificial viscosity on.
    pub viscosity: bool,
    /// Artificial heat on.
    pub heat: bool,
    /// Balsara shear limiter on the viscosity.
    pub balsara: bool,
    /// The viscosity's limited linear reconstruction of the velocity jump.
    pub reconstruction: bool,
    /// Monaghan / Gray-Monaghan-Swift artificial stress, when on.
    pub artificial_stress: Option<ArtificialStress>,
    /// Randles-Libersky kernel-gradient correction on.
    pub kernel_correction: bool,
    /// XSPH `epsilon`, when on.
    pub xsph: Option<crate::math::Real>,
    /// Mirror ghosts on.
    pub ghosts: bool,
    /// Repulsive wall particles on.
    pub repulsive: bool,
    /// Density approach.
    pub density: DensityKind,
    /// Smoothing scheme.
    pub smoothing: SmoothingScheme,
    /// Time step.
    pub time_step: TimeStep,
    /// Neighbour search.
    pub neighbour_search: NeighbourSearch,
    /// Each material's damage models, by material name (only materials that have any).
    pub damage: Vec<(String, Vec<DamageModel>)>,
}

/// The stages of a step for a scene, in the order they run.
fn stage_list(sc: &Scenario, strength: bool, ghosts: bool, repulsive: bool, damage: bool) -> Vec<Stage> {
    let summation = sc.density == DensityKind::Summation;
    let benz = sc.smoothing.scheme == SmoothingScheme::Benz;
    let ml = sc.smoothing.scheme == SmoothingScheme::MonaghanLattanzio;
    let asph = sc.smoothing.scheme == SmoothingScheme::Anisotropic;
    let mut stages = vec![Stage::TimeStep];
    let mut push = |on: bool, stage: Stage| {
        if on {
            stages.push(stage);
        }
    };
    push(benz, Stage::SmoothingLengthBenz);
    push(asph, Stage::SmoothingTensor);
    push(true, Stage::HalfKick);
    push(ml && !summation, Stage::SmoothingLengthMl);
    push(sc.xsph.is_some(), Stage::Xsph);
    push(true, Stage::Drift);
    // The evaluation of the rates at the new positions (`Plan::evaluation_range`).
    push(true, Stage::Neighbours);
    push(ghosts && summation, Stage::Ghosts);
    push(summation, Stage::SummationDensity);
    push(ml && summation, Stage::SmoothingLengthMl);
    push(true, Stage::Eos);
    push(strength, Stage::YieldProjection);
    push(damage, Stage::Damage);
    push(ghosts, Stage::Ghosts);
    push(sc.kernel_gradient == KernelGradient::Corrected, Stage::KernelCorrection);
    push(sc.artificial_stress.is_some(), Stage::ArtificialStress);
    push(true, Stage::ForcePass);
    push(asph, Stage::SmoothingTensorRate);
    push(strength, Stage::StressRate);
    push(repulsive, Stage::RepulsiveWall);
    push(sc.walls.iter().any(|w| w.friction > 0.0), Stage::WallFriction);
    // The end of the evaluation.
    push(true, Stage::FinalKick);
    push(benz, Stage::SmoothingLengthBenz);
    push(asph, Stage::SmoothingTensor);
    push(ml && !summation, Stage::SmoothingLengthMl);
    push(strength, Stage::RadialReturn);
    push(true, Stage::CommitRates);
    push(sc.viscosity.is_some_and(|v| v.switch.is_some()), Stage::ViscositySwitch);
    for stage in [Stage::EnergyAccounts, Stage::HealthCheck, Stage::EnergyRecord] {
        push(true, stage);
    }
    stages
}

impl Plan {
    /// The positions in [`Plan::stages`] of the evaluation of the rates: the stages after the drift
    /// and before the final kick, which are also the evaluation that starts a run.
    pub fn evaluation_range(&self) -> std::ops::Range<usize> {
        let start = self.stages.iter().position(|s| *s == Stage::Drift).map_or(0, |k| k + 1);
        let end = self.stages.iter().position(|s| *s == Stage::FinalKick).unwrap_or(self.stages.len());
        start..end.max(start)
    }

    /// Compose the plan for a scenario.
    pub fn new(sc: &Scenario) -> Plan {
        let strength = sc.materials.iter().any(|m| m.strength.is_some());
        let temperature = sc.materials.iter().any(|m| {
            m.strength.as_ref().is_some_and(|s| {
                use crate::material::StrengthModel;
                s.needs_temperature()
            })
        });
        let ghosts = sc.walls.iter().any(|w| w.ghosts);
        let repulsive = sc.walls.iter().any(|w| w.repulsive.is_some());
        let damage: Vec<(String, Vec<DamageModel>)> = (sc.materials.iter())
            .filter(|m| !m.damage.is_empty())
            .map(|m| (m.name.clone(), m.damage.clone()))
            .collect();
        let stages = stage_list(sc, strength, ghosts, repulsive, !damage.is_empty());
        Plan {
            stages,
            fields: Fields {
                strength,
                temperature,
                damage: !damage.is_empty(),
                viscosity_switch: sc.viscosity.is_some_and(|v| v.switch.is_some()),
                anisotropic: sc.smoothing.scheme == SmoothingScheme::Anisotropic,
            },
            kernel: sc.kernel,
            strength,
            viscosity: sc.viscosity.is_some(),
            heat: sc.heat.is_some(),
            balsara: sc.viscosity.is_some_and(|v| v.balsara),
            reconstruction: sc.viscosity.is_some_and(|v| v.reconstruction),
            artificial_stress: sc.artificial_stress,
            kernel_correction: sc.kernel_gradient == KernelGradient::Corrected,
            xsph: sc.xsph,
            ghosts,
            repulsive,
            density: sc.density,
            smoothing: sc.smoothing.scheme,
            time_step: sc.time_step,
            neighbour_search: sc.neighbour_search,
            damage,
        }
    }

    /// Names of the allocated per-particle fields, from the field table ([`crate::fields`]):
    /// transients of one evaluation are marked, mirror ghosts are listed as extra rows.
    pub fn field_names(&self) -> Vec<String> {
        let present =
            crate::fields::FIELDS.iter().filter(|f| f.presence.holds(self.fields, self.artificial_stress.is_some()));
        let mut f: Vec<String> =
            present.map(|f| if f.output { f.name.to_string() } else { format!("{} (transient)", f.name) }).collect();
        if self.ghosts {
            f.push("ghost rows".into());
        }
        f
    }

    /// The terms fused into the neighbour pass, with their equation references.
    pub fn pass_terms(&self) -> Vec<(&'static str, &'static str)> {
        let mut t = vec![
            ("continuity drho/dt", "paper Eq. 1a"),
            ("momentum, pressure", "paper Eq. 2a"),
            ("energy, pressure work", "paper Eq. 2b"),
        ];
        if self.strength {
            t.push(("momentum, deviatoric stress", "paper Eq. 2a (Libersky et al. 1993)"));
            t.push(("velocity gradient L", "docs/physics.md, Libersky et al. 1993"));
        }
        if self.viscosity {
            t.push(("Monaghan-Gingold viscosity Pi_ij", "Monaghan & Gingold 1983"));
            if self.balsara {
                t.push(("Balsara shear limiter on Pi_ij", "Balsara 1995"));
            }
            if self.fields.viscosity_switch {
                t.push(("shock switch on Pi_ij, (m_i + m_j)/2", "Morris & Monaghan 1997"));
            }
            if self.reconstruction {
                t.push(("Pi_ij of the van Leer-limited midpoint jump", "Frontiere, Raskin & Owen 2017"));
            }
        }
        if self.heat {
            t.push(("artificial heat H_i", "Monaghan 1995; paper Eq. 2b"));
        }
        if self.artificial_stress.is_some() {
            t.push((
                "artificial stress m_j f_ij^n (R_i + R_j) grad W and its work in de/dt",
                "Monaghan 2000; Gray, Monaghan & Swift 2001",
            ));
        }
        if self.kernel_correction {
            t.push((
                "corrected gradients: (L_i + L_j)/2 grad W in the exchanges, L_i grad W in L",
                "Randles & Libersky 1996; Bonet & Lok 1999",
            ));
        }
        if self.smoothing == SmoothingScheme::Anisotropic {
            t.push((
                "ellipsoidal kernels: W_i = det(H_i) w(|H_i x|), H_i = A_i^(-1/2), grad_i W_ij and W_ij the means of the two; h_ij along x_ij in Pi_ij",
                "Shapiro et al. 1996; Owen et al. 1998",
            ));
        }
        if self.ghosts {
            t.push(("mirror ghost neighbours", "Libersky et al. 1993"));
        }
        t
    }

    fn stage_note(&self, s: Stage) -> String {
        match s {
            Stage::TimeStep => match self.time_step {
                TimeStep::Constant(dt) => format!("constant dt = {dt:e} s"),
                TimeStep::Cfl { courant: c, viscous } => format!(
                    "CFL, dt = {c} min(h/(c + |v|{}), sqrt(h/|a|)) (Libersky-Petschek; Monaghan 1992){}",
                    if viscous { " + 1.2 (alpha c_s + beta h |div v|)" } else { "" },
                    if self.strength { ", c longitudinal sqrt(c^2 + 4G/3rho)" } else { "" }
                ),
            },
            Stage::HalfKick => "v, e, S += dt/2 rates; rho by exp(dt/2 d ln rho/dt) (leapfrog, kick-drift-kick)".into(),
            Stage::Xsph => format!(
                "v_x = v^(n+1/2) + {} sum_j (m_j/rho_ij) (v_j - v_i) W_ij at x^n, mirror rows included (Monaghan 1989)",
                self.xsph.unwrap_or(0.0)
            ),
            Stage::Drift => match self.xsph {
                None => "x += dt v^(n+1/2) (paper Eq. 1d)".into(),
                Some(_) => "x += dt v_x, the XSPH velocity (Monaghan 1989)".into(),
            },
            Stage::Neighbours => match self.neighbour_search {
                NeighbourSearch::CellGrid => "cell grid, Verlet skin, sorted CSR rows".into(),
                NeighbourSearch::KdTree => {
                    "kiddo kd-tree radius queries, Verlet skin, sorted CSR rows (the cell grid's lists)".into()
                }
            },
            Stage::Ghosts => {
                "mirror rows: x, v (free slip), m, rho, p, e, h, S_g = R S R, A_g = R A R (Libersky et al. 1993)".into()
            }
            Stage::SummationDensity => {
                "rho = sum m W / sum V W over the same material, Shepard-normalised, V = V0 n0 / n, n = sum W (paper section 3.2)".into()
            }
            Stage::SmoothingLengthMl => "h = kappa (m/rho)^(1/3) (Monaghan & Lattanzio 1985)".into(),
            Stage::Eos => "p, c per body (Mie-Grueneisen / Tillotson / ideal gas / a user's Eos)".into(),
            Stage::YieldProjection => "predicted S <- S Y/sigma* where sigma* > Y, nothing committed (Wilkins 1984)".into(),
            Stage::Damage => {
                let models: Vec<String> = (self.damage.iter())
                    .flat_map(|(mat, ms)| ms.iter().map(move |m| format!("{mat}: {} [{}]", m.name(), m.equation())))
                    .collect();
                format!(
                    "{}; then p_D = (1 - D) p for p < 0, S_D = (1 - D) S in the pass (Benz & Asphaug 1994)",
                    models.join("; ")
                )
            }
            Stage::ArtificialStress => {
                let a = self.artificial_stress.unwrap_or(ArtificialStress { epsilon: 0.0, exponent: 0.0 });
                format!(
                    "R_i in the principal frame of sigma = -p I + S: R'_aa = -{} sigma'_aa/rho^2 where sigma'_aa > 0; f_ij = W(r)/W(dp), n = {} (Monaghan 2000; Gray, Monaghan & Swift 2001)",
                    a.epsilon, a.exponent
                )
            }
            Stage::KernelCorrection => format!(
                "L_i = B_i^-1, B_i = -sum_j V_j grad_i W_ij (x) x_ij, eigenvalues of B floored at {}; ghosts R L R^T (Randles & Libersky 1996)",
                crate::solver::terms::kernel_correction::LAMBDA_MIN
            ),
            Stage::ForcePass => format!(
                "{} kernel; terms: {}",
                self.kernel.name(),
                self.pass_terms().iter().map(|(a, b)| format!("{a} [{b}]")).collect::<Vec<_>>().join("; ")
            ),
            Stage::RepulsiveWall => "D((r0/r)^n1 - (r0/r)^n2) x/r^2 (Monaghan 1994)".into(),
            Stage::WallFriction => "contact layer d < (m/rho)^(1/3): a_t = -min(mu (p - n.S.n) (m/rho)^(2/3)/m, |v_t|/dt) v_t/|v_t|, de = -a_t.v_t (Coulomb friction)".into(),
            Stage::StressRate => {
                "Jaumann: dS/dt = 2G edot' + S Omega^T + Omega S; de += S:edot/rho; S kicked (row ends of the force pass)"
                    .into()
            }
            Stage::SmoothingLengthBenz => {
                "dh/dt = -(1/3)(h/rho) drho/dt (Benz 1990), as d ln h = -(1/3) d ln rho; half kick before the pass, final kick after".into()
            }
            Stage::SmoothingTensor => {
                "A <- F A F^T, F = I + (dt/2) L, each semi-axis within [h0/r, h0 r], h = largest semi-axis (ASPH: Shapiro et al. 1996, Owen et al. 1998); half kick before the pass, final kick after".into()
            }
            Stage::SmoothingTensorRate => {
                "L_i = sum_j (m_j/rho_j) (v_j - v_i) (x) grad_i W_ij with the ellipsoidal kernels, for dA/dt = L A + A L^T".into()
            }
            Stage::FinalKick => "v, e, rho += dt/2 rates at the new state (S at the row ends of the pass)".into(),
            Stage::RadialReturn => {
                let jc = self.damage.iter().any(|(_, ms)| ms.iter().any(|m| matches!(m, DamageModel::JohnsonCook(_))));
                format!(
                    "S <- S Y/sigma*, d eps_p = (sigma* - Y)/3G, dW_p (paper Eqs. 3-4; Wilkins 1984){}",
                    if jc { "; Johnson-Cook fracture dD = d eps_p / eps_f (Johnson & Cook 1985)" } else { "" }
                )
            }
            Stage::CommitRates => "the new rates replace the half-step state in the rate slots".into(),
            Stage::ViscositySwitch => "dm/dt = max(-div v, 0)(1 - m) - (m - m_min) l c/h, integrated exactly over dt (Morris & Monaghan 1997)".into(),
            Stage::EnergyAccounts => {
                "t += dt; viscous dissipation and wall work by the trapezoid rule (plastic work in the radial return)".into()
            }
            Stage::HealthCheck => "finite x, v, e, p, S; finite positive rho, c, h; dt not collapsed below 1e-6 dt0; total energy not grown by 10%".into(),
            Stage::EnergyRecord => "kinetic, internal, plastic work, viscous dissipation, wall work; probes".into(),
        }
    }
}

impl fmt::Display for Plan {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "kernel: {}", self.kernel.name())?;
        writeln!(f, "density: {:?}", self.density)?;
        writeln!(f, "smoothing: {:?}", self.smoothing)?;
        writeln!(f, "neighbour_search: {}", self.neighbour_search.name())?;
        writeln!(f, "fields: {}", self.field_names().join(", "))?;
        writeln!(f, "stages:")?;
        for (k, s) in self.stages.iter().enumerate() {
            writeln!(f, "  {:>2}. {:<22} {}", k + 1, s.name(), self.stage_note(*s))?;
        }
        Ok(())
    }
}
