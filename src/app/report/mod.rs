//! `sloshsph report RUN_DIR`: figures and a table of numbers from a finished run, written to
//! RUN_DIR/report/ (report.md with the PNG figures beside it). What is drawn fits the case:
//!
//! A tank filled to `fluid.depth` (the paper's figures):
//! - Fig. 3/4: the pressure field at the end of settling (or, with no excitation, at the last
//!   snapshot) and SPH pressure against ρgh, h the depth below the SPH free surface (mean column
//!   height) of that snapshot;
//! - Fig. 5: wave height at the left wall, SPH (relative to its settled level, the mean η over the
//!   last 0.5 s of settling) against linear potential-flow theory (`theory::linear`);
//! - Fig. 6/7: the pressure field 3 s and 7 s after the start of shaking and SPH against Housner
//!   (hydrostatic + eq 25 + eq 26 with θ from SPH) for fluid particles below the still level;
//! - Fig. 8: side-wall loads, SPH against Housner and linear theory, with the RMS difference and
//!   the peak-to-peak ratio per forcing period.
//!
//! With a baffle, Housner and linear theory (written for the plain rectangle) do not apply: the
//! figures and report.md say so. A column released at rest (`fluid.blocks`, no excitation: the
//! dam break) gets the front position against time, in metres and seconds and in Martin & Moyce's
//! Z = front/a, T = t √(2g/a), with Ritter's shallow-water front as a bound, and snapshots of the
//! collapse. Every pressure field of one report shares one colour range, stated in report.md.
//!
//! What a run cannot give — a figure after the run's end, a table without a complete forcing
//! period, a field without snapshots — is listed at the top of report.md under "Left out of this
//! report", each with the reason and the run that would make it (and returned to the caller,
//! which prints them).

pub mod dam_break;
pub mod tank2d;
pub mod tank3d;

use crate::output::TimeseriesRow;
use crate::plot::{self, ColourScale};
use crate::run_files::{RunRecord, SnapKind, SnapRow};
use crate::written::Written;
use plotters::style::RGBColor;
use sloshsph_case::{Case, ExcitationKind, Resolved};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

const BLUE: RGBColor = RGBColor(30, 90, 200);
const BLACK: RGBColor = RGBColor(20, 20, 20);
const RED: RGBColor = RGBColor(210, 40, 40);
const GREEN: RGBColor = RGBColor(20, 150, 60);

/// A least-squares fit y = a + b x with R² and the RMS of y − x.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fit {
    pub slope: f64,
    pub intercept: f64,
    pub r2: f64,
    pub rms: f64,
    pub n: usize,
}

pub fn fit(pts: &[(f64, f64)]) -> Fit {
    let n = pts.len() as f64;
    let mx = pts.iter().map(|p| p.0).sum::<f64>() / n;
    let my = pts.iter().map(|p| p.1).sum::<f64>() / n;
    let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx) * (p.0 - mx)).sum();
    let syy: f64 = pts.iter().map(|p| (p.1 - my) * (p.1 - my)).sum();
    let slope = sxy / sxx;
    let rms = (pts.iter().map(|p| (p.1 - p.0) * (p.1 - p.0)).sum::<f64>() / n).sqrt();
    Fit { slope, intercept: my - slope * mx, r2: sxy * sxy / (sxx * syy), rms, n: pts.len() }
}

/// Mean surface height of a snapshot: highest fluid particle per column plus dx/2.
fn surface_level(case: &Case, parts: &[SnapRow]) -> f64 {
    let w = case.output.wave_strip as f64 * case.particles.spacing;
    let n = (case.tank.width / w).ceil() as usize;
    let mut top = vec![f64::NEG_INFINITY; n];
    for p in parts.iter().filter(|p| p.kind == SnapKind::Fluid) {
        let c = ((p.x / w).floor().max(0.0) as usize).min(n - 1);
        top[c] = top[c].max(p.y);
    }
    let tops: Vec<f64> = top.into_iter().filter(|t| t.is_finite()).collect();
    tops.iter().sum::<f64>() / tops.len() as f64 + 0.5 * case.particles.spacing
}

