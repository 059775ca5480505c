//! Run outputs: `timeseries.csv`, `wall_pressure.csv`, `particles/NNNNNN.csv`, `summary.json`
//! (docs/outputs.md, "The files of a run"). Rows are flushed as they are written, so a run that
//! stops early keeps everything recorded up to then.

use serde::Serialize;
use std::fs::File;
use std::io::{self, Write};
use std::path::PathBuf;

pub const SNAPSHOT_DIR: &str = "particles";

/// One row of `timeseries.csv`.
#[derive(Clone, Debug, Serialize, serde::Deserialize, PartialEq)]
pub struct TimeseriesRow {
    pub step: u64,
    pub t: f64,
    /// body force a_x(t), m/s²
    pub a_x: f64,
    pub eta_left: f64,
    pub eta_right: f64,
    /// free-surface slope dη/dx
    pub theta: f64,
    /// right edge of the rightmost surface column holding fluid, m
    pub front: f64,
    pub force_left: f64,
    pub force_right: f64,
    pub force_roof: f64,
    pub housner_force_left: f64,
    pub housner_force_right: f64,
    pub kinetic_energy: f64,
    pub mass: f64,
    /// Free-surface elevation above the fill level at the gauges half a spacing inside the
    /// left and right walls, m (`passes::gauges`; NaN in the files of older builds).
    #[serde(default = "f64_nan")]
    pub gauge_left: f64,
    #[serde(default = "f64_nan")]
    pub gauge_right: f64,
    /// δ-SPH: the force the fluid exerts on each wall's particles, as the outward normal load,
    /// N/m (left −Fx, right +Fx, floor −Fy, roof +Fy), and the base shear Σ Fx over all walls
    /// and baffles (`passes::wall_loads`); empty for the paper's scheme.
    #[serde(default)]
    pub particle_force_left: Option<f64>,
    #[serde(default)]
    pub particle_force_right: Option<f64>,
    #[serde(default)]
    pub particle_force_floor: Option<f64>,
    #[serde(default)]
    pub particle_force_roof: Option<f64>,
    #[serde(default)]
    pub base_shear: Option<f64>,
    /// 3-D only, absent in 2-D: the base shear along z, the side walls' force, the floor's
    /// load and the overturning moments without and with the floor (`wall_loads::BaseLoads`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub base_shear_z: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub side_force_x: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub side_force_z: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub floor_load: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub overturning_x: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub overturning_x_floor: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub overturning_z: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub overturning_z_floor: Option<f64>,
}

impl TimeseriesRow {
    /// The left-wall load: the force on the wall's particles where the scheme measures it
    /// (δ-SPH), else the integral of the wall pressure.
    pub fn load_left(&self) -> f64 {
        self.particle_force_left.unwrap_or(self.force_left)
    }

    /// The right-wall load, as `load_left`.
    pub fn load_right(&self) -> f64 {
        self.particle_force_right.unwrap_or(self.force_right)
    }

    /// The base shear of a 2-D row: Σ Fx over the walls where the scheme measures it, else the
    /// difference of the side-wall pressure integrals (as the design quantities take it).
    pub fn base_shear_2d(&self) -> f64 {
        self.base_shear.unwrap_or(self.force_right - self.force_left)
    }
}

fn f64_nan() -> f64 {
    f64::NAN
}

/// One row of `gauges.csv`: the free surface at one wave gauge.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct GaugeRow {
    pub step: u64,
    pub t: f64,
    /// 0 and 1: the gauges half a spacing inside the left and right walls; then `output.gauges`.
    pub gauge: usize,
    pub x: f64,
    /// 3-D: the gauge's z (the column is absent in 2-D).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub z: Option<f64>,
    /// elevation above the fill level, m
    pub eta: f64,
}

/// One row of `wall_pressure.csv`.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct WallPressureRow {
    pub step: u64,
    pub t: f64,
    pub wall: &'static str,
    pub y: f64,
    pub p: f64,
    pub p_housner: f64,
}

/// Counts and checksums (FNV-1a) the bytes the file accepted, so that a checkpoint can record
/// the length and checksum of each CSV without reading it back.
struct Counted {
    file: File,
    len: u64,
    hash: u64,
}

impl Write for Counted {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        let n = self.file.write(buf)?;
        self.hash = crate::checksum::fnv1a_continue(self.hash, &buf[..n]);
        self.len += n as u64;
        Ok(n)
    }

    fn flush(&mut self) -> io::Result<()> {
        self.file.flush()
    }
}

/// A CSV file whose rows are flushed one record batch at a time. `committed` is the length and
/// checksum after the last successful flush: every row up to there is whole.
pub struct CsvOut {
    /// None once abandoned after a failed write.
    w: Option<csv::Writer<Counted>>,
    path: PathBuf,
    committed: (u64, u64),
}

