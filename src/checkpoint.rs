//! `checkpoint.bin`: everything a run needs to continue bit-identically — the case, the step, the
//! particle state at a step boundary, the probe history of the time window, the output rows still
//! waiting for their window, the VTK index and the lengths of the CSV files at that moment.
//!
//! Layout: the 8 bytes `SLOSHCK1`, a little-endian u64 header length, the header as JSON, then
//! the step state (`fields::StepState::encode`: each checkpointed field of the scheme, by id; for
//! the paper's scheme positions, half-step velocities and predicted velocities as f32 pairs and
//! kinds as u32).
//! Written to a temporary file and renamed into place.

use crate::case::Case;
use crate::fields::StepState;
use crate::schemes::ono2007;
use serde::{Deserialize, Serialize};
use std::path::Path;

pub const FILE: &str = "checkpoint.bin";
pub const VERSION: u32 = 1;
const MAGIC: &[u8; 8] = b"SLOSHCK1";

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Header {
    pub version: u32,
    pub case_file: String,
    pub overrides: Vec<String>,
    pub case: Case,
    /// Steps done: the state is at t = step · dt, before that step is computed.
    pub step: u64,
    pub window: Vec<(u64, Vec<f32>)>,
    /// The output rows waiting for their time window (the run's own type, kept as JSON).
    pub pending: serde_json::Value,
    pub vtk_index: Vec<(f64, String, String)>,
    pub timeseries_len: u64,
    pub wall_pressure_len: u64,
}

pub fn write(path: &Path, header: &Header, state: &StepState) -> Result<(), String> {
    let json = serde_json::to_vec(header).map_err(|e| e.to_string())?;
    let particles = state.encode();
    let mut buf = Vec::with_capacity(16 + json.len() + particles.len());
    buf.extend_from_slice(MAGIC);
    buf.extend_from_slice(&(json.len() as u64).to_le_bytes());
    buf.extend_from_slice(&json);
    buf.extend_from_slice(&particles);
    let tmp = path.with_extension("bin.tmp");
    std::fs::write(&tmp, &buf)
        .and_then(|_| std::fs::rename(&tmp, path))
        .map_err(|e| format!("cannot write {}: {e}", path.display()))
}

pub fn read(path: &Path) -> Result<(Header, StepState), String> {
    let bad = |m: &str| format!("{}: {m}", path.display());
    let data = std::fs::read(path)
        .map_err(|e| format!("cannot read {}: {e} (is this a run directory with a checkpoint?)", path.display()))?;
    if data.len() < 16 || &data[..8] != MAGIC {
        return Err(bad("not a sloshsph checkpoint"));
    }
    let hl = u64::from_le_bytes(data[8..16].try_into().expect("8 bytes")) as usize;
    let body = data.get(16..16usize.saturating_add(hl)).ok_or_else(|| bad("truncated header"))?;
    let header: Header = serde_json::from_slice(body).map_err(|e| bad(&format!("header: {e}")))?;
    if header.version != VERSION {
        return Err(bad(&format!("version {} (this build reads {VERSION})", header.version)));
    }
    let rest = &data[16 + hl..];
    let state = StepState::decode(ono2007::FIELDS, rest).map_err(|e| bad(&e))?;
    Ok((header, state))
}
