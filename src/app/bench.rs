//! `sloshsph bench`: particle-steps per second of each backend on the paper's tank refined by
//! factors k (spacing dx/k, h = 1.3 dx/k, the same fill, dt/k so the acoustic CFL is unchanged),
//! with per-pass times, a CSV and a log-log plot of time per step against particle count.

use crate::plot;
use serde::Serialize;
use sloshsph_case::{Case, LoadedCase, Resolved};
use sloshsph_facade::{BATCH_STEPS, BackendChoice, ProbeSteps};
use std::path::{Path, PathBuf};
use std::time::Instant;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BenchBackend {
    Cpu,
    Gpu,
}

pub struct BenchOptions {
    pub backends: Vec<BenchBackend>,
    pub factors: Vec<u32>,
    pub steps: u64,
    pub warmup: u64,
    pub out: PathBuf,
    pub adapter: Option<String>,
    pub workgroup: u32,
    /// Skip a CPU size whose estimated time exceeds this many seconds.
    pub cpu_limit_s: f64,
    /// Print and write the per-pass profile (`crate::profile`).
    pub profile: bool,
    /// The memory bandwidth the profile compares with, B/s (None: the host's, measured, for the
    /// CPU; none for a GPU).
    pub bandwidth: Option<f64>,
}

#[derive(Clone, Debug, Serialize)]
pub struct BenchRow {
    pub backend: String,
    pub device: String,
    pub factor: u32,
    pub spacing: f64,
    pub fluid: usize,
    pub wall: usize,
    pub particles: usize,
    pub steps: u64,
    pub wall_seconds: f64,
    pub particle_steps_per_second: f64,
    pub ns_per_particle_step: f64,
    pub mean_neighbours: f64,
    /// GPU memory per particle (`Solver::gpu_memory_bytes`); None for the CPU backend.
    pub gpu_bytes_per_particle: Option<f64>,
    /// Per-pass seconds per step, in the order of the scheme's recording (GPU: timestamp queries;
    /// CPU: wall-clock timers).
    #[serde(skip)]
    pub passes: Vec<(String, f64)>,
}

/// The paper case refined by `k`, gravity only (the lattice settles: particles move).
pub fn refined_case(base: &Case, k: u32, steps: u64) -> Result<Case, String> {
    let mut c = base.clone();
    c.particles.spacing = base.particles.spacing / k as f64;
    let dt = Resolved::of(base).dt / k as f64;
    c.time.dt = sloshsph_case::TimeStep::Fixed(dt);
    c.time.end = (steps as f64 + 0.5) * dt;
    c.time.settling = 0.0;
    c.time.gravity_ramp = 0.0;
    c.excitation.kind = sloshsph_case::ExcitationKind::None;
    c.validate().map_err(|(f, m)| format!("refined case k = {k}: {f}: {m}"))?;
    Ok(c)
}

fn run_one(case: &Case, which: BenchBackend, opts: &BenchOptions) -> Result<BenchRow, String> {
    let choice = match which {
        BenchBackend::Cpu => BackendChoice::Cpu,
        BenchBackend::Gpu => {
            BackendChoice::Gpu { adapter: opts.adapter.clone(), profile: true, workgroup: opts.workgroup }
        }
    };
    let mut sim = crate::cores::of(case).open(case, &choice, None)?;
    // The probes of the steps a run of this case reads, as `run` asks for them.
    sim.set_probe_steps(ProbeSteps::of_run(case));
    // Time the passes of the CPU backend too.
    sim.profile_on();
    let device = sim.describe();
    let mut probes = Vec::with_capacity(BATCH_STEPS);
    let mut done = 0;
    while done < opts.warmup {
        let n = (opts.warmup - done).min(BATCH_STEPS as u64);
        probes.clear();
        sim.compute_batch(n as usize, &mut probes).map_err(|e| e.to_string())?;
        done += n;
    }
    let t0 = Instant::now();
    let mut done = 0;
    while done < opts.steps {
        let n = (opts.steps - done).min(BATCH_STEPS as u64);
        probes.clear();
        sim.compute_batch(n as usize, &mut probes).map_err(|e| e.to_string())?;
        done += n;
    }
    let wall = t0.elapsed().as_secs_f64();
    let layout = sim.layout().clone();
    let n = layout.particles();
    let bytes = sim.gpu_memory_bytes();
    Ok(BenchRow {
        backend: match which {
            BenchBackend::Cpu => "cpu".into(),
            BenchBackend::Gpu => "gpu".into(),
        },
        device,
        factor: 0,
        spacing: case.particles.spacing,
        fluid: layout.n_fluid,
        wall: layout.n_wall,
        particles: n,
        steps: opts.steps,
        wall_seconds: wall,
        particle_steps_per_second: n as f64 * opts.steps as f64 / wall,
        ns_per_particle_step: wall / (n as f64 * opts.steps as f64) * 1e9,
        mean_neighbours: 0.0,
        gpu_bytes_per_particle: bytes.map(|b| b as f64 / n as f64),
        passes: sim.profile().unwrap_or_default(),
    })
}

