//! `sloshsph compare RUN_DIR RUN_DIR… [--out DIR]`: runs of one tank overlaid, typically the two
//! schemes on the same case. For each run, against linear potential flow (`theory::linear`, on
//! the run's own steps and forcing):
//!
//! - the wave height at the left wall: the gauge half a spacing inside it, from the fill level
//!   (`gauge_left` of timeseries.csv);
//! - the left-wall load: the force on the wall's particles where the scheme measures it
//!   (`particle_force_left`, δ-SPH), otherwise the integral of the wall pressure (`force_left`);
//!   its dynamic part is the load less ρgH²/2.
//!
//! It writes compare_wave_height.png, compare_wall_load.png and compare.md (the per-period peaks
//! and their ratio to theory, which docs/validation.md quotes).

use crate::numbers::Num;
use crate::output::TimeseriesRow;
use crate::plot::{self, Figure, Line};
use crate::theory::linear::{LinearState, LinearTank};
use plotters::style::{BLACK, BLUE, GREEN, MAGENTA, RED, RGBColor};
use sloshsph_case::excitation::Forcing;
use sloshsph_case::{Case, ExcitationKind, Resolved, TankShape};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// A finished run: its directory, case and time series, and linear theory on its steps.
pub struct RunSeries {
    pub dir: PathBuf,
    pub case: Case,
    pub resolved: Resolved,
    pub rows: Vec<TimeseriesRow>,
    pub linear: Vec<LinearState>,
}

/// The peaks of one forcing period: |η| at the left wall and |F − ρgH²/2| on it, SPH and linear.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PeriodPeaks {
    pub eta_sph: f64,
    pub eta_linear: f64,
    pub load_sph: f64,
    pub load_linear: f64,
}

impl RunSeries {
    /// Reads RUN_DIR/summary.json and RUN_DIR/timeseries.csv, checked (`run_files::read_run`).
    pub fn load(dir: &Path) -> Result<Self, String> {
        let record = crate::run_files::read_run(dir)?;
        Self::new(dir, record.case, record.rows)
    }

    /// From a run's case and rows (the report has read them already): adds linear theory. A
    /// box's wall loads become loads per unit width (over depth_z), as a strip's are; a cylinder
    /// has no strip theory (its report compares it with its own).
    pub fn new(dir: &Path, case: Case, mut rows: Vec<TimeseriesRow>) -> Result<Self, String> {
        match case.tank.shape {
            TankShape::Cylinder => {
                return Err(format!(
                    "{}: a cylinder: compare overlays rectangular tanks against the strip theory; `sloshsph report` compares a cylinder with its own theory",
                    dir.display()
                ));
            }
            TankShape::Box => {
                let dz = case.tank.depth_z();
                for r in &mut rows {
                    for f in [
                        &mut r.particle_force_left,
                        &mut r.particle_force_right,
                        &mut r.particle_force_floor,
                        &mut r.particle_force_roof,
                    ] {
                        *f = f.map(|v| v / dz);
                    }
                }
            }
            TankShape::Rectangle => {}
        }
        let resolved = Resolved::of(&case);
        let dt = resolved.dt;
        let last = rows.last().map_or(0, |r| r.step);
        let force = Forcing::from_case(&case).map_err(|e| e.to_string())?;
        let f: Vec<f64> = (0..=last).map(|k| force.a_x(k as f64 * dt)).collect();
        let linear = LinearTank::strip(&case).response(&f, dt);
        Ok(RunSeries { dir: dir.to_path_buf(), case, resolved, rows, linear })
    }

    /// The static load ρgH²/2.
    fn static_load(&self) -> f64 {
        let c = &self.case;
        0.5 * c.fluid.density * c.gravity * c.fluid.depth * c.fluid.depth
    }

    /// The forcing period (a sinusoid's, else the first sloshing period) and the shaking start.
    pub fn period_and_start(&self) -> (f64, f64) {
        let c = &self.case;
        let omega = c
            .excitation
            .omega
            .filter(|_| c.excitation.kind == ExcitationKind::Sinusoid)
            .unwrap_or(LinearTank::strip(c).omega2(1).sqrt());
        (2.0 * std::f64::consts::PI / omega, self.resolved.excitation_start)
    }

