//! The owner of a command's output directory: a lock that keeps a second command out while one
//! writes, and a manifest of which command owns the directory (`Kind`) and every file it (and
//! its resumptions) wrote there. `--force` deletes exactly the files of the manifest, and only
//! when the manifest is of the same command: never a file the command did not write, never the
//! directory of another command or one an input lives in (`crate::inputs`), never through a
//! symbolic link; a command never overwrites a file it did not write (docs/reliability.md).

use crate::exit::RunError;
use serde::{Deserialize, Serialize};
use std::collections::BTreeSet;
use std::fs::{self, File};
use std::os::unix::fs::OpenOptionsExt;
use std::path::{Component, Path, PathBuf};

/// The manifest: the run's id and the files it wrote, relative to the directory.
pub const MANIFEST: &str = ".sloshsph-manifest.json";
/// Held with an exclusive advisory lock (flock) while a run writes; released when it exits,
/// also when it is killed.
pub const LOCK: &str = ".sloshsph.lock";
pub use crate::exclusive::TMP_SUFFIX;
/// The directory a command renders its files into before they are moved into place
/// (`crate::staging`); listed in the manifest while it exists.
pub const STAGING: &str = ".sloshsph-staging";

/// The command that owns a directory: `--force` of one command never replaces the directory of
/// another (a comparison deleting the run it compares, a run replacing a sweep).
#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum Kind {
    /// `run` (and `report`, `run --resume`, which add to a run's own directory).
    Run,
    /// `compare --out`.
    Compare,
    /// `study spacing --out` (its levels are run directories inside it).
    Study,
    /// A sweep directory (proved by its `sweep.json`), written by `sweep collect`.
    Sweep,
}

impl Kind {
    /// The command, as a user types it.
    pub fn command(self) -> &'static str {
        match self {
            Kind::Run => "sloshsph run",
            Kind::Compare => "sloshsph compare",
            Kind::Study => "sloshsph study",
            Kind::Sweep => "sloshsph sweep",
        }
    }

    /// The subdirectories the command writes into: each must be a real directory where it exists
    /// (a link or a file there is refused before anything is deleted or written).
    fn subdirs(self) -> &'static [&'static str] {
        match self {
            Kind::Run => &[crate::output::SNAPSHOT_DIR, "report"],
            Kind::Sweep => &["plots", "runs", "logs"],
            Kind::Compare | Kind::Study => &[],
        }
    }

    /// The kind of a manifest written before manifests named their command: told by the file
    /// only that command writes (None when it lists none of them).
    fn of_files(files: &BTreeSet<String>) -> Option<Kind> {
        [
            ("summary.json", Kind::Run),
            ("compare.md", Kind::Compare),
            ("spacing.md", Kind::Study),
            ("sweep.csv", Kind::Sweep),
        ]
        .into_iter()
        .find_map(|(f, k)| files.contains(f).then_some(k))
    }
}

#[derive(Clone, Debug, Default, Serialize, Deserialize, PartialEq)]
struct Manifest {
    run_id: u64,
    /// Absent in the manifests of earlier versions (`Kind::of_files` tells them).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    kind: Option<Kind>,
    files: BTreeSet<String>,
}

impl Manifest {
    fn kind(&self) -> Option<Kind> {
        self.kind.or_else(|| Kind::of_files(&self.files))
    }
}

