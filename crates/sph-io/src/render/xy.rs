//! Line-and-marker charts of one quantity against another: the plots of `sph study`
//! (a measure against a swept parameter, error against wall time, time per step per effect).

use super::style::{category, plot_err, register_fonts, tick, write_png, FONT};
use crate::error::Result;
use plotters::prelude::*;
use std::path::Path;

/// One named series of `(x, y)` points, drawn as a line through markers in the given order.
#[derive(Clone, Debug, PartialEq)]
pub struct XySeries {
    /// Legend entry.
    pub name: String,
    /// The points; non-finite ones (and, on a log axis, non-positive ones) are left out.
    pub points: Vec<(f64, f64)>,
    /// Draw only the markers (no connecting line).
    pub markers_only: bool,
}

/// A chart: title, axis labels, log or linear axes, and its series.
#[derive(Clone, Debug, PartialEq)]
pub struct XyChart {
    /// Title above the plot.
    pub title: String,
    /// X axis label (with its unit).
    pub x_label: String,
    /// Y axis label (with its unit).
    pub y_label: String,
    /// Logarithmic x axis.
    pub log_x: bool,
    /// Logarithmic y axis.
    pub log_y: bool,
    /// The series.
    pub series: Vec<XySeries>,
    /// Horizontal reference lines (name, y), e.g. an experimental value.
    pub references: Vec<(String, f64)>,
}

/// Map a value onto the drawn axis (log10 on a log axis); `None` if it cannot be drawn.
fn axis_value(v: f64, log: bool) -> Option<f64> {
    match (v.is_finite(), log) {
        (false, _) => None,
        (true, true) if v > 0.0 => Some(v.log10()),
        (true, true) => None,
        (true, false) => Some(v),
    }
}

/// The drawn range `[lo, hi]` of some axis values, padded by 5 % (a unit range around one value).
fn padded_range(vals: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = vals.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| (lo.min(v), hi.max(v)));
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    if hi - lo <= 1e-12 * lo.abs().max(1e-300) {
        return (lo - 0.5, hi + 0.5);
    }
    let pad = 0.05 * (hi - lo);
    (lo - pad, hi + pad)
}

/// A tick label; on a log axis the drawn value `v` is log10 of the real one.
fn axis_tick(v: f64, log: bool) -> String {
    if log {
        tick(10f64.powf(v))
    } else {
        tick(v)
    }
}

/// Draw `chart` to a PNG file of `size` pixels (written atomically).
pub fn render_xy(chart: &XyChart, path: &Path, size: (u32, u32)) -> Result<()> {
    register_fonts();
    let (w, h) = size;
    if w < 300 || h < 200 {
        return Err(plot_err(path, format!("picture size {w}x{h} is too small (at least 300x200)")));
    }
    let drawn: Vec<Vec<(f64, f64)>> = chart
        .series
        .iter()
        .map(|s| {
            s.points
                .iter()
                .filter_map(|&(x, y)| Some((axis_value(x, chart.log_x)?, axis_value(y, chart.log_y)?)))
                .collect()
        })
        .collect();
    let refs: Vec<(String, f64)> =
        chart.references.iter().filter_map(|(n, y)| Some((n.clone(), axis_value(*y, chart.log_y)?))).collect();
    let (x0, x1) = padded_range(drawn.iter().flatten().map(|p| p.0));
    let (y0, y1) = padded_range(drawn.iter().flatten().map(|p| p.1).chain(refs.iter().map(|r| r.1)));
    let mut buf = vec![255u8; (w * h * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
        let e = |err: DrawingAreaErrorKind<_>| plot_err(path, format!("{err:?}"));
        root.fill(&WHITE).map_err(e)?;
        let (plot, key) = root.split_horizontally(w - 260.min(w / 3));
        let mut c = ChartBuilder::on(&plot)
            .caption(&chart.title, (FONT, 24).into_font().style(FontStyle::Bold))
            .margin(20)
            .x_label_area_size(55)
            .y_label_area_size(90)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(e)?;
        let (lx, ly) = (chart.log_x, chart.log_y);
        c.configure_mesh()
            .x_desc(&chart.x_label)
            .y_desc(&chart.y_label)
            .label_style((FONT, 16))
            .axis_desc_style((FONT, 19))
            .max_light_lines(1)
            .light_line_style(RGBColor(245, 245, 245))
            .bold_line_style(RGBColor(210, 210, 210))
            .x_label_formatter(&|v| axis_tick(*v, lx))
            .y_label_formatter(&|v| axis_tick(*v, ly))
            .draw()
            .map_err(e)?;
        let mut row = 0;
        for (k, (s, pts)) in chart.series.iter().zip(&drawn).enumerate() {
            let colour = category(k);
            if !s.markers_only {
                c.draw_series(LineSeries::new(pts.iter().copied(), colour.stroke_width(2))).map_err(e)?;
            }
            c.draw_series(pts.iter().map(|&p| Circle::new(p, 5, colour.filled()))).map_err(e)?;
            let y = 80 + 30 * row;
            row += 1;
            key.draw(&PathElement::new(vec![(8, y), (40, y)], colour.stroke_width(2))).map_err(e)?;
            key.draw(&Circle::new((24, y), 5, colour.filled())).map_err(e)?;
            key.draw_text(&s.name, &(FONT, 16).into_font().color(&BLACK), (48, y - 9)).map_err(e)?;
        }
        for (name, y) in &refs {
            let grey = RGBColor(90, 90, 90);
            c.draw_series(DashedLineSeries::new(vec![(x0, *y), (x1, *y)], 8, 5, grey.stroke_width(2))).map_err(e)?;
            let ky = 80 + 30 * row;
            row += 1;
            key.draw(&PathElement::new(vec![(8, ky), (40, ky)], grey.stroke_width(2))).map_err(e)?;
            key.draw_text(name, &(FONT, 16).into_font().color(&BLACK), (48, ky - 9)).map_err(e)?;
        }
        root.present().map_err(e)?;
    }
    write_png(path, &buf, (w, h))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn log_axes_drop_what_cannot_be_drawn() {
        assert_eq!(axis_value(100.0, true), Some(2.0));
        assert_eq!(axis_value(0.0, true), None);
        assert_eq!(axis_value(-1.0, false), Some(-1.0));
        assert_eq!(axis_value(f64::NAN, false), None);
    }

    #[test]
    fn a_single_value_gets_a_unit_range() {
        assert_eq!(padded_range([3.0].into_iter()), (2.5, 3.5));
        let (lo, hi) = padded_range([0.0, 10.0].into_iter());
        assert!((lo + 0.5).abs() < 1e-12 && (hi - 10.5).abs() < 1e-12);
    }

    #[test]
    fn a_chart_is_written_as_png() {
        let dir = std::env::temp_dir().join(format!("sph-xy-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("chart.png");
        let chart = XyChart {
            title: "error against cost".into(),
            x_label: "wall time (s)".into(),
            y_label: "|error|".into(),
            log_x: true,
            log_y: true,
            series: vec![XySeries {
                name: "iron".into(),
                points: vec![(1.0, 0.1), (4.0, 0.05), (0.0, 1.0)],
                markers_only: false,
            }],
            references: vec![("target".into(), 0.02)],
        };
        render_xy(&chart, &path, (900, 600)).unwrap();
        let bytes = std::fs::read(&path).unwrap();
        assert_eq!(&bytes[1..4], b"PNG");
        assert!(render_xy(&chart, &path, (100, 100)).is_err());
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
