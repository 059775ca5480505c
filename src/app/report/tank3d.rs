//! The report of a 3-D run (`report::report` calls `tank`): its quantities against the theory
//! built in (docs/tanks-3d.md).
//!
//! - Cylinder: linear potential flow by modal superposition (`theory::cylinder`) on the run's
//!   own steps and forcing, x and z apart: the wave height at the gauges by the walls at θ = 0
//!   and π, the base shear and the overturning moments without and with the floor; the dynamic
//!   pressure up the loaded wall (θ = 0) at the peak base shear against the impulsive plus
//!   convective profile (Housner/Veletsos, Eurocode 8-4 Annex A); the rigid-tank masses and
//!   heights; the settled floor load; a free decay's period against ω₁.
//! - Box: the 2-D linear theory (`theory::linear`) of the strip, forced along x: wave height and
//!   base shear (its per-width wall forces times depth_z).
//! - Both: a plan view of the free surface at the largest wave.

use super::Report;
use crate::compare::time_end_reaching;
use crate::numbers::Num;
use crate::plot::{self, ColourScale, Figure, Line};
use crate::run_files::{SnapKind, read_csv};
use crate::theory::cylinder::CylinderTank;
use crate::theory::linear::LinearTank;
use plotters::style::RGBColor;
use sloshsph_case::excitation::Forcing;
use sloshsph_case::{Case, ExcitationKind, TankShape};
use std::fmt::Write as _;

const BLUE: RGBColor = RGBColor(30, 90, 200);
const BLACK: RGBColor = RGBColor(20, 20, 20);
const RED: RGBColor = RGBColor(210, 40, 40);
const GREEN: RGBColor = RGBColor(20, 150, 60);

/// Convective modes the theory integrates (the rest are quasi-static).
const MODES: usize = 10;

/// Linear theory at every step of a run, in the quantities of its time series (NaN where the
/// theory gives none: the box's moments).
pub struct Theory3 {
    pub eta_right: Vec<f64>,
    pub eta_left: Vec<f64>,
    pub shear_x: Vec<f64>,
    pub shear_z: Vec<f64>,
    pub moment_x: Vec<f64>,
    pub moment_x_floor: Vec<f64>,
}

/// The body force along x and along z at every step up to `last`.
fn forcing(case: &Case, dt: f64, last: u64) -> Result<(Vec<f64>, Vec<f64>), String> {
    let fx = Forcing::from_case(case).map_err(|e| e.to_string())?;
    let fz = Forcing::of_axis(case.excitation_z.as_ref(), case).map_err(|e| e.to_string())?;
    let at = |f: &Forcing| (0..=last).map(|k| f.a_x(k as f64 * dt)).collect::<Vec<f64>>();
    Ok((at(&fx), at(&fz)))
}

pub fn cylinder_of(case: &Case) -> CylinderTank {
    CylinderTank {
        rho: case.fluid.density,
        g: case.gravity,
        radius: case.tank.radius(),
        depth: case.fluid.depth,
        modes: MODES,
    }
}

impl Theory3 {
    pub fn of(case: &Case, dt: f64, last: u64) -> Result<Theory3, String> {
        let (fx, fz) = forcing(case, dt, last)?;
        if case.tank.shape == TankShape::Cylinder {
            let tank = cylinder_of(case);
            let (x, z) = (tank.response(&fx, dt), tank.response(&fz, dt));
            return Ok(Theory3 {
                eta_right: x.iter().map(|s| s.eta_wall).collect(),
                eta_left: x.iter().map(|s| -s.eta_wall).collect(),
                shear_x: x.iter().map(|s| s.base_shear).collect(),
                shear_z: z.iter().map(|s| s.base_shear).collect(),
                moment_x: x.iter().map(|s| s.moment_excl_floor).collect(),
                moment_x_floor: x.iter().map(|s| s.moment_incl_floor).collect(),
            });
        }
        let strip = LinearTank::strip(case);
        let depth_z = case.tank.depth_z();
        let lin = strip.response(&fx, dt);
        let nan = vec![f64::NAN; lin.len()];
        Ok(Theory3 {
            eta_right: lin.iter().map(|s| s.eta_right).collect(),
            eta_left: lin.iter().map(|s| s.eta_left).collect(),
            shear_x: lin.iter().map(|s| (s.force_right - s.force_left) * depth_z).collect(),
            shear_z: vec![0.0; lin.len()],
            moment_x: nan.clone(),
            moment_x_floor: nan,
        })
    }
}

