//! The report of a filled 2-D tank: hydrostatics (Figs. 3/4) and, when it is shaken, the wave
//! height, the pressure fields and Housner scatters, and the wall loads (Figs. 5–8).

use super::*;
use crate::compare::{RunSeries, time_end_reaching};
use crate::numbers::Num;
use crate::plot::{Figure, Line};
use crate::theory::Housner;
use sloshsph_case::excitation::Forcing;

/// A filled tank: hydrostatics (Figs. 3/4) and, when it is shaken, Figs. 5–8.
pub(super) fn section(r: &mut Report) -> Result<(), String> {
    let (dt, ts) = (r.resolved.dt, r.case.time.settling);
    let shaking = r.case.excitation.kind != ExcitationKind::None;
    let last_step = r.rows.last().map(|x| x.step).unwrap_or(0);
    // The hydrostatic state: the end of settling, or with no excitation the end of the run.
    let at_rest = if shaking { (ts / dt).round() as u64 } else { last_step };
    let Some((s_step, snap)) = r.snapshot_near(at_rest)? else {
        r.leave_out(
            "Figs. 3, 4, 6 and 7 (the pressure fields and the SPH–ρgh and SPH–Housner scatters)",
            "the run wrote no particle snapshot (output.snapshot_interval = 0); a run with output.snapshot_interval > 0 draws them".into(),
        );
        return if shaking { sloshing(r, &[], None) } else { no_excitation(r) };
    };
    let start = r.resolved.excitation_start;
    // Without a recorded row of shaking, `sloshing` says what is left out (Figs. 6/7 with it).
    let shaking_recorded = shaking && r.rows.iter().any(|x| x.t >= start);
    let mut shaken = Vec::new();
    for after in [3.0, 7.0] {
        let want = ((start + after) / dt).round() as u64;
        if !shaking_recorded {
            continue;
        }
        if want > last_step {
            r.leave_out(
                &format!("Figs. 6 and 7 at {after} s of shaking"),
                format!(
                    "the run ends at t = {} s, before {after} s of shaking (t = {} s); a run with time.end ≥ {} s draws them",
                    crate::numbers::short(r.t_end),
                    start + after,
                    time_end_reaching(start + after)
                ),
            );
        } else if let Some(s) = r.snapshot_near(want)? {
            shaken.push((after, s));
        }
    }
    let scale = pressure_scale(std::iter::once(&snap[..]).chain(shaken.iter().map(|(_, (_, s))| &s[..])));
    r.row("colour range of every pressure field (Pa)", format!("{} … {}", Num(scale.lo), Num(scale.hi)));
    let when = if !shaking {
        "the last snapshot, no excitation"
    } else if r.t_last() < ts {
        "the last snapshot: the run ends before the settling does"
    } else {
        "end of settling"
    };
    hydrostatics(r, s_step, &snap, &scale, when)?;
    if shaking { sloshing(r, &shaken, Some(&scale)) } else { no_excitation(r) }
}

/// A tank that nothing shakes: Figs. 5–8 have nothing to show.
fn no_excitation(r: &mut Report) -> Result<(), String> {
    r.leave_out(
        "Figs. 5–8 and the per-period tables",
        "the case has no excitation (excitation.kind = \"none\"); a case with a sinusoid or a record makes them".into(),
    );
    Ok(())
}

