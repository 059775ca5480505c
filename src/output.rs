//! Run outputs: `timeseries.csv`, `wall_pressure.csv`, `particles/NNNNNN.csv`, `summary.json`
//! (README, "Outputs"). Rows are flushed as they are written, so a run that stops early keeps
//! everything recorded up to then.

use serde::Serialize;
use std::fs::{self, File};
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};

/// Files a run writes (and `--force` may replace).
pub const RUN_FILES: [&str; 5] = ["timeseries.csv", "wall_pressure.csv", "summary.json", "fluid.pvd", "walls.pvd"];
pub const SNAPSHOT_DIR: &str = "particles";

/// Makes the output directory; refuses one that already holds files unless `force`, in which
/// case only the files a run writes are removed.
pub fn prepare_dir(dir: &Path, force: bool) -> Result<(), String> {
    if dir.exists() {
        if !dir.is_dir() {
            return Err(format!("output path {} exists and is not a directory", dir.display()));
        }
        let non_empty = fs::read_dir(dir).map_err(|e| format!("cannot read {}: {e}", dir.display()))?.next().is_some();
        if non_empty && !force {
            return Err(format!(
                "output directory {} is not empty: choose another with --out, or pass --force to replace its run files",
                dir.display()
            ));
        }
        if force {
            for f in RUN_FILES {
                let p = dir.join(f);
                if p.exists() {
                    fs::remove_file(&p).map_err(|e| format!("cannot remove {}: {e}", p.display()))?;
                }
            }
            let snaps = dir.join(SNAPSHOT_DIR);
            if snaps.is_dir() {
                for e in fs::read_dir(&snaps).map_err(|e| format!("cannot read {}: {e}", snaps.display()))? {
                    let p = e.map_err(|e| e.to_string())?.path();
                    if p.extension().is_some_and(|x| x == "csv" || x == "vtu") {
                        fs::remove_file(&p).map_err(|e| format!("cannot remove {}: {e}", p.display()))?;
                    }
                }
            }
        }
    }
    fs::create_dir_all(dir.join(SNAPSHOT_DIR)).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    Ok(())
}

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

/// A CSV file whose rows are flushed one record batch at a time.
pub struct CsvOut {
    w: csv::Writer<BufWriter<File>>,
    path: PathBuf,
}

impl CsvOut {
    pub fn create(path: PathBuf) -> Result<Self, String> {
        let f = File::create(&path).map_err(|e| format!("cannot create {}: {e}", path.display()))?;
        Ok(CsvOut { w: csv::Writer::from_writer(BufWriter::new(f)), path })
    }

    /// Continues a file written up to `len` bytes (a resumed run): later bytes are cut off.
    pub fn append(path: PathBuf, len: u64) -> Result<Self, String> {
        use std::io::{Seek, SeekFrom};
        let mut f = fs::OpenOptions::new()
            .write(true)
            .open(&path)
            .map_err(|e| format!("cannot open {}: {e}", path.display()))?;
        f.set_len(len)
            .and_then(|_| f.seek(SeekFrom::End(0)))
            .map_err(|e| format!("cannot cut {} to {len} bytes: {e}", path.display()))?;
        Ok(CsvOut { w: csv::WriterBuilder::new().has_headers(false).from_writer(BufWriter::new(f)), path })
    }

    /// Bytes written so far (after a flush).
    pub fn bytes_written(&self) -> Result<u64, String> {
        fs::metadata(&self.path).map(|m| m.len()).map_err(|e| format!("cannot stat {}: {e}", self.path.display()))
    }

    pub fn row<T: Serialize>(&mut self, r: &T) -> Result<(), String> {
        self.w.serialize(r).map_err(|e| format!("cannot write {}: {e}", self.path.display()))
    }

    pub fn flush(&mut self) -> Result<(), String> {
        self.w.flush().map_err(|e| format!("cannot write {}: {e}", self.path.display()))
    }
}

/// One particle of a snapshot.
pub struct SnapshotParticle {
    pub id: u32,
    pub x: f32,
    pub y: f32,
    pub vx: f32,
    pub vy: f32,
    pub rho: f32,
    pub p: f32,
    pub kind: u32,
}

/// Writes `particles/NNNNNN.csv` (NNNNNN: the step) through a temporary file and a rename.
pub fn write_snapshot(dir: &Path, step: u64, particles: &[SnapshotParticle]) -> Result<PathBuf, String> {
    let path = dir.join(SNAPSHOT_DIR).join(format!("{step:06}.csv"));
    let tmp = path.with_extension("csv.tmp");
    let res = (|| -> io::Result<()> {
        let mut w = BufWriter::new(File::create(&tmp)?);
        writeln!(w, "id,x,y,vx,vy,rho,p,kind")?;
        for q in particles {
            let kind = if q.kind == crate::params::KIND_FLUID { "fluid" } else { "wall" };
            writeln!(w, "{},{},{},{},{},{},{},{}", q.id, q.x, q.y, q.vx, q.vy, q.rho, q.p, kind)?;
        }
        w.flush()?;
        drop(w);
        fs::rename(&tmp, &path)
    })();
    res.map_err(|e| format!("cannot write {}: {e}", path.display()))?;
    Ok(path)
}

/// Writes `summary.json` through a temporary file and a rename.
pub fn write_json<T: Serialize>(path: &Path, value: &T) -> Result<(), String> {
    let tmp = path.with_extension("json.tmp");
    let text = serde_json::to_string_pretty(value).map_err(|e| e.to_string())?;
    fs::write(&tmp, text + "\n")
        .and_then(|_| fs::rename(&tmp, path))
        .map_err(|e| format!("cannot write {}: {e}", path.display()))
}
