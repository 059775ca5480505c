//! PNG figures with plotters' bitmap backend and the vendored DejaVu Sans (assets/fonts), so no
//! system font or library is needed.
//!
//! Conventions: every axis names its quantity and unit; scatters against a reference put the
//! reference on x and SPH on y (the fits are "SPH on reference"); field plots carry a colour bar
//! whose range the caller fixes for a whole report; tick labels carry only the decimals the tick
//! spacing needs.

use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::FontStyle;
use std::path::Path;
use std::sync::Once;

static FONT: Once = Once::new();

/// Registers the vendored font for every backend (SVG text is measured with it too).
pub fn ensure_font() {
    FONT.call_once(|| {
        let bytes: &'static [u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");
        // Registering can only fail for a malformed font, which the vendored one is not.
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, bytes);
    });
}

/// The text of a figure: file, title, axis names (quantity and unit) and an optional note
/// printed under the plot (e.g. where a reference theory does not apply).
pub struct Figure<'a> {
    pub path: &'a Path,
    pub title: &'a str,
    pub xlabel: &'a str,
    pub ylabel: &'a str,
    pub note: Option<&'a str>,
}

/// How a line is stroked. Measured (SPH) lines are solid; references (theories, bounds) are
/// dashed or dotted and drawn first, under the solid lines, so that where they coincide with
/// SPH the SPH line stays visible, and two references over each other both show.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stroke {
    Solid,
    Dashed,
    Dotted,
}

/// One line of a line plot.
pub struct Line<'a> {
    pub label: &'a str,
    pub points: Vec<(f64, f64)>,
    pub color: RGBColor,
    pub stroke: Stroke,
}

impl<'a> Line<'a> {
    /// A measured line (solid).
    pub fn solid(label: &'a str, points: Vec<(f64, f64)>, color: RGBColor) -> Self {
        Line { label, points, color, stroke: Stroke::Solid }
    }

    /// A reference line (dashed).
    pub fn dashed(label: &'a str, points: Vec<(f64, f64)>, color: RGBColor) -> Self {
        Line { label, points, color, stroke: Stroke::Dashed }
    }

    /// A second reference line (dotted), distinct from a dashed one drawn over it.
    pub fn dotted(label: &'a str, points: Vec<(f64, f64)>, color: RGBColor) -> Self {
        Line { label, points, color, stroke: Stroke::Dotted }
    }
}

/// The sample a legend entry shows: a stroke of a given width, a filled circle or an open square.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mark {
    Stroke(Stroke, u32),
    Circle,
    Square,
    /// A filled square in the colour, lightened as a band is.
    Fill,
}

/// One entry of a legend.
pub struct LegendEntry {
    pub label: String,
    pub color: RGBColor,
    pub mark: Mark,
}

const LEGEND_FONT: u32 = 14;
const LEGEND_ROW: u32 = 20;
/// Pixels of an entry besides its text: the sample, the gap after it and the gap to the next.
const LEGEND_SAMPLE: u32 = 34;
const LEGEND_GAP: u32 = 22;

/// The dash and gap lengths of a stroke, pixels (None: solid).
fn dash_of(stroke: Stroke) -> Option<(u32, u32)> {
    match stroke {
        Stroke::Solid => None,
        Stroke::Dashed => Some((10, 6)),
        Stroke::Dotted => Some((3, 4)),
    }
}

/// The legend's entries in rows that fit `width` pixels: per row, (entry index, x offset).
fn legend_rows<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[LegendEntry],
    width: u32,
) -> Vec<Vec<(usize, u32)>> {
    let font: TextStyle = ("sans-serif", LEGEND_FONT).into_font().into();
    let mut rows: Vec<Vec<(usize, u32)>> = vec![];
    let mut x = 0u32;
    for (i, e) in entries.iter().enumerate() {
        let text = area.estimate_text_size(&e.label, &font).map_or(8 * e.label.len() as u32, |s| s.0);
        let w = LEGEND_SAMPLE + text + LEGEND_GAP;
        if rows.is_empty() || (x > 0 && x + w > width) {
            rows.push(vec![]);
            x = 0;
        }
        rows.last_mut().expect("a row was pushed").push((i, x));
        x += w;
    }
    rows
}

