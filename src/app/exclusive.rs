//! The one way the program creates or replaces a file: a new file is created exclusively
//! (O_CREAT|O_EXCL) and never through a symbolic link (O_NOFOLLOW), so that a link or a file
//! planted under the name of an output or of its temporary file is never written through or
//! truncated; a whole file goes through `NAME.tmp` (created the same way) and a rename, which
//! replaces the directory entry itself (a link there is replaced, its target is untouched).

use std::fs::{File, OpenOptions};
use std::io::Write;
use std::os::unix::fs::OpenOptionsExt;
use std::path::{Path, PathBuf};

/// The suffix of the temporary file each whole-file write goes through.
pub const TMP_SUFFIX: &str = ".tmp";

/// `PATH.tmp`.
pub fn tmp_path(path: &Path) -> PathBuf {
    let mut tmp = path.as_os_str().to_owned();
    tmp.push(TMP_SUFFIX);
    PathBuf::from(tmp)
}

/// Creates `path`, which must not exist (not even as a dangling link), for writing.
pub fn create_new(path: &Path) -> std::io::Result<File> {
    OpenOptions::new()
        .write(true)
        .create_new(true)
        .custom_flags(libc::O_NOFOLLOW | libc::O_NOCTTY)
        .mode(0o644)
        .open(path)
}

/// Opens an existing regular file for writing, never through a link (a CSV continued on
/// `--resume`, a log appended to).
pub fn open_existing(path: &Path, append: bool) -> std::io::Result<File> {
    let f = OpenOptions::new()
        .write(true)
        .append(append)
        .custom_flags(libc::O_NOFOLLOW | libc::O_NOCTTY | libc::O_NONBLOCK)
        .open(path)?;
    if !f.metadata()?.is_file() {
        return Err(std::io::Error::other("not a regular file"));
    }
    Ok(f)
}

/// The error of a write whose temporary or target name is taken by something else.
fn explain(path: &Path, e: std::io::Error) -> String {
    match e.kind() {
        std::io::ErrorKind::AlreadyExists => format!(
            "cannot write {}: {} already exists (a link or a file this command did not write): it is left alone",
            path.display(),
            tmp_path(path).display()
        ),
        _ if e.raw_os_error() == Some(libc::ELOOP) => {
            format!("cannot write {}: it is a symbolic link, never written through", path.display())
        }
        _ => format!("cannot write {}: {e}", path.display()),
    }
}

/// Writes a whole file through `PATH.tmp` and a rename: a reader (or a killed run) sees the old
/// file or the new one, never part of one. The temporary file is created exclusively (a
/// leftover or a link of that name stops the write and is left alone) and removed when the
/// write fails.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), String> {
    let tmp = tmp_path(path);
    let mut f = create_new(&tmp).map_err(|e| explain(path, e))?;
    let res = f.write_all(bytes).and_then(|_| std::fs::rename(&tmp, path));
    res.map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        format!("cannot write {}: {e}", path.display())
    })
}

/// Writes a new file that must not exist (`bench --out`): exclusively, never through a link.
pub fn write_new(path: &Path, bytes: &[u8]) -> Result<(), String> {
    let mut f = create_new(path).map_err(|e| match e.kind() {
        std::io::ErrorKind::AlreadyExists => format!("{} exists: it is left alone", path.display()),
        _ => explain(path, e),
    })?;
    f.write_all(bytes).map_err(|e| format!("cannot write {}: {e}", path.display()))
}
