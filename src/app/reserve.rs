//! Space kept for the files a run must leave when a write fails. On a full disk the checkpoint,
//! the summary and the manifest would fail as the CSV did, leaving a run that cannot be
//! resumed; so a run holds `.sloshsph-reserve` (listed in its manifest) of the size they need,
//! and frees it just before it writes them: after a failed write (exit 4), and at the end of
//! every run. A disk without that room stops the run before its first step. A file-size limit
//! (`ulimit -f`) is per file: there the reserve may not be made (a warning says so), and the
//! checkpoint is written when it fits under the limit.

use crate::run_dir::RunDir;
use sloshsph_case::LoadedCase;
use std::io::Write;

pub const FILE: &str = ".sloshsph-reserve";

/// Bytes of a number in JSON, at most: an f32 of the time window (its shortest round-trip
/// digits, sign and exponent, and a comma) and an f64 of a pending row.
const JSON_F32: u64 = 16;
const JSON_F64: u64 = 26;
/// The fixed fields of the checkpoint header, of a pending row and of the manifest, bytes, at most.
const FIXED: u64 = 1 << 10;
/// The summary's fields besides its case (the resolved parameters, counts, design quantities).
const SUMMARY: u64 = 8 << 10;

/// The bytes the checkpoint, the summary and the manifest of a run of `loaded` need at most, with
/// a quarter more: the particle state, the full time window, the pending rows, the VTK index of
/// every snapshot and the case (in the header and in the summary).
pub fn needed(loaded: &LoadedCase, particles: u64, watched: u64, state_bytes_per_particle: u64) -> u64 {
    let (c, r) = (&loaded.case, &loaded.resolved());
    let case_json = serde_json::to_vec(&c.pinned()).map_or(64 << 10, |v| v.len() as u64);
    let overrides: u64 = loaded.overrides.iter().map(|o| o.len() as u64 + 4).sum();
    let half = c.output.time_window as u64;
    let window = (2 * half + 1) * (watched * JSON_F32 + 24);
    let pending_rows = (2 * half) / r.output_every.max(1) + 2;
    // A pending row: its fixed fields, the gauges and up to 32 wall-force components.
    let pending = pending_rows * (FIXED + (r.gauge_points.len() as u64 + 32) * JSON_F64);
    let snapshots = r.snapshot_every.map_or(1, |k| r.steps / k.max(1) + 2);
    let checkpoint =
        particles * state_bytes_per_particle + window + pending + snapshots * 64 + case_json + overrides + FIXED;
    let summary = case_json + overrides + SUMMARY;
    let manifest = snapshots * 3 * 48 + FIXED;
    (checkpoint + summary + manifest) * 5 / 4
}

/// Makes the reserve of `bytes` in the run's directory, replacing a killed run's. A disk without
/// that space stops the run before its first step (exit 4): a write failure later would leave no
/// checkpoint. Where the reserve cannot be made for another reason (a file-size limit lower than
/// it, a file system that cannot allocate) the run goes on without it and a warning says so.
pub fn make(dir: &mut RunDir, bytes: u64) -> Result<(), String> {
    release(dir);
    let path = dir.claim(FILE).map_err(|e| e.to_string())?;
    let Err(e) = fill(&path, bytes) else { return Ok(()) };
    let _ = std::fs::remove_file(&path);
    release(dir);
    let kb = bytes.div_ceil(1000);
    if matches!(e.raw_os_error(), Some(libc::ENOSPC | libc::EDQUOT)) {
        return Err(format!(
            "{}: no space for the {kb} kB that the checkpoint and summary of a failed write need ({e}): free space or choose another --out",
            dir.path.display()
        ));
    }
    crate::note!(
        "warning: cannot reserve {kb} kB for the checkpoint and summary ({}: {e}): if a write fails, they may not be written either",
        path.display()
    );
    Ok(())
}

/// Frees the reserve (nothing when there is none).
pub fn release(dir: &mut RunDir) {
    let _ = dir.remove(FILE);
}

/// Creates `path` (exclusively, never through a link) holding `bytes` allocated bytes:
/// `posix_fallocate`, or written where the file system cannot allocate without writing.
fn fill(path: &std::path::Path, bytes: u64) -> std::io::Result<()> {
    use std::os::fd::AsRawFd;
    let mut f = crate::exclusive::create_new(path)?;
    let len = libc::off_t::try_from(bytes).map_err(|_| std::io::Error::other("too large"))?;
    // SAFETY: the descriptor is open for writing and owned by `f` for the whole call.
    match unsafe { libc::posix_fallocate(f.as_raw_fd(), 0, len) } {
        0 => return Ok(()),
        libc::EOPNOTSUPP | libc::EINVAL => {}
        e => return Err(std::io::Error::from_raw_os_error(e)),
    }
    let block = vec![0x5au8; 1 << 16];
    let mut left = bytes;
    while left > 0 {
        let n = left.min(block.len() as u64) as usize;
        f.write_all(&block[..n])?;
        left -= n as u64;
    }
    f.sync_data()
}
