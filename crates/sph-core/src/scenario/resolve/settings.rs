//! `[sph]`: kernel-independent settings of the method, each with its default and its checks.

use super::{Ctx, R};
use crate::math::Real;
use crate::scenario::file::{
    ArtificialStressFile, CflFile, MorrisMonaghanFile, ReconstructionKind, SmoothingFile, SphFile, TimeStepFile,
    ViscositySwitchFile,
};
use crate::scenario::locate::KeyPath;
use crate::scenario::{ArtificialStress, Heat, Smoothing, SmoothingScheme, TimeStep, Viscosity, ViscositySwitch};

/// The checked `[sph]` settings that need more than a copy.
pub(super) struct SphSettings {
    pub smoothing: Smoothing,
    pub viscosity: Option<Viscosity>,
    pub time_step: TimeStep,
    pub heat: Option<Heat>,
    pub artificial_stress: Option<ArtificialStress>,
    pub skin_fraction: Real,
    pub xsph: Option<Real>,
}

impl Ctx<'_> {
    /// Check `[sph]`, in the order the keys are documented.
    pub(super) fn sph_settings(&self, raw: &SphFile) -> R<SphSettings> {
        let viscosity = self.viscosity(raw)?;
        self.anisotropic_alone(raw)?;
        Ok(SphSettings {
            smoothing: self.smoothing(raw)?,
            time_step: self.time_step(raw, viscosity.is_some())?,
            viscosity,
            heat: self.heat(raw)?,
            artificial_stress: self.artificial_stress(raw)?,
            skin_fraction: self.skin_fraction(raw)?,
            xsph: self.xsph(raw)?,
        })
    }

    /// `[sph] smoothing`: constant `h` with factor 1.2 unless given; `max_ratio` at least 1 (default 4).
    fn smoothing(&self, raw: &SphFile) -> R<Smoothing> {
        let sph = KeyPath::root().key("sph");
        Ok(match &raw.smoothing {
            None => Smoothing {
                scheme: SmoothingScheme::Constant,
                factor: SmoothingFile::DEFAULT_FACTOR,
                max_ratio: SmoothingFile::DEFAULT_MAX_RATIO,
            },
            Some(s) => {
                let p = sph.key("smoothing");
                let factor = match s.factor {
                    Some(f) => self.positive(&p.key("factor"), f, "smoothing factor")?,
                    None => SmoothingFile::DEFAULT_FACTOR,
                };
                let max_ratio = match s.max_ratio {
                    Some(r) if r.is_finite() && r >= 1.0 => r,
                    Some(r) => {
                        return Err(self.err(&p.key("max_ratio"), format!("max_ratio must be at least 1, got {r}")))
                    }
                    None => SmoothingFile::DEFAULT_MAX_RATIO,
                };
                Smoothing { scheme: s.scheme, factor, max_ratio }
            }
        })
    }

    /// `[sph] viscosity`: alpha = beta = 1 unless given; none when both are zero.
    fn viscosity(&self, raw: &SphFile) -> R<Option<Viscosity>> {
        let sph = KeyPath::root().key("sph");
        Ok(match &raw.viscosity {
            None => Some(Viscosity::plain(1.0, 1.0)),
            Some(v) => {
                let p = sph.key("viscosity");
                let alpha = self.non_negative(&p.key("alpha"), v.alpha, "alpha")?;
                let beta = self.non_negative(&p.key("beta"), v.beta, "beta")?;
                let switch = match &v.switch {
                    None => None,
                    Some(ViscositySwitchFile::MorrisMonaghan(mm)) => Some(self.morris_monaghan(&p.key("switch"), mm)?),
                };
                let balsara = v.balsara.unwrap_or(false);
                let reconstruction = v.reconstruction.unwrap_or_default() == ReconstructionKind::VanLeer;
                (alpha > 0.0 || beta > 0.0).then_some(Viscosity { alpha, beta, balsara, switch, reconstruction })
            }
        })
    }

    /// `[sph.viscosity] switch = { type = "morris_monaghan" }`: `min` in [0, 1) (default 0.1),
    /// `decay` positive (default 0.2).
    fn morris_monaghan(&self, p: &KeyPath, mm: &MorrisMonaghanFile) -> R<ViscositySwitch> {
        let min = mm.min.unwrap_or(MorrisMonaghanFile::DEFAULT_MIN);
        if !(min.is_finite() && (0.0..1.0).contains(&min)) {
            return Err(self.err(&p.key("min"), format!("the smallest multiplier must lie in [0, 1), got {min}")));
        }
        let decay =
            self.positive(&p.key("decay"), mm.decay.unwrap_or(MorrisMonaghanFile::DEFAULT_DECAY), "decay constant")?;
        Ok(ViscositySwitch { min, decay })
    }

    /// `[sph] time_step`: a positive constant `dt`, or CFL with a Courant number in (0, 1) (default 0.3)
    /// and the viscous signal speed on request.
    /// `viscous` needs a viscosity (`has_viscosity`): a switch with nothing to act on is refused.
    fn time_step(&self, raw: &SphFile, has_viscosity: bool) -> R<TimeStep> {
        let sph = KeyPath::root().key("sph");
        Ok(match &raw.time_step {
            None => TimeStep::Cfl { courant: CflFile::DEFAULT_COURANT, viscous: false },
            Some(TimeStepFile::Constant(c)) => {
                TimeStep::Constant(self.positive(&sph.key("time_step").key("dt"), c.dt, "dt (s)")?)
            }
            Some(TimeStepFile::Cfl(c)) => {
                let k = c.courant.unwrap_or(CflFile::DEFAULT_COURANT);
                if !(k > 0.0 && k < 1.0) {
                    return Err(self.err(
                        &sph.key("time_step").key("courant"),
                        format!("the Courant number must lie in (0, 1), got {k}"),
                    ));
                }
                let viscous = c.viscous.unwrap_or(false);
                if viscous && !has_viscosity {
                    return Err(self.err(
                        &sph.key("time_step").key("viscous"),
                        "viscous = true adds the artificial viscosity's signal speed, but the viscosity is off (alpha = beta = 0)",
                    ));
                }
                TimeStep::Cfl { courant: k, viscous }
            }
        })
    }

    /// `[sph] heat`: artificial heat only when the table is given.
    fn heat(&self, raw: &SphFile) -> R<Option<Heat>> {
        let sph = KeyPath::root().key("sph");
        Ok(match &raw.heat {
            None => None,
            Some(h) => {
                let p = sph.key("heat");
                Some(Heat {
                    g1: self.non_negative(&p.key("g1"), h.g1, "g1")?,
                    g2: self.non_negative(&p.key("g2"), h.g2, "g2")?,
                })
            }
        })
    }

    /// `[sph] artificial_stress`: epsilon positive (default 0.3), exponent at least 1 (default 4).
    fn artificial_stress(&self, raw: &SphFile) -> R<Option<ArtificialStress>> {
        let sph = KeyPath::root().key("sph");
        Ok(match &raw.artificial_stress {
            None => None,
            Some(a) => {
                let p = sph.key("artificial_stress");
                let epsilon = match a.epsilon {
                    Some(e) => self.positive(&p.key("epsilon"), e, "artificial stress epsilon")?,
                    None => ArtificialStressFile::DEFAULT_EPSILON,
                };
                let exponent = match a.exponent {
                    Some(n) if n.is_finite() && n >= 1.0 => n,
                    Some(n) => {
                        return Err(self.err(
                            &p.key("exponent"),
                            format!("the artificial stress exponent must be at least 1, got {n}"),
                        ))
                    }
                    None => ArtificialStressFile::DEFAULT_EXPONENT,
                };
                Some(ArtificialStress { epsilon, exponent })
            }
        })
    }

    /// `[sph] neighbour_skin`: a fraction of the search radius in [0, 2] (default 0.15).
    fn skin_fraction(&self, raw: &SphFile) -> R<Real> {
        let sph = KeyPath::root().key("sph");
        Ok(match raw.neighbour_skin {
            Some(s) if s.is_finite() && (0.0..=2.0).contains(&s) => s,
            Some(s) => {
                return Err(self.err(&sph.key("neighbour_skin"), format!("neighbour_skin must lie in [0, 2], got {s}")))
            }
            None => SphFile::DEFAULT_NEIGHBOUR_SKIN,
        })
    }

    /// `[sph] xsph`: epsilon in [0, 1]; none when absent or 0.
    /// Anisotropic smoothing has its ellipsoidal kernels in the force pass, the summation density
    /// and the time step only: a scene that asks for it together with an option whose pair sums
    /// still take the spherical kernel of `h` is refused, naming that option's key.
    fn anisotropic_alone(&self, raw: &SphFile) -> R<()> {
        use crate::scenario::file::KernelGradient;
        if raw.smoothing.as_ref().is_none_or(|s| s.scheme != SmoothingScheme::Anisotropic) {
            return Ok(());
        }
        let sph = KeyPath::root().key("sph");
        let other = if raw.kernel_gradient == KernelGradient::Corrected {
            Some("kernel_gradient")
        } else if raw.xsph.is_some_and(|e| e > 0.0) {
            Some("xsph")
        } else if raw.artificial_stress.is_some() {
            Some("artificial_stress")
        } else {
            None
        };
        match other {
            Some(key) => Err(self.err(
                &sph.key(key),
                format!("{key} is not available with anisotropic smoothing (smoothing.scheme = \"anisotropic\"): its pair sums take the spherical kernel of h"),
            )),
            None => Ok(()),
        }
    }

    fn xsph(&self, raw: &SphFile) -> R<Option<Real>> {
        let sph = KeyPath::root().key("sph");
        Ok(match raw.xsph {
            Some(e) if e.is_finite() && (0.0..=1.0).contains(&e) => (e > 0.0).then_some(e),
            Some(e) => return Err(self.err(&sph.key("xsph"), format!("xsph (epsilon) must lie in [0, 1], got {e}"))),
            None => None,
        })
    }
}