    /// The peaks of each whole forcing period after the shaking starts.
    pub fn peaks(&self) -> Vec<PeriodPeaks> {
        let (period, t0) = self.period_and_start();
        let end = self.rows.last().map_or(0.0, |r| r.t);
        let count = ((end - t0) / period).floor().max(0.0) as usize;
        let f0 = self.static_load();
        (0..count)
            .map(|k| {
                let (a, b) = (t0 + k as f64 * period, t0 + (k + 1) as f64 * period);
                let seg = self.rows.iter().filter(|r| r.t >= a && r.t < b);
                seg.fold(PeriodPeaks { eta_sph: 0.0, eta_linear: 0.0, load_sph: 0.0, load_linear: 0.0 }, |m, r| {
                    let l = &self.linear[r.step as usize];
                    PeriodPeaks {
                        eta_sph: m.eta_sph.max(r.gauge_left.abs()),
                        eta_linear: m.eta_linear.max(l.eta_left.abs()),
                        load_sph: m.load_sph.max((r.load_left() - f0).abs()),
                        load_linear: m.load_linear.max((l.force_left - f0).abs()),
                    }
                })
            })
            .collect()
    }

    /// Why the run has no row in the per-period table (None when it has a complete period).
    pub fn no_period(&self) -> Option<String> {
        if !self.peaks().is_empty() {
            return None;
        }
        let (period, t0) = self.period_and_start();
        let end = self.rows.last().map_or(0.0, |r| r.t);
        Some(format!(
            "{} ({}): no complete forcing period (T = {} s from t = {} s): its last output row is at t = {} s; a run with time.end ≥ {} s has one",
            self.label(),
            self.dir.display(),
            crate::numbers::derived(period),
            crate::numbers::short(t0),
            crate::numbers::short(end),
            time_end_reaching(t0 + period)
        ))
    }

    /// A short name: the case and its scheme, and the level of a spacing study's run.
    pub fn label(&self) -> String {
        let level = crate::study::record::level_of(&self.dir).map_or(String::new(), |l| format!(", dx/{}", l.level.k));
        format!("{} ({}{level})", self.case.name, self.case.scheme.kind.name())
    }
}

const COLOURS: [RGBColor; 4] = [BLUE, RED, MAGENTA, BLACK];

/// The time.end, s, rounded up to 0.01 s, of a run whose output rows reach `t` (its last row
/// is the state at time.end).
pub fn time_end_reaching(t: f64) -> String {
    crate::numbers::short((t * 100.0 - 1e-6).ceil() / 100.0)
}

