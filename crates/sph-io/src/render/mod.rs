//! PNG pictures of snapshots and of the energy history, in the manner of Zhou, Liu & Lou (2006):
//! top, side and 3D views of the particles (Figs. 2, 7-12) and the energy accounts against time
//! (Figs. 3 and 6); and the cumulative fragment mass distribution of a run that asks for fragments.
//!
//! Views (z is "up", the axis of the Taylor bar and the wall normal of the standard cases):
//! - [`View::Top`]: looking down the z axis onto the x-y plane;
//! - [`View::Side`]: looking along +y onto the x-z plane;
//! - [`View::Oblique`]: an orthographic 3D view from azimuth -60 degrees, elevation 25 degrees,
//!   with the particles shaded by depth.
//!
//! Particles are drawn as discs of their own size (diameter `(m/rho)^(1/3)`, the lattice spacing
//! of an undeformed body), nearest last, coloured by material, by body, or by a field on the
//! viridis map with a colour bar. The time is written in the title.

mod energy;
mod fragments;
mod particles;
mod style;
mod xy;

pub use energy::{read_energy_csv, render_energy, EnergyRow};
pub use fragments::{read_fragments_csv, render_fragments, FragmentRow};
pub use particles::render_snapshot;
pub use xy::{render_xy, XyChart, XySeries};

use crate::error::{Error, Result};
use crate::snapshot::{field_info, Snapshot, STRESS_COMPONENTS};

/// A viewpoint.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum View {
    /// Onto the x-y plane, looking down z.
    Top,
    /// Onto the x-z plane, looking along +y.
    Side,
    /// Orthographic 3D view (azimuth -60 degrees, elevation 25 degrees).
    Oblique,
}

impl View {
    /// All views, in the order of the paper's figures (top, side, 3D).
    pub const ALL: [View; 3] = [View::Top, View::Side, View::Oblique];

    /// Parse `top`, `side` or `3d`.
    pub fn parse(s: &str) -> Option<View> {
        match s.trim().to_ascii_lowercase().as_str() {
            "top" => Some(View::Top),
            "side" => Some(View::Side),
            "3d" | "oblique" => Some(View::Oblique),
            _ => None,
        }
    }

    /// The name used in file names and titles.
    pub fn name(self) -> &'static str {
        match self {
            View::Top => "top",
            View::Side => "side",
            View::Oblique => "3d",
        }
    }

    fn title(self) -> &'static str {
        match self {
            View::Top => "top view (x-y)",
            View::Side => "side view (x-z)",
            View::Oblique => "3D view",
        }
    }

    /// Screen coordinates `(u, v)` and depth (larger is nearer the viewer) of a point.
    pub fn project(self, p: [f64; 3]) -> (f64, f64, f64) {
        match self {
            View::Top => (p[0], p[1], p[2]),
            View::Side => (p[0], p[2], -p[1]),
            View::Oblique => {
                let (c, r, u) = oblique_basis();
                let dot = |a: [f64; 3]| a[0] * p[0] + a[1] * p[1] + a[2] * p[2];
                (dot(r), dot(u), dot(c))
            }
        }
    }
}

/// Camera direction `c` (from the scene towards the viewer), screen right `r` and screen up `u`.
fn oblique_basis() -> ([f64; 3], [f64; 3], [f64; 3]) {
    let (az, el) = ((-60.0f64).to_radians(), 25.0f64.to_radians());
    let c = [el.cos() * az.cos(), el.cos() * az.sin(), el.sin()];
    let r = [-az.sin(), az.cos(), 0.0];
    // u = c x r
    let u = [c[1] * r[2] - c[2] * r[1], c[2] * r[0] - c[0] * r[2], c[0] * r[1] - c[1] * r[0]];
    (c, r, u)
}

/// What the particles are coloured by.
#[derive(Clone, Debug, PartialEq)]
pub enum Colouring {
    /// The material (legend with the material names).
    Material,
    /// The body (legend with the body names).
    Body,
    /// A scalar field (colour bar): a scalar dataset name (`density`, `pressure`,
    /// `internal_energy`, `smoothing_length`, `sound_speed`, `von_mises_stress`, `plastic_strain`,
    /// `temperature`), `speed` (|velocity|), `velocity_x|y|z`, or `deviatoric_stress_xx|yy|zz|xy|xz|yz`.
    Field(String),
}

impl Colouring {
    /// Parse a `--field` value.
    pub fn parse(s: &str) -> Colouring {
        match s {
            "material" => Colouring::Material,
            "body" => Colouring::Body,
            other => Colouring::Field(other.to_string()),
        }
    }

    /// The name used in file names.
    pub fn name(&self) -> &str {
        match self {
            Colouring::Material => "material",
            Colouring::Body => "body",
            Colouring::Field(f) => f,
        }
    }
}

