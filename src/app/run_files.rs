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
    serde_json::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))
}

/// Rows of a CSV file with a header; errors name the file and row.
pub fn read_csv<T: serde::de::DeserializeOwned>(path: &Path) -> Result<Vec<T>, String> {
    let bytes = sloshsph_case::bounded::read_bytes(path, sloshsph_case::bounded::MAX_CSV_BYTES)
        .map_err(|e| format!("{}: {e}", path.display()))?;
    let mut r = csv::Reader::from_reader(bytes.as_slice());
    r.deserialize()
        .enumerate()
        .map(|(i, row)| row.map_err(|e| format!("{}: row {}: {e}", path.display(), i + 2)))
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
