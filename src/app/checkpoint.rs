//! `checkpoint.bin`: everything a run needs to continue bit-identically — the case, the step, the
//! particle state at a step boundary, the probe history of the time window, the output rows still
//! waiting for their window, the VTK index and the lengths and checksums of the CSV files at that
//! moment.
//!
//! Layout: the 8 bytes `SLOSHCK2`, a little-endian u64 header length, the header as JSON, the
//! particle state (`encode_state`), and a little-endian u64 FNV-1a checksum of every byte before
//! it. Written to a temporary file and renamed into place. `read` checks the layout and the
//! checksum; what the header says is checked against the case and the run directory by
//! `crate::run` before any file is touched.

use serde::{Deserialize, Serialize};
use sloshsph_case::Case;
use sloshsph_facade::StateBytes;
use std::path::Path;

pub const FILE: &str = "checkpoint.bin";
/// 3: the header's case names h/dx, α and the wall layers it ran with (`Case::pinned`), so
/// that a later build's defaults cannot change a resumed run; a version-2 checkpoint left them
/// to the defaults of the build that wrote it, which this build cannot know.
pub const VERSION: u32 = 3;
const MAGIC: &[u8; 8] = b"SLOSHCK2";
/// The most bytes per particle of any scheme's step state (δ-SPH's in 3-D: three vectors, the
/// density and the kind), for the size cap.
const MAX_PARTICLE_BYTES: usize = 3 * 4 * 3 + 8;
/// The largest header read, bytes (the time window and pending rows of the largest case are
/// far smaller).
const MAX_HEADER: u64 = 256 << 20;

#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Header {
    pub version: u32,
    /// The run this checkpoint belongs to (the id in the run directory's manifest).
    pub run_id: u64,
    pub case_file: String,
    pub overrides: Vec<String>,
    pub case: Case,
    /// The resolved time step, s: the step count means t = step · dt only at this dt.
    pub dt: f64,
    /// Steps done: the state is at t = step · dt, before that step is computed.
    pub step: u64,
    pub n_particles: u64,
    pub window: Vec<(u64, Vec<f32>)>,
    /// The output rows waiting for their time window (the run's own type, kept as JSON).
    pub pending: serde_json::Value,
    pub vtk_index: Vec<(f64, String, String)>,
    pub timeseries_len: u64,
    pub timeseries_hash: u64,
    pub wall_pressure_len: u64,
    pub wall_pressure_hash: u64,
    /// gauges.csv as for the other CSVs (absent in checkpoints of older builds: 0).
    #[serde(default)]
    pub gauges_len: u64,
    #[serde(default)]
    pub gauges_hash: u64,
    /// FNV-1a of the record file, for a record excitation.
    pub record_hash: Option<u64>,
}

/// The bytes of a checkpoint file. The particle state is the core's encoding (every
/// checkpointed field of the scheme in declared order, each a little-endian array by id).
pub fn encode(header: &Header, state: &StateBytes) -> Result<Vec<u8>, String> {
    let json = serde_json::to_vec(header).map_err(|e| e.to_string())?;
    let mut buf = Vec::with_capacity(24 + json.len() + state.bytes.len());
    buf.extend_from_slice(MAGIC);
    buf.extend_from_slice(&(json.len() as u64).to_le_bytes());
    buf.extend_from_slice(&json);
    buf.extend_from_slice(&state.bytes);
    let sum = crate::checksum::fnv1a(&buf);
    buf.extend_from_slice(&sum.to_le_bytes());
    Ok(buf)
}

pub fn write(path: &Path, header: &Header, state: &StateBytes) -> Result<(), String> {
    crate::run_dir::write_atomic(path, &encode(header, state)?)
}

/// Splits and checks checkpoint bytes: magic, lengths, checksum, header JSON, version, and the
/// payload's length for the header's particles of its scheme (what the state holds is checked
/// against the case by the core: `SolverCore::check_state`).
pub fn decode(name: &str, data: &[u8]) -> Result<(Header, StateBytes), String> {
    let bad = |m: &str| format!("{name}: {m}");
    if data.len() < 24 || &data[..8] != MAGIC {
        return Err(bad("not a sloshsph checkpoint of this version (SLOSHCK2)"));
    }
    let (body, sum) = data.split_at(data.len() - 8);
    if crate::checksum::fnv1a(body) != u64::from_le_bytes(sum.try_into().expect("8 bytes")) {
        return Err(bad("checksum mismatch: the file is damaged or was edited"));
    }
    let hl = u64::from_le_bytes(body[8..16].try_into().expect("8 bytes"));
    if hl > (body.len() - 16) as u64 {
        return Err(bad("truncated header"));
    }
    let (json, payload) = body[16..].split_at(hl as usize);
    let header: Header = serde_json::from_slice(json).map_err(|e| bad(&format!("header: {e}")))?;
    if header.version != VERSION {
        return Err(bad(&format!(
            "version {} (this build reads {VERSION}): an earlier build's checkpoint rests on that build's defaults; resume it with that build, or run the case again",
            header.version
        )));
    }
    // The scheme is the header's case's (`scheme.kind`): its fields are the payload's records.
    let kind = header.case.scheme.kind;
    let record = crate::cores::of(&header.case).state_bytes_per_particle(kind) as u64;
    let n = header.n_particles;
    if n.checked_mul(record) != Some(payload.len() as u64) {
        return Err(bad(&format!(
            "{} bytes of particle state, {n} particles of scheme {} need {}",
            payload.len(),
            kind.name(),
            n.saturating_mul(record)
        )));
    }
    Ok((header, StateBytes { particles: n, bytes: payload.to_vec() }))
}

/// Reads a checkpoint: a regular file of bounded size (never a FIFO or a device), checked by
/// `decode`.
pub fn read(path: &Path) -> Result<(Header, StateBytes), String> {
    let name = path.display().to_string();
    let cap = MAX_HEADER + 24 + sloshsph_case::validate::MAX_PARTICLES as u64 * MAX_PARTICLE_BYTES as u64;
    let data = sloshsph_case::bounded::read_bytes(path, cap)
        .map_err(|e| format!("{name}: {e} (a checkpoint is a regular file no larger than that of the largest case)"))?;
    decode(&name, &data)
}