/// Figs. 3/4: the pressure field and SPH against ρgh in the snapshot at rest.
fn hydrostatics(r: &mut Report, step: u64, snap: &[SnapRow], scale: &ColourScale, when: &str) -> Result<(), String> {
    let case = r.case.clone();
    let (rho, g, depth) = (case.fluid.density, case.gravity, case.fluid.depth);
    let t = r.resolved.time_of(step);
    let level = surface_level(&case, snap);
    let (fluid, walls) = split(snap);
    let hyd: Vec<(f64, f64)> = fluid.iter().map(|p| (rho * g * (level - p.1), p.2)).collect();
    let f34 = fit(&hyd);
    let title = format!("Fig. 3: pressure at t = {t:.2} s ({when})");
    let fig = Figure {
        path: &r.path("fig3_hydrostatic_field.png"),
        title: &title,
        xlabel: "x (m)",
        ylabel: "y (m)",
        note: None,
    };
    plot::field(&fig, &fluid, &walls, scale)?;
    let title = format!("Fig. 4: SPH pressure against ρgh, t = {t:.2} s");
    let fig = Figure {
        path: &r.path("fig4_hydrostatic_scatter.png"),
        title: &title,
        xlabel: "hydrostatic ρgh, h below the SPH surface (Pa)",
        ylabel: "SPH pressure p (Pa)",
        note: None,
    };
    plot::scatter_one_to_one(&fig, &hyd)?;
    r.row("hydrostatic snapshot t (s)", format!("{t:.3} ({when})"));
    r.row("SPH surface level in that snapshot (m)", format!("{:.4} (fill {depth})", Num(level)));
    r.row("Fig. 4 slope of p_SPH on ρgh", format!("{:.4}", Num(f34.slope)));
    r.row("Fig. 4 R²", format!("{:.4}", Num(f34.r2)));
    r.row(
        "Fig. 4 RMS(p_SPH − ρgh) (Pa)",
        format!("{:.1} ({:.1} % of ρgH)", Num(f34.rms), Num(100.0 * f34.rms / (rho * g * depth))),
    );
    Ok(())
}

/// Figs. 5–8 of a shaken tank, with the per-period tables; Figs. 6/7 at the `shaken`
/// snapshots (none without a colour `scale`: the run wrote no snapshot).
fn sloshing(r: &mut Report, shaken: &[(f64, (u64, Vec<SnapRow>))], scale: Option<&ColourScale>) -> Result<(), String> {
    let case = r.case.clone();
    let caveat = theory_caveat(&case);
    // Linear theory on the run's own steps and forcing, and the forcing period (a sinusoid's,
    // otherwise the tank's first sloshing period).
    let series = RunSeries::new(r.dir, case.clone(), r.rows.clone())?;
    let (period, ts) = series.period_and_start();
    if !r.rows.iter().any(|x| x.t >= ts) {
        r.leave_out(
            "Figs. 5–8 and the per-period tables",
            format!(
                "its output ends at t = {} s, before the shaking starts at t = {} s; a run with time.end ≥ {} s (one forcing period of shaking, T = {period:.3} s) makes Figs. 5 and 8 and the tables, time.end ≥ {} s and ≥ {} s Figs. 6 and 7 at 3 s and 7 s of shaking",
                crate::numbers::short(r.t_last()),
                crate::numbers::short(ts),
                time_end_reaching(ts + period),
                time_end_reaching(ts + 3.0),
                time_end_reaching(ts + 7.0)
            ),
        );
        return Ok(());
    }
    let lin = &series.linear;
    let force = Forcing::from_case(&case).map_err(|e| e.to_string())?;
    if let Some(c) = caveat {
        r.row("reference theories", c.to_string());
    }
    let wave = wave_height(r, lin, ts, period, caveat)?;
    if let Some(scale) = scale {
        housner_scatter(r, shaken, scale, &force, caveat)?;
    }
    let periods = ((r.t_last() - ts) / period).floor() as usize;
    wall_loads(r, lin, caveat)?;
    if periods == 0 {
        let why = format!(
            "the run ends at t = {} s, {:.2} s into the shaking, before one forcing period (T = {period:.3} s from t = {ts} s) is complete; a run with time.end ≥ {} s gives them",
            crate::numbers::short(r.t_end),
            r.t_end - ts,
            time_end_reaching(ts + period)
        );
        let _ = writeln!(r.md, "\nNo per-period tables: {why}.");
        r.leave_out("the per-period tables of the wall loads and the wave height", why);
        return Ok(());
    }
    let loads = md_loads(&r.rows, lin, ts, period, periods);
    let _ = writeln!(r.md);
    r.md.push_str(&loads);
    let _ = writeln!(r.md, "\n## Wave height at the left wall per forcing period (T = {period:.4} s)\n");
    let _ = writeln!(r.md, "SPH from its settled level (the mean η over the last 0.5 s before the shaking).\n");
    let _ = writeln!(
        r.md,
        "| period | SPH peak \\|η\\| (m) | linear peak \\|η\\| (m) | ratio | RMS(SPH − linear) (m) |\n|---|---|---|---|---|"
    );
    for (k, w) in per_period(&wave, ts, period, periods).iter().enumerate() {
        let _ = writeln!(
            r.md,
            "| {} | {:.4} | {:.4} | {:.3} | {:.4} |",
            k + 1,
            Num(w.0),
            Num(w.1),
            Num(w.0 / w.1),
            Num(w.4)
        );
    }
    let _ = writeln!(r.md, "\n## Wave gauge and wall load at the left wall per forcing period\n");
    r.md.push_str(&crate::compare::period_table(std::slice::from_ref(&series)));
    first_harmonics(r, &series, period, ts);
    free_sloshing(r, &series, ts);
    Ok(())
}