/// A 3-D tank's report: tables and figures against `Theory3`.
pub(super) fn section(r: &mut Report) -> Result<(), String> {
    let last = r.rows.last().map_or(0, |x| x.step);
    let theory = Theory3::of(&r.case, r.resolved.dt, last)?;
    settled(r)?;
    if r.case.tank.shape == TankShape::Cylinder {
        code_table(r);
    }
    let shaken = "the wave-height, base-shear and overturning-moment figures, the peaks table, the plan view of the free surface and the wall-pressure profile";
    if r.case.excitation.kind == ExcitationKind::None {
        r.leave_out(
            shaken,
            "the case has no excitation (excitation.kind = \"none\"); a case with a sinusoid or a record makes them"
                .into(),
        );
        return Ok(());
    }
    let start = r.resolved.excitation_start;
    if !r.rows.iter().any(|x| x.t >= start) {
        r.leave_out(
            shaken,
            format!(
                "its output ends at t = {} s, before the shaking starts at t = {} s; a run with time.end ≥ {} s makes them (the peaks table needs a whole forcing period)",
                crate::numbers::short(r.t_last()),
                crate::numbers::short(start),
                time_end_reaching(start)
            ),
        );
        return Ok(());
    }
    time_series(r, &theory)?;
    peaks_table(r, &theory);
    free_decay(r);
    free_surface(r)?;
    if r.case.tank.shape == TankShape::Cylinder {
        pressure_profile(r)?;
    }
    Ok(())
}

/// The window over which the settled state is averaged: the last 0.2 s of the settling (or of
/// the run, unshaken), s.
fn settled_window(r: &Report) -> (f64, f64) {
    let end = if r.case.excitation.kind == ExcitationKind::None { r.t_last() } else { r.case.time.settling };
    (end - 0.2, end)
}

/// Mean of `f` over the rows of `settled_window`; None when the run has no row there.
fn settled_mean(r: &Report, f: impl Fn(&crate::output::TimeseriesRow) -> Option<f64>) -> Option<f64> {
    let (a, b) = settled_window(r);
    let v: Vec<f64> = r.rows.iter().filter(|x| x.t >= a && x.t <= b).filter_map(&f).collect();
    (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64)
}

/// Why a settled quantity is not measured, and what run measures it.
fn unsettled(r: &Report) -> String {
    let (a, b) = settled_window(r);
    format!(
        "not measured: no output row in the last 0.2 s of the settling (t = {} … {b} s), the run ends at t = {} s; a run with time.end ≥ {b} s measures it",
        Num(a),
        crate::numbers::short(r.t_end)
    )
}

/// The settled column: floor load against the particles' weight and the nominal ρ g V, and
/// the level at the gauges.
fn settled(r: &mut Report) -> Result<(), String> {
    let g = r.case.gravity;
    let mass = r.rows.first().map_or(0.0, |x| x.mass);
    let nominal = if r.case.tank.shape == TankShape::Cylinder {
        cylinder_of(&r.case).liquid_mass()
    } else {
        r.case.fluid.density * r.case.tank.width * r.case.tank.depth_z() * r.case.fluid.depth
    };
    r.row(
        "fluid mass (particles; nominal ρV)",
        format!("{mass:.2} kg; {nominal:.2} kg ({:+.2} %)", Num(100.0 * (mass / nominal - 1.0))),
    );
    let floor = match settled_mean(r, |x| x.floor_load) {
        Some(f) => format!("{:.0} N / {:.0} N = {:.4}", Num(f), mass * g, Num(f / (mass * g))),
        None => unsettled(r),
    };
    r.row("settled floor load / particle weight m g", floor);
    let level = match settled_mean(r, |x| Some(0.5 * (x.gauge_left + x.gauge_right))) {
        Some(l) => format!("{:+.1} mm", Num(1000.0 * l)),
        None => unsettled(r),
    };
    r.row("settled level at the wall gauges − fill", level);
    Ok(())
}

