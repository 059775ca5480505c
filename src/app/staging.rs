//! How a command other than `run` writes its files into a directory it owns (`run_dir::RunDir`:
//! the lock and the manifest): it renders them into a private staging directory inside that
//! directory, created exclusively and listed in the manifest, with the same layout (files and
//! one level of subdirectories, e.g. `report/fig5.png`); `publish` then claims every file (a
//! file of that name the command did not write stops it, exit 2, before anything is moved) and
//! renames each into place. A rename replaces the entry itself, so nothing is written through
//! a link, and a reader sees the old file or the new one.

use crate::exit::RunError;
use crate::run_dir::{RunDir, STAGING};
use std::fs;
use std::path::{Path, PathBuf};

/// A staging directory, removed when published or dropped.
pub struct Staging {
    path: PathBuf,
}

impl Staging {
    /// A fresh, empty staging directory in `owner` (a killed command's leftover is removed
    /// first: the manifest lists it, so it is the owner's).
    pub fn new(owner: &mut RunDir) -> Result<Staging, RunError> {
        if owner.wrote(STAGING) {
            owner.remove(STAGING)?;
        }
        let path = owner.claim(STAGING)?;
        fs::create_dir(&path).map_err(|e| RunError::Io(format!("cannot create {}: {e}", path.display())))?;
        Ok(Staging { path })
    }

    /// Where the command writes.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Moves every staged file into place in `owner`; returns their paths there. Every target
    /// is checked before the first is claimed: a refusal leaves `owner` as it was.
    pub fn publish(self, owner: &mut RunDir) -> Result<Vec<PathBuf>, RunError> {
        let files = match staged_files(&self.path) {
            Ok(f) => f,
            Err(e) => return Err(self.discard(owner, e)),
        };
        if let Some(e) = files.iter().find_map(|rel| owner.claimable(rel).err()) {
            return Err(self.discard(owner, e));
        }
        let mut targets = Vec::with_capacity(files.len());
        for rel in &files {
            if let Some((sub, _)) = rel.split_once('/') {
                owner.subdir(sub)?;
            }
            targets.push(owner.claim(rel)?);
        }
        for (rel, target) in files.iter().zip(&targets) {
            let from = self.path.join(rel);
            fs::rename(&from, target).map_err(|e| RunError::Io(format!("cannot write {}: {e}", target.display())))?;
        }
        owner.remove(STAGING)?;
        Ok(targets)
    }
}

impl Staging {
    /// Gives the staging directory up after `why` stopped the command: the directory and its
    /// manifest entry go, so that a refused command leaves `owner` as it found it. Returns `why`.
    pub fn discard<E>(self, owner: &mut RunDir, why: E) -> E {
        let _ = fs::remove_dir_all(&self.path);
        let _ = owner.remove(STAGING);
        why
    }
}

impl Drop for Staging {
    fn drop(&mut self) {
        // Best effort: a directory this command created and alone wrote into.
        let _ = fs::remove_dir_all(&self.path);
    }
}

/// The regular files of the staging directory and of its subdirectories (one level), as
/// relative paths, sorted.
fn staged_files(root: &Path) -> Result<Vec<String>, RunError> {
    let read = |dir: &Path| -> Result<Vec<(String, fs::FileType)>, RunError> {
        let rd = fs::read_dir(dir).map_err(|e| RunError::Io(format!("cannot read {}: {e}", dir.display())))?;
        let mut v = Vec::new();
        for e in rd {
            let e = e.map_err(|e| RunError::Io(format!("cannot read {}: {e}", dir.display())))?;
            let ft = e.file_type().map_err(|e| RunError::Io(e.to_string()))?;
            if let Some(name) = e.file_name().to_str() {
                v.push((name.to_string(), ft));
            }
        }
        Ok(v)
    };
    let mut files = Vec::new();
    for (name, ft) in read(root)? {
        if ft.is_file() {
            files.push(name);
        } else if ft.is_dir() {
            for (inner, ft) in read(&root.join(&name))? {
                if ft.is_file() {
                    files.push(format!("{name}/{inner}"));
                }
            }
        }
    }
    files.sort();
    Ok(files)
}
