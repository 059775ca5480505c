//! The owner of a run's output directory: a lock that keeps a second run out while one writes,
//! and a manifest of every file this run (and its resumptions) wrote there. `--force` deletes
//! exactly the files of the manifest, never a file the run did not write, and never through a
//! symbolic link; a run never overwrites a file it did not write (docs/reliability.md).

use crate::exit::RunError;
use serde::{Deserialize, Serialize};
use std::collections::BTreeSet;
use std::fs::{self, File};
use std::path::{Component, Path, PathBuf};

/// The manifest: the run's id and the files it wrote, relative to the directory.
pub const MANIFEST: &str = ".sloshsph-manifest.json";
/// Held with an exclusive advisory lock (flock) while a run writes; released when it exits,
/// also when it is killed.
pub const LOCK: &str = ".sloshsph.lock";
/// The suffix of the temporary file each whole-file write goes through.
pub const TMP_SUFFIX: &str = ".tmp";

#[derive(Clone, Debug, Default, Serialize, Deserialize, PartialEq)]
struct Manifest {
    run_id: u64,
    files: BTreeSet<String>,
}

/// A locked output directory and the files its run wrote.
pub struct RunDir {
    pub path: PathBuf,
    manifest: Manifest,
    /// Kept open: the lock lasts as long as this handle.
    _lock: File,
}

/// A new run id: distinct for runs started at different times or by different processes.
fn new_run_id() -> u64 {
    let nanos = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map_or(0, |d| d.as_nanos());
    crate::checksum::fnv1a(&[nanos.to_le_bytes().as_slice(), &std::process::id().to_le_bytes()].concat())
}

/// Entries of `dir` other than the lock file.
fn entries(dir: &Path) -> Result<Vec<String>, RunError> {
    let rd = fs::read_dir(dir).map_err(|e| RunError::BadInput(format!("cannot read {}: {e}", dir.display())))?;
    let mut v = Vec::new();
    for e in rd {
        let e = e.map_err(|e| RunError::BadInput(format!("cannot read {}: {e}", dir.display())))?;
        let name = e.file_name().to_string_lossy().into_owned();
        if name != LOCK {
            v.push(name);
        }
    }
    Ok(v)
}

/// Takes the directory's lock, creating the lock file when needed.
fn lock(dir: &Path) -> Result<File, RunError> {
    let path = dir.join(LOCK);
    let f = fs::OpenOptions::new()
        .create(true)
        .truncate(false)
        .write(true)
        .open(&path)
        .map_err(|e| RunError::Io(format!("cannot create the lock file {}: {e}", path.display())))?;
    match f.try_lock() {
        Ok(()) => Ok(f),
        Err(fs::TryLockError::WouldBlock) => Err(RunError::Busy(format!(
            "output directory {} is in use by another sloshsph run (it holds {LOCK}): wait for it to end or choose another --out",
            dir.display()
        ))),
        Err(fs::TryLockError::Error(e)) => Err(RunError::Io(format!("cannot lock {}: {e}", path.display()))),
    }
}

/// A manifest entry is a plain relative path below the directory.
fn safe_relative(rel: &str) -> bool {
    let p = Path::new(rel);
    !rel.is_empty() && p.components().all(|c| matches!(c, Component::Normal(_)))
}

/// Whether any directory between `dir` and `dir/rel` is a symbolic link.
fn through_symlink(dir: &Path, rel: &str) -> bool {
    let mut cur = dir.to_path_buf();
    let parts: Vec<_> = Path::new(rel).components().collect();
    for c in &parts[..parts.len().saturating_sub(1)] {
        cur.push(c);
        if fs::symlink_metadata(&cur).map(|m| m.file_type().is_symlink()).unwrap_or(false) {
            return true;
        }
    }
    false
}