/// Eurocode 8-4 Annex A's rigid-tank quantities of the cylinder.
fn code_table(r: &mut Report) {
    let t = cylinder_of(&r.case);
    let (m, h) = (t.liquid_mass(), t.depth);
    r.row(
        "first sloshing period T₁ = 2π/ω₁ (linear)",
        format!("{:.4} s (ω₁ = {:.4} rad/s)", t.natural_period(1), t.omega(1)),
    );
    r.row("impulsive mass m_i / m", format!("{:.4}", t.impulsive_mass() / m));
    r.row("first convective mass m_c1 / m", format!("{:.4}", t.convective_mass(1) / m));
    r.row(
        "h_i / H, h'_i / H (without, with the floor)",
        format!("{:.4}, {:.4}", t.impulsive_height() / h, t.impulsive_height_with_floor() / h),
    );
    r.row(
        "h_c1 / H, h'_c1 / H",
        format!("{:.4}, {:.4}", t.convective_height(1) / h, t.convective_height_with_floor(1) / h),
    );
}

/// The settled level at each wall gauge (left, right), from which the report measures waves:
/// the particles' column settles a little below the fill (docs/tanks-3d.md). None when the run
/// has no row in the settled window (the waves are then measured from the fill level).
fn gauge_zero(r: &Report) -> Option<(f64, f64)> {
    Some((settled_mean(r, |x| Some(x.gauge_left))?, settled_mean(r, |x| Some(x.gauge_right))?))
}

/// The time series against theory: wave height, base shear, overturning moment.
fn time_series(r: &mut Report, th: &Theory3) -> Result<(), String> {
    let t0 = r.resolved.excitation_start - 0.2;
    let zero = gauge_zero(r);
    let (zl, zr) = zero.unwrap_or((0.0, 0.0));
    let series = |f: &dyn Fn(&crate::output::TimeseriesRow) -> f64| -> Vec<(f64, f64)> {
        r.rows.iter().filter(|x| x.t >= t0).map(|x| (x.t, f(x))).collect()
    };
    let theory = |v: &[f64]| -> Vec<(f64, f64)> {
        r.rows.iter().filter(|x| x.t >= t0).map(|x| (x.t, v[x.step as usize])).collect()
    };
    let lines = [
        Line::solid("SPH, gauge at the +x wall (θ = 0)", series(&|x| x.gauge_right - zr), BLUE),
        Line::dashed("linear theory, +x wall", theory(&th.eta_right), BLACK),
        Line::solid("SPH, gauge at the −x wall (θ = π)", series(&|x| x.gauge_left - zl), RED),
        Line::dotted("linear theory, −x wall", theory(&th.eta_left), GREEN),
    ];
    let fig = |path, title, ylabel| Figure { path, title, xlabel: "time t (s)", ylabel, note: None };
    let p = r.path("wave_height_3d.png");
    let ylabel =
        if zero.is_some() { "elevation above the settled level η (m)" } else { "elevation above the fill η (m)" };
    plot::lines(&fig(&p, "Wave height at the walls", ylabel), &lines, t0)?;
    let (k, unit) = si_scale(th.shear_x.iter().chain(&th.shear_z), "N");
    let scaled = |v: &[f64]| -> Vec<f64> { v.iter().map(|x| x / k).collect() };
    let mut shear = vec![
        Line::solid("SPH base shear Vx", series(&|x| x.base_shear.unwrap_or(f64::NAN) / k), BLUE),
        Line::dashed("linear theory Vx", theory(&scaled(&th.shear_x)), BLACK),
    ];
    if r.case.excitation_z.is_some() {
        let sz = series(&|x| x.base_shear_z.unwrap_or(f64::NAN) / k);
        shear.push(Line::solid("SPH base shear Vz", sz, RED));
        shear.push(Line::dotted("linear theory Vz", theory(&scaled(&th.shear_z)), GREEN));
    }
    let p = r.path("base_shear.png");
    let ylabel = format!("base shear V ({unit})");
    plot::lines(&fig(&p, "Base shear (force of the liquid on the tank)", &ylabel), &shear, t0)?;
    if th.moment_x.iter().all(|v| v.is_nan()) {
        r.leave_out(
            "the overturning-moment figure and its peaks",
            "the box is compared with the 2-D strip theory, which gives no overturning moment (the SPH moments are in timeseries.csv, overturning_x and overturning_x_floor)".into(),
        );
        return Ok(());
    }
    let (k, unit) = si_scale(th.moment_x_floor.iter(), "N·m");
    let scaled = |v: &[f64]| -> Vec<f64> { v.iter().map(|x| x / k).collect() };
    let moments = [
        Line::solid("SPH, walls only", series(&|x| x.overturning_x.unwrap_or(f64::NAN) / k), BLUE),
        Line::dashed("linear theory, walls only", theory(&scaled(&th.moment_x)), BLACK),
        Line::solid("SPH, with the floor", series(&|x| x.overturning_x_floor.unwrap_or(f64::NAN) / k), RED),
        Line::dotted("linear theory, with the floor", theory(&scaled(&th.moment_x_floor)), GREEN),
    ];
    let p = r.path("overturning_moment.png");
    let ylabel = format!("overturning moment M ({unit})");
    plot::lines(&fig(&p, "Overturning moment about the base (x direction)", &ylabel), &moments, t0)
}