/// Refuses a directory whose manifest is not of `want` (exit 2): its files are another
/// command's, which `want` never deletes or adds to.
fn check_kind(dir: &Path, m: &Manifest, want: Kind) -> Result<(), RunError> {
    match m.kind() {
        Some(k) if k == want => Ok(()),
        Some(k) => Err(RunError::BadInput(format!(
            "{} holds the files of `{}` ({MANIFEST} says so), not of `{}`: nothing there is deleted or replaced; choose another directory",
            dir.display(),
            k.command(),
            want.command()
        ))),
        None => Err(RunError::BadInput(format!(
            "{}: {MANIFEST} does not say which command wrote the directory (an earlier version's, listing none of its outputs): nothing there is deleted; remove its files yourself or choose another directory",
            dir.display()
        ))),
    }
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

/// Takes the directory's lock, creating the lock file when needed: a regular file in the
/// directory itself, never reached through a link (a dangling link would create a file
/// elsewhere) and never a FIFO (whose open would block).
fn lock(dir: &Path) -> Result<File, RunError> {
    lock_file(&dir.join(LOCK), dir)
}

/// Takes the exclusive lock of the lock file `path`, which guards `what` (the same rules as the
/// directory's lock: a regular file, never a link or a FIFO).
pub fn lock_file(path: &Path, what: &Path) -> Result<File, RunError> {
    let (path, dir) = (path.to_path_buf(), what);
    let not_a_lock = || {
        RunError::BadInput(format!(
            "{} is not a regular file (a link, FIFO or directory): a sloshsph lock is never followed or replaced; remove it or choose another directory",
            path.display()
        ))
    };
    if fs::symlink_metadata(&path).is_ok_and(|m| !m.is_file()) {
        return Err(not_a_lock());
    }
    let f = fs::OpenOptions::new()
        .create(true)
        .truncate(false)
        .write(true)
        .custom_flags(libc::O_NOFOLLOW | libc::O_NONBLOCK | libc::O_NOCTTY)
        .mode(0o644)
        .open(&path)
        .map_err(|e| match e.raw_os_error() {
            Some(libc::ELOOP) => not_a_lock(),
            // Its directory is missing or is not one: the layout was changed, not the disk.
            Some(libc::ENOENT | libc::ENOTDIR) => RunError::BadInput(format!(
                "cannot create the lock file {}: {e} (is it inside a directory a sloshsph command made?)",
                path.display()
            )),
            _ => RunError::Io(format!("cannot create the lock file {}: {e}", path.display())),
        })?;
    if !f.metadata().is_ok_and(|m| m.is_file()) {
        return Err(not_a_lock());
    }
    match f.try_lock() {
        Ok(()) => Ok(f),
        Err(fs::TryLockError::WouldBlock) => Err(RunError::Busy(format!(
            "output directory {} is in use by another sloshsph run (it holds {LOCK}): wait for it to end or choose another --out",
            dir.display()
        ))),
        Err(fs::TryLockError::Error(e)) => Err(RunError::Io(format!("cannot lock {}: {e}", path.display()))),
    }
}

/// A manifest entry is a plain relative path below the directory, and never the directory's
/// own lock or manifest (a manifest edited to list the lock would let `--force` delete the
/// lock a running process holds).
fn safe_relative(rel: &str) -> bool {
    let p = Path::new(rel);
    let own = [LOCK, MANIFEST].iter().any(|f| rel == *f || rel.strip_suffix(TMP_SUFFIX) == Some(f));
    !rel.is_empty() && !own && p.components().all(|c| matches!(c, Component::Normal(_)))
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
    let text =
        crate::run_files::read_text(&path, sloshsph_case::bounded::MAX_JSON_BYTES).map_err(RunError::BadInput)?;
    let m: Manifest = serde_json::from_str(&text).map_err(|e| {
        let e = crate::numbers::excerpt_quoted(&e.to_string());
        RunError::BadInput(format!("{}: not a sloshsph manifest ({e})", path.display()))
    })?;
    if let Some(bad) = m.files.iter().find(|f| !safe_relative(f)) {
        return Err(RunError::BadInput(format!(
            "{}: entry {:?} is not a file a command writes inside the directory (the manifest was edited): nothing is deleted; remove the directory's files yourself or choose another",
            path.display(),
            crate::numbers::excerpt(bad)
        )));
    }
    Ok(Some(m))
}

impl RunDir {
    /// The directory of a new output of `kind`, whose command reads `inputs` (files or
    /// directories). An existing directory must be empty, or with `force` hold a manifest of the
    /// same kind: then exactly the files it lists are deleted (with their temporary files). A
    /// directory an input lives in is refused either way, before anything is touched.
    pub fn create(dir: &Path, kind: Kind, force: bool, inputs: &[PathBuf]) -> Result<RunDir, RunError> {
        if fs::symlink_metadata(dir).is_ok() && !dir.is_dir() {
            return Err(RunError::BadInput(format!("output path {} exists and is not a directory", dir.display())));
        }
        crate::inputs::refuse_where_inputs_live(dir, inputs)?;
        let existing = if dir.is_dir() { entries(dir)? } else { Vec::new() };
        if !existing.is_empty() && !force {
            return Err(RunError::BadInput(format!(
                "output directory {} is not empty: choose another with --out, or pass --force to replace the files of the sloshsph run in it",
                dir.display()
            )));
        }
        if !existing.is_empty() {
            match read_manifest(dir)? {
                None => {
                    return Err(RunError::BadInput(format!(
                        "output directory {} holds files but no {MANIFEST}: they were not written by sloshsph, so --force deletes nothing there; choose another --out",
                        dir.display()
                    )));
                }
                Some(m) => check_kind(dir, &m, kind)?,
            }
        }
        fs::create_dir_all(dir).map_err(|e| RunError::Io(format!("cannot create {}: {e}", dir.display())))?;
        let lock = lock(dir)?;
        // Read again under the lock: another command may have changed it meanwhile.
        if let Some(old) = read_manifest(dir)? {
            check_kind(dir, &old, kind)?;
            check_entries(dir, &old)?;
            check_subdirs(dir, kind)?;
            for f in &old.files {
                remove_written(dir, f)?;
            }
            // The manifest's own temporary file, left by a run killed while it saved it.
            remove_temporary(dir, MANIFEST)?;
        }
        Self::start(dir, kind, lock)
    }

    /// The subdirectory `sub` (e.g. `particles`, `report`), created when missing: a real
    /// directory, never a symbolic link (a command writes only inside its output directory).
    pub fn subdir(&self, sub: &str) -> Result<PathBuf, RunError> {
        let path = self.path.join(sub);
        refuse_non_directory(&path).map_err(RunError::BadInput)?;
        if !path.exists() {
            fs::create_dir(&path).map_err(|e| RunError::Io(format!("cannot create {}: {e}", path.display())))?;
        }
        Ok(path)
    }

    /// The directory of an earlier run, to continue it (`--resume`) or add its report:
    /// locked, with its manifest, which must be a run's.
    pub fn open(dir: &Path) -> Result<RunDir, RunError> {
        Self::open_kind(dir, Kind::Run)
    }

    /// The directory of an earlier output of `kind`: locked, with its manifest.
    pub fn open_kind(dir: &Path, kind: Kind) -> Result<RunDir, RunError> {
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
        check_kind(dir, &manifest, kind)?;
        check_entries(dir, &manifest)?;
        check_subdirs(dir, kind)?;
        // The temporary files of its own files (a killed write's leftovers, or links planted
        // under their names): removed as entries, never followed, before anything is written.
        for f in manifest.files.iter().map(String::as_str).chain([MANIFEST]) {
            remove_temporary(dir, f)?;
        }
        Ok(RunDir { path: dir.to_path_buf(), manifest, _lock: lock })
    }

    /// A directory that another record already proves to be sloshsph's (a sweep directory, by
    /// its sweep.json): opened with its manifest, or given a new, empty one; nothing is deleted.
    pub fn open_or_start(dir: &Path, kind: Kind) -> Result<RunDir, RunError> {
        if read_manifest(dir)?.is_some() {
            return Self::open_kind(dir, kind);
        }
        let lock = lock(dir)?;
        if read_manifest(dir)?.is_some() {
            drop(lock);
            return Self::open_kind(dir, kind);
        }
        Self::start(dir, kind, lock)
    }

    /// A new output of `kind` in `dir`, holding its `lock`: a fresh run id, an empty manifest,
    /// saved.
    fn start(dir: &Path, kind: Kind, lock: File) -> Result<RunDir, RunError> {
        let rd = RunDir {
            path: dir.to_path_buf(),
            manifest: Manifest { run_id: new_run_id(), kind: Some(kind), files: BTreeSet::new() },
            _lock: lock,
        };
        rd.save()?;
        Ok(rd)
    }

    pub fn run_id(&self) -> u64 {
        self.manifest.run_id
    }

    /// The run id in the manifest of `dir`, read without the lock (None: no manifest). A
    /// resumed run keeps its id; a run started afresh in the directory gets a new one.
    pub fn run_id_of(dir: &Path) -> Result<Option<u64>, RunError> {
        Ok(read_manifest(dir)?.map(|m| m.run_id))
    }

    /// Whether the run wrote `rel`.
    pub fn wrote(&self, rel: &str) -> bool {
        self.manifest.files.contains(rel)
    }

    /// The path of `rel`, recorded in the manifest before the file is created. A file of that
    /// name that this run did not write is never overwritten.
    pub fn claim(&mut self, rel: &str) -> Result<PathBuf, RunError> {
        self.claimable(rel)?;
        if !self.manifest.files.contains(rel) {
            self.manifest.files.insert(rel.to_string());
            self.save()?;
        }
        Ok(self.path.join(rel))
    }

    /// Whether `rel` may be claimed: the command wrote it, or nothing (not even a link or a
    /// temporary file) stands under its name and it is not reached through a symbolic link.
    pub fn claimable(&self, rel: &str) -> Result<(), RunError> {
        if self.manifest.files.contains(rel) {
            return Ok(());
        }
        let path = self.path.join(rel);
        let tmp = self.path.join(format!("{rel}{TMP_SUFFIX}"));
        let taken = [&path, &tmp].into_iter().find(|p| fs::symlink_metadata(p).is_ok());
        match taken.or(through_symlink(&self.path, rel).then_some(&path)) {
            Some(taken) => Err(RunError::BadInput(format!(
                "{} exists (or is reached through a symbolic link) and was not written by sloshsph in {}: it is left alone; move it away or choose another output directory",
                taken.display(),
                self.path.display()
            ))),
            None => Ok(()),
        }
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

/// Refuses a subdirectory of `kind` that is a link or a file (exit 2), before anything is
/// deleted or written.
fn check_subdirs(dir: &Path, kind: Kind) -> Result<(), RunError> {
    for sub in kind.subdirs() {
        refuse_non_directory(&dir.join(sub)).map_err(RunError::BadInput)?;
    }
    Ok(())
}

/// Refuses `path` where it exists and is not a real directory (a symbolic link or a file): a
/// command writes, and deletes, only inside its output directory. A missing path is fine.
pub fn refuse_non_directory(path: &Path) -> Result<(), String> {
    if fs::symlink_metadata(path).is_ok_and(|m| !m.is_dir()) {
        return Err(format!(
            "{} is not a directory (a symbolic link or a file): a command writes only inside its output directory; it is left alone",
            path.display()
        ));
    }
    Ok(())
}

/// Refuses a directory where a file of the manifest should be (exit 2): it cannot be replaced
/// by the command's file, so the write would fail midway.
fn check_entries(dir: &Path, m: &Manifest) -> Result<(), RunError> {
    let blocked = m.files.iter().filter(|f| f.as_str() != STAGING).find(|f| {
        fs::symlink_metadata(dir.join(f)).is_ok_and(|md| md.is_dir())
            || fs::symlink_metadata(dir.join(format!("{f}{TMP_SUFFIX}"))).is_ok_and(|md| md.is_dir())
    });
    match blocked {
        Some(f) => Err(RunError::BadInput(format!(
            "{}: a directory stands where {MANIFEST} lists the file {f}: it is left alone; remove it or choose another directory",
            dir.display()
        ))),
        None => Ok(()),
    }
}

/// Removes `dir/rel` and its temporary file if they exist: a link itself, never its target,
/// and nothing reached through a symbolic link. The staging directory goes
/// with what is in it: only a command ever writes there.
fn remove_written(dir: &Path, rel: &str) -> Result<(), RunError> {
    if !safe_relative(rel) || through_symlink(dir, rel) {
        return Ok(());
    }
    let p = dir.join(rel);
    if rel == STAGING && fs::symlink_metadata(&p).is_ok_and(|m| m.is_dir()) {
        return fs::remove_dir_all(&p).map_err(|e| RunError::Io(format!("cannot remove {}: {e}", p.display())));
    }
    if fs::symlink_metadata(&p).is_ok_and(|m| !m.is_dir()) {
        fs::remove_file(&p).map_err(|e| RunError::Io(format!("cannot remove {}: {e}", p.display())))?;
    }
    remove_temporary(dir, rel)
}

/// Removes `dir/rel.tmp` if it exists and is not a directory (as an entry: a link goes, its
/// target stays).
fn remove_temporary(dir: &Path, rel: &str) -> Result<(), RunError> {
    if through_symlink(dir, rel) {
        return Ok(());
    }
    let p = dir.join(format!("{rel}{TMP_SUFFIX}"));
    if fs::symlink_metadata(&p).is_ok_and(|m| !m.is_dir()) {
        fs::remove_file(&p).map_err(|e| RunError::Io(format!("cannot remove {}: {e}", p.display())))?;
    }
    Ok(())
}

pub use crate::exclusive::write_atomic;
