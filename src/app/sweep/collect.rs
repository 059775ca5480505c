//! `sweep collect`: `SWEEP_DIR/sweep.csv` (one row per point: its parameters, status and design
//! quantities) and figures in `SWEEP_DIR/plots/`: the frequency-response curve when the sweep
//! varies excitation.omega of a sinusoid (SPH at the points, linear theory and the two-mass model
//! as curves for the same forcing duration), the per-record peaks with mean and mean ± σ when it
//! runs a suite of records.

use super::manifest::{self, Manifest, State};
use super::plot::{self, BLUE, GREEN, GREY, Panel, RED, Series, Style};
use crate::design::{Design, Quantities};
use crate::exit::RunError;
use crate::run_dir::RunDir;
use crate::staging::Staging;
use crate::study::gci::{Estimate, estimate};
use sloshsph_case::{Case, ExcitationKind};
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// What one point gave.
struct Row {
    index: usize,
    state: State,
    case: Option<Case>,
    steps: u64,
    design: Option<Design>,
}

fn series(label: impl Into<String>, points: Vec<(f64, f64)>, color: plotters::style::RGBColor, style: Style) -> Series {
    Series { label: label.into(), points, color, style }
}

/// Model curves are drawn at this many times the sweep's frequencies.
const CURVE_REFINE: usize = 10;

/// The design quantities of a source, as `Quantities` names them.
const NAMES: [&str; 9] = [
    "wave_height_left",
    "wave_height_right",
    "force_left",
    "force_right",
    "dynamic_force_left",
    "dynamic_force_right",
    "base_shear",
    "moment_walls",
    "moment_with_floor",
];

/// The quantities of a source as (name, value) columns: peaks and their times.
fn columns(prefix: &str, q: Option<&Quantities>) -> Vec<(String, String)> {
    let v = q.and_then(|q| serde_json::to_value(q).ok());
    let mut out = Vec::new();
    for n in NAMES {
        let p = v.as_ref().map(|v| &v[n]);
        let get = |f: &str| p.and_then(|p| p[f].as_f64()).map(|x| x.to_string()).unwrap_or_default();
        out.push((format!("{prefix}_{n}"), get("value")));
        out.push((format!("{prefix}_{n}_t"), get("t")));
    }
    out
}

/// What point `index` gave; a summary whose case is not valid (an edited file) is refused,
/// naming the file: its case would reach the model curves.
fn read_row(dir: &Path, m: &Manifest, index: usize) -> Result<Row, String> {
    let run = m.run_dir(dir, index);
    let state = manifest::state(&run);
    let path = run.join("summary.json");
    let v = crate::run_files::read_json(&path).ok();
    let case: Option<Case> = v.as_ref().and_then(|v| serde_json::from_value(v["case"].clone()).ok());
    if let Some(Err((field, e))) = case.as_ref().map(Case::validate) {
        return Err(format!("{}: case: field `{field}`: {e} (was the file edited?)", path.display()));
    }
    let design = v.as_ref().and_then(|v| serde_json::from_value(v["design"].clone()).ok());
    let steps = v.as_ref().and_then(|v| v["steps_planned"].as_u64()).unwrap_or(0);
    // The model curves run over the point's steps: they must be its case's.
    if let Some(c) = &case
        && steps != sloshsph_case::Resolved::of(c).steps
    {
        return Err(format!("{}: steps_planned {steps} is not its case's (was the file edited?)", path.display()));
    }
    Ok(Row { index, state, case, steps, design })
}

/// Writes sweep.csv and the figures into the sweep directory, which it owns for the time (its
/// lock and manifest, `crate::run_dir`: a sweep.csv or figure it did not write is left alone,
/// exit 2); returns the paths written.
pub fn collect(dir: &Path) -> Result<Vec<PathBuf>, RunError> {
    let m = Manifest::read(dir).map_err(RunError::BadInput)?;
    let rows: Vec<Row> =
        (0..m.points.len()).map(|i| read_row(dir, &m, i)).collect::<Result<_, _>>().map_err(RunError::BadInput)?;
    let mut owner = owner_waiting(dir)?;
    let stage = Staging::new(&mut owner)?;
    if let Err(e) = stage_files(&m, &rows, stage.path()) {
        return Err(stage.discard(&mut owner, RunError::Io(e)));
    }
    stage.publish(&mut owner)
}

/// The sweep directory's owner: a collect of another process (a second sweep ending at the same
/// moment) holds it for a second or two, so a busy lock is waited for, up to 30 s.
fn owner_waiting(dir: &Path) -> Result<RunDir, RunError> {
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(30);
    loop {
        match RunDir::open_or_start(dir, crate::run_dir::Kind::Sweep) {
            Err(RunError::Busy(_)) if std::time::Instant::now() < deadline => {
                std::thread::sleep(std::time::Duration::from_millis(200));
            }
            other => return other,
        }
    }
}