/// The factor and prefixed unit (N, kN, MN) that keep the largest |value| under a thousand.
fn si_scale<'a>(values: impl Iterator<Item = &'a f64>, unit: &str) -> (f64, String) {
    let m = values.filter(|v| v.is_finite()).fold(0.0f64, |a, v| a.max(v.abs()));
    match m {
        m if m >= 1e6 => (1e6, format!("M{unit}")),
        m if m >= 1e3 => (1e3, format!("k{unit}")),
        _ => (1.0, unit.to_string()),
    }
}

/// The windows of the peaks table (`study::quantities::forcing_windows`): (name, from, to).
fn peak_windows(r: &Report) -> Vec<(String, f64, f64)> {
    let windows = crate::study::quantities::forcing_windows(&r.case, r.t_last());
    windows.into_iter().map(|w| (w.name, w.from, w.to)).collect()
}

/// The peaks of each forcing period of a sinusoid, or of the whole shaking of a record: SPH
/// against theory.
fn peaks_table(r: &mut Report, th: &Theory3) {
    let windows = peak_windows(r);
    let _ = writeln!(r.md, "\n### Peaks against linear theory\n");
    if windows.is_empty() {
        let period = std::f64::consts::TAU / r.case.excitation.omega.unwrap_or(f64::NAN);
        let start = r.resolved.excitation_start;
        let why = format!(
            "the run ends at t = {} s, before one forcing period (T = {period:.3} s from t = {start} s) is complete; a run with time.end ≥ {} s gives it",
            crate::numbers::short(r.t_end),
            time_end_reaching(start + period)
        );
        let _ = writeln!(r.md, "No peaks table: {why}.");
        r.leave_out("the peaks table", why);
        return;
    }
    let zr = match gauge_zero(r) {
        Some((_, zr)) => {
            let _ = writeln!(
                r.md,
                "Wave heights from the settled level at the gauge ({:+.1} mm from the fill).\n",
                Num(1000.0 * zr)
            );
            zr
        }
        None => {
            let _ =
                writeln!(r.md, "Wave heights from the fill level (the run has no settled level: {}).\n", unsettled(r));
            0.0
        }
    };
    let _ = writeln!(r.md, "| window | quantity | SPH | theory | SPH / theory |\n|---|---|---|---|---|");
    type Get<'a> = Box<dyn Fn(&crate::output::TimeseriesRow) -> f64 + 'a>;
    let rows: [(&str, Get, &[f64]); 4] = [
        ("wave height at the +x wall (m)", Box::new(move |x| x.gauge_right - zr), &th.eta_right),
        ("base shear Vx (N)", Box::new(|x| x.base_shear.unwrap_or(f64::NAN)), &th.shear_x),
        ("overturning moment, walls (N·m)", Box::new(|x| x.overturning_x.unwrap_or(f64::NAN)), &th.moment_x),
        (
            "overturning moment, with floor (N·m)",
            Box::new(|x| x.overturning_x_floor.unwrap_or(f64::NAN)),
            &th.moment_x_floor,
        ),
    ];
    for (name, a, b) in &windows {
        for (q, get, theory) in &rows {
            let seg = r.rows.iter().filter(|x| x.t >= *a && x.t < *b);
            let (s, t) =
                seg.fold((0.0f64, 0.0f64), |(s, t), x| (s.max(get(x).abs()), t.max(theory[x.step as usize].abs())));
            if t.is_finite() && t > 0.0 {
                let _ = writeln!(r.md, "| {name} | {q} | {s:.4e} | {t:.4e} | {:.3} |", Num(s / t));
            }
        }
    }
}

