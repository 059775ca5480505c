//! `SWEEP_DIR/sweep.json`: the expanded points, their overrides and the hashes of the sweep file
//! and the base case. A sweep directory belongs to one sweep: preparing it again from a different
//! sweep file (or a changed case, or a different expansion) is refused.

use super::spec::{Point, Sweep};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

pub const FILE: &str = "sweep.json";
pub const VERSION: u32 = 1;

#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct Manifest {
    pub version: u32,
    pub name: String,
    pub sweep_file: String,
    /// FNV-1a 64 of the sweep file's bytes, hex.
    pub sweep_hash: String,
    pub case_file: String,
    pub case_hash: String,
    /// The sweep's `set`, applied to every point before its own overrides.
    pub set: Vec<String>,
    pub combine: super::spec::Combine,
    pub points: Vec<Point>,
}

/// What a point's run directory says about it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum State {
    /// Not started (no run directory, or an empty one).
    Pending,
    /// Files exist but no summary and no checkpoint: running now, or killed before it wrote one.
    Started,
    /// A checkpoint to resume from: `true` when the run stopped on Ctrl-C / SIGTERM (its
    /// summary says "interrupted"), `false` while it runs or after it was killed (a periodic
    /// checkpoint).
    Resumable(bool),
    Completed,
    /// The run failed (summary.json says why); rerunning would fail the same way.
    Failed(String),
}

impl State {
    pub fn name(&self) -> &'static str {
        match self {
            State::Pending => "pending",
            State::Started => "started",
            State::Resumable(true) => "interrupted",
            State::Resumable(false) => "checkpointed",
            State::Completed => "completed",
            State::Failed(_) => "failed",
        }
    }

    /// Whether a (re)run has work to do.
    pub fn needs_run(&self) -> bool {
        matches!(self, State::Pending | State::Started | State::Resumable(_))
    }
}

/// FNV-1a, 64 bits: a fingerprint of the inputs, not a security hash.
pub fn fnv1a(bytes: &[u8]) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in bytes {
        h ^= *b as u64;
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    format!("{h:016x}")
}

impl Manifest {
    pub fn from_sweep(sweep: &Sweep, points: Vec<Point>) -> Result<Manifest, String> {
        let case = sloshsph_case::bounded::read_bytes(&sweep.case_file, sloshsph_case::validate::MAX_CASE_BYTES)
            .map_err(|e| format!("{}: {e}", sweep.case_file.display()))?;
        Ok(Manifest {
            version: VERSION,
            name: sweep.spec.name.clone(),
            sweep_file: sweep.file.display().to_string(),
            sweep_hash: fnv1a(sweep.text.as_bytes()),
            case_file: sweep.case_file.display().to_string(),
            case_hash: fnv1a(&case),
            set: sweep.spec.set.clone(),
            combine: sweep.spec.combine,
            points,
        })
    }

    pub fn read(dir: &Path) -> Result<Manifest, String> {
        let path = dir.join(FILE);
        let text = sloshsph_case::bounded::read_text(&path, sloshsph_case::bounded::MAX_JSON_BYTES)
            .map_err(|e| format!("{}: {e} (is {} a sweep directory?)", path.display(), dir.display()))?;
        let m: Manifest = serde_json::from_str(&text)
            .map_err(|e| format!("{}: {}", path.display(), crate::numbers::excerpt_quoted(&e.to_string())))?;
        if m.version != VERSION {
            return Err(format!("{}: version {} (this build reads {VERSION})", path.display(), m.version));
        }
        m.check_points().map_err(|e| format!("{}: {e} (was the file edited?)", path.display()))?;
        Ok(m)
    }