/// Runs the benchmark; returns the rows (also written as CSV, with a plot beside it).
pub fn bench(base: &LoadedCase, opts: &BenchOptions) -> Result<Vec<BenchRow>, String> {
    let mut rows = Vec::new();
    for &which in &opts.backends {
        let mut last_rate: Option<f64> = None;
        for &k in &opts.factors {
            let case = refined_case(&base.case, k, opts.warmup + opts.steps)?;
            let setup_n = crate::cores::of(&case).layout(&case).particles();
            if which == BenchBackend::Cpu
                && let Some(rate) = last_rate
            {
                let est = setup_n as f64 * (opts.warmup + opts.steps) as f64 / rate;
                if est > opts.cpu_limit_s {
                    crate::note!(
                        "cpu k = {k}: {setup_n} particles skipped (estimated {est:.0} s > {:.0} s)",
                        opts.cpu_limit_s
                    );
                    break;
                }
            }
            crate::note!(
                "{} k = {k}: {setup_n} particles, {} + {} steps …",
                if which == BenchBackend::Cpu { "cpu" } else { "gpu" },
                opts.warmup,
                opts.steps
            );
            let mut row = run_one(&case, which, opts)?;
            row.factor = k;
            row.mean_neighbours = crate::cores::of(&case).mean_neighbours(&case);
            last_rate = Some(row.particle_steps_per_second);
            crate::note!(
                "  {:.3e} particle-steps/s, {:.1} ns per particle-step, {:.2} ms per step",
                row.particle_steps_per_second,
                row.ns_per_particle_step,
                1e3 * row.wall_seconds / row.steps as f64
            );
            rows.push(row);
        }
    }
    let costs = crate::cores::of(&base.case).pass_costs(&base.case);
    let names: Vec<&str> = costs.iter().map(|c| c.name).collect();
    write_csv(&opts.out, &rows, &names)?;
    write_plot(&opts.out.with_extension("svg"), &rows)?;
    if opts.profile {
        profile(base, opts, &rows)?;
    }
    Ok(rows)
}

/// The per-pass profile of every row: printed, and written beside the CSV as `.passes.csv`.
fn profile(base: &LoadedCase, opts: &BenchOptions, rows: &[BenchRow]) -> Result<(), String> {
    let host = rows.iter().any(|r| r.backend == "cpu" && opts.bandwidth.is_none()).then(crate::profile::host_bandwidth);
    let mut all = Vec::new();
    let mut bandwidths = Vec::new();
    for row in rows {
        let case = refined_case(&base.case, row.factor, opts.warmup + opts.steps)?;
        let times = crate::profile::RowTimes {
            backend: row.backend.clone(),
            device: row.device.clone(),
            factor: row.factor,
            particles: row.particles,
            passes: row.passes.clone(),
        };
        let passes = crate::profile::of_row(&times, &crate::cores::of(&case).pass_costs(&case));
        let bw = opts.bandwidth.or(if row.backend == "cpu" { host } else { None });
        match bw {
            Some(bw) => crate::console::out_text(&crate::profile::table(&times, &passes, bw)),
            None => {
                crate::say!("{} k = {}: give --bandwidth GB/s (the device's) for the fraction", row.backend, row.factor)
            }
        }
        bandwidths.push(bw.unwrap_or(f64::NAN));
        all.push((times, passes));
    }
    let path = opts.out.with_extension("passes.csv");
    crate::profile::write_csv(&path, &all, &bandwidths)?;
    crate::say!("wrote {}", path.display());
    Ok(())
}

