//! Drawing one snapshot: particle discs of their own size, nearest last, on equal axes, with
//! the title, the key of the colouring and, in the 3D view, the axes triad.

use super::style::{
    category, colour_map, display_unit, nice_ticks, plot_err, register_fonts, shade, tick, write_png, FONT,
};
use super::{field_values, value_range, Bounds, Colouring, Picture, View};
use crate::error::{Error, Result};
use crate::snapshot::Snapshot;
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

type Area<'a> = DrawingArea<BitMapBackend<'a>, Shift>;
type Chart<'a, 'b> = ChartContext<'a, BitMapBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// One particle on the screen: `u`, `v` (m), depth, disc diameter (m), colour.
type Item = (f64, f64, f64, f64, RGBColor);

/// The window of the picture in screen coordinates (m): `u0, u1, v0, v1`.
type Window = (f64, f64, f64, f64);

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
    let (colours, key) = colours(snap, pic)?;
    let items = project(snap, pic, &colours);
    let window = window(snap, pic, &items);
    let mut buf = vec![255u8; (w * h * 3) as usize];
    draw(&mut buf, snap, pic, &items, window, &key, path)?;
    write_png(path, &buf, (w, h))
}

/// The colour of every particle and the key that explains them.
fn colours(snap: &Snapshot, pic: &Picture) -> Result<(Vec<RGBColor>, Key)> {
    let body = snap.u32("body_id").unwrap_or(&[]);
    let material = snap.u32("material_id").unwrap_or(&[]);
    Ok(match &pic.colouring {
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
    })
}

/// Screen coordinates, depth and disc size of each particle with finite coordinates, far to near.
fn project(snap: &Snapshot, pic: &Picture, colours: &[RGBColor]) -> Vec<Item> {
    let positions = snap.positions();
    let mass = snap.f64("mass").map(|m| m.0).unwrap_or(&[]);
    let rho = snap.f64("density").map(|m| m.0).unwrap_or(&[]);
    let hl = snap.f64("smoothing_length").map(|m| m.0).unwrap_or(&[]);
    let mut items: Vec<Item> = (0..positions.len())
        .filter(|&i| positions[i].iter().all(|v| v.is_finite()))
        .map(|i| {
            let (u, v, d) = pic.view.project(positions[i]);
            let vol = mass.get(i).zip(rho.get(i)).map(|(m, r)| m / r).filter(|v| v.is_finite() && *v > 0.0);
            let diameter = vol.map(f64::cbrt).unwrap_or_else(|| hl.get(i).copied().unwrap_or(0.0) / 1.25);
            (u, v, d, diameter, colours.get(i).copied().unwrap_or(BLACK))
        })
        .collect();
    items.sort_by(|a, b| a.2.total_cmp(&b.2));
    items
}

/// The projected bounds (the picture's, or the snapshot's own), padded by the largest disc.
fn window(snap: &Snapshot, pic: &Picture, items: &[Item]) -> Window {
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
    (u0 - pad, u1 + pad, v0 - pad, v1 + pad)
}

/// Draw title, particles and key into the RGB buffer `buf`.
fn draw(
    buf: &mut [u8],
    snap: &Snapshot,
    pic: &Picture,
    items: &[Item],
    (u0, u1, v0, v1): Window,
    key: &Key,
    path: &Path,
) -> Result<()> {
    let (w, h) = pic.size;
    let root = BitMapBackend::with_buffer(buf, (w, h)).into_drawing_area();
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
    title.draw_text(&title_text, &(FONT, 24).into_font().style(FontStyle::Bold).color(&BLACK), (16, 14)).map_err(&e)?;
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
        draw_mesh(&mut chart, pic.view, path)?;
    }
    draw_particles(&mut chart, items, scale, pic.view, path)?;
    if pic.view == View::Oblique {
        draw_triad(&plot, path)?;
    }
    draw_key(&key_area, key, path)?;
    root.present().map_err(&e)?;
    Ok(())
}

/// The axes in millimetres of a top or side view.
fn draw_mesh(chart: &mut Chart<'_, '_>, view: View, path: &Path) -> Result<()> {
    let e = draw_err(path);
    let (xd, yd) = match view {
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
        .map_err(&e)
}

/// The particle discs, far to near, `scale` pixels per metre.
fn draw_particles(chart: &mut Chart<'_, '_>, items: &[Item], scale: f64, view: View, path: &Path) -> Result<()> {
    let e = draw_err(path);
    let mm = 1e3;
    let (dlo, dhi) = items.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), it| (a.min(it.2), b.max(it.2)));
    let depth_span = if dhi > dlo { dhi - dlo } else { 1.0 };
    if view == View::Oblique {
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
    Ok(())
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

/// The key beside the plot: the categories shown, or a colour bar of a field.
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

/// Draw the key into its area.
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
