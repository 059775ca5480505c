//! The sweep figures: a 2 × 2 grid of panels, each with lines, dashed lines and markers, and
//! its legend in a strip under it (never over the data), each entry drawn as its series is.

use plotters::prelude::*;
use std::path::Path;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Style {
    Line,
    Dashed,
    /// Filled circles.
    Points,
    /// Open squares.
    Squares,
}

pub struct Series {
    pub label: String,
    pub points: Vec<(f64, f64)>,
    pub color: RGBColor,
    pub style: Style,
}

pub struct Panel {
    pub title: String,
    pub ylabel: String,
    pub series: Vec<Series>,
}

pub const BLUE: RGBColor = RGBColor(30, 90, 200);
pub const RED: RGBColor = RGBColor(210, 40, 40);
pub const GREEN: RGBColor = RGBColor(20, 150, 60);
pub const GREY: RGBColor = RGBColor(110, 110, 110);

fn range(panel: &Panel) -> (f64, f64, f64, f64) {
    let pts = panel.series.iter().flat_map(|s| s.points.iter()).filter(|p| p.0.is_finite() && p.1.is_finite());
    let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, 0.0f64, f64::MIN);
    for &(x, y) in pts {
        x0 = x0.min(x);
        x1 = x1.max(x);
        y0 = y0.min(y);
        y1 = y1.max(y);
    }
    if x0 > x1 {
        return (0.0, 1.0, 0.0, 1.0);
    }
    let px = if x1 > x0 { 0.04 * (x1 - x0) } else { 0.5 };
    let py = if y1 > y0 { 0.05 * (y1 - y0) } else { 1.0 };
    (x0 - px, x1 + px, y0, y1 + py)
}

/// Draws the panels (up to four) into one PNG; `x_names` labels integer x ticks (record suites).
pub fn panels(
    path: &Path,
    title: &str,
    xlabel: &str,
    panels: &[Panel],
    x_names: Option<&[String]>,
) -> Result<(), String> {
    crate::plot::ensure_font();
    let root = BitMapBackend::new(path, (1400, 980)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let root = root.titled(title, ("sans-serif", 26)).map_err(|e| e.to_string())?;
    for (area, panel) in root.split_evenly((2, 2)).iter().zip(panels) {
        let (x0, x1, y0, y1) = range(panel);
        let area = crate::plot::with_legend(area, &panel.series.iter().map(legend_entry).collect::<Vec<_>>())?;
        let mut chart = ChartBuilder::on(&area)
            .caption(&panel.title, ("sans-serif", 19))
            .margin(12)
            .x_label_area_size(42)
            .y_label_area_size(78)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(|e| e.to_string())?;
        let names = x_names.map(|n| n.to_vec());
        let fmt = move |x: &f64| match &names {
            Some(n) if (x - x.round()).abs() < 1e-6 && x.round() >= 1.0 => {
                n.get(x.round() as usize - 1).cloned().unwrap_or_default()
            }
            Some(_) => String::new(),
            None => crate::plot::tick_label(*x, x1 - x0),
        };
        let fy = |y: &f64| crate::plot::tick_label(*y, y1 - y0);
        let mut mesh = chart.configure_mesh();
        mesh.x_desc(xlabel).y_desc(&panel.ylabel).x_label_formatter(&fmt).y_label_formatter(&fy);
        if let Some(n) = x_names {
            mesh.x_labels(n.len() + 2);
        }
        mesh.draw().map_err(|e| e.to_string())?;
        for s in &panel.series {
            draw(&mut chart, s)?;
        }
    }
    root.present().map_err(|e| format!("cannot write {}: {e}", path.display()))
}

type Chart<'a, 'b> = ChartContext<
    'a,
    BitMapBackend<'b>,
    Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
>;

/// The legend entry of a series, drawn as the series is (a dashed line dashed).
fn legend_entry(s: &Series) -> crate::plot::LegendEntry {
    use crate::plot::{Mark, Stroke};
    let mark = match s.style {
        Style::Line => Mark::Stroke(Stroke::Solid, 2),
        Style::Dashed => Mark::Stroke(Stroke::Dashed, 1),
        Style::Points => Mark::Circle,
        Style::Squares => Mark::Square,
    };
    crate::plot::LegendEntry { label: s.label.clone(), color: s.color, mark }
}

fn draw(chart: &mut Chart, s: &Series) -> Result<(), String> {
    let c = s.color;
    let pts: Vec<(f64, f64)> = s.points.iter().copied().filter(|p| p.0.is_finite() && p.1.is_finite()).collect();
    let e = |e: plotters::drawing::DrawingAreaErrorKind<_>| e.to_string();
    match s.style {
        Style::Line => chart.draw_series(LineSeries::new(pts, c.stroke_width(2))).map(|_| ()),
        Style::Dashed => chart.draw_series(DashedLineSeries::new(pts, 10, 6, c.stroke_width(1))).map(|_| ()),
        Style::Points => chart.draw_series(pts.iter().map(|&p| Circle::new(p, 5, c.filled()))).map(|_| ()),
        Style::Squares => chart
            .draw_series(
                pts.iter().map(|&p| EmptyElement::at(p) + Rectangle::new([(-5, -5), (5, 5)], c.stroke_width(2))),
            )
            .map(|_| ()),
    }
    .map_err(e)
}