fn read_manifest(dir: &Path) -> Result<Option<Manifest>, RunError> {
    let path = dir.join(MANIFEST);
    match fs::symlink_metadata(&path) {
        Err(_) => return Ok(None),
        Ok(m) if !m.is_file() || m.len() > 64 << 20 => {
            return Err(RunError::BadInput(format!("{}: not a sloshsph manifest", path.display())));
        }
        Ok(_) => {}
    }
    let text = crate::run_files::read_text(&path, sloshsph_case::bounded::MAX_JSON_BYTES).map_err(RunError::BadInput)?;
    let m: Manifest = serde_json::from_str(&text)
        .map_err(|e| RunError::BadInput(format!("{}: not a sloshsph manifest ({e})", path.display())))?;
    if let Some(bad) = m.files.iter().find(|f| !safe_relative(f)) {
        return Err(RunError::BadInput(format!(
            "{}: entry {bad:?} is not a path inside the directory",
            path.display()
        )));
    }
    Ok(Some(m))
}

impl RunDir {
    /// The directory of a new run. An existing directory must be empty, or with `force` hold
    /// a manifest: then exactly the files it lists are deleted (with their temporary files).
    pub fn create(dir: &Path, force: bool) -> Result<RunDir, RunError> {
        if fs::symlink_metadata(dir).is_ok() && !dir.is_dir() {
            return Err(RunError::BadInput(format!("output path {} exists and is not a directory", dir.display())));
        }
        let existing = if dir.is_dir() { entries(dir)? } else { Vec::new() };
        if !existing.is_empty() && !force {
            return Err(RunError::BadInput(format!(
                "output directory {} is not empty: choose another with --out, or pass --force to replace the files of the sloshsph run in it",
                dir.display()
            )));
        }
        if !existing.is_empty() && read_manifest(dir)?.is_none() {
            return Err(RunError::BadInput(format!(
                "output directory {} holds files but no {MANIFEST}: they were not written by a sloshsph run, so --force deletes nothing there; choose another --out",
                dir.display()
            )));
        }
        fs::create_dir_all(dir).map_err(|e| RunError::Io(format!("cannot create {}: {e}", dir.display())))?;
        let lock = lock(dir)?;
        // Read again under the lock: another run may have changed it meanwhile.
        if let Some(old) = read_manifest(dir)? {
            for f in &old.files {
                remove_written(dir, f)?;
            }
            // The manifest's own temporary file, left by a run killed while it saved it.
            let _ = fs::remove_file(dir.join(format!("{MANIFEST}{TMP_SUFFIX}")));
        }
        let rd = RunDir {
            path: dir.to_path_buf(),
            manifest: Manifest { run_id: new_run_id(), files: BTreeSet::new() },
            _lock: lock,
        };
        rd.save()?;
        let snaps = dir.join(crate::output::SNAPSHOT_DIR);
        if fs::symlink_metadata(&snaps).is_ok_and(|m| m.file_type().is_symlink()) {
            return Err(RunError::BadInput(format!(
                "{} is a symbolic link: a run writes only inside its output directory",
                snaps.display()
            )));
        }
        fs::create_dir_all(&snaps).map_err(|e| RunError::Io(format!("cannot create {}: {e}", snaps.display())))?;
        Ok(rd)
    }

    /// The directory of an earlier run, to continue it (`--resume`): locked, with its manifest.
    pub fn open(dir: &Path) -> Result<RunDir, RunError> {
        if !dir.is_dir() {
            return Err(RunError::BadInput(format!(
                "{} is not a directory (is this a run directory with a checkpoint?)",
                dir.display()
            )));
        }
        if read_manifest(dir)?.is_none() {
            return Err(RunError::BadInput(format!(
                "{} has no {MANIFEST}: not the directory of a sloshsph run with a checkpoint",
                dir.display()
            )));
        }
        let lock = lock(dir)?;
        let manifest =
            read_manifest(dir)?.ok_or_else(|| RunError::BadInput(format!("{}: manifest removed", dir.display())))?;
        Ok(RunDir { path: dir.to_path_buf(), manifest, _lock: lock })
    }

