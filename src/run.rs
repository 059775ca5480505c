//! `sloshsph run`: a case from start to end with every output of the README.

use crate::case::LoadedCase;
use crate::output::{self, CsvOut, SnapshotParticle, TimeseriesRow, WallPressureRow};
use crate::probes::{Surface, TimeWindow};
use crate::simulation::{BackendChoice, GPU_BATCH, Simulation};
use crate::theory::Side;
use serde::Serialize;
use std::collections::VecDeque;
use std::path::{Path, PathBuf};
use std::time::Instant;

pub struct RunOptions {
    pub out_dir: PathBuf,
    pub force: bool,
    pub quiet: bool,
    pub threads: usize,
    pub backend: BackendChoice,
}

/// What `summary.json` holds.
#[derive(Serialize)]
pub struct Summary {
    pub case_file: String,
    pub overrides: Vec<String>,
    pub case: crate::case::Case,
    pub backend: String,
    pub backend_note: Option<String>,
    pub threads: usize,
    pub resolved: Resolved,
    pub counts: Counts,
    pub steps_planned: u64,
    pub steps_done: u64,
    pub t_end: f64,
    pub wall_seconds: f64,
    pub particle_steps_per_second: f64,
    pub status: String,
    pub message: Option<String>,
    /// Seconds per step of each GPU pass (`--profile`), from timestamp queries.
    pub profile: Option<Vec<(String, f64)>>,
}

#[derive(Serialize)]
pub struct Resolved {
    pub h: f64,
    pub support_radius: f64,
    pub dt: f64,
    pub acoustic_speed: f64,
    pub acoustic_cfl: f64,
    pub artificial_sound_speed: f64,
    pub particle_mass: f64,
    pub grid_cells: [u32; 2],
    pub grid_cell_size: f64,
    pub housner_convective_omega: f64,
}

#[derive(Serialize)]
pub struct Counts {
    pub fluid: usize,
    pub wall: usize,
    pub total: usize,
}

/// An output step waiting for the later half of its time window.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
struct Pending {
    step: u64,
    t: f64,
    a_x: f64,
    surface: Surface,
    kinetic_energy: f64,
}

/// Why `run_case` stopped without a summary.
#[derive(Debug)]
pub enum RunError {
    /// The output directory was refused (non-empty without --force, or not usable): bad input.
    OutputDir(String),
    /// Writing an output failed.
    Io(String),
    /// The chosen backend could not start (no adapter, a missing limit).
    Backend(String),
}

impl std::fmt::Display for RunError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            RunError::OutputDir(m) | RunError::Io(m) => f.write_str(m),
            RunError::Backend(m) => write!(f, "{m}. The CPU backend runs everywhere: --backend cpu"),
        }
    }
}

impl From<String> for RunError {
    fn from(m: String) -> Self {
        RunError::Io(m)
    }
}

/// Set by Ctrl-C / SIGTERM: the run writes a checkpoint after the current batch and stops.
pub static STOP: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

/// Runs the case; returns the summary (also written). A run that fails midway (a particle
/// leaves the domain) returns its summary with status "failed" and keeps all it recorded.
pub fn run_case(loaded: &LoadedCase, opts: &RunOptions) -> Result<Summary, RunError> {
    drive(loaded, opts, None)
}

/// Continues the run in `opts.out_dir` from its `checkpoint.bin`. Without `overrides` the
/// resumed run is bit-identical to an uninterrupted one; overrides of `scheme.*` and `time.end`
/// change the case from there on (e.g. the clamp or more artificial viscosity after a blow-up).
/// Anything else would change the particles or the meaning of the kept probe history.
pub fn resume_run(opts: &RunOptions, overrides: &[String]) -> Result<Summary, RunError> {
    let (mut header, state) =
        crate::checkpoint::read(&opts.out_dir.join(crate::checkpoint::FILE)).map_err(RunError::OutputDir)?;
    for o in overrides {
        let key = o.split('=').next().unwrap_or("").trim();
        if !(key.starts_with("scheme.") || key == "time.end") {
            return Err(RunError::OutputDir(format!(
                "--set {o}: on --resume only scheme.* and time.end may change (the particles and the probe history are kept)"
            )));
        }
    }
    let mut loaded = LoadedCase {
        case: header.case.clone(),
        file: header.case_file.clone(),
        text: String::new(),
        overrides: header.overrides.clone(),
    };
    if !overrides.is_empty() {
        let text = toml::to_string(&header.case).map_err(|e| RunError::OutputDir(format!("checkpoint case: {e}")))?;
        let name = format!("{} (from the checkpoint)", header.case_file);
        let changed =
            crate::case::Case::from_text(&name, &text, overrides).map_err(|e| RunError::OutputDir(e.to_string()))?;
        loaded.case = changed.case.clone();
        loaded.overrides.extend(overrides.iter().cloned());
        header.case = changed.case;
    }
    drive(&loaded, opts, Some((header, state)))
}