/// sweep.csv and plots/ into the staging directory.
fn stage_files(m: &Manifest, rows: &[Row], stage: &Path) -> Result<(), String> {
    write_csv(stage, m, rows)?;
    let plots = stage.join("plots");
    std::fs::create_dir(&plots).map_err(|e| format!("cannot create {}: {e}", plots.display()))?;
    // A sweep with levels draws its finest level (sweep.csv has every level and the estimates).
    let finest = m.points.iter().filter_map(|p| p.level).max();
    let done: Vec<&Row> = rows
        .iter()
        .filter(|r| r.state == State::Completed && r.design.is_some() && r.case.is_some())
        .filter(|r| m.points[r.index].level == finest)
        .collect();
    let varies_omega =
        m.points.first().is_some_and(|p| p.parameters.iter().any(|(k, _)| k.starts_with("excitation.omega")));
    let records = m.points.first().is_some_and(|p| p.parameters.iter().any(|(k, _)| k == "record"));
    if varies_omega && !done.is_empty() {
        frequency_response(&plots, m, &done)?;
    }
    if records && !done.is_empty() {
        record_suite(&plots, m, &done)?;
    }
    Ok(())
}

fn write_csv(dir: &Path, m: &Manifest, rows: &[Row]) -> Result<PathBuf, String> {
    let mut params: Vec<String> = Vec::new();
    for p in &m.points {
        for (k, _) in &p.parameters {
            if !params.contains(k) {
                params.push(k.clone());
            }
        }
    }
    let mut text = String::new();
    let mut header = vec!["index".to_string(), "label".into()];
    header.extend(params.iter().cloned());
    header.extend(["status".into(), "omega_over_omega1".into()]);
    for src in ["sph", "two_mass", "linear"] {
        header.extend(columns(src, None).into_iter().map(|c| c.0));
    }
    let estimates = level_estimates(m, rows);
    if m.points.iter().any(|p| p.level.is_some()) {
        header.extend(NAMES.iter().flat_map(|n| ESTIMATE_COLUMNS.map(|c| format!("sph_{n}_{c}"))));
    }
    let _ = writeln!(text, "{}", header.join(","));
    for r in rows {
        let p = &m.points[r.index];
        let mut cells = vec![r.index.to_string(), p.label.clone()];
        for k in &params {
            cells.push(p.parameters.iter().find(|(n, _)| n == k).map(|(_, v)| v.to_string()).unwrap_or_default());
        }
        cells.push(r.state.name().to_string());
        let ratio = r
            .case
            .as_ref()
            .filter(|c| c.excitation.kind == ExcitationKind::Sinusoid)
            .and_then(|c| c.excitation.omega.map(|w| w / super::spec::first_mode(c)));
        cells.push(ratio.map(|x| x.to_string()).unwrap_or_default());
        let d = r.design.as_ref();
        for (src, q) in
            [("sph", d.map(|d| &d.sph)), ("two_mass", d.map(|d| &d.two_mass)), ("linear", d.map(|d| &d.linear))]
        {
            cells.extend(columns(src, q).into_iter().map(|c| c.1));
        }
        if m.points.iter().any(|p| p.level.is_some()) {
            cells.extend(estimate_cells(estimates.get(&r.index)));
        }
        let _ = writeln!(text, "{}", cells.join(","));
    }
    let path = dir.join("sweep.csv");
    std::fs::write(&path, text).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
    Ok(path)
}

/// The columns of each quantity's estimate in a sweep with levels.
const ESTIMATE_COLUMNS: [&str; 4] = ["gci", "order", "extrapolated", "convergence"];

/// The estimate's cells of each quantity (empty on the rows of the coarser levels).
fn estimate_cells(e: Option<&Vec<Option<Estimate>>>) -> Vec<String> {
    let num = |v: Option<f64>| v.map(|x| x.to_string()).unwrap_or_default();
    NAMES
        .iter()
        .enumerate()
        .flat_map(|(i, _)| {
            let e = e.and_then(|v| v[i]);
            let convergence = e.and_then(|e| serde_json::to_value(e.convergence).ok());
            [
                num(e.map(|e| e.gci)),
                num(e.and_then(|e| e.order)),
                num(e.and_then(|e| e.extrapolated)),
                convergence.and_then(|c| c.as_str().map(str::to_string)).unwrap_or_default(),
            ]
        })
        .collect()
}