/// The first harmonic at the forcing frequency of the left-wall gauge (from its settled level)
/// and of linear theory's η there, per forcing period while the tank shakes.
fn first_harmonics(r: &mut Report, series: &RunSeries, period: f64, ts: f64) {
    let omega = std::f64::consts::TAU / period;
    let shaking_end = r.case.excitation.duration.map_or(f64::INFINITY, |d| ts + d);
    let within = |t: f64| t >= ts && t < shaking_end + 1e-9;
    let sph: Vec<(f64, f64)> = series.rows.iter().filter(|x| within(x.t)).map(|x| (x.t, x.gauge_left)).collect();
    let lin: Vec<(f64, f64)> =
        series.rows.iter().filter(|x| within(x.t)).map(|x| (x.t, series.linear[x.step as usize].eta_left)).collect();
    let (a, b) = (crate::harmonics::per_period(&sph, omega, ts), crate::harmonics::per_period(&lin, omega, ts));
    if a.is_empty() {
        return;
    }
    let _ = writeln!(r.md, "\n## First harmonic of the left-wall gauge per forcing period\n");
    let _ = writeln!(
        r.md,
        "Least-squares a cos ωt + b sin ωt + c over each whole period of the shaking (ω = {omega:.4} rad/s), SPH (`gauge_left`) and linear theory the same way.\n"
    );
    let _ = writeln!(r.md, "| period | SPH (m) | linear (m) | ratio |\n|---|---|---|---|");
    for (k, (s, l)) in a.iter().zip(&b).enumerate() {
        let _ = writeln!(r.md, "| {} | {:.4} | {:.4} | {:.3} |", k + 1, Num(*s), Num(*l), Num(s / l));
    }
}

/// When the shaking stops with at least three free periods of the tank's first mode left: the
/// free sloshing's period against 2π/ω₁ and its damping ratio at the left-wall gauge, fitted
/// from half a period after the shaking stops to the end of the run.
fn free_sloshing(r: &mut Report, series: &RunSeries, ts: f64) {
    let Some(duration) = r.case.excitation.duration else { return };
    let t1 = std::f64::consts::TAU / crate::theory::linear::LinearTank::strip(&r.case).omega2(1).sqrt();
    let from = ts + duration + 0.5 * t1;
    if r.t_last() < from + 3.0 * t1 {
        let why = format!(
            "the run ends at t = {} s, less than three periods of the first mode (T₁ = {t1:.4} s) after t = {from:.2} s (half a period after the shaking stops); a run with time.end ≥ {:.2} s gives it",
            crate::numbers::short(r.t_last()),
            from + 3.0 * t1
        );
        r.leave_out("the free sloshing's period and damping ratio", why);
        return;
    }
    let pts: Vec<(f64, f64)> = series.rows.iter().filter(|x| x.t >= from).map(|x| (x.t, x.gauge_left)).collect();
    let _ = writeln!(r.md, "\n## Free sloshing after the shaking\n");
    let Some(d) = crate::harmonics::free_decay(&pts, t1) else {
        let _ = writeln!(r.md, "The left-wall gauge has fewer than four half-cycles after t = {from:.2} s: no fit.");
        return;
    };
    let harmonic = d
        .zeta_harmonic
        .map_or("not measured (fewer than three whole periods)".to_string(), |z| format!("{:.3} %", Num(100.0 * z)));
    let _ = writeln!(
        r.md,
        "The left-wall gauge from t = {:.2} s to {:.2} s ({} half-cycles): `src/app/harmonics.rs`.\n\n| quantity | value |\n|---|---|",
        d.from, d.to, d.half_cycles
    );
    r.row(
        "free period (mean of the extrema); 2π/ω₁; ratio",
        format!("{:.4} s; {t1:.4} s; {:.4}", Num(d.period), Num(d.period / t1)),
    );
    r.row("damping ratio ζ, slope of ln(peak-to-peak)", format!("{:.3} %", Num(100.0 * d.zeta_peaks)));
    r.row("damping ratio ζ, slope of ln(first harmonic per period)", harmonic);
}