/// Splits `area` into the plot and, under it, a strip holding the legend (so that the legend
/// never covers the data), and draws the legend there. Entries with an empty label are left out.
pub fn with_legend<'a>(
    area: &DrawingArea<BitMapBackend<'a>, Shift>,
    entries: &[LegendEntry],
) -> Result<DrawingArea<BitMapBackend<'a>, Shift>, String> {
    let entries: Vec<&LegendEntry> = entries.iter().filter(|e| !e.label.is_empty()).collect();
    if entries.is_empty() {
        return Ok(area.clone());
    }
    let owned: Vec<LegendEntry> =
        entries.iter().map(|e| LegendEntry { label: e.label.clone(), color: e.color, mark: e.mark }).collect();
    let (w, h) = area.dim_in_pixel();
    let left = 70u32;
    let rows = legend_rows(area, &owned, w.saturating_sub(left + 20));
    let strip = 10 + LEGEND_ROW * rows.len() as u32;
    let (plot, bottom) = area.split_vertically(h.saturating_sub(strip));
    let font = ("sans-serif", LEGEND_FONT).into_font().color(&BLACK);
    let e = |e: DrawingAreaErrorKind<_>| e.to_string();
    for (k, row) in rows.iter().enumerate() {
        let y = (6 + LEGEND_ROW * k as u32 + LEGEND_ROW / 2) as i32;
        for &(i, dx) in row {
            let entry = &owned[i];
            let x = (left + dx) as i32;
            let c = entry.color;
            match entry.mark {
                Mark::Stroke(stroke, width) => match dash_of(stroke) {
                    None => {
                        bottom.draw(&PathElement::new(vec![(x, y), (x + 28, y)], c.stroke_width(width))).map_err(e)?
                    }
                    Some((on, off)) => bottom
                        .draw(&DashedPathElement::new(vec![(x, y), (x + 28, y)], on, off, c.stroke_width(width)))
                        .map_err(e)?,
                },
                Mark::Circle => bottom.draw(&Circle::new((x + 14, y), 5, c.filled())).map_err(e)?,
                Mark::Square => {
                    bottom.draw(&Rectangle::new([(x + 9, y - 5), (x + 19, y + 5)], c.stroke_width(2))).map_err(e)?
                }
                Mark::Fill => {
                    bottom.draw(&Rectangle::new([(x, y - 6), (x + 28, y + 6)], c.mix(0.25).filled())).map_err(e)?
                }
            }
            bottom.draw_text(&entry.label, &font, (x + LEGEND_SAMPLE as i32, y - 8)).map_err(e)?;
        }
    }
    Ok(plot)
}

/// `v` trimmed of trailing zeros after formatting with `decimals`, and never "-0".
fn trimmed(v: f64, decimals: usize) -> String {
    let mut s = format!("{v:.decimals$}");
    if s.contains('.') {
        s = s.trim_end_matches('0').trim_end_matches('.').to_string();
    }
    if s == "-0" { "0".into() } else { s }
}

/// A tick label on a linear axis spanning `span`: the decimals of a tick spacing of span/20 (finer
/// than plotters' at most 10 ticks), trailing zeros trimmed, so 7000 not "7000.0", 0.3 not
/// "0.30000000000000004", 0 not "-0.0".
pub fn tick_label(v: f64, span: f64) -> String {
    let decimals = if span > 0.0 && span.is_finite() { (-(span / 20.0).log10()).ceil().clamp(0.0, 15.0) } else { 3.0 };
    if v.abs() < 1e-9 * span.abs() {
        return "0".into();
    }
    trimmed(v, decimals as usize)
}

/// A tick label on a log axis: three significant digits, plain from 10⁻⁴ to 10⁶.
pub fn log_tick_label(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let e = v.abs().log10().floor() as i32;
    if (-4..=6).contains(&e) { trimmed(v, (2 - e).max(0) as usize) } else { format!("{v:.2e}") }
}

