//! `sloshsph report RUN_DIR`: the paper's figures and a table of numbers from a finished run,
//! written to RUN_DIR/report/ (report.md with the PNG figures beside it).
//!
//! - Fig. 3/4: the pressure field at the end of settling and SPH pressure against ρgh, h the depth
//!   below the SPH free surface (mean column height) of that snapshot;
//! - Fig. 5: wave height at the left wall, SPH (relative to its settled level, the mean η over the
//!   last 0.5 s of settling) against linear potential-flow theory (`theory::linear`);
//! - Fig. 6/7: the pressure field 3 s and 7 s after the start of shaking and SPH against Housner
//!   (hydrostatic + eq 25 + eq 26 with θ from SPH) for fluid particles below the still level;
//! - Fig. 8: side-wall loads, SPH against Housner and linear theory, with the RMS difference and
//!   the peak-to-peak ratio per forcing period.

use crate::case::{Case, ExcitationKind};
use crate::excitation::Forcing;
use crate::output::TimeseriesRow;
use crate::plot::{self, Line};
use crate::theory::linear::LinearTank;
use crate::theory::{Housner, Side};
use plotters::style::RGBColor;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

const BLUE: RGBColor = RGBColor(30, 90, 200);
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

/// One particle of a snapshot file.
#[derive(Clone, Copy, Debug, serde::Deserialize)]
pub struct SnapRow {
    pub id: u32,
    pub x: f64,
    pub y: f64,
    pub vx: f64,
    pub vy: f64,
    pub rho: f64,
    pub p: f64,
    pub kind: SnapKind,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum SnapKind {
    Fluid,
    Wall,
}

/// Rows of a CSV file with a header; errors name the file and row.
pub(crate) fn read_csv<T: serde::de::DeserializeOwned>(path: &Path) -> Result<Vec<T>, String> {
    let mut r = csv::Reader::from_path(path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    r.deserialize()
        .enumerate()
        .map(|(i, row)| row.map_err(|e| format!("{}: row {}: {e}", path.display(), i + 2)))
        .collect()
}

/// The snapshot nearest to step `want`: (step, particles).
fn nearest_snapshot(dir: &Path, want: u64) -> Result<(u64, Vec<SnapRow>), String> {
    let snaps = dir.join("particles");
    let mut steps: Vec<u64> = std::fs::read_dir(&snaps)
        .map_err(|e| format!("cannot read {}: {e}", snaps.display()))?
        .filter_map(|e| e.ok()?.file_name().to_str()?.strip_suffix(".csv")?.parse().ok())
        .collect();
    steps.sort();
    let best =
        *steps.iter().min_by_key(|&&s| s.abs_diff(want)).ok_or(format!("no snapshots in {}", snaps.display()))?;
    Ok((best, read_csv(&snaps.join(format!("{best:06}.csv")))?))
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

/// Writes RUN_DIR/report/; returns the path of report.md.
pub fn report(run_dir: &Path) -> Result<PathBuf, String> {
    let summary: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(run_dir.join("summary.json"))
            .map_err(|e| format!("cannot read {}/summary.json: {e}", run_dir.display()))?,
    )
    .map_err(|e| format!("{}/summary.json: {e}", run_dir.display()))?;
    let case: Case = serde_json::from_value(summary["case"].clone()).map_err(|e| format!("summary.json: case: {e}"))?;
    let rows: Vec<TimeseriesRow> = read_csv(&run_dir.join("timeseries.csv"))?;
    if rows.is_empty() {
        return Err(format!("{}/timeseries.csv has no rows", run_dir.display()));
    }
    let out = run_dir.join("report");
    std::fs::create_dir_all(&out).map_err(|e| format!("cannot create {}: {e}", out.display()))?;
    let dt = case.dt();
    let ts = case.time.settling;
    let rho = case.fluid.density;
    let g = case.gravity;
    let depth = case.fluid.depth;
    let l = 0.5 * case.tank.width;
    let housner = Housner { rho, g, depth, half_width: l };
    let mut md = String::new();
    let _ = writeln!(md, "# Validation report: {}\n", case.name);
    let _ = writeln!(
        md,
        "Run `{}`: {} steps of {:.3e} s ({} of {} planned), status {}, backend {}.\n",
        run_dir.display(),
        summary["steps_done"],
        dt,
        summary["steps_done"],
        summary["steps_planned"],
        summary["status"],
        summary["backend"]
    );
    let _ = writeln!(md, "| quantity | value |\n|---|---|");
    let mut table = |k: &str, v: String| {
        let _ = writeln!(md, "| {k} | {v} |");
    };

    // Fig. 3/4: hydrostatics at the end of settling.
    let (s_step, snap) = nearest_snapshot(run_dir, (ts / dt).round() as u64)?;
    let level = surface_level(&case, &snap);
    let fluid: Vec<&SnapRow> = snap.iter().filter(|p| p.kind == SnapKind::Fluid).collect();
    let walls: Vec<(f64, f64)> = snap.iter().filter(|p| p.kind == SnapKind::Wall).map(|p| (p.x, p.y)).collect();
    let hyd: Vec<(f64, f64)> = fluid.iter().map(|p| (rho * g * (level - p.y), p.p)).collect();
    let f34 = fit(&hyd);
    plot::field(
        &out.join("fig3_hydrostatic_field.png"),
        &format!("Fig. 3: pressure at t = {:.2} s (end of settling)", s_step as f64 * dt),
        &fluid.iter().map(|p| (p.x, p.y, p.p)).collect::<Vec<_>>(),
        &walls,
        "Pa",
    )?;
    plot::scatter_one_to_one(
        &out.join("fig4_hydrostatic_scatter.png"),
        "Fig. 4: SPH pressure against ρgh",
        "ρgh (Pa)",
        "SPH p (Pa)",
        &hyd,
    )?;
    table("hydrostatic snapshot t (s)", format!("{:.3}", s_step as f64 * dt));
    table("SPH surface level after settling (m)", format!("{level:.4} (fill {depth})"));
    table("Fig. 4 slope of p_SPH on ρgh", format!("{:.4}", f34.slope));
    table("Fig. 4 R²", format!("{:.4}", f34.r2));
    table(
        "Fig. 4 RMS(p_SPH − ρgh) (Pa)",
        format!("{:.1} ({:.1} % of ρgH)", f34.rms, 100.0 * f34.rms / (rho * g * depth)),
    );

    let shaking = case.excitation.kind != ExcitationKind::None;
    if shaking {
        // Per-period tables use the forcing period of a sinusoid, otherwise the first sloshing
        // period of the tank.
        let tank = LinearTank { rho, g, depth, width: case.tank.width, modes: 40 };
        let omega = case
            .excitation
            .omega
            .filter(|_| case.excitation.kind == ExcitationKind::Sinusoid)
            .unwrap_or(tank.omega2(1).sqrt());
        let period = 2.0 * std::f64::consts::PI / omega;
        let ts = if case.excitation.kind == ExcitationKind::Record { case.excitation.start.unwrap_or(ts) } else { ts };
        // Linear theory on the run's own steps and forcing.
        let last_step = rows.last().map(|r| r.step).unwrap_or(0);
        let force = Forcing::from_case(&case).map_err(|e| e.to_string())?;
        let forcing: Vec<f64> = (0..=last_step).map(|k| force.a_x(k as f64 * dt)).collect();
        let lin = tank.response(&forcing, dt);
        let settled: Vec<&TimeseriesRow> = rows.iter().filter(|r| r.t >= ts - 0.5 && r.t < ts).collect();
        let zero_l = if settled.is_empty() {
            0.0
        } else {
            settled.iter().map(|r| r.eta_left).sum::<f64>() / settled.len() as f64
        };
        let eta: Vec<(f64, f64, f64)> =
            rows.iter().map(|r| (r.t, r.eta_left - zero_l, lin[r.step as usize].eta_left)).collect();
        plot::lines(
            &out.join("fig5_wave_height.png"),
            "Fig. 5: wave height at the left wall",
            "t (s)",
            "η (m)",
            &[
                Line {
                    label: "SPH (from the settled level)",
                    points: eta.iter().map(|r| (r.0, r.1)).collect(),
                    color: BLUE,
                },
                Line { label: "linear potential flow", points: eta.iter().map(|r| (r.0, r.2)).collect(), color: GREEN },
            ],
        )?;
        table("settled level of η_left (m)", format!("{zero_l:.4}"));
        let periods = ((rows.last().unwrap().t - ts) / period).floor() as usize;
        let wave = per_period(&eta, ts, period, periods);
        let _ = &wave;

        // Fig. 6/7 at 3 s and 7 s of shaking.
        let mut fig7 = Vec::new();
        for (tag, after) in [("3s", 3.0), ("7s", 7.0)] {
            let want = ((ts + after) / dt).round() as u64;
            if want > last_step {
                continue;
            }
            let (step, snap) = nearest_snapshot(run_dir, want)?;
            let t = step as f64 * dt;
            let row = rows.iter().min_by_key(|r| r.step.abs_diff(step)).expect("rows exist");
            let fl: Vec<&SnapRow> = snap.iter().filter(|p| p.kind == SnapKind::Fluid).collect();
            let walls: Vec<(f64, f64)> = snap.iter().filter(|p| p.kind == SnapKind::Wall).map(|p| (p.x, p.y)).collect();
            plot::field(
                &out.join(format!("fig6_pressure_{tag}.png")),
                &format!("Fig. 6: pressure {after} s after the start of shaking (t = {t:.2} s)"),
                &fl.iter().map(|p| (p.x, p.y, p.p)).collect::<Vec<_>>(),
                &walls,
                "Pa",
            )?;
            let a = force.a_x(t);
            let pts: Vec<(f64, f64)> =
                fl.iter().filter(|p| p.y <= depth).map(|p| (p.p, housner.total(a, row.theta, p.x - l, p.y))).collect();
            plot::scatter_one_to_one(
                &out.join(format!("fig7_housner_{tag}.png")),
                &format!("Fig. 7: Housner against SPH, {after} s of shaking"),
                "SPH p (Pa)",
                "Housner p (Pa)",
                &pts,
            )?;
            let f = fit(&pts.iter().map(|p| (p.1, p.0)).collect::<Vec<_>>());
            fig7.push((after, t, f));
        }
        for (after, t, f) in &fig7 {
            table(
                &format!("Fig. 7 at {after} s (t = {t:.2} s): slope of p_SPH on p_Housner, R², RMS (Pa)"),
                format!("{:.4}, {:.4}, {:.1} ({} particles)", f.slope, f.r2, f.rms, f.n),
            );
        }

        // Fig. 8: side-wall loads.
        let mut loads = md_loads(&rows, &lin, ts, period, periods);
        for (side, name) in [(Side::Left, "left"), (Side::Right, "right")] {
            let sel = |r: &TimeseriesRow| {
                if side == Side::Left {
                    (r.force_left, r.housner_force_left)
                } else {
                    (r.force_right, r.housner_force_right)
                }
            };
            let lin_f = |k: usize| if side == Side::Left { lin[k].force_left } else { lin[k].force_right };
            plot::lines(
                &out.join(format!("fig8_wall_load_{name}.png")),
                &format!("Fig. 8: load on the {name} wall"),
                "t (s)",
                "N/m",
                &[
                    Line { label: "SPH", points: rows.iter().map(|r| (r.t, sel(r).0)).collect(), color: BLUE },
                    Line {
                        label: "Housner (θ from SPH)",
                        points: rows.iter().map(|r| (r.t, sel(r).1)).collect(),
                        color: RED,
                    },
                    Line {
                        label: "linear potential flow",
                        points: rows.iter().map(|r| (r.t, lin_f(r.step as usize))).collect(),
                        color: GREEN,
                    },
                ],
            )?;
        }
        let _ = writeln!(md);
        md.push_str(&std::mem::take(&mut loads));
        let _ = writeln!(md, "\n## Wave height at the left wall per forcing period (T = {period:.4} s)\n");
        let _ = writeln!(
            md,
            "| period | SPH peak \\|η\\| (m) | linear peak \\|η\\| (m) | ratio | RMS(SPH − linear) (m) |\n|---|---|---|---|---|"
        );
        for (k, w) in wave.iter().enumerate() {
            let _ = writeln!(md, "| {} | {:.4} | {:.4} | {:.3} | {:.4} |", k + 1, w.0, w.1, w.0 / w.1, w.4);
        }
    } else {
        let _ = writeln!(md, "\nNo excitation in this case: Figs. 5–8 are not drawn.");
    }

    let _ = writeln!(md, "\n## Figures\n");
    let mut figs: Vec<String> = std::fs::read_dir(&out)
        .map_err(|e| e.to_string())?
        .filter_map(|e| e.ok()?.file_name().to_str().map(str::to_string))
        .filter(|n| n.ends_with(".png"))
        .collect();
    figs.sort();
    for f in figs {
        let _ = writeln!(md, "![{f}]({f})\n");
    }
    let path = out.join("report.md");
    std::fs::write(&path, md).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
    Ok(path)
}

/// The wall-load table: per forcing period, SPH and Housner peak-to-peak and their ratio, RMS
/// difference, for both walls, and the same against linear theory.
fn md_loads(
    rows: &[TimeseriesRow],
    lin: &[crate::theory::linear::LinearState],
    ts: f64,
    period: f64,
    periods: usize,
) -> String {
    let mut md = String::new();
    let _ = writeln!(md, "## Side-wall loads per forcing period\n");
    let _ = writeln!(
        md,
        "| wall | period | SPH p2p (N/m) | Housner p2p | SPH/Housner | RMS(SPH − Housner) | linear p2p | SPH/linear | RMS(SPH − linear) |\n|---|---|---|---|---|---|---|---|---|"
    );
    for (name, left) in [("left", true), ("right", false)] {
        let h: Vec<(f64, f64, f64)> = rows
            .iter()
            .map(|r| {
                (
                    r.t,
                    if left { r.force_left } else { r.force_right },
                    if left { r.housner_force_left } else { r.housner_force_right },
                )
            })
            .collect();
        let li: Vec<(f64, f64, f64)> = rows
            .iter()
            .map(|r| {
                let s = lin[r.step as usize];
                (r.t, if left { r.force_left } else { r.force_right }, if left { s.force_left } else { s.force_right })
            })
            .collect();
        let ph = per_period(&h, ts, period, periods);
        let pl = per_period(&li, ts, period, periods);
        for (k, (a, b)) in ph.iter().zip(&pl).enumerate() {
            let _ = writeln!(
                md,
                "| {name} | {} | {:.0} | {:.0} | {:.3} | {:.0} | {:.0} | {:.3} | {:.0} |",
                k + 1,
                a.2,
                a.3,
                a.2 / a.3,
                a.4,
                b.3,
                b.2 / b.3,
                b.4
            );
        }
        let shaking: Vec<&(f64, f64, f64)> = h.iter().filter(|r| r.0 >= ts).collect();
        if !shaking.is_empty() {
            let rms = (shaking.iter().map(|r| (r.1 - r.2).powi(2)).sum::<f64>() / shaking.len() as f64).sqrt();
            let _ = writeln!(md, "| {name} | all shaking | | | | {rms:.0} | | | |");
        }
    }
    md
}
