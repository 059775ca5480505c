//! PNG figures with plotters' bitmap backend and the vendored DejaVu Sans (assets/fonts), so no
//! system font or library is needed.

use plotters::prelude::*;
use plotters::style::FontStyle;
use std::path::Path;
use std::sync::Once;

static FONT: Once = Once::new();

/// Registers the vendored font for every backend (SVG text is measured with it too).
pub fn ensure_font() {
    FONT.call_once(|| {
        let bytes: &'static [u8] = include_bytes!("../assets/fonts/DejaVuSans.ttf");
        // Registering can only fail for a malformed font, which the vendored one is not.
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, bytes);
    });
}

/// One line of a line plot.
pub struct Line<'a> {
    pub label: &'a str,
    pub points: Vec<(f64, f64)>,
    pub color: RGBColor,
}

fn bounds(points: impl Iterator<Item = (f64, f64)>) -> (f64, f64, f64, f64) {
    let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for (x, y) in points {
        if x.is_finite() && y.is_finite() {
            x0 = x0.min(x);
            x1 = x1.max(x);
            y0 = y0.min(y);
            y1 = y1.max(y);
        }
    }
    if x0 > x1 {
        return (0.0, 1.0, 0.0, 1.0);
    }
    let pad = |a: f64, b: f64| if b - a > 0.0 { 0.05 * (b - a) } else { 0.5 * a.abs().max(1.0) };
    let (px, py) = (pad(x0, x1), pad(y0, y1));
    (x0 - px, x1 + px, y0 - py, y1 + py)
}

/// Lines against a common x axis.
pub fn lines(path: &Path, title: &str, xlabel: &str, ylabel: &str, series: &[Line]) -> Result<(), String> {
    ensure_font();
    let (x0, x1, y0, y1) = bounds(series.iter().flat_map(|s| s.points.iter().copied()));
    let root = BitMapBackend::new(path, (1100, 520)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 22))
        .margin(14)
        .x_label_area_size(44)
        .y_label_area_size(70)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(|e| e.to_string())?;
    chart.configure_mesh().x_desc(xlabel).y_desc(ylabel).draw().map_err(|e| e.to_string())?;
    for s in series {
        let c = s.color;
        chart
            .draw_series(LineSeries::new(s.points.iter().copied().filter(|p| p.1.is_finite()), c.stroke_width(2)))
            .map_err(|e| e.to_string())?
            .label(s.label)
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2)));
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperLeft)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()
        .map_err(|e| e.to_string())?;
    root.present().map_err(|e| format!("cannot write {}: {e}", path.display()))
}

/// A scatter of (x, y) with the 1:1 line.
pub fn scatter_one_to_one(
    path: &Path,
    title: &str,
    xlabel: &str,
    ylabel: &str,
    pts: &[(f64, f64)],
) -> Result<(), String> {
    ensure_font();
    let (a0, a1, b0, b1) = bounds(pts.iter().copied());
    let lo = a0.min(b0);
    let hi = a1.max(b1);
    let root = BitMapBackend::new(path, (640, 620)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 20))
        .margin(14)
        .x_label_area_size(44)
        .y_label_area_size(70)
        .build_cartesian_2d(lo..hi, lo..hi)
        .map_err(|e| e.to_string())?;
    chart.configure_mesh().x_desc(xlabel).y_desc(ylabel).draw().map_err(|e| e.to_string())?;
    chart.draw_series(LineSeries::new(vec![(lo, lo), (hi, hi)], BLACK.stroke_width(1))).map_err(|e| e.to_string())?;
    chart
        .draw_series(pts.iter().map(|&p| Circle::new(p, 2, RGBColor(30, 90, 200).filled())))
        .map_err(|e| e.to_string())?;
    root.present().map_err(|e| format!("cannot write {}: {e}", path.display()))
}

/// Blue (low) → red (high) colour of v within [lo, hi].
fn colour(v: f64, lo: f64, hi: f64) -> RGBColor {
    let t = if hi > lo { ((v - lo) / (hi - lo)).clamp(0.0, 1.0) } else { 0.5 };
    let r = (255.0 * t) as u8;
    let b = (255.0 * (1.0 - t)) as u8;
    let g = (255.0 * (1.0 - (2.0 * t - 1.0).abs()) * 0.8) as u8;
    RGBColor(r, g, b)
}

/// Particles at (x, y) coloured by value, wall particles in grey, with the value range in the title.
pub fn field(
    path: &Path,
    title: &str,
    fluid: &[(f64, f64, f64)],
    walls: &[(f64, f64)],
    unit: &str,
) -> Result<(), String> {
    ensure_font();
    let (x0, x1, y0, y1) = bounds(fluid.iter().map(|p| (p.0, p.1)).chain(walls.iter().copied()));
    // The colour range spans the 2nd to 98th percentile, so a few outliers do not wash it out.
    let mut vals: Vec<f64> = fluid.iter().map(|p| p.2).filter(|v| v.is_finite()).collect();
    vals.sort_by(|a, b| a.total_cmp(b));
    let q = |f: f64| vals.get(((vals.len().max(1) - 1) as f64 * f).round() as usize).copied().unwrap_or(0.0);
    let (lo, hi) = (q(0.02), q(0.98));
    let w = 900u32;
    let h = ((w as f64) * (y1 - y0) / (x1 - x0)).clamp(300.0, 1000.0) as u32 + 60;
    let root = BitMapBackend::new(path, (w, h)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let caption = format!("{title}  (colour: {lo:.0} {unit} blue … {hi:.0} {unit} red)");
    let mut chart = ChartBuilder::on(&root)
        .caption(caption, ("sans-serif", 18))
        .margin(10)
        .x_label_area_size(36)
        .y_label_area_size(56)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(|e| e.to_string())?;
    chart.configure_mesh().x_desc("x (m)").y_desc("y (m)").draw().map_err(|e| e.to_string())?;
    chart
        .draw_series(walls.iter().map(|&p| Circle::new(p, 2, RGBColor(160, 160, 160).filled())))
        .map_err(|e| e.to_string())?;
    chart
        .draw_series(fluid.iter().map(|&(x, y, v)| Circle::new((x, y), 3, colour(v, lo, hi).filled())))
        .map_err(|e| e.to_string())?;
    root.present().map_err(|e| format!("cannot write {}: {e}", path.display()))
}