/// In a sweep with `levels`: for the row of the finest completed level of each point, the
/// estimate of each SPH design quantity from that point's completed levels
/// (`study::gci::estimate`, spacing and value).
fn level_estimates(m: &Manifest, rows: &[Row]) -> BTreeMap<usize, Vec<Option<Estimate>>> {
    let others = |r: &Row| -> String {
        let p = &m.points[r.index];
        p.parameters.iter().filter(|(k, _)| k != "level").map(|(k, v)| format!("{k}={v}")).collect::<Vec<_>>().join(",")
    };
    let done: Vec<&Row> = rows
        .iter()
        .filter(|r| {
            m.points[r.index].level.is_some() && r.state == State::Completed && r.design.is_some() && r.case.is_some()
        })
        .collect();
    let mut out = BTreeMap::new();
    let mut groups: Vec<String> = Vec::new();
    for g in done.iter().map(|r| others(r)) {
        if !groups.contains(&g) {
            groups.push(g);
        }
    }
    for g in groups {
        let group: Vec<&&Row> = done.iter().filter(|r| others(r) == g).collect();
        let Some(finest) = group.iter().max_by_key(|r| m.points[r.index].level) else { continue };
        let estimates = NAMES
            .iter()
            .map(|n| {
                let pairs: Vec<(f64, f64)> = group
                    .iter()
                    .filter_map(|r| {
                        let v = serde_json::to_value(&r.design.as_ref()?.sph).ok()?;
                        Some((r.case.as_ref()?.particles.spacing, v[n]["value"].as_f64()?))
                    })
                    .collect();
                estimate(&pairs)
            })
            .collect();
        out.insert(finest.index, estimates);
    }
    out
}

/// The four plotted peaks of a source: wave height (larger wall), dynamic wall load (larger wall),
/// |base shear|, |overturning moment| (walls only, with the floor).
fn plotted(q: &Quantities) -> [f64; 5] {
    [
        q.wave_height_left.value.max(q.wave_height_right.value),
        q.dynamic_force_left.value.abs().max(q.dynamic_force_right.value.abs()),
        q.base_shear.value.abs(),
        q.moment_walls.map_or(f64::NAN, |p| p.value.abs()),
        q.moment_with_floor.map_or(f64::NAN, |p| p.value.abs()),
    ]
}

fn empty_panels() -> Vec<Panel> {
    [
        ("peak wave height at the walls (rise above the settled level)", "wave height η (m)"),
        ("peak dynamic side-wall load", "dynamic load ΔF (N/m)"),
        ("peak base shear", "base shear V (N/m)"),
        ("peak overturning moment about the base", "moment M (N·m/m)"),
    ]
    .iter()
    .map(|(t, y)| Panel { title: t.to_string(), ylabel: y.to_string(), series: vec![] })
    .collect()
}

/// One figure per combination of the other axes' values.
fn frequency_response(plots: &Path, m: &Manifest, done: &[&Row]) -> Result<Vec<PathBuf>, String> {
    let others = |r: &Row| -> String {
        let p = &m.points[r.index];
        let v: Vec<String> = p
            .parameters
            .iter()
            .filter(|(k, _)| !k.starts_with("excitation.omega"))
            .map(|(k, v)| format!("{k}={v}"))
            .collect();
        v.join(", ")
    };
    let mut groups: Vec<(String, Vec<&Row>)> = Vec::new();
    for r in done {
        let g = others(r);
        match groups.iter_mut().find(|(k, _)| *k == g) {
            Some((_, v)) => v.push(r),
            None => groups.push((g, vec![r])),
        }
    }
    let mut out = Vec::new();
    for (k, (group, rows)) in groups.iter().enumerate() {
        let name = if groups.len() == 1 {
            "frequency-response.png".to_string()
        } else {
            format!("frequency-response-{k}.png")
        };
        let path = plots.join(name);
        frequency_figure(&path, m, group, rows)?;
        out.push(path);
    }
    Ok(out)
}