/// Per forcing period: (SPH, reference) peak |value| or peak-to-peak, and RMS difference.
fn per_period(rows: &[(f64, f64, f64)], t0: f64, period: f64, count: usize) -> Vec<(f64, f64, f64, f64, f64)> {
    (0..count)
        .filter_map(|k| {
            let a = t0 + k as f64 * period;
            let seg: Vec<&(f64, f64, f64)> = rows.iter().filter(|r| r.0 >= a && r.0 < a + period).collect();
            if seg.len() < 3 {
                return None;
            }
            let p2p = |f: &dyn Fn(&(f64, f64, f64)) -> f64| {
                let (lo, hi) = seg.iter().fold((f64::MAX, f64::MIN), |(l, h), r| (l.min(f(r)), h.max(f(r))));
                hi - lo
            };
            let peak = |f: &dyn Fn(&(f64, f64, f64)) -> f64| seg.iter().fold(0.0f64, |m, r| m.max(f(r).abs()));
            let rms = (seg.iter().map(|r| (r.1 - r.2).powi(2)).sum::<f64>() / seg.len() as f64).sqrt();
            Some((peak(&|r| r.1), peak(&|r| r.2), p2p(&|r| r.1), p2p(&|r| r.2), rms))
        })
        .collect()
}

/// A report being written: the run, its case and rows, report.md so far.
pub(crate) struct Report<'a> {
    pub(crate) dir: &'a Path,
    pub(crate) out: PathBuf,
    pub(crate) case: Case,
    /// What the case resolves to (dt, the excitation's start, …).
    pub(crate) resolved: Resolved,
    pub(crate) rows: Vec<TimeseriesRow>,
    pub(crate) md: String,
    /// Where the run ended: steps done × dt, s (the last output row may lie a little before).
    pub(crate) t_end: f64,
    /// What the report could not make: "what: why; what run would make it".
    pub(crate) left_out: Vec<String>,
    /// Set when a run file the report reads (a snapshot, wall_pressure.csv) was refused: the
    /// report then stops as for bad input (exit 2), not as one that could not finish.
    pub(crate) bad_input: std::cell::Cell<bool>,
}

impl Report<'_> {
    /// A row of a two-column table.
    pub(crate) fn row(&mut self, key: &str, value: String) {
        let _ = writeln!(self.md, "| {key} | {value} |");
    }

    /// Records that `what` is not in the report: `why` gives the reason and the run that would
    /// make it.
    pub(crate) fn leave_out(&mut self, what: &str, why: String) {
        self.left_out.push(format!("{what}: {why}"));
    }

    /// The time of the last output row, s.
    pub(crate) fn t_last(&self) -> f64 {
        self.rows.last().map_or(0.0, |x| x.t)
    }

    /// The snapshot nearest to step `want`, or None when the run wrote none.
    pub(crate) fn snapshot_near(&self, want: u64) -> Result<Option<(u64, Vec<SnapRow>)>, String> {
        if crate::run_files::snapshot_steps(self.dir).unwrap_or_default().is_empty() {
            return Ok(None);
        }
        self.input(crate::run_files::nearest_snapshot(self.dir, want)).map(Some)
    }

    /// A run file read for the report, passed on; its failure marks the report `bad_input`.
    pub(crate) fn input<T>(&self, read: Result<T, String>) -> Result<T, String> {
        if read.is_err() {
            self.bad_input.set(true);
        }
        read
    }

    pub(crate) fn path(&self, file: &str) -> PathBuf {
        self.out.join(file)
    }
}

/// Fluid particles (x, y, p) and wall particles (x, y) of a snapshot.
type FluidAndWalls = (Vec<(f64, f64, f64)>, Vec<(f64, f64)>);

fn split(snap: &[SnapRow]) -> FluidAndWalls {
    let fluid = snap.iter().filter(|p| p.kind == SnapKind::Fluid).map(|p| (p.x, p.y, p.p)).collect();
    let walls = snap.iter().filter(|p| p.kind == SnapKind::Wall).map(|p| (p.x, p.y)).collect();
    (fluid, walls)
}

/// One colour range for every pressure field of a report: the central 96 % of each snapshot's
/// fluid pressures, joined and rounded outward.
fn pressure_scale<'a>(snaps: impl Iterator<Item = &'a [SnapRow]>) -> ColourScale<'static> {
    let (mut lo, mut hi) = (f64::MAX, f64::MIN);
    for snap in snaps {
        if let Some((a, b)) = plot::central_range(snap.iter().filter(|p| p.kind == SnapKind::Fluid).map(|p| p.p)) {
            (lo, hi) = (lo.min(a), hi.max(b));
        }
    }
    let (lo, hi) = if lo <= hi { plot::round_range(lo, hi) } else { (0.0, 1.0) };
    ColourScale { lo, hi, quantity: "pressure p (Pa)" }
}