impl CsvOut {
    pub fn create(path: PathBuf) -> Result<Self, String> {
        let file = crate::exclusive::create_new(&path).map_err(|e| format!("cannot create {}: {e}", path.display()))?;
        let h = crate::checksum::fnv1a(&[]);
        let counted = Counted { file, len: 0, hash: h };
        Ok(CsvOut { w: Some(csv::Writer::from_writer(counted)), path, committed: (0, h) })
    }

    /// Continues a file whose first `len` bytes (checksum `hash`, checked by the caller) a
    /// checkpoint recorded: later bytes are cut off. An empty file gets its header first.
    pub fn append(path: PathBuf, len: u64, hash: u64) -> Result<Self, String> {
        use std::io::{Seek, SeekFrom};
        let mut file = crate::exclusive::open_existing(&path, false)
            .map_err(|e| format!("cannot open {}: {e}", path.display()))?;
        file.set_len(len)
            .and_then(|_| file.seek(SeekFrom::End(0)))
            .map_err(|e| format!("cannot cut {} to {len} bytes: {e}", path.display()))?;
        let counted = Counted { file, len, hash };
        let w = csv::WriterBuilder::new().has_headers(len == 0).from_writer(counted);
        Ok(CsvOut { w: Some(w), path, committed: (len, hash) })
    }

    /// Length and checksum of the file after the last successful flush.
    pub fn committed(&self) -> (u64, u64) {
        self.committed
    }

    fn writer(&mut self) -> Result<&mut csv::Writer<Counted>, String> {
        let path = &self.path;
        self.w.as_mut().ok_or_else(|| format!("{}: no longer written after a failed write", path.display()))
    }

    pub fn row<T: Serialize>(&mut self, r: &T) -> Result<(), String> {
        let path = self.path.display().to_string();
        self.writer()?.serialize(r).map_err(|e| format!("cannot write {path}: {e}"))
    }

    pub fn flush(&mut self) -> Result<(), String> {
        let path = self.path.display().to_string();
        let w = self.writer()?;
        w.flush().map_err(|e| format!("cannot write {path}: {e}"))?;
        let c = w.get_ref();
        self.committed = (c.len, c.hash);
        Ok(())
    }

    /// After a failed write: drops what is buffered and cuts the file back to its last whole
    /// row (best effort: the disk may refuse this too).
    pub fn abandon(&mut self) {
        let Some(w) = self.w.take() else { return };
        // The writer's last flush may add part of a row; the cut below removes it.
        drop(w);
        if let Ok(f) = crate::exclusive::open_existing(&self.path, false) {
            let _ = f.set_len(self.committed.0);
        }
    }
}

/// One particle of a snapshot.
pub struct SnapshotParticle {
    pub id: u32,
    pub x: f32,
    pub y: f32,
    /// 3-D only (the columns z and vz are absent in 2-D).
    pub z: f32,
    pub vx: f32,
    pub vy: f32,
    pub vz: f32,
    pub rho: f32,
    pub p: f32,
    pub kind: u32,
}

/// The text of `particles/NNNNNN.csv`.
pub fn snapshot_csv(dim: usize, particles: &[SnapshotParticle]) -> Vec<u8> {
    use std::fmt::Write as _;
    let mut w = String::with_capacity(64 * particles.len() + 32);
    let three_d = dim == 3;
    w.push_str(if three_d { "id,x,y,z,vx,vy,vz,rho,p,kind\n" } else { "id,x,y,vx,vy,rho,p,kind\n" });
    for q in particles {
        let kind = if q.kind == sloshsph_facade::KIND_FLUID { "fluid" } else { "wall" };
        let _ = if three_d {
            writeln!(w, "{},{},{},{},{},{},{},{},{},{}", q.id, q.x, q.y, q.z, q.vx, q.vy, q.vz, q.rho, q.p, kind)
        } else {
            writeln!(w, "{},{},{},{},{},{},{},{}", q.id, q.x, q.y, q.vx, q.vy, q.rho, q.p, kind)
        };
    }
    w.into_bytes()
}

/// The name of the snapshot of `step`, relative to the run directory.
pub fn snapshot_name(step: u64) -> String {
    format!("{SNAPSHOT_DIR}/{step:06}.csv")
}

/// `summary.json` (or any JSON value) as text.
pub fn json_text<T: Serialize>(value: &T) -> Result<Vec<u8>, String> {
    serde_json::to_string_pretty(value).map(|t| (t + "\n").into_bytes()).map_err(|e| e.to_string())
}

/// An output step waiting for the later half of its time window.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Pending {
    pub step: u64,
    pub t: f64,
    pub a_x: f64,
    pub surface: crate::measures::Surface,
    pub kinetic_energy: f64,
    /// Surface elevation at each gauge, m (absent in checkpoints of older builds).
    #[serde(default)]
    pub gauges: Vec<f32>,
    /// (Fx, Fy) on each wall group, N/m (`passes::wall_loads::GROUPS`; empty: not measured).
    #[serde(default)]
    pub wall_force: Vec<f32>,
}