/// After a sinusoid of given duration: the period of the free sloshing at the +x gauge (mean
/// of the periods between upward crossings of its mean) against T₁.
fn free_decay(r: &mut Report) {
    let e = &r.case.excitation;
    let Some(d) = e.duration.filter(|_| e.kind == ExcitationKind::Sinusoid) else { return };
    let from = r.resolved.excitation_start + d;
    let pts: Vec<(f64, f64)> = r.rows.iter().filter(|x| x.t >= from).map(|x| (x.t, x.gauge_right)).collect();
    let t1 = if r.case.tank.shape == TankShape::Cylinder {
        cylinder_of(&r.case).natural_period(1)
    } else {
        std::f64::consts::TAU / LinearTank::strip(&r.case).omega2(1).sqrt()
    };
    let Some(period) = crate::harmonics::mean_period(&pts) else {
        let why = format!(
            "the run ends at t = {} s, with fewer than two upward crossings at the +x gauge after the forcing stops at t = {from:.3} s; a run with time.end ≥ {:.1} s (2.5 periods T₁ = {t1:.3} s of free sloshing) measures it",
            crate::numbers::short(r.t_end),
            from + 2.5 * t1
        );
        let _ = writeln!(r.md, "\nNo free-sloshing period: {why}.");
        r.leave_out("the period of the free sloshing", why);
        return;
    };
    let _ = writeln!(
        r.md,
        "\nFree sloshing after the forcing (from t = {from:.3} s): period {period:.4} s at the +x gauge, linear T₁ = {t1:.4} s, ratio {:.4}.",
        period / t1
    );
}

/// Fewer columns than this across z and a box's plan view would be a few rows of dots: its
/// free surface is drawn along x instead, one line per row of columns.
const PLAN_ROWS: usize = 4;

/// The free surface in plan at the snapshot nearest the largest wave at the +x gauge: the top
/// fluid particle of every column of `output.wave_strip` spacings square (a column one spacing
/// wide may hold only a particle below the surface once the lattice has moved), as elevation
/// above the settled top. A box too narrow in z for a plan (`PLAN_ROWS`) gets the profile along x.
fn free_surface(r: &mut Report) -> Result<(), String> {
    let start = r.resolved.excitation_start;
    let peak =
        r.rows.iter().filter(|x| x.t >= start).max_by(|a, b| a.gauge_right.abs().total_cmp(&b.gauge_right.abs()));
    let Some(peak) = peak else { return Ok(()) };
    let Some((step, snap)) = r.snapshot_near(peak.step)? else {
        r.leave_out(
            "the plan view of the free surface",
            "the run wrote no particle snapshot (output.snapshot_interval = 0); a run with output.snapshot_interval > 0 draws it".into(),
        );
        return Ok(());
    };
    let dx = r.case.particles.spacing;
    let bin = r.case.output.wave_strip as f64 * dx;
    let mut tops: std::collections::BTreeMap<(i64, i64), (f64, f64, f64)> = Default::default();
    for p in snap.iter().filter(|p| p.kind == SnapKind::Fluid) {
        let key = ((p.x / bin).floor() as i64, (p.z / bin).floor() as i64);
        let e = tops.entry(key).or_insert((p.x, p.z, f64::NEG_INFINITY));
        if p.y > e.2 {
            *e = (p.x, p.z, p.y);
        }
    }
    let (zl, zr) = gauge_zero(r).unwrap_or((0.0, 0.0));
    let top = r.case.fluid.depth - 0.5 * dx + 0.5 * (zl + zr);
    let title_t = format!("t = {:.3} s (step {step})", r.resolved.time_of(step));
    let rows: std::collections::BTreeSet<i64> = tops.keys().map(|k| k.1).collect();
    if r.case.tank.shape == TankShape::Box && rows.len() < PLAN_ROWS {
        return surface_profile(r, &tops, top, bin, &title_t);
    }
    let pts: Vec<(f64, f64, f64)> = tops.values().map(|&(x, z, y)| (x, z, y - top)).collect();
    let walls: Vec<(f64, f64)> =
        snap.iter().filter(|p| p.kind == SnapKind::Wall && p.y > 0.0 && p.y < dx).map(|p| (p.x, p.z)).collect();
    // A few particles thrown off a column do not set the scale (the central 96 %).
    let (a, b) = plot::central_range(pts.iter().map(|p| p.2)).unwrap_or((-1e-3, 1e-3));
    let m = a.abs().max(b.abs()).max(1e-6);
    let (lo, hi) = plot::round_range(-m, m);
    let bound = hi.max(-lo);
    let scale = ColourScale { lo: -bound, hi: bound, quantity: "top particle − settled top (m)" };
    let title = format!("Free surface in plan at {title_t}");
    let p = r.path("free_surface.png");
    let fig = Figure { path: &p, title: &title, xlabel: "x (m)", ylabel: "z (m)", note: None };
    plot::field(&fig, &pts, &walls, &scale)
}

