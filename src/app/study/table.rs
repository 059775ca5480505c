//! What a spacing study writes besides its runs: `spacing.md` (the levels with their h, dt and
//! steps; each quantity at each level with its observed order, extrapolated value and
//! `value ± GCI` at the finest level), the quantities of `spacing.json`, and the figures: each
//! per-period quantity at every level over the finest level's band, and the time series overlaid.

use super::gci::{self, Estimate};
use super::quantities::Measured;
use super::record::{LevelRecord, QuantityRecord, StudyRecord};
use crate::numbers::Num;
use crate::output::TimeseriesRow;
use crate::plot::{self, Band, Figure, Line};
use plotters::style::RGBColor;
use sloshsph_case::{LoadedCase, TimeStep};
use std::fmt::Write as _;
use std::path::Path;

const COLOURS: [RGBColor; 5] = [
    RGBColor(30, 90, 200),
    RGBColor(210, 40, 40),
    RGBColor(20, 150, 60),
    RGBColor(140, 60, 170),
    RGBColor(220, 140, 0),
];
/// The band of the finest level's value ± GCI.
const BAND: RGBColor = RGBColor(110, 110, 110);

/// A level that completed: its record, what was measured on it and its time series.
pub struct Done {
    pub level: LevelRecord,
    pub measured: Vec<Measured>,
    pub rows: Vec<TimeseriesRow>,
}

/// Each quantity of the finest completed level, with its value at every level of `record` and
/// its estimate from the completed ones.
pub fn quantities(record: &StudyRecord, done: &[Done]) -> Vec<QuantityRecord> {
    let Some(finest) = done.iter().max_by_key(|d| d.level.k) else { return Vec::new() };
    finest
        .measured
        .iter()
        .map(|m| {
            let value_at = |l: &LevelRecord| {
                let d = done.iter().find(|d| d.level.k == l.k)?;
                let x = d.measured.iter().find(|x| x.quantity == m.quantity && x.window == m.window)?;
                x.value.is_finite().then_some(x.value)
            };
            let values: Vec<Option<f64>> = record.levels.iter().map(value_at).collect();
            let pairs: Vec<(f64, f64)> =
                record.levels.iter().zip(&values).filter_map(|(l, v)| v.map(|v| (l.dx, v))).collect();
            QuantityRecord {
                quantity: m.quantity.to_string(),
                unit: m.unit.to_string(),
                window: m.window.clone(),
                values,
                estimate: gci::estimate(&pairs),
            }
        })
        .collect()
}

/// Decimals that show `x` to two significant digits (at least `min`).
fn decimals(x: f64, min: usize) -> usize {
    if !(x.is_finite() && x != 0.0) {
        return min;
    }
    ((1.0 - x.abs().log10().floor()).max(0.0) as usize).max(min)
}

/// A value with its band, to the decimals of two significant digits of the GCI (four of the
/// value where the GCI is 0).
fn with_band(e: &Estimate) -> String {
    let d = if e.gci > 0.0 { decimals(e.gci, 0) } else { decimals(e.value, 0) + 2 };
    format!("{:.d$} ± {:.d$}", Num(e.value), Num(e.gci))
}

/// A value to four significant digits.
fn four(v: f64) -> String {
    let d = decimals(v, 0) + 2;
    format!("{:.d$}", Num(v))
}