fn drive(
    loaded: &LoadedCase,
    opts: &RunOptions,
    resume: Option<(crate::checkpoint::Header, crate::backend::BoundaryState)>,
) -> Result<Summary, RunError> {
    let case = &loaded.case;
    let mut sim =
        Simulation::start(case, &opts.backend, resume.as_ref().map(|(h, s)| (s, h.step))).map_err(RunError::Backend)?;
    if resume.is_none() {
        output::prepare_dir(&opts.out_dir, opts.force).map_err(RunError::OutputDir)?;
    }
    let say = |s: String| {
        if !opts.quiet {
            eprintln!("{s}");
        }
    };
    let p = sim.params;
    let grid = p.grid();
    let resolved = Resolved {
        h: case.h(),
        support_radius: 2.0 * case.h(),
        dt: case.dt(),
        acoustic_speed: case.acoustic_speed(),
        acoustic_cfl: case.acoustic_cfl(),
        artificial_sound_speed: p.c_pi as f64,
        particle_mass: p.mass as f64,
        grid_cells: [grid.nx, grid.ny],
        grid_cell_size: grid.cell as f64,
        housner_convective_omega: sim.housner.convective_omega2().sqrt(),
    };
    let steps = case.steps();
    say(format!(
        "case {} ({}): {} fluid + {} wall = {} particles, h = {:.4} m, dt = {:.3e} s, {} steps, acoustic CFL c0·dt/h = {:.3} (c0 = {:.2} m/s), backend {}",
        case.name,
        loaded.file,
        sim.n_fluid,
        sim.n_wall,
        sim.n_fluid + sim.n_wall,
        case.h(),
        case.dt(),
        steps,
        resolved.acoustic_cfl,
        resolved.acoustic_speed,
        sim.backend.describe()
    ));
    if let Some(note) = &sim.backend_note {
        say(note.clone());
    }

    let (mut ts, mut wp) = match &resume {
        None => (
            CsvOut::create(opts.out_dir.join("timeseries.csv"))?,
            CsvOut::create(opts.out_dir.join("wall_pressure.csv"))?,
        ),
        Some((h, _)) => (
            CsvOut::append(opts.out_dir.join("timeseries.csv"), h.timeseries_len)?,
            CsvOut::append(opts.out_dir.join("wall_pressure.csv"), h.wall_pressure_len)?,
        ),
    };
    let every = case.output_every();
    let snap_every = case.snapshot_every();
    let ck_every = case.output.checkpoint_every;
    let (mut window, mut pending, mut vtk_index, mut n) = match resume {
        None => (TimeWindow::new(case.output.time_window), VecDeque::new(), Vec::new(), 0u64),
        Some((h, _)) => {
            let pending: Vec<Pending> =
                serde_json::from_value(h.pending).map_err(|e| RunError::OutputDir(format!("checkpoint: {e}")))?;
            (TimeWindow::from_samples(case.output.time_window, h.window), pending.into(), h.vtk_index, h.step)
        }
    };
    // The rate in summary.json counts only the steps this process ran (a resumed run starts at n).
    let first_step = n;
    let mut interrupted = false;
    let dx = case.particles.spacing;
    let n_left = sim.wall_probes.left.len();
    let n_right = sim.wall_probes.right.len();
    let wall_y: Vec<f64> = sim
        .wall_probes
        .left
        .iter()
        .chain(&sim.wall_probes.right)
        .map(|&i| sim.initial_pos[i as usize][1] as f64)
        .collect();
    let mass = sim.fluid_mass();
    let started = Instant::now();
    let mut last_report = Instant::now();
    let progress = Progress::new(opts.quiet, steps, case.time.end);
    let mut failure: Option<String> = None;

    let emit =
        |pd: &Pending, window: &TimeWindow, ts: &mut CsvOut, wp: &mut CsvOut, sim: &Simulation| -> Result<(), String> {
            let pw = window.mean(pd.step);
            let load = |r: std::ops::Range<usize>| pw[r].iter().sum::<f64>() * dx;
            let hs = &sim.housner;
            let slope = pd.surface.slope;
            ts.row(&TimeseriesRow {
                step: pd.step,
                t: pd.t,
                a_x: pd.a_x,
                eta_left: pd.surface.eta_left,
                eta_right: pd.surface.eta_right,
                theta: slope,
                front: pd.surface.front,
                force_left: load(0..n_left),
                force_right: load(n_left..n_left + n_right),
                force_roof: load(n_left + n_right..pw.len()),
                housner_force_left: hs.wall_force(pd.a_x, slope, Side::Left),
                housner_force_right: hs.wall_force(pd.a_x, slope, Side::Right),
                kinetic_energy: pd.kinetic_energy,
                mass,
            })?;
            for (k, &y) in wall_y.iter().enumerate() {
                let side = if k < n_left { Side::Left } else { Side::Right };
                let xc = side.sign() * hs.half_width;
                wp.row(&WallPressureRow {
                    step: pd.step,
                    t: pd.t,
                    wall: if k < n_left { "left" } else { "right" },
                    y,
                    p: pw[k],
                    p_housner: hs.total(pd.a_x, slope, xc, y),
                })?;
            }
            ts.flush()?;
            wp.flush()
        };

    let mut batch = Vec::with_capacity(GPU_BATCH);
    while n < steps {
        // A batch ends at the next snapshot step, so that its state can be read.
        let mut end = steps.min(n + GPU_BATCH as u64);
        if let Some(k) = snap_every {
            let next = n.div_ceil(k) * k;
            if next < end {
                end = next + 1;
            }
        }
        // … and at the next checkpoint step.
        if let Some(k) = n.checked_div(ck_every) {
            end = end.min((k + 1) * ck_every);
        }
        // The state at the start of each batch is kept (on the host), so that a blow-up inside
        // the batch can leave the last good state behind as the checkpoint.
        let state = match boundary_state(&mut sim, n) {
            Ok(s) => s,
            Err(m) => {
                failure = Some(m);
                break;
            }
        };
        let last_good = (state, checkpoint_header(loaded, n, &window, &pending, &vtk_index, &mut ts, &mut wp)?);
        batch.clear();
        let res = sim.compute_batch((end - n) as usize, &mut batch);
        for (i, probes) in batch.iter().enumerate() {
            let step = n + i as u64;
            window.push(step, probes);
            if step.is_multiple_of(every) {
                pending.push_back(Pending {
                    step,
                    t: sim.time_of(step),
                    a_x: sim.body_x(step),
                    surface: sim.columns.surface(&probes.column_top),
                    kinetic_energy: probes.kinetic_energy,
                });
            }
            while pending.front().is_some_and(|pd| window.ready(pd.step, step)) {
                let pd = pending.pop_front().expect("just checked");
                emit(&pd, &window, &mut ts, &mut wp, &sim)?;
            }
        }
        if let Err(e) = res {
            let (state, header) = last_good;
            crate::checkpoint::write(&opts.out_dir.join(crate::checkpoint::FILE), &header, &state)?;
            failure = Some(format!(
                "{e}. The last good state (step {}, t = {:.4} s) is in {}: `sloshsph run --resume {} --set KEY=VALUE` continues from it with a changed case",
                header.step,
                sim.time_of(header.step),
                opts.out_dir.join(crate::checkpoint::FILE).display(),
                opts.out_dir.display()
            ));
            break;
        }
        let last = end - 1;
        if snap_every.is_some_and(|k| last.is_multiple_of(k)) {
            write_snapshot(&mut sim, &opts.out_dir, last, &mut vtk_index)?;
        }
        n = end;
        progress.update(n, sim.time_of(n), &started, &mut last_report);
        let stop = STOP.load(std::sync::atomic::Ordering::SeqCst);
        if (ck_every > 0 && n.is_multiple_of(ck_every) && n < steps) || (stop && n < steps) {
            let state = match boundary_state(&mut sim, n) {
                Ok(s) => s,
                Err(m) => {
                    failure = Some(m);
                    break;
                }
            };
            let header = checkpoint_header(loaded, n, &window, &pending, &vtk_index, &mut ts, &mut wp)?;
            crate::checkpoint::write(&opts.out_dir.join(crate::checkpoint::FILE), &header, &state)?;
            if stop {
                interrupted = true;
                say(format!(
                    "interrupted at step {n} (t = {:.4} s): checkpoint written; continue with --resume {}",
                    sim.time_of(n),
                    opts.out_dir.display()
                ));
                break;
            }
        }
    }
    progress.finish();
    // The last output steps get the part of their window that exists (not when interrupted:
    // the resumed run emits them with their full windows).
    while !interrupted && let Some(pd) = pending.pop_front() {
        emit(&pd, &window, &mut ts, &mut wp, &sim)?;
    }
    let wall = started.elapsed().as_secs_f64();
    let summary = Summary {
        case_file: loaded.file.clone(),
        overrides: loaded.overrides.clone(),
        case: case.clone(),
        backend: sim.backend.describe(),
        backend_note: sim.backend_note.clone(),
        threads: opts.threads,
        resolved,
        counts: Counts { fluid: sim.n_fluid, wall: sim.n_wall, total: sim.n_fluid + sim.n_wall },
        steps_planned: steps,
        steps_done: sim.step,
        t_end: sim.time_of(sim.step),
        wall_seconds: wall,
        particle_steps_per_second: ((sim.step - first_step) as f64 * (sim.n_fluid + sim.n_wall) as f64)
            / wall.max(1e-9),
        status: if failure.is_some() {
            "failed".into()
        } else if interrupted {
            "interrupted".into()
        } else {
            "completed".into()
        },
        message: failure,
        profile: sim.backend.profile(),
    };
    output::write_json(&opts.out_dir.join("summary.json"), &summary)?;
    if let Some(prof) = &summary.profile {
        let total: f64 = prof.iter().map(|(_, t)| t).sum();
        say("GPU time per step by pass (timestamp queries, last step of each batch):".into());
        for (name, t) in prof {
            say(format!("  {name:<20} {:9.1} µs  {:5.1} %", t * 1e6, 100.0 * t / total.max(1e-30)));
        }
        say(format!("  {:<20} {:9.1} µs", "total", total * 1e6));
    }
    say(format!(
        "{} {} steps in {:.1} s ({:.2e} particle-steps/s); outputs in {}",
        summary.status,
        summary.steps_done,
        wall,
        summary.particle_steps_per_second,
        opts.out_dir.display()
    ));
    Ok(summary)
}