/// Ticks for a log axis over [lo, hi]: 1, 2, 5 × 10^k inside it, and every integer multiple of
/// 10^k when that gives fewer than three (a range inside one decade still gets labels).
pub fn log_ticks(lo: f64, hi: f64) -> Vec<f64> {
    let (k0, k1) = (lo.log10().floor() as i32, hi.log10().ceil() as i32);
    let pick = |ms: &[f64]| -> Vec<f64> {
        (k0..=k1)
            .flat_map(|k| ms.iter().map(move |m| m * 10f64.powi(k)))
            // Round away the float noise of m·10^k (0.009000000000000001).
            .map(|v| format!("{v:.3e}").parse::<f64>().unwrap_or(v))
            .filter(|v| *v >= lo && *v <= hi)
            .collect()
    };
    let ticks = pick(&[1.0, 2.0, 5.0]);
    if ticks.len() >= 3 { ticks } else { pick(&[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0]) }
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

/// `text` broken at spaces into lines of at most `width` characters.
fn wrap(text: &str, width: usize) -> Vec<String> {
    let mut lines = vec![String::new()];
    for word in text.split_whitespace() {
        let last = lines.last_mut().expect("one line at least");
        if !last.is_empty() && last.chars().count() + 1 + word.chars().count() > width {
            lines.push(word.to_string());
        } else {
            if !last.is_empty() {
                last.push(' ');
            }
            last.push_str(word);
        }
    }
    lines
}

/// Splits the root into the plot and, when there is a note, a strip under it with the note.
fn with_note<'a>(
    root: &DrawingArea<BitMapBackend<'a>, Shift>,
    note: Option<&str>,
) -> Result<DrawingArea<BitMapBackend<'a>, Shift>, String> {
    let Some(note) = note else { return Ok(root.clone()) };
    let (w, h) = root.dim_in_pixel();
    let lines = wrap(note, (w.saturating_sub(28) / 8).max(20) as usize);
    let strip = 8 + 18 * lines.len() as u32;
    let (plot, bottom) = root.split_vertically(h - strip);
    for (k, l) in lines.iter().enumerate() {
        bottom
            .draw_text(l, &("sans-serif", 15).into_font().color(&RGBColor(150, 30, 30)), (14, 2 + 18 * k as i32))
            .map_err(|e| e.to_string())?;
    }
    Ok(plot)
}

type Chart<'a, 'b> = ChartContext<'a, BitMapBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// How the x axis is ticked: a continuous quantity, or a count (forcing periods 1, 2, …) from
/// `first` to `last`, labelled with whole numbers in that range only.
#[derive(Clone, Copy, PartialEq)]
enum XAxis {
    Continuous,
    Count { first: f64, last: f64 },
}

/// Tick labels a count axis asks for at most (plotters then steps by 1, 2, 5, …).
const MAX_COUNT_TICKS: usize = 12;

/// The grid and the axis names of a figure, ticks labelled by `tick_label` for axis spans `span`.
fn draw_mesh(chart: &mut Chart, fig: &Figure, span: (f64, f64), x: XAxis) -> Result<(), String> {
    let fy = |v: &f64| tick_label(*v, span.1);
    let fx = |v: &f64| match x {
        XAxis::Continuous => tick_label(*v, span.0),
        XAxis::Count { first, last } if (v - v.round()).abs() < 1e-9 && *v >= first && *v <= last => {
            format!("{}", v.round())
        }
        XAxis::Count { .. } => String::new(),
    };
    let mut mesh = chart.configure_mesh();
    mesh.x_desc(fig.xlabel).y_desc(fig.ylabel).x_label_formatter(&fx).y_label_formatter(&fy);
    if let XAxis::Count { first, last } = x {
        let whole = (last - first).round().max(0.0) as usize + 1;
        mesh.x_labels(whole.clamp(2, MAX_COUNT_TICKS)).x_max_light_lines(0);
    }
    mesh.draw().map_err(|e| e.to_string())
}