/// The heading and the levels' table.
fn levels_md(base: &LoadedCase, record: &StudyRecord, md: &mut String) {
    let c = &base.case;
    let _ = writeln!(md, "# Spacing study: {}\n", c.name);
    let set: Vec<String> = record.overrides.iter().map(|o| format!(" --set {o}")).collect();
    let f: Vec<String> = record.factors.iter().map(u32::to_string).collect();
    let _ = writeln!(md, "`sloshsph study spacing {} --factors {}{}`\n", record.case_file, f.join(","), set.concat());
    let dt = match c.time.dt {
        TimeStep::Fixed(dt) => format!("the fixed step {dt} s scaled by 1/k"),
        TimeStep::Rule(_) => format!("the case's rule dt = \"cfl\" (cfl = {}) resolved at each level", c.time.cfl),
    };
    let _ = writeln!(
        md,
        "Each level is the case at dx/k with h/dx = {} kept, dt from {dt}, and output rows every {} s at every level (`spacing.json` has each level's `--set` values: `sloshsph run {} --set …` repeats it).\n",
        c.h_over_dx(),
        c.output.timeseries_interval,
        record.case_file
    );
    let _ = writeln!(
        md,
        "| level | dx (m) | h (m) | dt (s) | steps | a row every (steps) | particles | status | wall time (s) | load average (start, end) | directory |\n|---|---|---|---|---|---|---|---|---|---|---|"
    );
    for l in &record.levels {
        let opt = |v: Option<String>| v.unwrap_or_else(|| "—".into());
        let status = match &l.message {
            Some(m) => format!("{}: {m}", l.status),
            None => l.status.clone(),
        };
        let _ = writeln!(
            md,
            "| dx/{} | {} | {} | {:.4e} | {} | {} | {} | {status} | {} | {} | {} |",
            l.k,
            l.dx,
            four(l.h),
            l.dt,
            l.steps,
            l.output_every,
            opt(l.particles.map(|p| p.to_string())),
            opt(l.wall_seconds.map(|w| format!("{w:.1}"))),
            opt(l.load_average.map(|[a, b]| format!("{a:.2}, {b:.2}"))),
            l.dir
        );
    }
}

/// The estimates' table and its legend.
fn estimates_md(record: &StudyRecord, quantities: &[QuantityRecord], md: &mut String) {
    let finest = record.levels.iter().zip(0..).filter(|(l, _)| l.status == "completed").max_by_key(|(l, _)| l.k);
    let Some((finest, _)) = finest else {
        let _ = writeln!(md, "\nNo level completed: no estimates.");
        return;
    };
    let _ = writeln!(md, "\n## Each quantity with its discretisation error at the finest level (dx/{})\n", finest.k);
    let heads: Vec<String> = record.levels.iter().map(|l| format!("dx/{}", l.k)).collect();
    let _ = writeln!(
        md,
        "| quantity | window | unit | {} | order p | extrapolated | value ± GCI | GCI / \\|value\\| | note |\n|---|---|---|{}---|---|---|---|---|",
        heads.join(" | "),
        "---|".repeat(heads.len())
    );
    for q in quantities {
        let values: Vec<String> = q.values.iter().map(|v| v.map_or("—".into(), four)).collect();
        let (p, ext, band, rel, note) = match &q.estimate {
            Some(e) => (
                e.order.map_or("—".into(), |p| format!("{p:.2}")),
                e.extrapolated.map_or("—".into(), four),
                with_band(e),
                {
                    let pct = 100.0 * e.gci / e.value.abs();
                    let d = decimals(pct, 1);
                    format!("{:.d$} %", Num(pct))
                },
                e.convergence.note().to_string(),
            ),
            None => ("—".into(), "—".into(), "—".into(), "—".into(), "fewer than two levels measured it".into()),
        };
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {p} | {ext} | {band} | {rel} | {note} |",
            q.quantity,
            q.window,
            q.unit,
            values.join(" | ")
        );
    }
    let _ = writeln!(
        md,
        "\nOrder, extrapolation and GCI from the three finest levels that measured the quantity (Roache's grid convergence index, Celik et al. 2008): where they converge monotonically at an order p in [{}, {}], GCI = {} |φ₁ − φ₂| / (r₂₁ᵖ − 1) and the extrapolated value (r₂₁ᵖ φ₁ − φ₂)/(r₂₁ᵖ − 1); otherwise (noted) the conservative GCI = {} max(|φ₁ − φ₂| / (r₂₁ − 1), |φ₂ − φ₃| / (r₃₂ − 1)), the order taken as 1, and no extrapolation. φ₁ is the finest level's value, r₂₁ and r₃₂ the ratios of the spacings of the levels 2 to 1 and 3 to 2. p2p: peak-to-peak over the window. Definitions: docs/outputs.md, \"Spacing study\".",
        gci::ORDER_RANGE[0],
        gci::ORDER_RANGE[1],
        gci::FS_THREE_LEVELS,
        gci::FS_CONSERVATIVE
    );
}

