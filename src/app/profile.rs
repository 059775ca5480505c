//! `bench --profile`: per pass of the step, the time it took, its dispatches a step, the bytes it
//! must move a particle (each array it binds streamed once: `SolverCore::pass_costs`), the
//! bandwidth that makes and its fraction of a stated memory bandwidth — so that a run on a new
//! device says at once which pass is far from its floor.

use sloshsph_facade::PassCost;
use std::fmt::Write as _;
use std::path::Path;

/// What the profile needs of a bench row (kept apart from `crate::bench`, which calls this
/// module).
#[derive(Clone, Debug)]
pub struct RowTimes {
    pub backend: String,
    pub device: String,
    pub factor: u32,
    pub particles: usize,
    /// Per pass, seconds a step, in the recording's order.
    pub passes: Vec<(String, f64)>,
}

/// One pass of one bench row.
#[derive(Clone, Debug, PartialEq)]
pub struct PassProfile {
    pub name: String,
    pub seconds_per_step: f64,
    pub dispatches: u32,
    pub bytes_per_particle: f64,
    /// The floor's bytes over the pass's time, B/s.
    pub bytes_per_second: f64,
}

/// The passes of a row, in the order of the costs (the recording's).
pub fn of_row(row: &RowTimes, costs: &[PassCost]) -> Vec<PassProfile> {
    costs
        .iter()
        .map(|c| {
            let s = row.passes.iter().find(|(n, _)| n == c.name).map_or(f64::NAN, |(_, s)| *s);
            PassProfile {
                name: c.name.to_string(),
                seconds_per_step: s,
                dispatches: c.dispatches,
                bytes_per_particle: c.bytes_per_particle,
                bytes_per_second: c.bytes_per_particle * row.particles as f64 / s,
            }
        })
        .collect()
}

/// The streaming bandwidth of this host's memory with the current thread pool, B/s: the best
/// of five runs of a triad a = b + s·c over three arrays of 64 MiB (reads of b and c, the write
/// of a; the read a write-allocate adds is not counted, as STREAM does not).
pub fn host_bandwidth() -> f64 {
    use rayon::prelude::*;
    let n = 16 << 20;
    let (b, c) = (vec![1.0f32; n], vec![2.0f32; n]);
    let mut a = vec![0.0f32; n];
    let mut best = f64::INFINITY;
    for _ in 0..5 {
        let t = std::time::Instant::now();
        a.par_chunks_mut(1 << 16).zip(b.par_chunks(1 << 16).zip(c.par_chunks(1 << 16))).for_each(|(a, (b, c))| {
            for ((x, y), z) in a.iter_mut().zip(b).zip(c) {
                *x = y + 3.0 * z;
            }
        });
        best = best.min(t.elapsed().as_secs_f64());
    }
    std::hint::black_box(&a);
    (3 * 4 * n) as f64 / best
}

/// The table printed for one row, against a memory bandwidth (B/s).
pub fn table(row: &RowTimes, passes: &[PassProfile], bandwidth: f64) -> String {
    let total: f64 = passes.iter().map(|p| p.seconds_per_step).filter(|s| s.is_finite()).sum();
    let mut s = format!(
        "{} k = {}, {} particles ({}): per pass, against {:.1} GB/s\n  {:<18} {:>10} {:>6} {:>10} {:>10} {:>8} {:>7}\n",
        row.backend,
        row.factor,
        row.particles,
        row.device,
        bandwidth / 1e9,
        "pass",
        "µs/step",
        "share",
        "dispatch",
        "B/particle",
        "GB/s",
        "of bw"
    );
    for p in passes {
        let _ = writeln!(
            s,
            "  {:<18} {:>10.1} {:>5.1}% {:>10} {:>10.1} {:>8.2} {:>6.1}%",
            p.name,
            p.seconds_per_step * 1e6,
            100.0 * p.seconds_per_step / total,
            p.dispatches,
            p.bytes_per_particle,
            p.bytes_per_second / 1e9,
            100.0 * p.bytes_per_second / bandwidth
        );
    }
    let dispatches: u32 = passes.iter().map(|p| p.dispatches).sum();
    let _ = writeln!(s, "  {:<18} {:>10.1} {:>6} {:>10}", "total", total * 1e6, "", dispatches);
    s
}

/// Writes every row's passes as CSV (one line a pass of a row), a new file created exclusively
/// and never through a link (`crate::exclusive`).
pub fn write_csv(path: &Path, rows: &[(RowTimes, Vec<PassProfile>)], bandwidth: &[f64]) -> Result<(), String> {
    let mut w = csv::Writer::from_writer(Vec::new());
    let header = ["backend", "factor", "particles", "pass", "us_per_step", "dispatches", "bytes_per_particle"];
    let mut header: Vec<&str> = header.to_vec();
    header.extend(["gb_per_s", "bandwidth_gb_per_s", "fraction_of_bandwidth"]);
    w.write_record(&header).map_err(|e| e.to_string())?;
    for ((row, passes), &bw) in rows.iter().zip(bandwidth) {
        for p in passes {
            w.write_record([
                row.backend.clone(),
                row.factor.to_string(),
                row.particles.to_string(),
                p.name.clone(),
                format!("{:.2}", p.seconds_per_step * 1e6),
                p.dispatches.to_string(),
                format!("{:.1}", p.bytes_per_particle),
                format!("{:.3}", p.bytes_per_second / 1e9),
                format!("{:.1}", bw / 1e9),
                format!("{:.4}", p.bytes_per_second / bw),
            ])
            .map_err(|e| e.to_string())?;
        }
    }
    let bytes = w.into_inner().map_err(|e| e.to_string())?;
    crate::exclusive::write_new(path, &bytes)
}
