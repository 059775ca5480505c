//! `sloshsph study spacing CASE --factors 1,2,4`: the case at dx/k for each k (h scaled with dx;
//! a fixed dt scaled by 1/k so the acoustic Courant number stays, a "cfl" dt by its rule), each
//! run in OUT/k<k>/, then an overlay of the wave-height histories and wall loads and a table of
//! differences against the finest run in OUT/spacing.md.

use crate::compare::RunSeries;
use crate::output::TimeseriesRow;
use crate::plot::{self, Line};
use crate::run::{RunOptions, run_case};
use plotters::style::RGBColor;
use sloshsph_case::{Case, LoadedCase, TimeStep};
use sloshsph_facade::BackendChoice;
use std::fmt::Write as _;
use std::path::Path;

const COLOURS: [RGBColor; 5] = [
    RGBColor(30, 90, 200),
    RGBColor(210, 40, 40),
    RGBColor(20, 150, 60),
    RGBColor(140, 60, 170),
    RGBColor(220, 140, 0),
];

/// The case refined by k.
pub fn refine(case: &Case, k: u32) -> Result<Case, String> {
    let mut c = case.clone();
    c.particles.spacing = case.particles.spacing / k as f64;
    if let TimeStep::Fixed(dt) = case.time.dt {
        c.time.dt = TimeStep::Fixed(dt / k as f64);
    }
    c.name = format!("{} (dx/{k})", case.name);
    c.validate().map_err(|(f, m)| format!("refined by {k}: field `{f}`: {m}"))?;
    Ok(c)
}

fn read_rows(dir: &Path) -> Result<Vec<TimeseriesRow>, String> {
    let path = dir.join("timeseries.csv");
    crate::run_files::read_csv(&path)
}

/// Runs the study: each refined run in its own run directory `out`/kK, spacing.md and its
/// figures into `stage` (published into `out` by the caller, who owns it).
pub fn spacing(
    base: &LoadedCase,
    factors: &[u32],
    out: &Path,
    backend: &BackendChoice,
    force: bool,
    quiet: bool,
    stage: &Path,
) -> Result<(), String> {
    let mut runs = Vec::new();
    for &k in factors {
        let case = refine(&base.case, k)?;
        let dir = out.join(format!("k{k}"));
        let loaded = LoadedCase { case: case.clone(), ..base.clone() };
        let opts = RunOptions {
            out_dir: dir.clone(),
            force,
            quiet,
            threads: rayon::current_num_threads(),
            backend: backend.clone(),
        };
        let s = run_case(&loaded, &opts).map_err(|e| e.to_string())?;
        if s.status != "completed" {
            return Err(format!("dx/{k}: {}", s.message.unwrap_or_default()));
        }
        runs.push(Refined { k, case, particles: s.counts.total, wall: s.wall_seconds, rows: read_rows(&dir)? });
    }
    let mut md = table(base, &runs);
    plots(stage, base.case.time.settling, &runs, &mut md)?;
    let path = stage.join("spacing.md");
    std::fs::write(&path, md).map_err(|e| format!("cannot write {}: {e}", path.display()))
}

/// One run of the study: the factor, its case, particles, wall time and its rows.
struct Refined {
    k: u32,
    case: Case,
    particles: usize,
    wall: f64,
    rows: Vec<TimeseriesRow>,
}