/// The colourings a snapshot offers (for `--field` and its error message).
pub fn available_fields(snap: &Snapshot) -> Vec<String> {
    let mut out = vec!["material".to_string(), "body".to_string(), "speed".to_string()];
    out.extend(["velocity_x", "velocity_y", "velocity_z"].map(String::from));
    for (name, col) in &snap.columns {
        if let crate::snapshot::Column::F64 { components, .. } = col {
            match *components {
                1 => out.push(name.clone()),
                6 => out.extend(STRESS_COMPONENTS.iter().map(|c| format!("{name}_{c}"))),
                _ => {}
            }
        }
    }
    out
}

/// The values (SI) and SI units of a field colouring, one per particle.
pub fn field_values(snap: &Snapshot, name: &str) -> Result<(Vec<f64>, &'static str)> {
    let unknown = || {
        Error::format(
            &snap.path,
            format!("no field `{name}` in this snapshot; available: {}", available_fields(snap).join(", ")),
        )
    };
    let component = |ds: &str, k: usize| -> Option<Vec<f64>> {
        let (d, c) = snap.f64(ds)?;
        Some(d.chunks_exact(c).map(|r| r[k]).collect())
    };
    if name == "speed" {
        let (v, _) = snap.f64("velocity").ok_or_else(unknown)?;
        return Ok((v.chunks_exact(3).map(|r| (r[0] * r[0] + r[1] * r[1] + r[2] * r[2]).sqrt()).collect(), "m/s"));
    }
    if let Some(axis) = name.strip_prefix("velocity_") {
        let k = ["x", "y", "z"].iter().position(|a| *a == axis).ok_or_else(unknown)?;
        return Ok((component("velocity", k).ok_or_else(unknown)?, "m/s"));
    }
    if let Some(comp) = name.strip_prefix("deviatoric_stress_") {
        let k = STRESS_COMPONENTS.iter().position(|a| *a == comp).ok_or_else(unknown)?;
        return Ok((component("deviatoric_stress", k).ok_or_else(unknown)?, "Pa"));
    }
    let info =
        field_info(name).filter(|f| f.components() == 1 && f.kind == crate::snapshot::Kind::F64).ok_or_else(unknown)?;
    let (d, _) = snap.f64(name).ok_or_else(unknown)?;
    Ok((d.to_vec(), info.unit))
}

/// An axis-aligned box (m).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bounds {
    /// Lower corner.
    pub min: [f64; 3],
    /// Upper corner.
    pub max: [f64; 3],
}

impl Bounds {
    /// The box around every finite particle position of the snapshots.
    pub fn of(snaps: &[&Snapshot]) -> Bounds {
        let mut b = Bounds { min: [f64::INFINITY; 3], max: [f64::NEG_INFINITY; 3] };
        for s in snaps {
            for p in s.positions() {
                if p.iter().all(|v| v.is_finite()) {
                    for (k, v) in p.iter().enumerate() {
                        b.min[k] = b.min[k].min(*v);
                        b.max[k] = b.max[k].max(*v);
                    }
                }
            }
        }
        if !b.min[0].is_finite() {
            b = Bounds { min: [0.0; 3], max: [1e-3; 3] };
        }
        b
    }

    fn corners(&self) -> impl Iterator<Item = [f64; 3]> + '_ {
        (0..8).map(move |k| {
            [
                if k & 1 == 0 { self.min[0] } else { self.max[0] },
                if k & 2 == 0 { self.min[1] } else { self.max[1] },
                if k & 4 == 0 { self.min[2] } else { self.max[2] },
            ]
        })
    }
}

/// How to draw one picture.
#[derive(Clone, Debug, PartialEq)]
pub struct Picture {
    /// Viewpoint.
    pub view: View,
    /// Colouring.
    pub colouring: Colouring,
    /// Image size in pixels.
    pub size: (u32, u32),
    /// Colour range of a field (SI); `None`: the field's range in this snapshot.
    pub range: Option<(f64, f64)>,
    /// Region shown; `None`: the particles of this snapshot. Shared bounds keep frames of a series
    /// at one scale.
    pub bounds: Option<Bounds>,
}

impl Picture {
    /// A picture of the given view and colouring at 1200 x 900 pixels.
    pub fn new(view: View, colouring: Colouring) -> Picture {
        Picture { view, colouring, size: (1200, 900), range: None, bounds: None }
    }
}

/// The range of finite values (lo < hi guaranteed).
pub fn value_range(values: &[f64]) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for &v in values.iter().filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    if hi <= lo {
        let pad = if lo == 0.0 { 1.0 } else { lo.abs() * 1e-3 };
        return (lo - pad, hi + pad);
    }
    (lo, hi)
}
