//! `spacing.json`, the study's record of its levels and estimates: rewritten after every level
//! (so that an interrupted or failed study says which levels ran, and `--resume` carries their
//! records over), and with the estimates once the levels have run. `report` and `compare` find a
//! level's study through it (`level_of`).

use super::gci::Estimate;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// The record's file name in the study's directory.
pub const FILE: &str = "spacing.json";

/// One level: what it was set to, and how its run ended.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct LevelRecord {
    pub k: u32,
    /// The level's run directory, relative to the study's.
    pub dir: String,
    pub dx: f64,
    pub h: f64,
    pub dt: f64,
    pub steps: u64,
    /// Steps between two rows of the time series.
    pub output_every: u64,
    /// The `--set` values that make a plain run of this level.
    pub overrides: Vec<String>,
    /// "completed", "failed", "interrupted", or "not run" (the study stopped before it).
    pub status: String,
    pub message: Option<String>,
    pub particles: Option<usize>,
    pub wall_seconds: Option<f64>,
    /// The 1-minute load average when the level started and ended (Linux's /proc/loadavg).
    pub load_average: Option<[f64; 2]>,
    /// The run id of the level's run directory (its manifest's), which identifies the run.
    pub run_id: Option<u64>,
}

/// One quantity: its value at each level (in the order of `levels`; None where not measured)
/// and its error estimate at the finest.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct QuantityRecord {
    pub quantity: String,
    pub unit: String,
    pub window: String,
    pub values: Vec<Option<f64>>,
    pub estimate: Option<Estimate>,
}

#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct StudyRecord {
    pub case_file: String,
    pub overrides: Vec<String>,
    pub factors: Vec<u32>,
    pub levels: Vec<LevelRecord>,
    pub quantities: Vec<QuantityRecord>,
}

/// The 1-minute load average now, where the system says it.
pub fn load_average() -> Option<f64> {
    let text = std::fs::read_to_string("/proc/loadavg").ok()?;
    text.split_whitespace().next()?.parse().ok()
}

/// The record in `study_dir`, if there is one that reads.
pub fn read(study_dir: &Path) -> Option<StudyRecord> {
    let value = crate::run_files::read_json(&study_dir.join(FILE)).ok()?;
    serde_json::from_value(value).ok()
}

/// A run directory that is a level of a study: the study's directory and record, and the level.
pub struct LevelOf {
    pub study_dir: PathBuf,
    pub record: StudyRecord,
    pub level: LevelRecord,
}

impl LevelOf {
    /// "level dx/2 (k = 2 of 1, 2, 4)".
    pub fn name(&self) -> String {
        let f: Vec<String> = self.record.factors.iter().map(u32::to_string).collect();
        format!("level dx/{} (k = {} of {})", self.level.k, self.level.k, f.join(", "))
    }

    /// Where the study's table is.
    pub fn table(&self) -> PathBuf {
        self.study_dir.join("spacing.md")
    }
}

/// The study `run_dir` is a level of: its parent's record names it and its run id (so a run
/// started afresh in the directory, outside the study, is not taken for the level).
pub fn level_of(run_dir: &Path) -> Option<LevelOf> {
    let name = run_dir.file_name()?.to_str()?;
    let study_dir = run_dir.parent().map_or_else(|| PathBuf::from("."), Path::to_path_buf);
    let study_dir = if study_dir.as_os_str().is_empty() { PathBuf::from(".") } else { study_dir };
    let record = read(&study_dir)?;
    let id = crate::run_dir::RunDir::run_id_of(run_dir).ok()??;
    let level = record.levels.iter().find(|l| l.dir == name && l.run_id == Some(id))?.clone();
    Some(LevelOf { study_dir, record, level })
}