/// The y range of `series` fitted to the points with x ≥ `from`, padded.
fn y_range(series: &[Line], from: f64) -> (f64, f64) {
    let (_, _, y0, y1) = bounds(series.iter().flat_map(|s| s.points.iter().copied()).filter(|p| p.0 >= from));
    (y0, y1)
}

/// Where `lines` fits its y range to x ≥ `from` and points before `from` fall outside it:
/// the lowest and highest y of those points (for a note saying what runs off the frame).
pub fn off_frame_before(series: &[Line], from: f64) -> Option<(f64, f64)> {
    let (y0, y1) = y_range(series, from);
    let before = series.iter().flat_map(|s| s.points.iter()).filter(|p| p.0 < from && p.1.is_finite());
    let (lo, hi, out) = before
        .fold((f64::MAX, f64::MIN, false), |(lo, hi, out), p| (lo.min(p.1), hi.max(p.1), out || p.1 < y0 || p.1 > y1));
    out.then_some((lo, hi))
}

/// The legend entry of a line.
fn entry_of(s: &Line) -> LegendEntry {
    LegendEntry { label: s.label.to_string(), color: s.color, mark: Mark::Stroke(s.stroke, 2) }
}

/// The chart of a line plot over `area`, with its grid and axis names, spanning `(x0, x1, y0, y1)`.
fn line_chart<'a, 'b>(
    area: &'a DrawingArea<BitMapBackend<'b>, Shift>,
    fig: &Figure,
    frame: (f64, f64, f64, f64),
) -> Result<Chart<'a, 'b>, String> {
    chart_on(area, fig, frame, XAxis::Continuous)
}

/// The chart of a figure over `area`, spanning `(x0, x1, y0, y1)`, its x axis ticked as `x`.
fn chart_on<'a, 'b>(
    area: &'a DrawingArea<BitMapBackend<'b>, Shift>,
    fig: &Figure,
    (x0, x1, y0, y1): (f64, f64, f64, f64),
    x: XAxis,
) -> Result<Chart<'a, 'b>, String> {
    let mut chart = ChartBuilder::on(area)
        .caption(fig.title, ("sans-serif", 22))
        .margin(14)
        .x_label_area_size(44)
        .y_label_area_size(78)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(|e| e.to_string())?;
    draw_mesh(&mut chart, fig, (x1 - x0, y1 - y0), x)?;
    Ok(chart)
}

/// Draws `points` as one line in the stroke and colour of `s`.
fn draw_stroke(chart: &mut Chart, s: &Line, points: &[(f64, f64)]) -> Result<(), String> {
    let (style, run) = (s.color.stroke_width(2), points.iter().copied());
    match dash_of(s.stroke) {
        None => chart.draw_series(LineSeries::new(run, style)).map(|_| ()),
        Some((on, off)) => chart.draw_series(DashedLineSeries::new(run, on, off, style)).map(|_| ()),
    }
    .map_err(|e| e.to_string())
}

/// Lines against a common x axis, the legend under the plot. The y range covers the points with
/// x ≥ `y_range_from` (so a start-up transient does not set it); lines leave the frame where
/// they go off scale (`off_frame_before` says whether any does, for the figure's note).
/// Reference lines (dashed, dotted) are drawn first, the solid ones over them.
pub fn lines(fig: &Figure, series: &[Line], y_range_from: f64) -> Result<(), String> {
    ensure_font();
    let (x0, x1, _, _) = bounds(series.iter().flat_map(|s| s.points.iter().copied()));
    let (y0, y1) = y_range(series, y_range_from);
    let root = BitMapBackend::new(fig.path, (1100, 560)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let area = with_note(&root, fig.note)?;
    // A line without a drawable point (a quantity the scheme does not measure) gets no entry.
    let legend: Vec<LegendEntry> =
        series.iter().filter(|s| s.points.iter().any(|p| p.0.is_finite() && p.1.is_finite())).map(entry_of).collect();
    let area = with_legend(&area, &legend)?;
    let mut chart = line_chart(&area, fig, (x0, x1, y0, y1))?;
    let references = series.iter().filter(|s| s.stroke != Stroke::Solid);
    for s in references.chain(series.iter().filter(|s| s.stroke == Stroke::Solid)) {
        // Runs of points inside the y range, so nothing is drawn outside the frame.
        let inside = |p: &(f64, f64)| p.1.is_finite() && p.1 >= y0 && p.1 <= y1;
        for run in s.points.split(|p| !inside(p)).filter(|r| !r.is_empty()) {
            draw_stroke(&mut chart, s, run)?;
        }
    }
    root.present().map_err(|e| format!("cannot write {}: {e}", fig.path.display()))
}

/// A band between two curves, e.g. a value ± its error estimate: (x, low, high).
pub struct Band<'a> {
    pub label: &'a str,
    pub points: Vec<(f64, f64, f64)>,
    pub color: RGBColor,
}