/// Fig. 5: SPH wave height at the left wall from its settled level, against linear theory;
/// returns (t, SPH, linear).
fn wave_height(
    r: &mut Report,
    lin: &[crate::theory::linear::LinearState],
    ts: f64,
    period: f64,
    caveat: Option<&str>,
) -> Result<Vec<(f64, f64, f64)>, String> {
    let settled: Vec<&TimeseriesRow> = r.rows.iter().filter(|x| x.t >= ts - 0.5 && x.t < ts).collect();
    let zero_l = (!settled.is_empty()).then(|| settled.iter().map(|x| x.eta_left).sum::<f64>() / settled.len() as f64);
    let eta: Vec<(f64, f64, f64)> =
        r.rows.iter().map(|x| (x.t, x.eta_left - zero_l.unwrap_or(0.0), lin[x.step as usize].eta_left)).collect();
    let title = format!("Fig. 5: wave height at the left wall (forcing period {period:.3} s)");
    let fig = Figure {
        path: &r.path("fig5_wave_height.png"),
        title: &title,
        xlabel: "time t (s)",
        ylabel: "wave height η (m)",
        note: caveat,
    };
    let sph = if zero_l.is_some() { "SPH (from the settled level)" } else { "SPH (from the fill level)" };
    plot::lines(
        &fig,
        &[
            Line::solid(sph, eta.iter().map(|x| (x.0, x.1)).collect(), BLUE),
            Line::dashed("linear potential flow", eta.iter().map(|x| (x.0, x.2)).collect(), GREEN),
        ],
        f64::NEG_INFINITY,
    )?;
    let level = match zero_l {
        Some(z) => format!("{:.4}", Num(z)),
        None => format!(
            "not measured: no output row in the 0.5 s before the shaking starts at t = {ts} s (time.settling = {}); η is measured from the fill level",
            r.case.time.settling
        ),
    };
    r.row("settled level of η_left (m)", level);
    Ok(eta)
}

/// Figs. 6/7 at 3 s and 7 s of shaking: the pressure field, and SPH against Housner for the
/// fluid below the still level.
fn housner_scatter(
    r: &mut Report,
    shaken: &[(f64, (u64, Vec<SnapRow>))],
    scale: &ColourScale,
    force: &Forcing,
    caveat: Option<&str>,
) -> Result<(), String> {
    let case = r.case.clone();
    let (depth, l) = (case.fluid.depth, 0.5 * case.tank.width);
    let housner = Housner { rho: case.fluid.density, g: case.gravity, depth, half_width: l };
    for (after, (step, snap)) in shaken {
        let t = r.resolved.time_of(*step);
        let tag = format!("{after}s");
        let row = r.rows.iter().min_by_key(|x| x.step.abs_diff(*step)).expect("rows exist").clone();
        let (fluid, walls) = split(snap);
        // The snapshot nearest to `after` s of shaking, which may lie off it by up to half the
        // snapshot interval: the titles give the time of the snapshot drawn.
        let shook = t - r.resolved.excitation_start;
        let title = format!("Fig. 6: pressure after {:.2} s of shaking (t = {t:.2} s)", Num(shook));
        let fig = Figure {
            path: &r.path(&format!("fig6_pressure_{tag}.png")),
            title: &title,
            xlabel: "x (m)",
            ylabel: "y (m)",
            note: None,
        };
        plot::field(&fig, &fluid, &walls, scale)?;
        let a = force.a_x(t);
        let pts: Vec<(f64, f64)> =
            fluid.iter().filter(|p| p.1 <= depth).map(|p| (housner.total(a, row.theta, p.0 - l, p.1), p.2)).collect();
        let title = format!("Fig. 7: SPH against Housner, {:.2} s of shaking", Num(shook));
        let fig = Figure {
            path: &r.path(&format!("fig7_housner_{tag}.png")),
            title: &title,
            xlabel: "Housner pressure, θ from SPH (Pa)",
            ylabel: "SPH pressure p (Pa)",
            note: caveat,
        };
        plot::scatter_one_to_one(&fig, &pts)?;
        let f = fit(&pts);
        r.row(
            &format!("Fig. 7 at {after} s (t = {t:.2} s): slope of p_SPH on p_Housner, R², RMS (Pa)"),
            format!("{:.4}, {:.4}, {:.1} ({} particles)", Num(f.slope), Num(f.r2), Num(f.rms), f.n),
        );
    }
    Ok(())
}