    pub fn run_id(&self) -> u64 {
        self.manifest.run_id
    }

    /// Whether the run wrote `rel`.
    pub fn wrote(&self, rel: &str) -> bool {
        self.manifest.files.contains(rel)
    }

    /// The path of `rel`, recorded in the manifest before the file is created. A file of that
    /// name that this run did not write is never overwritten.
    pub fn claim(&mut self, rel: &str) -> Result<PathBuf, RunError> {
        let path = self.path.join(rel);
        if !self.manifest.files.contains(rel) {
            if fs::symlink_metadata(&path).is_ok() || through_symlink(&self.path, rel) {
                return Err(RunError::BadInput(format!(
                    "{} exists and was not written by this run: it is left alone; choose another --out",
                    path.display()
                )));
            }
            self.manifest.files.insert(rel.to_string());
            self.save()?;
        }
        Ok(path)
    }

    /// Records files that sloshsph itself just wrote below the directory (the report): the
    /// files of `sub` that are new or changed since `before` (from `listing`).
    pub fn adopt_changed(
        &mut self,
        sub: &str,
        before: &[(String, u64, std::time::SystemTime)],
    ) -> Result<(), RunError> {
        for entry in listing(&self.path, sub) {
            if !before.contains(&entry) && safe_relative(&entry.0) {
                self.manifest.files.insert(entry.0);
            }
        }
        self.save()
    }

    /// Deletes a file the run wrote and no longer needs (the checkpoint of a completed run).
    pub fn remove(&mut self, rel: &str) -> Result<(), RunError> {
        if self.manifest.files.remove(rel) {
            remove_written(&self.path, rel)?;
            self.save()?;
        }
        Ok(())
    }

    fn save(&self) -> Result<(), RunError> {
        let text = serde_json::to_vec_pretty(&self.manifest).map_err(|e| RunError::Io(e.to_string()))?;
        write_atomic(&self.path.join(MANIFEST), &text).map_err(RunError::Io)
    }
}

/// The regular files directly in `dir/sub`: (relative name, length, modification time).
pub fn listing(dir: &Path, sub: &str) -> Vec<(String, u64, std::time::SystemTime)> {
    let Ok(rd) = fs::read_dir(dir.join(sub)) else { return Vec::new() };
    rd.filter_map(|e| e.ok())
        .filter_map(|e| {
            let m = e.metadata().ok().filter(|m| m.is_file())?;
            let name = format!("{sub}/{}", e.file_name().to_str()?);
            Some((name, m.len(), m.modified().ok()?))
        })
        .collect()
}

/// Removes `dir/rel` and its temporary file if they exist: a link itself, never its target,
/// and nothing reached through a symbolic link.
fn remove_written(dir: &Path, rel: &str) -> Result<(), RunError> {
    if !safe_relative(rel) || through_symlink(dir, rel) {
        return Ok(());
    }
    for p in [dir.join(rel), dir.join(format!("{rel}{TMP_SUFFIX}"))] {
        if fs::symlink_metadata(&p).is_ok_and(|m| !m.is_dir()) {
            fs::remove_file(&p).map_err(|e| RunError::Io(format!("cannot remove {}: {e}", p.display())))?;
        }
    }
    Ok(())
}

/// Writes a whole file through `PATH.tmp` and a rename: a reader (or a killed run) sees the old
/// file or the new one, never part of one. The temporary file is removed when the write fails.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), String> {
    use std::io::Write;
    let mut tmp = path.as_os_str().to_owned();
    tmp.push(TMP_SUFFIX);
    let tmp = PathBuf::from(tmp);
    let res = File::create(&tmp).and_then(|mut f| f.write_all(bytes)).and_then(|_| fs::rename(&tmp, path));
    res.map_err(|e| {
        let _ = fs::remove_file(&tmp);
        format!("cannot write {}: {e}", path.display())
    })
}