/// Lines through discrete values (each point marked) over a shaded band, the legend under the
/// plot; the axes span the lines and the band. The band is split where it has no finite bounds.
pub fn marked_lines_with_band(fig: &Figure, band: &Band, series: &[Line]) -> Result<(), String> {
    ensure_font();
    let band_pts = band.points.iter().flat_map(|&(x, lo, hi)| [(x, lo), (x, hi)]);
    let frame = bounds(series.iter().flat_map(|s| s.points.iter().copied()).chain(band_pts));
    let root = BitMapBackend::new(fig.path, (1100, 560)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let area = with_note(&root, fig.note)?;
    let mut legend = vec![LegendEntry { label: band.label.to_string(), color: band.color, mark: Mark::Fill }];
    legend.extend(series.iter().filter(|s| s.points.iter().any(|p| p.1.is_finite())).map(entry_of));
    let area = with_legend(&area, &legend)?;
    let xs = series.iter().flat_map(|s| s.points.iter()).filter(|p| p.1.is_finite()).map(|p| p.0);
    let (first, last) = xs.fold((f64::MAX, f64::MIN), |(a, b), x| (a.min(x), b.max(x)));
    let mut chart = chart_on(&area, fig, frame, XAxis::Count { first: first.ceil(), last: last.floor() })?;
    let finite = |p: &(f64, f64, f64)| p.1.is_finite() && p.2.is_finite();
    for run in band.points.split(|p| !finite(p)).filter(|r| !r.is_empty()) {
        let mut outline: Vec<(f64, f64)> = run.iter().map(|p| (p.0, p.2)).collect();
        outline.extend(run.iter().rev().map(|p| (p.0, p.1)));
        if run.len() == 1 {
            // One window alone: a bar of the band's height, a little wide.
            let (x, lo, hi) = run[0];
            let w = 0.08 * (frame.1 - frame.0);
            outline = vec![(x - w, lo), (x + w, lo), (x + w, hi), (x - w, hi)];
        }
        let fill = band.color.mix(0.25).filled();
        chart.draw_series(std::iter::once(Polygon::new(outline, fill))).map_err(|e| e.to_string())?;
    }
    for s in series {
        let pts: Vec<(f64, f64)> = s.points.iter().copied().filter(|p| p.1.is_finite()).collect();
        draw_stroke(&mut chart, s, &pts)?;
        chart.draw_series(pts.iter().map(|&p| Circle::new(p, 4, s.color.filled()))).map_err(|e| e.to_string())?;
    }
    root.present().map_err(|e| format!("cannot write {}: {e}", fig.path.display()))
}

/// A scatter of (reference on x, SPH on y) with the 1:1 line. Each axis spans its own data (an
/// SPH outlier does not stretch the reference axis past the reference's values); the 1:1 line is
/// drawn where it crosses the frame.
pub fn scatter_one_to_one(fig: &Figure, pts: &[(f64, f64)]) -> Result<(), String> {
    ensure_font();
    let (x0, x1, y0, y1) = bounds(pts.iter().copied());
    let root = BitMapBackend::new(fig.path, (640, 620 + if fig.note.is_some() { 70 } else { 0 })).into_drawing_area();
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let area = with_note(&root, fig.note)?;
    let mut chart = ChartBuilder::on(&area)
        .caption(fig.title, ("sans-serif", 20))
        .margin(14)
        .x_label_area_size(44)
        .y_label_area_size(70)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(|e| e.to_string())?;
    draw_mesh(&mut chart, fig, (x1 - x0, y1 - y0), XAxis::Continuous)?;
    let (a, b) = (x0.max(y0), x1.min(y1));
    if a < b {
        chart.draw_series(LineSeries::new(vec![(a, a), (b, b)], BLACK.stroke_width(1))).map_err(|e| e.to_string())?;
    }
    chart
        .draw_series(pts.iter().map(|&p| Circle::new(p, 2, RGBColor(30, 90, 200).filled())))
        .map_err(|e| e.to_string())?;
    root.present().map_err(|e| format!("cannot write {}: {e}", fig.path.display()))
}

/// The colour range of the field plots of one report, and what it shows.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ColourScale<'a> {
    pub lo: f64,
    pub hi: f64,
    /// Quantity and unit, e.g. "p (Pa)".
    pub quantity: &'a str,
}