/// The per-period quantities as one table: a row per forcing period, `value ± GCI (p)` per
/// quantity (p the observed order; "c" where the GCI is the conservative form).
fn periods_md(quantities: &[QuantityRecord], md: &mut String) {
    let per_period: Vec<&QuantityRecord> = quantities.iter().filter(|q| q.window.starts_with("period ")).collect();
    let mut names: Vec<(&str, &str)> = Vec::new();
    let mut windows: Vec<&str> = Vec::new();
    for q in &per_period {
        if !names.contains(&(q.quantity.as_str(), q.unit.as_str())) {
            names.push((q.quantity.as_str(), q.unit.as_str()));
        }
        if !windows.contains(&q.window.as_str()) {
            windows.push(q.window.as_str());
        }
    }
    if windows.is_empty() {
        return;
    }
    let _ = writeln!(
        md,
        "
## Per forcing period, at the finest level: value ± GCI (observed order)
"
    );
    let heads: Vec<String> = names.iter().map(|(n, u)| format!("{n} ({u})")).collect();
    let _ = writeln!(
        md,
        "| window | {} |
|---|{}",
        heads.join(" | "),
        "---|".repeat(heads.len())
    );
    for w in windows {
        let cells: Vec<String> = names
            .iter()
            .map(|(n, _)| {
                let q = per_period.iter().find(|q| q.quantity == *n && q.window == w);
                match q.and_then(|q| q.estimate) {
                    Some(e) => format!("{} ({})", with_band(&e), order_mark(&e)),
                    None => "—".into(),
                }
            })
            .collect();
        let _ = writeln!(md, "| {w} | {} |", cells.join(" | "));
    }
    let _ = writeln!(md, "
(c): the conservative GCI (the levels do not converge monotonically at an order in [0.5, 4], or two levels); the next table says which.");
}

/// The observed order of a standard estimate, "c" for the conservative form, "=" for levels
/// that agree exactly.
fn order_mark(e: &Estimate) -> String {
    match (e.convergence, e.order) {
        (gci::Convergence::Monotone, Some(p)) => format!("{p:.1}"),
        (gci::Convergence::Unchanged, _) => "=".into(),
        _ => "c".into(),
    }
}

/// spacing.md, with its figures written into `stage`.
pub fn markdown(base: &LoadedCase, record: &StudyRecord, done: &[Done], stage: &Path) -> Result<String, String> {
    let mut md = String::new();
    levels_md(base, record, &mut md);
    periods_md(&record.quantities, &mut md);
    estimates_md(record, &record.quantities, &mut md);
    let figures = band_figures(record, stage)?.into_iter().chain(overlays(base, done, stage)?);
    let _ = writeln!(md, "\n## Figures\n");
    for f in figures {
        let _ = writeln!(md, "![{f}]({f})\n");
    }
    Ok(md)
}

/// The per-period quantities the band figures draw: (quantity, file).
const BAND_FIGURES: [(&str, &str); 6] = [
    ("wave height p2p, left-wall gauge", "spacing_wave_height.png"),
    ("dynamic load p2p, left wall", "spacing_wall_load.png"),
    ("base shear p2p", "spacing_base_shear.png"),
    ("wave height p2p, +x-wall gauge", "spacing_wave_height.png"),
    ("base shear Vx p2p", "spacing_base_shear.png"),
    ("overturning moment p2p, with the floor (x)", "spacing_overturning_moment.png"),
];

/// Per forcing period, a quantity at every level and the finest level's value ± GCI.
fn band_figures(record: &StudyRecord, stage: &Path) -> Result<Vec<String>, String> {
    let mut files = Vec::new();
    for (quantity, file) in BAND_FIGURES {
        let qs: Vec<&QuantityRecord> =
            record.quantities.iter().filter(|q| q.quantity == quantity && q.window.starts_with("period ")).collect();
        let Some(unit) = qs.first().map(|q| q.unit.clone()) else { continue };
        let period = |q: &QuantityRecord| q.window.trim_start_matches("period ").parse::<f64>().unwrap_or(f64::NAN);
        let labels: Vec<String> = record.levels.iter().map(|l| format!("dx/{}", l.k)).collect();
        let lines: Vec<Line> = labels
            .iter()
            .enumerate()
            .map(|(i, label)| {
                let pts = qs.iter().map(|q| (period(q), q.values[i].unwrap_or(f64::NAN))).collect();
                Line::solid(label, pts, COLOURS[i % COLOURS.len()])
            })
            .collect();
        let band_pts = qs
            .iter()
            .map(|q| {
                q.estimate.map_or((period(q), f64::NAN, f64::NAN), |e| (period(q), e.value - e.gci, e.value + e.gci))
            })
            .collect();
        let band = Band { label: "finest level ± GCI", points: band_pts, color: BAND };
        let title = format!("Spacing study: {quantity}, per forcing period");
        let ylabel = format!("{quantity} ({unit})");
        let fig =
            Figure { path: &stage.join(file), title: &title, xlabel: "forcing period", ylabel: &ylabel, note: None };
        plot::marked_lines_with_band(&fig, &band, &lines)?;
        files.push(file.to_string());
    }
    Ok(files)
}

/// The time series of every level overlaid: 2-D the gauge and the load at the left wall, 3-D
/// the +x gauge, the base shear and the overturning moment.
fn overlays(base: &LoadedCase, done: &[Done], stage: &Path) -> Result<Vec<String>, String> {
    type Get = fn(&TimeseriesRow) -> f64;
    let series: Vec<(&str, &str, &str, Get)> = if base.resolved().dim == 2 {
        vec![
            ("spacing_gauge_left.png", "gauge at the left wall", "wave height η (m)", |r| r.gauge_left),
            ("spacing_load_left.png", "load on the left wall", "load per unit width F (N/m)", TimeseriesRow::load_left),
        ]
    } else {
        vec![
            ("spacing_gauge_right.png", "gauge at the +x wall", "wave height η (m)", |r| r.gauge_right),
            ("spacing_base_shear_t.png", "base shear Vx", "base shear V (N)", |r| r.base_shear.unwrap_or(f64::NAN)),
            ("spacing_overturning_t.png", "overturning moment with the floor", "moment M (N·m)", |r| {
                r.overturning_x_floor.unwrap_or(f64::NAN)
            }),
        ]
    };
    let ts = base.case.time.settling;
    let mut files = Vec::new();
    for (file, title, unit, get) in series {
        let labels: Vec<String> = done.iter().map(|d| format!("dx/{}", d.level.k)).collect();
        let lines: Vec<Line> = done
            .iter()
            .zip(&labels)
            .enumerate()
            .map(|(i, (d, label))| {
                Line::solid(label, d.rows.iter().map(|r| (r.t, get(r))).collect(), COLOURS[i % COLOURS.len()])
            })
            .collect();
        // The y range is fitted to the second half of the settling on (the first holds the
        // lattice's start-up transient); the note says what runs off the frame.
        let from = 0.5 * ts;
        let note = plot::off_frame_before(&lines, from).map(|(lo, hi)| {
            format!(
                "The y range is fitted to t ≥ {from} s; the start-up transients of the particle lattices before it span {} to {} and are cut where they leave the frame.",
                plot::tick_label(lo, hi - lo),
                plot::tick_label(hi, hi - lo)
            )
        });
        let title = format!("Spacing study: {title}");
        let fig = Figure {
            path: &stage.join(file),
            title: &title,
            xlabel: "time t (s)",
            ylabel: unit,
            note: note.as_deref(),
        };
        plot::lines(&fig, &lines, from)?;
        files.push(file.to_string());
    }
    Ok(files)
}