/// The free surface of a box narrow in z, along x: per row of columns (`tops` keyed by the
/// column's (x, z) bin), the top particle's elevation above the settled `top` against its x.
fn surface_profile(
    r: &mut Report,
    tops: &std::collections::BTreeMap<(i64, i64), (f64, f64, f64)>,
    top: f64,
    bin: f64,
    title_t: &str,
) -> Result<(), String> {
    const COLOURS: [RGBColor; 4] = [BLUE, RED, GREEN, BLACK];
    let rows: std::collections::BTreeSet<i64> = tops.keys().map(|k| k.1).collect();
    let labels: Vec<String> = rows.iter().map(|k| format!("columns at z = {:.3} m", (*k as f64 + 0.5) * bin)).collect();
    let lines: Vec<Line> = rows
        .iter()
        .zip(&labels)
        .enumerate()
        .map(|(i, (row, label))| {
            let pts = tops.iter().filter(|(k, _)| k.1 == *row).map(|(_, &(x, _, y))| (x, y - top)).collect();
            Line::solid(label, pts, COLOURS[i % COLOURS.len()])
        })
        .collect();
    let note = format!(
        "The box is {} column(s) of {bin} m deep in z (tank.depth_z = {} m, columns of output.wave_strip spacings): too few for a plan view, so the top particle of each column is drawn against x.",
        rows.len(),
        r.case.tank.depth_z()
    );
    let _ = writeln!(r.md, "\nfree_surface.png draws the surface along x, not in plan: {note}");
    let title = format!("Free surface along x at {title_t}");
    let p = r.path("free_surface.png");
    let fig = Figure {
        path: &p,
        title: &title,
        xlabel: "x (m)",
        ylabel: "top particle − settled top (m)",
        note: Some(&note),
    };
    plot::lines(&fig, &lines, f64::NEG_INFINITY)
}

/// Half the width of the time window the pressure profile is averaged over, s.
const PROFILE_WINDOW: f64 = 0.05;

/// One row of wall_pressure.csv.
#[derive(serde::Deserialize)]
struct PressureRow {
    step: u64,
    wall: String,
    y: f64,
    p: f64,
}

/// The dynamic pressure up the +x wall (θ = 0) around the output step of the largest |Vx|
/// against the impulsive and convective theory there, both averaged over the output steps
/// within `PROFILE_WINDOW` of it (the instantaneous SPH pressure carries acoustic noise of the
/// order of these small dynamic pressures).
fn pressure_profile(r: &mut Report) -> Result<(), String> {
    let rows: Vec<PressureRow> = r.input(read_csv(&r.dir.join("wall_pressure.csv")))?;
    let start = r.resolved.excitation_start;
    let rest = r.rows.iter().filter(|x| x.t <= start).map(|x| x.step).max().unwrap_or(0);
    let peak = r
        .rows
        .iter()
        .filter(|x| x.t >= start)
        .max_by(|a, b| a.base_shear.unwrap_or(0.0).abs().total_cmp(&b.base_shear.unwrap_or(0.0).abs()));
    let Some(peak) = peak else { return Ok(()) };
    let (peak_t, peak_step) = (peak.t, peak.step);
    let line = |step: u64| -> Vec<(f64, f64)> {
        rows.iter().filter(|w| w.step == step && w.wall == "right").map(|w| (w.y, w.p)).collect()
    };
    let steps: Vec<u64> = r.rows.iter().filter(|x| (x.t - peak_t).abs() <= PROFILE_WINDOW).map(|x| x.step).collect();
    let at_rest = line(rest);
    let depth = r.case.fluid.depth;
    let mut sph: Vec<(f64, f64)> = at_rest.iter().filter(|a| a.0 <= depth).map(|a| (0.0, a.0)).collect();
    for &s in &steps {
        for (k, (a, b)) in line(s).iter().zip(&at_rest).take(sph.len()).enumerate() {
            sph[k].0 += (a.1 - b.1) / steps.len() as f64;
        }
    }
    let tank = cylinder_of(&r.case);
    let last = steps.iter().copied().max().unwrap_or(peak_step);
    let (fx, _) = forcing(&r.case, r.resolved.dt, last)?;
    let modal = tank.pseudo_accelerations(&fx, r.resolved.dt);
    let zs: Vec<f64> = (0..=50).map(|k| depth * k as f64 / 50.0).collect();
    let mut prof =
        vec![crate::theory::cylinder::WallPressure { impulsive: 0.0, convective: 0.0, residual: 0.0 }; zs.len()];
    for &s in &steps {
        let a: Vec<f64> = modal.iter().map(|m| m[s as usize]).collect();
        for (acc, w) in prof.iter_mut().zip(tank.wall_pressure_profile(fx[s as usize], &a, &zs)) {
            let n = steps.len() as f64;
            (acc.impulsive, acc.convective, acc.residual) =
                (acc.impulsive + w.impulsive / n, acc.convective + w.convective / n, acc.residual + w.residual / n);
        }
    }
    let title =
        format!("Dynamic pressure up the +x wall (θ = 0), t = {peak_t:.2} ± {PROFILE_WINDOW} s (peak base shear)");
    let totals: Vec<f64> = prof.iter().map(|w| w.total()).collect();
    profile_table(r, &title, &sph, depth, &totals);
    let lines = [
        Line::solid("SPH, p − p at rest", sph, BLUE),
        Line::dashed(
            "theory, impulsive + convective",
            prof.iter().zip(&zs).map(|(w, &z)| (w.total(), z)).collect(),
            BLACK,
        ),
        Line::dotted("theory, impulsive", prof.iter().zip(&zs).map(|(w, &z)| (w.impulsive, z)).collect(), GREEN),
    ];
    let p = r.path("wall_pressure_profile.png");
    let fig = Figure {
        path: &p,
        title: &title,
        xlabel: "dynamic pressure (Pa)",
        ylabel: "height above the floor y (m)",
        note: None,
    };
    plot::lines(&fig, &lines, f64::NEG_INFINITY)
}

