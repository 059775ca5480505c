//! The report of a column released at rest (the dam break): the front against time, in metres
//! and in Martin & Moyce's scaling with Ritter's front as a bound, and snapshots of the collapse.

use super::*;
use crate::plot::{Figure, Line};
use crate::run_files::{read_snapshot, snapshot_steps};

/// A column released at rest: the front against time and snapshots of the collapse.
pub(super) fn section(r: &mut Report) -> Result<(), String> {
    let case = r.case.clone();
    let g = case.gravity;
    // The column: the bounding box of the fluid blocks, standing on the left.
    let left = case.fluid.blocks.iter().map(|b| b.x[0]).fold(f64::MAX, f64::min);
    let a = case.fluid.blocks.iter().map(|b| b.x[1]).fold(f64::MIN, f64::max) - left;
    let height = case.fluid.blocks.iter().map(|b| b.y[1]).fold(f64::MIN, f64::max)
        - case.fluid.blocks.iter().map(|b| b.y[0]).fold(f64::MAX, f64::min);
    let far = case.tank.width;
    let t_scale = (2.0 * g / a).sqrt();
    let ritter = 2.0 * (g * height).sqrt();
    let arrival = r.rows.iter().find(|x| x.front >= far - 1e-9).map(|x| x.t);
    let until = arrival.unwrap_or(f64::INFINITY);
    let run: Vec<(f64, f64)> = r.rows.iter().filter(|x| x.t <= until).map(|x| (x.t, x.front)).collect();
    let t_end = run.last().map(|p| p.0).unwrap_or(0.0);
    r.row("column width a, height H (m)", format!("{a}, {height}"));
    r.row("Ritter's front speed 2√(gH) (m/s)", format!("{ritter:.3}"));
    match arrival {
        Some(t) => {
            r.row("front reaches the far wall at t (s), T = t√(2g/a)", format!("{t:.3}, {:.2}", t * t_scale));
            r.row(
                "mean front speed to the far wall (m/s), / 2√(gH)",
                format!("{:.3}, {:.3}", (far - left - a) / t, (far - left - a) / t / ritter),
            );
        }
        None => r.row("front reaches the far wall", "not within the run".into()),
    }
    let ritter_line = |t: f64| (left + a + ritter * t).min(far);
    let note =
        "Ritter (1892): shallow-water dam break on a dry bed, front speed 2√(gH) from the release: an upper bound.";
    let fig = Figure {
        path: &r.path("fig1_front_position.png"),
        title: "Dam break: front position",
        xlabel: "time t (s)",
        ylabel: "front position x (m)",
        note: Some(note),
    };
    let ritter_pts: Vec<(f64, f64)> =
        (0..=100).map(|k| k as f64 * t_end / 100.0).map(|t| (t, ritter_line(t))).collect();
    plot::lines(
        &fig,
        &[
            Line::solid("SPH front (2 dx columns)", run.clone(), BLUE),
            Line::dashed("Ritter 2√(gH)", ritter_pts.clone(), RED),
        ],
        f64::NEG_INFINITY,
    )?;
    let scaled = |p: &(f64, f64)| (p.0 * t_scale, (p.1 - left) / a);
    let fig = Figure {
        path: &r.path("fig2_front_dimensionless.png"),
        title: "Dam break: front position, Martin & Moyce's scaling",
        xlabel: "T = t √(2g/a)",
        ylabel: "Z = front / a",
        note: Some(note),
    };
    plot::lines(
        &fig,
        &[
            Line::solid("SPH front (2 dx columns)", run.iter().map(scaled).collect(), BLUE),
            Line::dashed("Ritter 2√(gH)", ritter_pts.iter().map(scaled).collect(), RED),
        ],
        f64::NEG_INFINITY,
    )?;
    collapse_snapshots(r, height)?;
    front_table(r, &run, left, a, t_scale);
    Ok(())
}

/// The front every 0.1 s to the far wall: t, T, front, Z.
fn front_table(r: &mut Report, run: &[(f64, f64)], left: f64, a: f64, t_scale: f64) {
    let _ = writeln!(r.md, "\n## Front position (the right edge of the rightmost 2 dx column holding fluid)\n");
    let _ = writeln!(r.md, "| t (s) | T = t√(2g/a) | front (m) | Z = front/a |\n|---|---|---|---|");
    let t_end = run.last().map(|p| p.0).unwrap_or(0.0);
    let mut k = 0;
    while k as f64 * 0.1 <= t_end + 1e-9 {
        if let Some(p) = run.iter().min_by(|x, y| (x.0 - 0.1 * k as f64).abs().total_cmp(&(y.0 - 0.1 * k as f64).abs()))
        {
            let _ = writeln!(r.md, "| {:.2} | {:.2} | {:.2} | {:.2} |", p.0, p.0 * t_scale, p.1, (p.1 - left) / a);
        }
        k += 1;
    }
}

/// Six snapshots spread over the run, on one colour range: 0 … ρgH of the column (`height`).
fn collapse_snapshots(r: &mut Report, height: f64) -> Result<(), String> {
    let dt = r.resolved.dt;
    let steps = snapshot_steps(r.dir).unwrap_or_default();
    if steps.is_empty() {
        r.leave_out(
            "the snapshots of the collapse (Fig. 3)",
            "the run wrote no particle snapshot (output.snapshot_interval = 0); a run with output.snapshot_interval > 0 draws them".into(),
        );
        return Ok(());
    }
    // Evenly spread over the snapshots there are: the first, the last and four between.
    let mut picked: Vec<u64> = (0..6).map(|k| steps[(k * (steps.len() - 1) + 2) / 5]).collect();
    picked.dedup();
    let mut snaps = Vec::new();
    for step in picked {
        snaps.push((step, r.input(read_snapshot(r.dir, step))?));
    }
    // The column's hydrostatic range: impacts on the far wall (far higher, briefly) are drawn red.
    let (rho, g) = (r.case.fluid.density, r.case.gravity);
    let (lo, hi) = plot::round_range(0.0, rho * g * height);
    let scale = ColourScale { lo, hi, quantity: "pressure p (Pa)" };
    r.row(
        "colour range of every pressure field (Pa)",
        format!("{lo} … {hi} (0 … ρgH of the column, rounded up; higher impact pressures are drawn red)"),
    );
    for (k, (step, snap)) in snaps.iter().enumerate() {
        let t = *step as f64 * dt;
        let (fluid, walls) = split(snap);
        let title = format!("Dam break: pressure at t = {t:.2} s");
        let fig = Figure {
            path: &r.path(&format!("fig3_collapse_{}_{:06}.png", k + 1, step)),
            title: &title,
            xlabel: "x (m)",
            ylabel: "y (m)",
            note: None,
        };
        plot::field(&fig, &fluid, &walls, &scale)?;
    }
    Ok(())
}