/// Fig. 8: the loads on each side wall, SPH against Housner and linear theory. The y range is
/// fitted to the second half of the settling on: the first half holds the start-up transient of
/// the lattice, and where it runs off the frame the note says so, with its range.
fn wall_loads(r: &mut Report, lin: &[crate::theory::linear::LinearState], caveat: Option<&str>) -> Result<(), String> {
    let from = 0.5 * r.case.time.settling;
    for (left, name) in [(true, "left"), (false, "right")] {
        let sel = |x: &TimeseriesRow| {
            if left { (x.force_left, x.housner_force_left) } else { (x.force_right, x.housner_force_right) }
        };
        let lin_f = |k: usize| if left { lin[k].force_left } else { lin[k].force_right };
        let particle_force: Vec<(f64, f64)> = r
            .rows
            .iter()
            .filter_map(|x| Some((x.t, if left { x.particle_force_left } else { x.particle_force_right }?)))
            .collect();
        let lines = [
            Line::solid("SPH", r.rows.iter().map(|x| (x.t, sel(x).0)).collect(), BLUE),
            Line::solid("SPH, force on the wall's particles", particle_force, BLACK),
            Line::dashed("Housner (θ from SPH)", r.rows.iter().map(|x| (x.t, sel(x).1)).collect(), RED),
            Line::dotted(
                "linear potential flow",
                r.rows.iter().map(|x| (x.t, lin_f(x.step as usize))).collect(),
                GREEN,
            ),
        ];
        let title = format!("Fig. 8: load on the {name} wall");
        let clipped = plot::off_frame_before(&lines, from).map(|(lo, hi)| {
            format!(
                "The y range is fitted to t ≥ {from} s; the start-up transient of the particle lattice before it spans {:.0} to {:.0} N/m and is cut where it leaves the frame.",
                Num(lo),
                Num(hi)
            )
        });
        let note = match (caveat, clipped) {
            (Some(c), Some(k)) => Some(format!("{c} {k}")),
            (c, k) => c.map(str::to_string).or(k),
        };
        let fig = Figure {
            path: &r.path(&format!("fig8_wall_load_{name}.png")),
            title: &title,
            xlabel: "time t (s)",
            ylabel: "load per unit width F (N/m)",
            note: note.as_deref(),
        };
        plot::lines(&fig, &lines, from)?;
    }
    Ok(())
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
                Num(a.2),
                Num(a.3),
                Num(a.2 / a.3),
                Num(a.4),
                Num(b.3),
                Num(b.2 / b.3),
                Num(b.4)
            );
        }
        let shaking: Vec<&(f64, f64, f64)> = h.iter().filter(|r| r.0 >= ts).collect();
        if !shaking.is_empty() {
            let rms = (shaking.iter().map(|r| (r.1 - r.2).powi(2)).sum::<f64>() / shaking.len() as f64).sqrt();
            let _ = writeln!(md, "| {name} | all shaking | | | | {:.0} | | | |", Num(rms));
        }
    }
    md
}