impl ColourScale<'_> {
    /// Blue (low) → red (high); values outside the range take the end colours.
    pub fn colour(&self, v: f64) -> RGBColor {
        let t = if self.hi > self.lo { ((v - self.lo) / (self.hi - self.lo)).clamp(0.0, 1.0) } else { 0.5 };
        let r = (255.0 * t) as u8;
        let b = (255.0 * (1.0 - t)) as u8;
        let g = (255.0 * (1.0 - (2.0 * t - 1.0).abs()) * 0.8) as u8;
        RGBColor(r, g, b)
    }
}

/// A range that covers [lo, hi], with ends on a round step (about a tenth of the span).
pub fn round_range(lo: f64, hi: f64) -> (f64, f64) {
    if hi.partial_cmp(&lo) != Some(std::cmp::Ordering::Greater) {
        return (lo, lo + 1.0);
    }
    let raw = (hi - lo) / 10.0;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0].iter().map(|m| m * mag).find(|s| *s >= raw).unwrap_or(10.0 * mag);
    ((lo / step).floor() * step, (hi / step).ceil() * step)
}

/// The 2nd and 98th percentiles of `values` (a few outliers do not set a colour range).
pub fn central_range(values: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    let mut v: Vec<f64> = values.filter(|v| v.is_finite()).collect();
    if v.is_empty() {
        return None;
    }
    v.sort_by(|a, b| a.total_cmp(b));
    let q = |f: f64| v[((v.len() - 1) as f64 * f).round() as usize];
    Some((q(0.02), q(0.98)))
}

fn colour_bar(area: &DrawingArea<BitMapBackend, Shift>, scale: &ColourScale) -> Result<(), String> {
    let (lo, hi) = (scale.lo, scale.hi);
    let mut bar = ChartBuilder::on(area)
        .margin_top(40)
        .margin_bottom(46)
        .margin_right(6)
        .y_label_area_size(0)
        .right_y_label_area_size(88)
        .build_cartesian_2d(0.0..1.0, lo..hi)
        .map_err(|e| e.to_string())?;
    let f = |v: &f64| tick_label(*v, hi - lo);
    bar.configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .label_style(("sans-serif", 14))
        .axis_desc_style(("sans-serif", 15))
        .y_desc(scale.quantity)
        .y_label_formatter(&f)
        .draw()
        .map_err(|e| e.to_string())?;
    let n = 120;
    bar.draw_series((0..n).map(|k| {
        let (a, b) = (lo + (hi - lo) * k as f64 / n as f64, lo + (hi - lo) * (k + 1) as f64 / n as f64);
        Rectangle::new([(0.0, a), (1.0, b)], scale.colour(0.5 * (a + b)).filled())
    }))
    .map_err(|e| e.to_string())?;
    Ok(())
}

