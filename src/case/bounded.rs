//! The one way the program reads a file it did not just write: a case, a record, a sweep file,
//! a checkpoint, a run's or a sweep's JSON and CSV files. Only a regular file is read: a FIFO,
//! a socket, a directory or a device (`/dev/zero`) is refused before it is opened for reading,
//! so that it can neither block the command forever nor stream until memory runs out; the open
//! itself does not block (O_NONBLOCK), the descriptor is checked again after it (a file swapped
//! in between is caught), and never more than `cap` bytes are read, whatever size it reports.

use std::io::Read;
use std::path::Path;

/// Cap of a ground-motion record file.
pub const MAX_RECORD_BYTES: u64 = 512 << 20;
/// Cap of a JSON file the program wrote (summary.json, sweep.json, jobs.json, a manifest).
pub const MAX_JSON_BYTES: u64 = 64 << 20;
/// Cap of a CSV output read back (time series, wall pressures, snapshots).
pub const MAX_CSV_BYTES: u64 = 4 << 30;

/// What the file is, when it is not a regular file.
fn kind_of(ft: std::fs::FileType) -> &'static str {
    use std::os::unix::fs::FileTypeExt;
    if ft.is_dir() {
        "a directory"
    } else if ft.is_fifo() {
        "a FIFO"
    } else if ft.is_socket() {
        "a socket"
    } else if ft.is_char_device() || ft.is_block_device() {
        "a device"
    } else {
        "not a regular file"
    }
}

fn refuse(ft: std::fs::FileType) -> String {
    format!("not a regular file ({}; only regular files are read)", kind_of(ft))
}

/// Opens the regular file `path` for reading, refusing anything else before the open (and again
/// on the descriptor after it), and a file larger than `cap`.
fn open_regular(path: &Path, cap: u64) -> Result<(std::fs::File, u64), String> {
    use std::os::unix::fs::OpenOptionsExt;
    let meta = std::fs::metadata(path).map_err(|e| format!("cannot read: {e}"))?;
    if !meta.is_file() {
        return Err(refuse(meta.file_type()));
    }
    if meta.len() > cap {
        return Err(format!("{} bytes: larger than the {} allowed", meta.len(), size(cap)));
    }
    let file = std::fs::OpenOptions::new()
        .read(true)
        .custom_flags(libc::O_NONBLOCK | libc::O_NOCTTY)
        .open(path)
        .map_err(|e| format!("cannot read: {e}"))?;
    let meta = file.metadata().map_err(|e| format!("cannot read: {e}"))?;
    if !meta.is_file() {
        return Err(refuse(meta.file_type()));
    }
    Ok((file, meta.len()))
}

/// The first `len` bytes of the regular file `path` (fewer when it is shorter).
pub fn read_prefix(path: &Path, len: u64) -> Result<Vec<u8>, String> {
    let (file, _) = open_regular(path, u64::MAX)?;
    let mut bytes = Vec::new();
    file.take(len).read_to_end(&mut bytes).map_err(|e| format!("cannot read: {e}"))?;
    Ok(bytes)
}

/// The bytes of the regular file `path`, at most `cap` of them. The error says why, without the
/// path (the caller names the file and the field).
pub fn read_bytes(path: &Path, cap: u64) -> Result<Vec<u8>, String> {
    let (file, len) = open_regular(path, cap)?;
    let mut bytes = Vec::with_capacity(len.min(cap) as usize);
    file.take(cap + 1).read_to_end(&mut bytes).map_err(|e| format!("cannot read: {e}"))?;
    if bytes.len() as u64 > cap {
        return Err(format!("larger than the {} allowed", size(cap)));
    }
    Ok(bytes)
}

/// The text of the regular file `path`, at most `cap` bytes of UTF-8.
pub fn read_text(path: &Path, cap: u64) -> Result<String, String> {
    let bytes = read_bytes(path, cap)?;
    String::from_utf8(bytes).map_err(|e| format!("cannot read as text: {e}"))
}

/// A cap in words: "16 MiB", "4 GiB".
fn size(cap: u64) -> String {
    if cap >= 1 << 30 { format!("{} GiB", cap >> 30) } else { format!("{} MiB", cap >> 20) }
}
