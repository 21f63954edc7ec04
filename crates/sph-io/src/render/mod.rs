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
mod style;
mod xy;

pub use energy::{read_energy_csv, render_energy, EnergyRow};
pub use fragments::{read_fragments_csv, render_fragments, FragmentRow};
pub use xy::{render_xy, XyChart, XySeries};

use crate::error::{Error, Result};
use crate::snapshot::{field_info, Snapshot, STRESS_COMPONENTS};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;
use style::{category, colour_map, display_unit, nice_ticks, plot_err, register_fonts, shade, tick, write_png, FONT};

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

type Area<'a> = DrawingArea<BitMapBackend<'a>, Shift>;

fn draw_err<E: std::fmt::Debug>(path: &Path) -> impl Fn(E) -> Error + '_ {
    move |e| plot_err(path, format!("{e:?}"))
}

/// Draw one snapshot to a PNG file (written atomically).
pub fn render_snapshot(snap: &Snapshot, pic: &Picture, path: &Path) -> Result<()> {
    register_fonts();
    let (w, h) = pic.size;
    if w < 200 || h < 150 {
        return Err(plot_err(path, format!("picture size {w}x{h} is too small (at least 200x150)")));
    }
    // Colours of the particles first: an unknown field fails before anything is drawn.
    let positions = snap.positions();
    let n = positions.len();
    let body = snap.u32("body_id").unwrap_or(&[]);
    let material = snap.u32("material_id").unwrap_or(&[]);
    let (colours, key): (Vec<RGBColor>, Key) = match &pic.colouring {
        Colouring::Material => (
            material.iter().map(|&m| category(m as usize)).collect(),
            Key::Categories(used(material, &snap.material_names)),
        ),
        Colouring::Body => {
            (body.iter().map(|&b| category(b as usize)).collect(), Key::Categories(used(body, &snap.body_names)))
        }
        Colouring::Field(name) => {
            let (values, units) = field_values(snap, name)?;
            let (lo, hi) = pic.range.unwrap_or_else(|| value_range(&values));
            let span = if hi > lo { hi - lo } else { 1.0 };
            let c = values.iter().map(|v| colour_map((v - lo) / span)).collect();
            (c, Key::Bar { name: name.clone(), units, lo, hi })
        }
    };
    // Screen coordinates, depth and disc size of each particle.
    let mass = snap.f64("mass").map(|m| m.0).unwrap_or(&[]);
    let rho = snap.f64("density").map(|m| m.0).unwrap_or(&[]);
    let hl = snap.f64("smoothing_length").map(|m| m.0).unwrap_or(&[]);
    let mut items: Vec<(f64, f64, f64, f64, RGBColor)> = (0..n)
        .filter(|&i| positions[i].iter().all(|v| v.is_finite()))
        .map(|i| {
            let (u, v, d) = pic.view.project(positions[i]);
            let vol = mass.get(i).zip(rho.get(i)).map(|(m, r)| m / r).filter(|v| v.is_finite() && *v > 0.0);
            let diameter = vol.map(f64::cbrt).unwrap_or_else(|| hl.get(i).copied().unwrap_or(0.0) / 1.25);
            (u, v, d, diameter, colours.get(i).copied().unwrap_or(BLACK))
        })
        .collect();
    items.sort_by(|a, b| a.2.total_cmp(&b.2));
    let bounds = pic.bounds.unwrap_or_else(|| Bounds::of(&[snap]));
    let (mut u0, mut u1, mut v0, mut v1) = (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY);
    for c in bounds.corners() {
        let (u, v, _) = pic.view.project(c);
        u0 = u0.min(u);
        u1 = u1.max(u);
        v0 = v0.min(v);
        v1 = v1.max(v);
    }
    let dmax = items.iter().map(|it| it.3).fold(0.0, f64::max);
    let pad = 0.04 * (u1 - u0).max(v1 - v0).max(1e-9) + dmax;
    let (u0, u1, v0, v1) = (u0 - pad, u1 + pad, v0 - pad, v1 + pad);
    let (dlo, dhi) = items.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), it| (a.min(it.2), b.max(it.2)));

    let mut buf = vec![255u8; (w * h * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
        let e = draw_err(path);
        root.fill(&WHITE).map_err(&e)?;
        let (title, body_area) = root.split_vertically(48);
        let title_text = format!(
            "{}   t = {} \u{b5}s   (step {})   {}, {}",
            snap.scenario_name,
            fmt_us(snap.time),
            snap.step,
            pic.view.title(),
            pic.colouring.name()
        );
        title
            .draw_text(&title_text, &(FONT, 24).into_font().style(FontStyle::Bold).color(&BLACK), (16, 14))
            .map_err(&e)?;
        let side = 190u32.min(w / 3);
        let (plot, key_area) = body_area.split_horizontally(w - side);
        let axes = pic.view != View::Oblique;
        let (xl, yl) = if axes { (50, 70) } else { (0, 0) };
        let probe = ChartBuilder::on(&plot)
            .margin(16)
            .x_label_area_size(xl)
            .y_label_area_size(yl)
            .build_cartesian_2d(0.0..1.0, 0.0..1.0)
            .map_err(&e)?;
        let (pw, ph) = probe.plotting_area().dim_in_pixel();
        drop(probe);
        // Equal scales on both axes: widen the range that has room to spare.
        let scale = (pw as f64 / (u1 - u0)).min(ph as f64 / (v1 - v0));
        let (cu, cv) = (0.5 * (u0 + u1), 0.5 * (v0 + v1));
        let (hu, hv) = (0.5 * pw as f64 / scale, 0.5 * ph as f64 / scale);
        let mm = 1e3;
        let mut chart = ChartBuilder::on(&plot)
            .margin(16)
            .x_label_area_size(xl)
            .y_label_area_size(yl)
            .build_cartesian_2d((cu - hu) * mm..(cu + hu) * mm, (cv - hv) * mm..(cv + hv) * mm)
            .map_err(&e)?;
        if axes {
            let (xd, yd) = match pic.view {
                View::Top => ("x (mm)", "y (mm)"),
                _ => ("x (mm)", "z (mm)"),
            };
            chart
                .configure_mesh()
                .x_desc(xd)
                .y_desc(yd)
                .max_light_lines(1)
                .light_line_style(RGBColor(245, 245, 245))
                .bold_line_style(RGBColor(220, 220, 220))
                .label_style((FONT, 16))
                .axis_desc_style((FONT, 18))
                .x_label_formatter(&|v| tick(*v))
                .y_label_formatter(&|v| tick(*v))
                .draw()
                .map_err(&e)?;
        }
        let depth_span = if dhi > dlo { dhi - dlo } else { 1.0 };
        if pic.view == View::Oblique {
            // Shaded by depth, with two lighter off-centre discs towards the light (upper left)
            // that give each particle a rounded look; drawn particle by particle, far to near.
            chart
                .draw_series(items.iter().map(|&(u, v, d, dia, c)| {
                    let r = (0.5 * dia * scale).max(1.0);
                    let base = shade(c, 0.55 + 0.45 * (d - dlo) / depth_span);
                    let big = r >= 3.0;
                    let lit = |lift: f64| {
                        let l = |x: u8| {
                            if big {
                                (x as f64 + lift * (255.0 - x as f64)).round() as u8
                            } else {
                                x
                            }
                        };
                        RGBColor(l(base.0), l(base.1), l(base.2))
                    };
                    let (o1, o2) = ((0.18 * r).round() as i32, (0.34 * r).round() as i32);
                    EmptyElement::at((u * mm, v * mm))
                        + Circle::new((0, 0), r.round() as u32, base.filled())
                        + Circle::new((-o1, -o1), (0.62 * r).round() as u32, lit(0.22).filled())
                        + Circle::new((-o2, -o2), (0.3 * r).round() as u32, lit(0.5).filled())
                }))
                .map_err(&e)?;
            draw_triad(&plot, path)?;
        } else {
            chart
                .draw_series(items.iter().map(|&(u, v, _, dia, c)| {
                    // A darker rim separates touching particles of one colour.
                    let r = (0.5 * dia * scale).max(1.0);
                    let rim = if r >= 3.0 { shade(c, 0.7) } else { c };
                    EmptyElement::at((u * mm, v * mm))
                        + Circle::new((0, 0), r.round() as u32, c.filled())
                        + Circle::new((0, 0), r.round() as u32, rim.stroke_width(1))
                }))
                .map_err(&e)?;
        }
        draw_key(&key_area, &key, path)?;
        root.present().map_err(&e)?;
    }
    write_png(path, &buf, (w, h))
}