/// The profile of `pressure_profile` as a table up to 0.8 H: the SPH wall points (pressure,
/// height) at or below it, about ten of them evenly picked, each with the theory at its height,
/// interpolated between the theory's values at `depth` · k/50 (k = 0 … 50).
fn profile_table(r: &mut Report, title: &str, sph: &[(f64, f64)], depth: f64, theory: &[f64]) {
    let below: Vec<&(f64, f64)> = sph.iter().filter(|p| p.1 <= 0.8 * depth).collect();
    if below.is_empty() || theory.len() < 2 {
        return;
    }
    let _ = writeln!(r.md, "\n### {title}\n");
    let _ = writeln!(
        r.md,
        "| height y (m) | y / H | SPH, p − p at rest (Pa) | theory, impulsive + convective (Pa) | SPH / theory |\n|---|---|---|---|---|"
    );
    // A ratio where the theory is within a thousandth of its largest magnitude of zero says nothing.
    let tiny = 1e-3 * theory.iter().fold(0.0f64, |m, t| m.max(t.abs()));
    for &&(p, y) in below.iter().step_by(below.len().div_ceil(10)) {
        let th = at_height(theory, depth, y);
        let ratio = if th.abs() > tiny { format!("{:.3}", Num(p / th)) } else { "–".to_string() };
        let _ = writeln!(r.md, "| {y:.3} | {:.2} | {:.1} | {:.1} | {ratio} |", y / depth, Num(p), Num(th));
    }
}

/// The value at height y of a profile sampled at `depth` · k/(n − 1), linear between samples
/// and held at the ends.
fn at_height(profile: &[f64], depth: f64, y: f64) -> f64 {
    let last = profile.len() - 1;
    let f = (y / depth * last as f64).clamp(0.0, last as f64);
    let i = (f.floor() as usize).min(last - 1);
    let w = f - i as f64;
    profile[i] * (1.0 - w) + profile[i + 1] * w
}

#[cfg(test)]
mod tests {
    use super::at_height;

    /// Linear between samples, exact at them, held beyond the ends.
    #[test]
    fn a_profile_is_read_at_any_height() {
        let p = [0.0, 10.0, 30.0];
        assert_eq!(at_height(&p, 1.0, 0.5), 10.0);
        assert_eq!(at_height(&p, 1.0, 0.75), 20.0);
        assert_eq!(at_height(&p, 1.0, 1.0), 30.0);
        assert_eq!(at_height(&p, 1.0, -0.1), 0.0);
        assert_eq!(at_height(&p, 1.0, 1.2), 30.0);
    }
}