fn write_snapshot(
    sim: &mut Simulation,
    dir: &Path,
    step: u64,
    vtk_index: &mut Vec<(f64, String, String)>,
) -> Result<(), String> {
    let s = sim.snapshot()?;
    let parts: Vec<SnapshotParticle> = (0..s.pos.len())
        .map(|i| SnapshotParticle {
            id: i as u32,
            x: s.pos[i][0],
            y: s.pos[i][1],
            vx: s.vel[i][0],
            vy: s.vel[i][1],
            rho: s.rho[i],
            p: s.p[i],
            kind: s.kind[i],
        })
        .collect();
    output::write_snapshot(dir, step, &parts)?;
    if sim.case.output.vtk {
        for (kind, name) in [(crate::params::KIND_FLUID, "fluid"), (crate::params::KIND_WALL, "walls")] {
            let idx: Vec<usize> = (0..s.pos.len()).filter(|&i| s.kind[i] == kind).collect();
            let pos: Vec<[f32; 2]> = idx.iter().map(|&i| s.pos[i]).collect();
            let vel: Vec<[f32; 2]> = idx.iter().map(|&i| s.vel[i]).collect();
            let rho: Vec<f32> = idx.iter().map(|&i| s.rho[i]).collect();
            let p: Vec<f32> = idx.iter().map(|&i| s.p[i]).collect();
            let id: Vec<u32> = idx.iter().map(|&i| i as u32).collect();
            let text = crate::vtk::vtu(&crate::vtk::VtuPoints { pos: &pos, vel: &vel, rho: &rho, p: &p, id: &id });
            crate::vtk::write_atomic(&dir.join(output::SNAPSHOT_DIR).join(format!("{name}_{step:06}.vtu")), &text)?;
        }
        let t = sim.time_of(step);
        vtk_index.push((
            t,
            format!("{}/fluid_{step:06}.vtu", output::SNAPSHOT_DIR),
            format!("{}/walls_{step:06}.vtu", output::SNAPSHOT_DIR),
        ));
        let fluid: Vec<(f64, String)> = vtk_index.iter().map(|(t, f, _)| (*t, f.clone())).collect();
        let walls: Vec<(f64, String)> = vtk_index.iter().map(|(t, _, w)| (*t, w.clone())).collect();
        crate::vtk::write_atomic(&dir.join("fluid.pvd"), &crate::vtk::pvd(&fluid))?;
        crate::vtk::write_atomic(&dir.join("walls.pvd"), &crate::vtk::pvd(&walls))?;
    }
    Ok(())
}