fn write_csv(path: &Path, rows: &[BenchRow], pass_names: &[&str]) -> Result<(), String> {
    let mut w = csv::Writer::from_writer(Vec::new());
    let mut header: Vec<String> = [
        "backend",
        "device",
        "factor",
        "spacing",
        "fluid",
        "wall",
        "particles",
        "steps",
        "wall_seconds",
        "particle_steps_per_second",
        "ns_per_particle_step",
        "mean_neighbours",
        "gpu_bytes_per_particle",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    header.extend(pass_names.iter().map(|n| format!("{n}_us")));
    w.write_record(&header).map_err(|e| e.to_string())?;
    for r in rows {
        let mut rec = vec![
            r.backend.clone(),
            r.device.clone(),
            r.factor.to_string(),
            r.spacing.to_string(),
            r.fluid.to_string(),
            r.wall.to_string(),
            r.particles.to_string(),
            r.steps.to_string(),
            format!("{:.6}", r.wall_seconds),
            format!("{:.1}", r.particle_steps_per_second),
            format!("{:.3}", r.ns_per_particle_step),
            format!("{:.2}", r.mean_neighbours),
            r.gpu_bytes_per_particle.map(|b| format!("{b:.1}")).unwrap_or_default(),
        ];
        for &name in pass_names {
            let t =
                r.passes.iter().find(|(n, _)| n == name).map(|(_, t)| format!("{:.2}", t * 1e6)).unwrap_or_default();
            rec.push(t);
        }
        w.write_record(&rec).map_err(|e| e.to_string())?;
    }
    let bytes = w.into_inner().map_err(|e| e.to_string())?;
    // A new file, created exclusively and never through a link.
    crate::exclusive::write_new(path, &bytes)
}

fn write_plot(path: &Path, rows: &[BenchRow]) -> Result<(), String> {
    use plotters::prelude::*;
    if rows.is_empty() {
        return Ok(());
    }
    let xs: Vec<f64> = rows.iter().map(|r| r.particles as f64).collect();
    let ys: Vec<f64> = rows.iter().map(|r| r.wall_seconds / r.steps as f64).collect();
    let (x0, x1) = (xs.iter().cloned().fold(f64::MAX, f64::min) / 1.5, xs.iter().cloned().fold(0.0, f64::max) * 1.5);
    let (y0, y1) = (ys.iter().cloned().fold(f64::MAX, f64::min) / 2.0, ys.iter().cloned().fold(0.0, f64::max) * 2.0);
    plot::ensure_font();
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (800, 560)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let mut chart = ChartBuilder::on(&root)
            .caption("sloshsph: time per step against particle count", ("sans-serif", 22))
            .margin(16)
            .x_label_area_size(48)
            .y_label_area_size(72)
            // Ticks of our own: plotters' log ticks repeat labels and leave a range inside one decade
            // (two sizes) without any.
            .build_cartesian_2d(
                (x0..x1).log_scale().with_key_points(plot::log_ticks(x0, x1)),
                (y0..y1).log_scale().with_key_points(plot::log_ticks(y0, y1)),
            )
            .map_err(|e| e.to_string())?;
        let (xl, yl) = (plot::log_tick_label, plot::log_tick_label);
        chart
            .configure_mesh()
            .x_desc("particles")
            .y_desc("wall time per step (s)")
            .x_label_formatter(&|v| xl(*v))
            .y_label_formatter(&|v| yl(*v))
            .draw()
            .map_err(|e| e.to_string())?;
        for (name, color) in [("cpu", RED), ("gpu", BLUE)] {
            let pts: Vec<(f64, f64)> = rows
                .iter()
                .filter(|r| r.backend == name)
                .map(|r| (r.particles as f64, r.wall_seconds / r.steps as f64))
                .collect();
            if pts.is_empty() {
                continue;
            }
            let label = rows.iter().find(|r| r.backend == name).map(|r| r.device.clone()).unwrap_or_default();
            chart
                .draw_series(LineSeries::new(pts.clone(), color.stroke_width(2)))
                .map_err(|e| e.to_string())?
                .label(label)
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color));
            chart.draw_series(pts.iter().map(|&p| Circle::new(p, 4, color.filled()))).map_err(|e| e.to_string())?;
        }
        chart
            .configure_series_labels()
            .background_style(WHITE)
            .border_style(BLACK)
            .draw()
            .map_err(|e| e.to_string())?;
        root.present().map_err(|e| e.to_string())?;
    }
    crate::exclusive::write_new(path, svg.as_bytes())
}

/// The table printed at the end.
pub fn table(rows: &[BenchRow]) -> String {
    let mut s = String::from(
        "backend  k   particles  neighbours  steps   s/step      particle-steps/s  ns/particle-step  GPU B/particle\n",
    );
    for r in rows {
        s += &format!(
            "{:<7} {:>2} {:>11} {:>11.1} {:>6} {:>10.3e} {:>17.3e} {:>17.1} {:>15}\n",
            r.backend,
            r.factor,
            r.particles,
            r.mean_neighbours,
            r.steps,
            r.wall_seconds / r.steps as f64,
            r.particle_steps_per_second,
            r.ns_per_particle_step,
            r.gpu_bytes_per_particle.map(|b| format!("{b:.1}")).unwrap_or_else(|| "-".into())
        );
    }
    s
}
