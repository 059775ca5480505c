//! Reading a run directory's files back: CSV tables, the particle snapshots and the case of its
//! `summary.json` (for `report`, `compare`, the design quantities and sweeps).

use std::path::Path;

/// One particle of a snapshot file.
#[derive(Clone, Copy, Debug, serde::Deserialize)]
pub struct SnapRow {
    pub id: u32,
    pub x: f64,
    pub y: f64,
    /// 3-D only (0 in 2-D snapshots).
    #[serde(default)]
    pub z: f64,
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

/// The text of a file the program reads back, through the bounded reader (regular files only,
/// at most `cap` bytes); the error names the file.
pub fn read_text(path: &Path, cap: u64) -> Result<String, String> {
    sloshsph_case::bounded::read_text(path, cap).map_err(|e| format!("{}: {e}", path.display()))
}

/// A JSON file the program wrote (summary.json, sweep.json), read back bounded.
pub fn read_json(path: &Path) -> Result<serde_json::Value, String> {
    let text = read_text(path, sloshsph_case::bounded::MAX_JSON_BYTES)?;
    serde_json::from_str(&text)
        .map_err(|e| format!("{}: {}", path.display(), crate::numbers::excerpt_quoted(&e.to_string())))
}

/// Rows of a CSV file with a header; errors name the file and row.
pub fn read_csv<T: serde::de::DeserializeOwned>(path: &Path) -> Result<Vec<T>, String> {
    let bytes = sloshsph_case::bounded::read_bytes(path, sloshsph_case::bounded::MAX_CSV_BYTES)
        .map_err(|e| format!("{}: {e}", path.display()))?;
    let mut r = csv::Reader::from_reader(bytes.as_slice());
    r.deserialize()
        .enumerate()
        .map(|(i, row)| {
            row.map_err(|e| {
                format!("{}: row {}: {}", path.display(), i + 2, crate::numbers::excerpt_quoted(&e.to_string()))
            })
        })
        .collect()
}

/// The steps of the snapshots in RUN_DIR/particles/, in order.
pub fn snapshot_steps(dir: &Path) -> Result<Vec<u64>, String> {
    let snaps = dir.join("particles");
    let mut steps: Vec<u64> = std::fs::read_dir(&snaps)
        .map_err(|e| format!("cannot read {}: {e}", snaps.display()))?
        .filter_map(|e| e.ok()?.file_name().to_str()?.strip_suffix(".csv")?.parse().ok())
        .collect();
    steps.sort();
    Ok(steps)
}

pub fn read_snapshot(dir: &Path, step: u64) -> Result<Vec<SnapRow>, String> {
    read_csv(&dir.join("particles").join(format!("{step:06}.csv")))
}

/// The snapshot nearest to step `want`: (step, particles).
pub fn nearest_snapshot(dir: &Path, want: u64) -> Result<(u64, Vec<SnapRow>), String> {
    let steps = snapshot_steps(dir)?;
    let best = *steps
        .iter()
        .min_by_key(|&&s| s.abs_diff(want))
        .ok_or(format!("no snapshots in {}", dir.join("particles").display()))?;
    Ok((best, read_snapshot(dir, best)?))
}

/// A run directory read back as input (`report`, `compare`): its summary, the case in it and
/// its time series, each checked as when it was written, so that an edited file is refused
/// (exit 2, naming the file and the row) instead of reaching the figures.
pub struct RunRecord {
    pub summary: serde_json::Value,
    /// The case of `summary.json`, valid as a case file must be.
    pub case: sloshsph_case::Case,
    /// The rows of `timeseries.csv`: at least one, at strictly increasing steps of the run,
    /// each at its time step · dt.
    pub rows: Vec<crate::output::TimeseriesRow>,
}

/// Reads and checks RUN_DIR/summary.json and RUN_DIR/timeseries.csv.
pub fn read_run(dir: &Path) -> Result<RunRecord, String> {
    use crate::numbers::{excerpt, excerpt_quoted};
    let path = dir.join("summary.json");
    let summary = read_json(&path)?;
    let bad = |what: String| format!("{}: {what} (was the file edited?)", path.display());
    let case: sloshsph_case::Case = serde_json::from_value(summary["case"].clone())
        .map_err(|e| bad(format!("case: {}", excerpt_quoted(&e.to_string()))))?;
    case.validate().map_err(|(field, m)| bad(format!("case: field `{}`: {}", excerpt(&field), excerpt_quoted(&m))))?;
    let resolved = sloshsph_case::Resolved::of(&case);
    let steps_of = |key: &str| summary[key].as_u64().ok_or_else(|| bad(format!("`{key}` is not a step count")));
    let (planned, done) = (steps_of("steps_planned")?, steps_of("steps_done")?);
    if planned != resolved.steps || done > planned {
        return Err(bad(format!(
            "{done} steps done of {planned} planned, where its case plans {} steps",
            resolved.steps
        )));
    }
    let rows_path = dir.join("timeseries.csv");
    let rows: Vec<crate::output::TimeseriesRow> = read_csv(&rows_path)?;
    if rows.is_empty() {
        return Err(format!("{} has no rows", rows_path.display()));
    }
    check_steps(&rows_path, rows.iter().map(|r| (r.step, r.t)), done, resolved.dt)?;
    Ok(RunRecord { summary, case, rows })
}

/// The rows' (step, t) of a CSV file of the run: strictly increasing steps up to `done`, each at
/// t = step · dt; the error names the file and the row (numbered as lines, the header is 1).
pub fn check_steps(path: &Path, rows: impl Iterator<Item = (u64, f64)>, done: u64, dt: f64) -> Result<(), String> {
    let mut last: Option<u64> = None;
    for (i, (step, t)) in rows.enumerate() {
        let row = i + 2;
        let why = if last.is_some_and(|l| step <= l) {
            Some(format!("step {step} comes after step {}: the rows are out of order", last.unwrap_or(0)))
        } else if step > done {
            Some(format!("step {step} is after the run's last step {done}"))
        } else if !(t.is_finite() && (t - step as f64 * dt).abs() <= 1e-9 * t.abs().max(dt)) {
            Some(format!(
                "t = {} is not the time of step {step} ({} s at dt = {} s)",
                sloshsph_case::numbers::short(t),
                sloshsph_case::numbers::short(step as f64 * dt),
                sloshsph_case::numbers::short(dt)
            ))
        } else {
            None
        };
        if let Some(why) = why {
            return Err(format!("{}: row {row}: {why} (was the file edited?)", path.display()));
        }
        last = Some(step);
    }
    Ok(())
}