/// Particles at (x, y) coloured by value on a fixed scale with its colour bar, wall particles in
/// grey.
pub fn field(fig: &Figure, fluid: &[(f64, f64, f64)], walls: &[(f64, f64)], scale: &ColourScale) -> Result<(), String> {
    ensure_font();
    let (x0, x1, y0, y1) = bounds(fluid.iter().map(|p| (p.0, p.1)).chain(walls.iter().copied()));
    let (w, bar_w) = (900u32, 130u32);
    let note_h = if fig.note.is_some() { 30 } else { 0 };
    let h = ((w as f64) * (y1 - y0) / (x1 - x0)).clamp(300.0, 1000.0) as u32 + 60 + note_h;
    let root = BitMapBackend::new(fig.path, (w + bar_w, h)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let area = with_note(&root, fig.note)?;
    let (plot, bar) = area.split_horizontally(w);
    let mut chart = ChartBuilder::on(&plot)
        .caption(fig.title, ("sans-serif", 18))
        .margin(10)
        .x_label_area_size(36)
        .y_label_area_size(56)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(|e| e.to_string())?;
    draw_mesh(&mut chart, fig, (x1 - x0, y1 - y0), XAxis::Continuous)?;
    chart
        .draw_series(walls.iter().map(|&p| Circle::new(p, 2, RGBColor(160, 160, 160).filled())))
        .map_err(|e| e.to_string())?;
    chart
        .draw_series(fluid.iter().map(|&(x, y, v)| Circle::new((x, y), 3, scale.colour(v).filled())))
        .map_err(|e| e.to_string())?;
    colour_bar(&bar, scale)?;
    root.present().map_err(|e| format!("cannot write {}: {e}", fig.path.display()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tick_labels_carry_no_float_noise() {
        assert_eq!(tick_label(7000.0, 8000.0), "7000");
        assert_eq!(tick_label(-0.0, 8000.0), "0");
        assert_eq!(tick_label(-1e-17, 0.3), "0");
        assert_eq!(tick_label(0.30000000000000004, 0.6), "0.3");
        assert_eq!(tick_label(0.25, 0.6), "0.25");
        assert_eq!(tick_label(1.5, 12.0), "1.5");
        assert_eq!(log_tick_label(0.009000000000000001), "0.009");
        assert_eq!(log_tick_label(0.01), "0.01");
        assert_eq!(log_tick_label(6000.0), "6000");
        assert_eq!(log_tick_label(2.5e-7), "2.50e-7");
    }

    #[test]
    fn log_ticks_are_distinct_and_label_a_range_inside_one_decade() {
        let t = log_ticks(0.004, 0.2);
        assert_eq!(t, vec![0.005, 0.01, 0.02, 0.05, 0.1, 0.2]);
        let labels: Vec<String> = t.iter().map(|v| log_tick_label(*v)).collect();
        let mut d = labels.clone();
        d.dedup();
        assert_eq!(d, labels);
        // Two bench sizes, 1 886 and 6 236 particles, padded by 1.5: still labelled.
        let t = log_ticks(1257.0, 9354.0);
        assert_eq!(t, vec![2000.0, 3000.0, 4000.0, 5000.0, 6000.0, 7000.0, 8000.0, 9000.0]);
    }

    /// The note of a figure whose y range is fitted to t ≥ 1 s says that something is cut only
    /// when a point before 1 s leaves that range (the δ-SPH report's transient stays inside).
    #[test]
    fn off_frame_before_finds_only_points_that_leave_the_range() {
        let calm: Vec<(f64, f64)> = (0..100).map(|k| (k as f64 * 0.05, (k as f64).sin())).collect();
        let mut spiky = calm.clone();
        spiky[3].1 = 40.0;
        assert_eq!(off_frame_before(&[Line::solid("a", calm, BLACK)], 1.0), None);
        let cut = off_frame_before(&[Line::solid("a", spiky, BLACK)], 1.0).expect("the spike leaves the frame");
        assert_eq!(cut.1, 40.0);
    }

    #[test]
    fn round_ranges_cover_and_end_on_round_numbers() {
        assert_eq!(round_range(0.0, 7799.0), (0.0, 8000.0));
        assert_eq!(round_range(-120.0, 5836.0), (-1000.0, 6000.0));
        assert_eq!(round_range(0.0, 0.0), (0.0, 1.0));
    }
}