/// Writes the report of RUN_DIR, read and checked as `record` (`run_files::read_run`), into
/// `stage`/report/ (`crate::staging`, published into RUN_DIR by the caller); returns the path of
/// report.md there and what it left out. The error: (exit status, message): 2 when a run file it
/// read was refused, 1 when the report could not be finished.
pub fn report(run_dir: &Path, record: RunRecord, stage: &Path) -> Result<Written, (u8, String)> {
    let RunRecord { summary, case, rows } = record;
    let out = stage.join("report");
    let failed = |e: String| (crate::exit::FAILED, e);
    std::fs::create_dir(&out).map_err(|e| failed(format!("cannot create {}: {e}", out.display())))?;
    let resolved = Resolved::of(&case);
    let t_end = summary["t_end"].as_f64().unwrap_or_else(|| rows.last().map_or(0.0, |x| x.t));
    let mut r = Report {
        dir: run_dir,
        out,
        case,
        resolved,
        rows,
        md: String::new(),
        t_end,
        left_out: Vec::new(),
        bad_input: Default::default(),
    };
    write(&mut r, &summary).map_err(|e| {
        let code = if r.bad_input.get() { crate::exit::BAD_INPUT } else { crate::exit::FAILED };
        (code, e)
    })
}

/// report.md and the figures of `r`, with the run's `summary`.
fn write(r: &mut Report, summary: &serde_json::Value) -> Result<Written, String> {
    let run_dir = r.dir;
    let _ = writeln!(r.md, "# Validation report: {}\n", r.case.name);
    let _ = writeln!(
        r.md,
        "Run `{}`: {} steps of {:.3e} s ({} of {} planned), status {}, backend {}.\n",
        run_dir.display(),
        summary["steps_done"],
        r.resolved.dt,
        summary["steps_done"],
        summary["steps_planned"],
        summary["status"],
        summary["backend"]
    );
    if let Some(l) = crate::study::record::level_of(run_dir) {
        let _ = writeln!(
            r.md,
            "This run is {} of the spacing study in `{}`: the study's table of every level, with each quantity's discretisation error, is `{}`.\n",
            l.name(),
            l.study_dir.display(),
            l.table().display()
        );
    }
    let left_out_at = r.md.len();
    let _ = writeln!(r.md, "| quantity | value |\n|---|---|");
    let released_column = r.case.excitation.kind == ExcitationKind::None && !r.case.fluid.blocks.is_empty();
    if r.case.tank.shape.dim() == 3 {
        tank3d::section(r)?
    } else if released_column {
        dam_break::section(r)?
    } else {
        tank2d::section(r)?
    }

    let _ = writeln!(r.md, "\n## Figures\n");
    let mut figs: Vec<String> = std::fs::read_dir(&r.out)
        .map_err(|e| e.to_string())?
        .filter_map(|e| e.ok()?.file_name().to_str().map(str::to_string))
        .filter(|n| n.ends_with(".png"))
        .collect();
    figs.sort();
    for f in figs {
        let _ = writeln!(r.md, "![{f}]({f})\n");
    }
    if !r.left_out.is_empty() {
        let mut list = String::from("## Left out of this report\n\n");
        for item in &r.left_out {
            let _ = writeln!(list, "- {item}");
        }
        r.md.insert_str(left_out_at, &(list + "\n"));
    }
    let path = r.out.join("report.md");
    std::fs::write(&path, &r.md).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
    Ok(Written { path, left_out: r.left_out.clone() })
}

/// Where Housner (1957) and linear potential flow do not apply, the note each figure carries.
fn theory_caveat(case: &Case) -> Option<&'static str> {
    if !case.tank.baffles.is_empty() {
        Some(
            "Housner (1957) and linear potential flow are for the plain rectangular tank: with a baffle they do not apply (drawn for reference only).",
        )
    } else if !case.fluid.blocks.is_empty() {
        Some(
            "Housner (1957) and linear potential flow assume a still fill across the tank: with fluid.blocks they do not apply (drawn for reference only).",
        )
    } else {
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn case(file: &str, text: &str) -> Case {
        Case::from_text(file, text, &[]).expect("a shipped case is valid").case
    }

    #[test]
    fn housner_and_linear_theory_are_flagged_where_they_do_not_apply() {
        assert!(theory_caveat(&case("paper", include_str!("../../../cases/ono2007-sloshing.toml"))).is_none());
        let baffled = theory_caveat(&case("baffled", include_str!("../../../cases/baffled-tank.toml")));
        assert!(baffled.is_some_and(|c| c.contains("baffle") && c.contains("do not apply")));
        let dam = theory_caveat(&case("dam", include_str!("../../../cases/dam-break.toml")));
        assert!(dam.is_some_and(|c| c.contains("fluid.blocks")));
    }
}