    /// The caps and names a prepared sweep obeys, checked again when its sweep.json is read
    /// back: at most `MAX_POINTS` points, numbered in order, each with a label of at most
    /// `MAX_LABEL` characters of a file name and its run directory `runs/NNN-label` (never a
    /// path that leaves the sweep directory).
    fn check_points(&self) -> Result<(), String> {
        use super::spec::{MAX_LABEL, MAX_POINTS};
        if self.points.len() > MAX_POINTS {
            return Err(format!("{} points, more than the {MAX_POINTS} a sweep may have", self.points.len()));
        }
        for (i, p) in self.points.iter().enumerate() {
            let label = crate::numbers::excerpt(&p.label);
            let named = p.label.chars().all(|c| c.is_ascii_alphanumeric() || "._-".contains(c));
            if p.index != i {
                return Err(format!("point {i} says it is point {}", p.index));
            }
            if p.label.len() > MAX_LABEL || !named || p.label.is_empty() {
                return Err(format!(
                    "point {i}: the label \"{label}\" is not a run directory's name (at most {MAX_LABEL} letters, digits and ._-)"
                ));
            }
            if p.dir != format!("runs/{i:03}-{}", p.label) {
                return Err(format!(
                    "point {i}: its run directory \"{}\" is not runs/{i:03}-{label}",
                    crate::numbers::excerpt(&p.dir)
                ));
            }
        }
        Ok(())
    }

    /// Writes the manifest into a new sweep directory, or checks that the one there is the same.
    pub fn prepare(&self, dir: &Path) -> Result<(), String> {
        let path = dir.join(FILE);
        if path.exists() {
            let old = Manifest::read(dir)?;
            if old.sweep_hash != self.sweep_hash {
                return Err(format!(
                    "{} was prepared from another sweep file ({}, hash {}; {} has hash {}): give this sweep another --out",
                    dir.display(),
                    old.sweep_file,
                    old.sweep_hash,
                    self.sweep_file,
                    self.sweep_hash
                ));
            }
            if old.case_hash != self.case_hash {
                return Err(format!(
                    "the base case {} changed since {} was prepared (hash {} then, {} now): its finished runs would not match; give this sweep another --out",
                    self.case_file,
                    dir.display(),
                    old.case_hash,
                    self.case_hash
                ));
            }
            if old.set != self.set {
                return Err(format!(
                    "{} was prepared with the overrides [{}] for every point (the sweep file's `set` and --set), this command gives [{}]: give this sweep another --out",
                    dir.display(),
                    old.set.join(", "),
                    self.set.join(", ")
                ));
            }
            if old != *self {
                return Err(format!(
                    "{} holds a different expansion of this sweep file (moved files?): give this sweep another --out",
                    dir.display()
                ));
            }
            return Ok(());
        }
        if dir.exists()
            && std::fs::read_dir(dir).map_err(|e| format!("cannot read {}: {e}", dir.display()))?.next().is_some()
        {
            return Err(format!(
                "{} is not empty and holds no {FILE}: choose another --out (nothing there was changed)",
                dir.display()
            ));
        }
        std::fs::create_dir_all(dir.join("runs"))
            .and_then(|_| std::fs::create_dir_all(dir.join("logs")))
            .map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
        let text = serde_json::to_string_pretty(self).map_err(|e| e.to_string())? + "\n";
        crate::exclusive::write_atomic(&path, text.as_bytes())
    }

    pub fn run_dir(&self, dir: &Path, index: usize) -> PathBuf {
        dir.join(&self.points[index].dir)
    }

    /// The overrides of point `index`: the sweep's `set`, then the point's own
    /// (`spec::point_overrides`).
    pub fn overrides(&self, index: usize) -> Vec<String> {
        super::spec::point_overrides(&self.set, &self.points[index])
    }
}

/// The state of a run directory.
pub fn state(run_dir: &Path) -> State {
    let summary = run_dir.join("summary.json");
    let mut interrupted = false;
    if let Ok(v) = crate::run_files::read_json(&summary) {
        match v["status"].as_str() {
            Some("completed") => return State::Completed,
            Some("failed") => return State::Failed(v["message"].as_str().unwrap_or("").to_string()),
            Some("interrupted") => interrupted = true,
            _ => {}
        }
    }
    if run_dir.join(crate::checkpoint::FILE).exists() {
        return State::Resumable(interrupted);
    }
    let non_empty = std::fs::read_dir(run_dir).is_ok_and(|mut it| it.next().is_some());
    if non_empty { State::Started } else { State::Pending }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fnv1a_of_known_strings() {
        // Reference values of FNV-1a 64.
        assert_eq!(fnv1a(b""), "cbf29ce484222325");
        assert_eq!(fnv1a(b"a"), "af63dc4c8601ec8c");
    }
}