/// The table of differences against the finest run, over the shaking.
fn table(base: &LoadedCase, runs: &[Refined]) -> String {
    let fine = runs.iter().max_by_key(|r| r.k).expect("at least one factor");
    let ts = base.case.time.settling;
    let mut md = String::new();
    let _ = writeln!(md, "# Spacing study: {}\n", base.case.name);
    let _ = writeln!(
        md,
        "Differences against the finest run (dx/{}) over the shaking (t ≥ {ts} s), on the common output times.\n",
        fine.k
    );
    let _ = writeln!(
        md,
        "| k | dx (m) | particles | wall time (s) | RMS Δη_left (m) | RMS Δforce_left (N/m) | RMS Δforce_right (N/m) | peak \\|η_left\\| (m) | RMS Δgauge_left (m) | RMS Δgauge_left / peak \\|gauge_left\\| | RMS Δload_left (N/m) |\n|---|---|---|---|---|---|---|---|---|---|---|"
    );
    for r in runs {
        let (mut se, mut sl, mut sr, mut sg, mut sp, mut c) = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
        for row in r.rows.iter().filter(|row| row.t >= ts) {
            if let Some(f) = fine.rows.iter().find(|f| (f.t - row.t).abs() < 1e-9) {
                se += (row.eta_left - f.eta_left).powi(2);
                sl += (row.force_left - f.force_left).powi(2);
                sr += (row.force_right - f.force_right).powi(2);
                sg += (row.gauge_left - f.gauge_left).powi(2);
                sp += (RunSeries::load_left(row) - RunSeries::load_left(f)).powi(2);
                c += 1.0;
            }
        }
        let rms = |s: f64| if c > 0.0 { (s / c).sqrt() } else { f64::NAN };
        let peak_of = |f: &dyn Fn(&TimeseriesRow) -> f64| {
            r.rows.iter().filter(|row| row.t >= ts).fold(0.0f64, |m, row| m.max(f(row).abs()))
        };
        let (peak, peak_gauge) = (peak_of(&|x| x.eta_left), peak_of(&|x| x.gauge_left));
        let _ = writeln!(
            md,
            "| {} | {} | {} | {:.1} | {:.4} | {:.1} | {:.1} | {peak:.4} | {:.4} | {:.3} | {:.1} |",
            r.k,
            r.case.particles.spacing,
            r.particles,
            r.wall,
            rms(se),
            rms(sl),
            rms(sr),
            rms(sg),
            rms(sg) / peak_gauge,
            rms(sp)
        );
    }
    let _ = writeln!(
        md,
        "\nΔ: against the finest run. gauge_left: the wave gauge half a spacing inside the left wall; load_left: the force on the left wall's particles where the scheme measures it (δ-SPH), else force_left.\n"
    );
    md
}

/// The overlays of wave height and wall loads at every spacing, linked from `md`.
fn plots(out: &Path, ts: f64, runs: &[Refined], md: &mut String) -> Result<(), String> {
    let series = |f: &dyn Fn(&TimeseriesRow) -> f64| -> Vec<(u32, Vec<(f64, f64)>)> {
        runs.iter().map(|r| (r.k, r.rows.iter().map(|row| (row.t, f(row))).collect())).collect()
    };
    for (file, title, unit, data) in [
        ("spacing_eta_left.png", "wave height at the left wall", "wave height η (m)", series(&|r| r.eta_left)),
        ("spacing_gauge_left.png", "gauge at the left wall", "wave height η (m)", series(&|r| r.gauge_left)),
        ("spacing_force_left.png", "load on the left wall", "load per unit width F (N/m)", series(&|r| r.force_left)),
        (
            "spacing_force_right.png",
            "load on the right wall",
            "load per unit width F (N/m)",
            series(&|r| r.force_right),
        ),
    ] {
        let labels: Vec<String> = data.iter().map(|(k, _)| format!("dx/{k}")).collect();
        let lines: Vec<Line> = data
            .into_iter()
            .zip(&labels)
            .enumerate()
            .map(|(i, ((_, pts), label))| Line::solid(label, pts, COLOURS[i % COLOURS.len()]))
            .collect();
        let title = format!("Spacing study: {title}");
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
        let fig = plot::Figure {
            path: &out.join(file),
            title: &title,
            xlabel: "time t (s)",
            ylabel: unit,
            note: note.as_deref(),
        };
        plot::lines(&fig, &lines, from)?;
        let _ = writeln!(md, "\n![{file}]({file})");
    }
    Ok(())
}