fn frequency_figure(path: &Path, m: &Manifest, group: &str, rows: &[&Row]) -> Result<(), String> {
    let ratio = |c: &Case| c.excitation.omega.unwrap_or(0.0) / super::spec::first_mode(c);
    let mut sph: Vec<(f64, [f64; 5])> = rows
        .iter()
        .map(|r| (ratio(r.case.as_ref().expect("done")), plotted(&r.design.as_ref().expect("done").sph)))
        .collect();
    sph.sort_by(|a, b| a.0.total_cmp(&b.0));
    // The model curves: the first point's case at finer frequencies, same forcing duration.
    let base = rows[0].case.clone().expect("done");
    let w1 = super::spec::first_mode(&base);
    let (lo, hi) = (sph[0].0, sph[sph.len() - 1].0);
    let n = (CURVE_REFINE * (sph.len().max(2) - 1)).max(1);
    let mut lin = Vec::new();
    let mut two = Vec::new();
    for k in 0..=n {
        let r = lo + (hi - lo) * k as f64 / n as f64;
        let mut c = base.clone();
        c.excitation.omega = Some(r * w1);
        let (t, l) = crate::design::models(&c, rows[0].steps)?;
        two.push((r, plotted(&t)));
        lin.push((r, plotted(&l)));
    }
    let mut panels = empty_panels();
    let pick = |v: &[(f64, [f64; 5])], i: usize| v.iter().map(|(x, q)| (*x, q[i])).collect::<Vec<_>>();
    for (i, p) in panels.iter_mut().enumerate().take(3) {
        p.series.push(series("linear potential flow", pick(&lin, i), GREEN, Style::Line));
        p.series.push(series("two-mass model (ζ = 0.5 %)", pick(&two, i), RED, Style::Line));
        p.series.push(series("SPH", pick(&sph, i), BLUE, Style::Points));
    }
    let p = &mut panels[3];
    p.series.push(series("two-mass, with floor", pick(&two, 4), RED, Style::Line));
    p.series.push(series("two-mass, walls only", pick(&two, 3), RED, Style::Dashed));
    p.series.push(series("SPH, with floor (linear floor pressure)", pick(&sph, 4), BLUE, Style::Points));
    p.series.push(series("SPH, walls only", pick(&sph, 3), GREY, Style::Squares));
    let shaking = base.time.end - sloshsph_case::Resolved::of(&base).excitation_start;
    let mut title = format!("{}: frequency response, {shaking:.1} s of shaking from rest", m.name);
    if !group.is_empty() {
        title += &format!(" ({group})");
    }
    plot::panels(path, &title, "ω / ω₁", &panels, None)
}

fn record_suite(plots: &Path, m: &Manifest, done: &[&Row]) -> Result<PathBuf, String> {
    let names: Vec<String> =
        done.iter().map(|r| m.points[r.index].label.trim_start_matches("rec-").to_string()).collect();
    let mut panels = empty_panels();
    for (i, p) in panels.iter_mut().enumerate() {
        let q = if i == 3 { 4 } else { i };
        let per_record = |src: fn(&Design) -> &Quantities| -> Vec<(f64, f64)> {
            done.iter()
                .enumerate()
                .map(|(k, r)| ((k + 1) as f64, plotted(src(r.design.as_ref().expect("done")))[q]))
                .collect()
        };
        let (sph, two, lin) = (per_record(|d| &d.sph), per_record(|d| &d.two_mass), per_record(|d| &d.linear));
        let (mean, sd) = mean_sd(&sph.iter().map(|p| p.1).collect::<Vec<_>>());
        let span = |y: f64| vec![(0.6, y), (done.len() as f64 + 0.4, y)];
        let num = |x: f64| if x.abs() < 1.0 { format!("{x:.4}") } else { format!("{x:.0}") };
        p.series.push(series(format!("SPH mean {}", num(mean)), span(mean), BLUE, Style::Line));
        p.series.push(series(format!("SPH mean ± σ (σ = {})", num(sd)), span(mean + sd), BLUE, Style::Dashed));
        p.series.push(series(String::new(), span(mean - sd), BLUE, Style::Dashed));
        p.series.push(series("SPH", sph, BLUE, Style::Points));
        p.series.push(series("two-mass model", two, RED, Style::Squares));
        if i < 3 {
            p.series.push(series("linear potential flow", lin, GREEN, Style::Squares));
        }
        if i == 3 {
            p.title = "peak overturning moment about the base (with floor)".into();
        }
    }
    let path = plots.join("record-suite.png");
    plot::panels(&path, &format!("{}: peaks per record", m.name), "record", &panels, Some(&names))?;
    Ok(path)
}

/// Mean and sample standard deviation (n − 1; 0 for one value).
pub fn mean_sd(v: &[f64]) -> (f64, f64) {
    let n = v.len() as f64;
    let mean = v.iter().sum::<f64>() / n;
    let var = if v.len() > 1 { v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0) } else { 0.0 };
    (mean, var.sqrt())
}

#[cfg(test)]
mod tests {
    #[test]
    fn mean_and_sample_sd_by_hand() {
        let (m, s) = super::mean_sd(&[1.0, 2.0, 3.0, 4.0]);
        assert_eq!(m, 2.5);
        assert!((s - (5.0f64 / 3.0).sqrt()).abs() < 1e-15);
    }
}