/// Progress: a bar with simulated time, steps per second and ETA on a terminal; a plain line
/// every few seconds otherwise (CI logs); nothing with --quiet.
enum Progress {
    Quiet,
    Bar(indicatif::ProgressBar),
    Lines { steps: u64 },
}

impl Progress {
    fn new(quiet: bool, steps: u64, t_end: f64) -> Self {
        use std::io::IsTerminal;
        if quiet {
            Progress::Quiet
        } else if std::io::stderr().is_terminal() {
            let bar = indicatif::ProgressBar::new(steps);
            let style = indicatif::ProgressStyle::with_template("{bar:40.cyan/blue} {percent:>3}%  {msg}  ETA {eta}")
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar());
            bar.set_style(style);
            bar.set_message(format!("t = 0.000/{t_end} s"));
            Progress::Bar(bar)
        } else {
            Progress::Lines { steps }
        }
    }

    fn update(&self, n: u64, t: f64, started: &Instant, last: &mut Instant) {
        match self {
            Progress::Quiet => {}
            Progress::Bar(bar) => {
                bar.set_position(n);
                let rate = n as f64 / started.elapsed().as_secs_f64().max(1e-9);
                bar.set_message(format!("t = {t:.3} s  {rate:.0} steps/s"));
            }
            Progress::Lines { steps } => {
                if last.elapsed().as_secs_f64() > 2.0 || n == *steps {
                    *last = Instant::now();
                    let rate = n as f64 / started.elapsed().as_secs_f64();
                    eprintln!(
                        "  t = {t:7.3} s  step {n:>8}/{steps}  {:5.1}%  {rate:8.0} steps/s  ETA {:6.1} s",
                        100.0 * n as f64 / *steps as f64,
                        (*steps - n) as f64 / rate
                    );
                }
            }
        }
    }

    fn finish(&self) {
        if let Progress::Bar(bar) = self {
            bar.finish_and_clear();
        }
    }
}

