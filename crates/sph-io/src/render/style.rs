//! Shared drawing pieces: the embedded font, colour maps, unit scaling, PNG encoding.

use crate::error::{Error, Result};
use plotters::style::colors::colormaps::{ColorMap, ViridisRGB};
use plotters::style::{FontStyle, RGBColor};
use std::path::Path;
use std::sync::Once;

/// The font family name every picture uses; registered from the embedded DejaVu Sans.
pub(crate) const FONT: &str = "sans-serif";

/// Register the embedded fonts (DejaVu Sans regular and bold) once per process. Pictures then
/// need no system font.
pub(crate) fn register_fonts() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        // The embedded TTF files are valid fonts; a failure here would be a packaging error, and
        // the text would then be missing from the pictures, not the pictures themselves.
        let _ = plotters::style::register_font(FONT, FontStyle::Normal, dejavu::sans::regular());
        let _ = plotters::style::register_font(FONT, FontStyle::Bold, dejavu::sans::bold());
    });
}

/// Colour of a value in `[0, 1]` on the viridis map.
pub(crate) fn colour_map(f: f64) -> RGBColor {
    let f = if f.is_finite() { f.clamp(0.0, 1.0) } else { 0.0 };
    ViridisRGB.get_color(f as f32)
}

/// Distinct colours for materials and bodies (the Tableau 10 palette).
pub(crate) const PALETTE: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
];

/// Colour of category `k`.
pub(crate) fn category(k: usize) -> RGBColor {
    PALETTE[k % PALETTE.len()]
}

/// Scale a colour by `f` (shading).
pub(crate) fn shade(c: RGBColor, f: f64) -> RGBColor {
    let s = |v: u8| ((v as f64) * f).round().clamp(0.0, 255.0) as u8;
    RGBColor(s(c.0), s(c.1), s(c.2))
}

/// A display unit for values of SI unit `units` whose magnitude reaches `max_abs`: the factor to
/// divide by and the unit label.
pub(crate) fn display_unit(units: &str, max_abs: f64) -> (f64, String) {
    let pick = |steps: &[(f64, &str)]| {
        let mut best = steps[0];
        for &s in steps {
            if max_abs >= s.0 {
                best = s;
            }
        }
        (best.0, best.1.to_string())
    };
    match units {
        "Pa" => pick(&[(1.0, "Pa"), (1e3, "kPa"), (1e6, "MPa"), (1e9, "GPa")]),
        "J/kg" => pick(&[(1.0, "J/kg"), (1e3, "kJ/kg"), (1e6, "MJ/kg")]),
        "J" => pick(&[(1e-3, "mJ"), (1.0, "J"), (1e3, "kJ"), (1e6, "MJ")]),
        "m" => (1e-3, "mm".to_string()),
        "m/s" => pick(&[(1.0, "m/s"), (1e3, "km/s")]),
        "1" | "" => (1.0, String::new()),
        other => (1.0, other.to_string()),
    }
}

/// A short number for tick labels.
pub(crate) fn tick(v: f64) -> String {
    let a = v.abs();
    if a == 0.0 {
        "0".to_string()
    } else if (1e-2..1e4).contains(&a) {
        let s = format!("{v:.3}");
        let s = s.trim_end_matches('0').trim_end_matches('.');
        s.to_string()
    } else {
        format!("{v:.2e}")
    }
}

/// Round tick values inside `[lo, hi]` (about `n` of them, steps of 1, 2 or 5 times a power of ten).
pub(crate) fn nice_ticks(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    if !(lo.is_finite() && hi.is_finite()) || hi <= lo {
        return vec![lo];
    }
    let raw = (hi - lo) / n.max(1) as f64;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0].iter().map(|m| m * mag).find(|s| *s >= raw).unwrap_or(10.0 * mag);
    let mut out = Vec::new();
    let mut k = (lo / step).ceil();
    while k * step <= hi + 1e-9 * step {
        let v = k * step;
        out.push(if v.abs() < 1e-12 * step { 0.0 } else { v });
        k += 1.0;
    }
    out
}

/// Encode an RGB buffer as PNG and write it atomically.
pub(crate) fn write_png(path: &Path, rgb: &[u8], (w, h): (u32, u32)) -> Result<()> {
    let mut bytes = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut bytes, w, h);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        let mut writer = enc.write_header().map_err(|e| plot_err(path, e))?;
        writer.write_image_data(rgb).map_err(|e| plot_err(path, e))?;
        writer.finish().map_err(|e| plot_err(path, e))?;
    }
    sph_core::output::write_atomic(path, &bytes)?;
    Ok(())
}

/// A drawing error for `path`.
pub(crate) fn plot_err(path: &Path, e: impl std::fmt::Display) -> Error {
    Error::Plot { path: path.display().to_string(), message: e.to_string() }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn units_scale_to_readable_prefixes() {
        assert_eq!(display_unit("Pa", 2.5e9), (1e9, "GPa".to_string()));
        assert_eq!(display_unit("Pa", 3e8), (1e6, "MPa".to_string()));
        assert_eq!(display_unit("Pa", 0.5), (1.0, "Pa".to_string()));
        assert_eq!(display_unit("m", 0.02), (1e-3, "mm".to_string()));
        assert_eq!(display_unit("J", 150.0), (1.0, "J".to_string()));
    }

    #[test]
    fn ticks_are_short() {
        assert_eq!(tick(0.0), "0");
        assert_eq!(tick(12.5), "12.5");
        assert_eq!(tick(2.0), "2");
        assert_eq!(tick(1.5e-5), "1.50e-5");
    }

    #[test]
    fn ticks_are_round_and_inside() {
        assert_eq!(nice_ticks(0.0, 1.0, 5), vec![0.0, 0.2, 0.4, 0.6000000000000001, 0.8, 1.0]);
        let t = nice_ticks(-2.09, 1.465, 5);
        assert_eq!(t, vec![-2.0, -1.0, 0.0, 1.0]);
        assert!(nice_ticks(7.3, 7.9, 4).iter().all(|v| (7.3..=7.9).contains(v)));
    }

    #[test]
    fn colour_map_spans_dark_to_light() {
        let lo = colour_map(0.0);
        let hi = colour_map(1.0);
        let lum = |c: RGBColor| c.0 as u32 + c.1 as u32 + c.2 as u32;
        assert!(lum(hi) > lum(lo) + 200);
        assert_eq!(colour_map(f64::NAN), lo);
    }
}