/// Microseconds with a sensible number of decimals.
fn fmt_us(t: f64) -> String {
    let us = t * 1e6;
    if us == 0.0 {
        "0".into()
    } else if us.abs() >= 100.0 {
        format!("{us:.1}")
    } else if us.abs() >= 1.0 {
        format!("{us:.2}")
    } else {
        format!("{us:.3}")
    }
}

enum Key {
    Categories(Vec<(usize, String)>),
    Bar { name: String, units: &'static str, lo: f64, hi: f64 },
}

/// The categories present, with their names.
fn used(ids: &[u32], names: &[String]) -> Vec<(usize, String)> {
    let mut present: Vec<usize> = ids.iter().map(|&k| k as usize).collect();
    present.sort_unstable();
    present.dedup();
    present.into_iter().map(|k| (k, names.get(k).cloned().unwrap_or_else(|| format!("#{k}")))).collect()
}

fn draw_key(area: &Area<'_>, key: &Key, path: &Path) -> Result<()> {
    let e = draw_err(path);
    let (_, h) = area.dim_in_pixel();
    match key {
        Key::Categories(items) => {
            let mut y = 30;
            for (k, name) in items {
                area.draw(&Rectangle::new([(10, y), (30, y + 20)], category(*k).filled())).map_err(&e)?;
                area.draw_text(name, &(FONT, 18).into_font().color(&BLACK), (38, y + 1)).map_err(&e)?;
                y += 30;
            }
        }
        Key::Bar { name, units, lo, hi } => {
            let (factor, unit) = display_unit(units, lo.abs().max(hi.abs()));
            let label = if unit.is_empty() { name.clone() } else { format!("{name} ({unit})") };
            area.draw_text(&label, &(FONT, 16).into_font().color(&BLACK), (8, 8)).map_err(&e)?;
            let (top, bottom) = (40i32, h as i32 - 70);
            let (x0, x1) = (12i32, 40i32);
            let steps = (bottom - top).max(1);
            for k in 0..steps {
                let f = 1.0 - k as f64 / steps as f64;
                area.draw(&Rectangle::new([(x0, top + k), (x1, top + k + 1)], colour_map(f).filled())).map_err(&e)?;
            }
            area.draw(&Rectangle::new([(x0, top), (x1, bottom)], BLACK.stroke_width(1))).map_err(&e)?;
            for v in nice_ticks(lo / factor, hi / factor, 6) {
                let f = (v * factor - lo) / (hi - lo);
                let y = bottom - ((bottom - top) as f64 * f).round() as i32;
                area.draw(&PathElement::new(vec![(x1, y), (x1 + 6, y)], BLACK.stroke_width(1))).map_err(&e)?;
                area.draw_text(&tick(v), &(FONT, 15).into_font().color(&BLACK), (x1 + 10, y - 8)).map_err(&e)?;
            }
        }
    }
    Ok(())
}

/// The x, y, z directions of the 3D view, drawn in the lower left corner.
fn draw_triad(area: &Area<'_>, path: &Path) -> Result<()> {
    let e = draw_err(path);
    let (_, h) = area.dim_in_pixel();
    let origin = (60i32, h as i32 - 60);
    let len = 40.0;
    for (k, name) in ["x", "y", "z"].iter().enumerate() {
        let mut p = [0.0; 3];
        p[k] = 1.0;
        let (u, v, _) = View::Oblique.project(p);
        let tip = (origin.0 + (len * u).round() as i32, origin.1 - (len * v).round() as i32);
        area.draw(&PathElement::new(vec![origin, tip], BLACK.stroke_width(2))).map_err(&e)?;
        let lab = (origin.0 + (1.3 * len * u).round() as i32 - 4, origin.1 - (1.3 * len * v).round() as i32 - 8);
        area.draw_text(name, &(FONT, 16).into_font().color(&BLACK), lab).map_err(&e)?;
    }
    Ok(())
}