/// The checkpoint header of the run at step boundary `step`; flushes the CSV files so that their
/// recorded lengths hold every row written so far.
fn checkpoint_header(
    loaded: &LoadedCase,
    step: u64,
    window: &TimeWindow,
    pending: &VecDeque<Pending>,
    vtk_index: &[(f64, String, String)],
    ts: &mut CsvOut,
    wp: &mut CsvOut,
) -> Result<crate::checkpoint::Header, String> {
    ts.flush()?;
    wp.flush()?;
    Ok(crate::checkpoint::Header {
        version: crate::checkpoint::VERSION,
        case_file: loaded.file.clone(),
        overrides: loaded.overrides.clone(),
        case: loaded.case.clone(),
        step,
        window: window.samples(),
        pending: serde_json::to_value(pending.iter().collect::<Vec<_>>()).map_err(|e| e.to_string())?,
        vtk_index: vtk_index.to_vec(),
        timeseries_len: ts.bytes_written()?,
        wall_pressure_len: wp.bytes_written()?,
    })
}

/// Advances the pending step and reads the state at that boundary; a device failure comes back
/// as the run's failure message.
fn boundary_state(sim: &mut Simulation, step: u64) -> Result<crate::backend::BoundaryState, String> {
    sim.backend.advance_pending().and_then(|_| sim.backend.boundary_state()).map_err(|e| device_failure(sim, step, e))
}

/// The message of a device that failed between steps (reading the state back).
fn device_failure(sim: &Simulation, step: u64, detail: String) -> String {
    crate::simulation::StepError {
        step,
        t: sim.time_of(step),
        fault: crate::cpu::Fault::Device,
        acoustic_cfl: sim.case.acoustic_cfl(),
        detail: Some(detail),
    }
    .to_string()
}