/// Writes the comparison of `dirs` into `out` (a staging directory, `crate::staging`); returns
/// the path of compare.md there and what it left out (each with its reason).
pub fn compare(dirs: &[PathBuf], out: &Path) -> Result<crate::written::Written, String> {
    let runs: Vec<RunSeries> = dirs.iter().map(|d| RunSeries::load(d)).collect::<Result<_, _>>()?;
    let first = runs.first().ok_or("compare needs at least one run directory")?;
    // Linear theory dashed, drawn under the runs (solid), so that a run following it stays visible.
    let theory = |f: &dyn Fn(&LinearState) -> f64| {
        let points = first.rows.iter().map(|r| (r.t, f(&first.linear[r.step as usize]))).collect();
        Line::dashed("linear potential flow", points, GREEN)
    };
    let labels = distinct_labels(&runs);
    let series = |f: &dyn Fn(&TimeseriesRow) -> f64| -> Vec<Line> {
        runs.iter()
            .zip(&labels)
            .zip(COLOURS.iter().cycle())
            .map(|((r, l), c)| Line::solid(l, r.rows.iter().map(|x| (x.t, f(x))).collect(), *c))
            .collect()
    };
    let mut eta = series(&|x| x.gauge_left);
    eta.push(theory(&|l| l.eta_left));
    let eta_png = out.join("compare_wave_height.png");
    let title = "Wave height at the left wall (gauge, from the fill level)";
    let fig = Figure { path: &eta_png, title, xlabel: "time t (s)", ylabel: "wave height η (m)", note: None };
    plot::lines(&fig, &eta, f64::NEG_INFINITY)?;
    let mut load = series(&TimeseriesRow::load_left);
    load.push(theory(&|l| l.force_left));
    // The y range is fitted to the second half of the settling on (start-up transients before).
    let from = 0.5 * first.case.time.settling;
    let note = plot::off_frame_before(&load, from).map(|(lo, hi)| {
        format!(
            "The y range is fitted to t ≥ {from} s; the start-up transients of the particle lattices before it span {:.0} to {:.0} N/m and are cut where they leave the frame.",
            Num(lo),
            Num(hi)
        )
    });
    let load_png = out.join("compare_wall_load.png");
    let ylabel = "load per unit width F (N/m)";
    let fig =
        Figure { path: &load_png, title: "Load on the left wall", xlabel: "time t (s)", ylabel, note: note.as_deref() };
    plot::lines(&fig, &load, from)?;
    let left_out = runs.iter().filter_map(RunSeries::no_period).collect();
    let path = out.join("compare.md");
    std::fs::write(&path, markdown(&runs)).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
    Ok(crate::written::Written { path, left_out })
}

/// The legend's name of each run: its case and scheme, and its directory's name where two runs
/// would otherwise share a name.
fn distinct_labels(runs: &[RunSeries]) -> Vec<String> {
    let plain: Vec<String> = runs.iter().map(RunSeries::label).collect();
    runs.iter()
        .zip(&plain)
        .map(|(r, l)| {
            if plain.iter().filter(|m| *m == l).count() > 1 {
                let name =
                    r.dir.file_name().map_or_else(|| r.dir.display().to_string(), |n| n.to_string_lossy().into());
                format!("{l}, {name}")
            } else {
                l.clone()
            }
        })
        .collect()
}

/// compare.md: per run, the peaks of each forcing period against linear theory.
fn markdown(runs: &[RunSeries]) -> String {
    let mut md = String::from("# Comparison\n\n");
    md.push_str(&period_table(runs));
    md
}

/// The per-period table of `runs` (also in each run's report), with its legend; a run without a
/// complete forcing period is named under the table, with the reason.
pub fn period_table(runs: &[RunSeries]) -> String {
    let mut md = String::new();
    let _ = writeln!(
        md,
        "Wave height: the gauge half a spacing inside the left wall, from the fill level. Load: the force on \
         the left wall's particles where measured (δ-SPH), else the integrated wall pressure; dynamic part \
         F − ρgH²/2. Linear potential flow on each run's own steps and forcing.\n"
    );
    let _ = writeln!(
        md,
        "| run | directory | period | peak \\|η\\| SPH (m) | linear (m) | ratio | peak \\|F − ρgH²/2\\| SPH (N/m) | linear (N/m) | ratio |\n|---|---|---|---|---|---|---|---|---|"
    );
    for r in runs {
        for (k, p) in r.peaks().iter().enumerate() {
            let _ = writeln!(
                md,
                "| {} | {} | {} | {:.4} | {:.4} | {:.3} | {:.1} | {:.1} | {:.3} |",
                r.label(),
                r.dir.display(),
                k + 1,
                Num(p.eta_sph),
                Num(p.eta_linear),
                Num(p.eta_sph / p.eta_linear),
                Num(p.load_sph),
                Num(p.load_linear),
                Num(p.load_sph / p.load_linear)
            );
        }
    }
    let missing: Vec<String> = runs.iter().filter_map(RunSeries::no_period).collect();
    if !missing.is_empty() {
        let _ = writeln!(md, "\nNot in the table:\n");
        for m in missing {
            let _ = writeln!(md, "- {m}");
        }
    }
    md
}
