//! `sloshsph run`: a case from start to end with every output of docs/outputs.md.

use crate::exit::RunError;
use crate::measures::{Columns, TimeWindow};
use crate::output::Pending;
use crate::output::{self, CsvOut, GaugeRow, SnapshotParticle, TimeseriesRow, WallPressureRow};
use crate::run_dir::RunDir;
use crate::theory::{Housner, Side};
use serde::Serialize;
use sloshsph_case::LoadedCase;
use sloshsph_case::numbers::{derived, excerpt};
use sloshsph_facade::wall_loads::{self, BaseLoads, Component};
use sloshsph_facade::{
    BATCH_STEPS, BackendChoice, Fault, ProbeSteps, Restore, Solver, StateBytes, StepError, StepProbes,
};
use std::collections::VecDeque;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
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
    pub case: sloshsph_case::Case,
    pub backend: String,
    pub backend_note: Option<String>,
    pub threads: usize,
    pub resolved: ResolvedSummary,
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
    /// Peak wave heights, wall loads, base shear and overturning moments, with the two-mass model
    /// and linear theory beside them (`crate::design`; docs/outputs.md).
    pub design: Option<crate::design::Design>,
}

/// The resolved parameters `summary.json` states.
#[derive(Serialize, Clone, Copy)]
pub struct ResolvedSummary {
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

/// Set by the first Ctrl-C / SIGTERM: the run writes a checkpoint after the current batch and
/// stops. (A second signal exits at once: `main`.)
pub static STOP: AtomicBool = AtomicBool::new(false);

/// Runs the case; returns the summary (also written). A run that fails midway (a particle
/// leaves the domain) returns its summary with status "failed" and keeps all it recorded.
pub fn run_case(loaded: &LoadedCase, opts: &RunOptions) -> Result<Summary, RunError> {
    let record_hash = crate::resume::record_hash(&loaded.case).map_err(RunError::BadInput)?;
    let sim = start_simulation(loaded, opts, None)?;
    let inputs = crate::inputs::of_case(loaded);
    let mut dir = RunDir::create(&opts.out_dir, crate::run_dir::Kind::Run, opts.force, &inputs)?;
    dir.subdir(crate::output::SNAPSHOT_DIR)?;
    let ts = CsvOut::create(dir.claim("timeseries.csv")?)?;
    let wp = CsvOut::create(dir.claim("wall_pressure.csv")?)?;
    let gs = CsvOut::create(dir.claim("gauges.csv")?)?;
    let history = History {
        window: TimeWindow::new(loaded.case.output.time_window),
        pending: VecDeque::new(),
        vtk_index: Vec::new(),
    };
    Run::new(loaded, opts, sim, dir, [ts, wp, gs], history, record_hash).go(0)
}

/// Continues the run in `opts.out_dir` from its `checkpoint.bin`. Without `overrides` the
/// resumed run is bit-identical to an uninterrupted one; overrides of `scheme.*` and `time.end`
/// change the case from there on (e.g. the clamp or more artificial viscosity after a blow-up).
/// Everything is validated (`crate::resume`) before a file is touched.
pub fn resume_run(opts: &RunOptions, overrides: &[String]) -> Result<Summary, RunError> {
    let plan = crate::resume::plan(&opts.out_dir, overrides)?;
    let h = &plan.header;
    let sim = start_simulation(&plan.loaded, opts, Some(Restore { state: &plan.state, step: h.step }))?;
    let mut dir = plan.dir;
    // Snapshots go into a real particles/ (a link or a file there is refused, exit 2).
    dir.subdir(crate::output::SNAPSHOT_DIR)?;
    // From here on files change: the stale summary goes, the CSVs are cut to the checkpoint.
    let summary = opts.out_dir.join("summary.json");
    if dir.wrote("summary.json") && summary.exists() {
        std::fs::remove_file(&summary)
            .map_err(|e| RunError::Io(format!("cannot remove {}: {e}", summary.display())))?;
    }
    let ts = CsvOut::append(dir.claim("timeseries.csv")?, h.timeseries_len, h.timeseries_hash)?;
    let wp = CsvOut::append(dir.claim("wall_pressure.csv")?, h.wall_pressure_len, h.wall_pressure_hash)?;
    let gs = CsvOut::append(dir.claim("gauges.csv")?, h.gauges_len, h.gauges_hash)?;
    let history = History {
        window: TimeWindow::from_samples(plan.loaded.case.output.time_window, h.window.clone()),
        pending: plan.pending.into(),
        vtk_index: h.vtk_index.clone(),
    };
    let (step, record_hash) = (h.step, h.record_hash);
    Run::new(&plan.loaded, opts, sim, dir, [ts, wp, gs], history, record_hash).go(step)
}

/// Sets the case up on its backend: a failure here is the backend's (the case and the
/// checkpoint were checked before); a case without fluid is refused.
fn start_simulation(
    loaded: &LoadedCase,
    opts: &RunOptions,
    restore: Option<Restore<'_>>,
) -> Result<Box<dyn Solver>, RunError> {
    sloshsph_case::excitation::Forcing::from_case(&loaded.case).map_err(|e| RunError::BadInput(e.to_string()))?;
    let sim = crate::cores::of(&loaded.case).open(&loaded.case, &opts.backend, restore).map_err(RunError::Backend)?;
    if sim.layout().n_fluid == 0 {
        return Err(RunError::BadInput(format!(
            "{}: the case sets up no fluid particle (do the baffles or blocks cover the whole fill?)",
            loaded.file
        )));
    }
    Ok(sim)
}

/// The probe history a checkpoint keeps: time window, rows waiting for it, the VTK index.
struct History {
    window: TimeWindow,
    pending: VecDeque<Pending>,
    vtk_index: Vec<(f64, String, String)>,
}

/// How the step loop ended.
enum Outcome {
    Completed,
    Interrupted,
    Failed(String),
}

/// A run in progress: the simulation, its directory and outputs, and the probe history.
struct Run<'a> {
    loaded: &'a LoadedCase,
    opts: &'a RunOptions,
    sim: Box<dyn Solver>,
    /// The surface columns and Housner's model of the tank, for the time series.
    columns: Columns,
    housner: Housner,
    dir: RunDir,
    ts: CsvOut,
    wp: CsvOut,
    gs: CsvOut,
    history: History,
    record_hash: Option<u64>,
    resolved: ResolvedSummary,
    /// Wall probes: how many on the left and right wall, and their heights.
    n_left: usize,
    n_right: usize,
    wall_y: Vec<f64>,
    /// The start of the current batch, kept so that a failure can leave it as the checkpoint.
    last_good: Option<(StateBytes, crate::checkpoint::Header)>,
    /// The step this process started from (a resumed run's rate counts only its own steps).
    first_step: u64,
    /// Why `auto` took the backend it took.
    backend_note: Option<String>,
    /// The steps whose probes the outputs read.
    probe_steps: ProbeSteps,
}

impl<'a> Run<'a> {
    fn new(
        loaded: &'a LoadedCase,
        opts: &'a RunOptions,
        sim: Box<dyn Solver>,
        dir: RunDir,
        [ts, wp, gs]: [CsvOut; 3],
        history: History,
        record_hash: Option<u64>,
    ) -> Self {
        let (case, r) = (&loaded.case, &loaded.resolved());
        let mut sim = sim;
        let probe_steps = ProbeSteps::of_run(case);
        sim.set_probe_steps(probe_steps);
        let housner = Housner::of(case);
        let layout = sim.layout();
        let resolved = ResolvedSummary {
            h: r.h,
            support_radius: 2.0 * r.h,
            dt: r.dt,
            acoustic_speed: r.acoustic_speed,
            acoustic_cfl: r.acoustic_cfl,
            // As the solver holds it (single precision).
            artificial_sound_speed: r.artificial_sound_speed as f32 as f64,
            particle_mass: layout.particle_mass,
            grid_cells: [layout.grid_cells[0], layout.grid_cells[1]],
            grid_cell_size: layout.grid_cell,
            housner_convective_omega: housner.convective_omega2().sqrt(),
        };
        let (n_left, n_right, wall_y) = (layout.n_left, layout.n_right, layout.wall_y.clone());
        Run {
            loaded,
            opts,
            columns: Columns::new(case, r.columns),
            housner,
            sim,
            dir,
            ts,
            wp,
            gs,
            history,
            record_hash,
            resolved,
            n_left,
            n_right,
            wall_y,
            last_good: None,
            first_step: 0,
            backend_note: None,
            probe_steps,
        }
    }

    fn say(&self, s: String) {
        if !self.opts.quiet {
            crate::note!("{s}");
        }
    }

    /// Runs from step `n` to the end and writes the summary.
    fn go(mut self, n: u64) -> Result<Summary, RunError> {
        self.first_step = n;
        self.backend_note = self.sim.note().map(crate::auto_note::note);
        let (case, r, layout) = (&self.loaded.case, &self.loaded.resolved(), self.sim.layout());
        self.say(format!(
            "case {} ({}): {} fluid + {} wall = {} particles, h = {} m, dt = {} s, {} steps, acoustic CFL c0·dt/h = {} (c0 = {} m/s), backend {}",
            excerpt(&case.name),
            self.loaded.file,
            layout.n_fluid,
            layout.n_wall,
            layout.particles(),
            derived(r.h),
            derived(r.dt),
            r.steps,
            derived(self.resolved.acoustic_cfl),
            derived(self.resolved.acoustic_speed),
            self.sim.describe()
        ));
        if let Some(note) = &self.backend_note {
            self.say(note.clone());
        }
        let per_particle = crate::cores::of(case).state_bytes_per_particle(case.scheme.kind) as u64;
        let reserve =
            crate::reserve::needed(self.loaded, layout.particles() as u64, layout.watched() as u64, per_particle);
        crate::reserve::make(&mut self.dir, reserve).map_err(RunError::Io)?;
        let started = Instant::now();
        let outcome = self.steps(n, &started).and_then(|o| self.finish_rows(o));
        match outcome {
            Ok(o) => self.summary(o, &started),
            Err(e) => Err(self.abandon(e, &started)),
        }
    }

    /// The last output steps get the part of their window that exists (not when interrupted:
    /// the resumed run emits them with their full windows); a completed run's checkpoint goes.
    fn finish_rows(&mut self, o: Outcome) -> Result<Outcome, RunError> {
        if !matches!(o, Outcome::Interrupted) {
            while let Some(pd) = self.history.pending.pop_front() {
                self.emit(&pd)?;
            }
        }
        if matches!(o, Outcome::Completed) {
            self.dir.remove(crate::checkpoint::FILE)?;
        }
        Ok(o)
    }

    /// After a write failed: the CSVs are cut back to their last whole row, the reserve is
    /// freed, the state at the start of the batch is left as the checkpoint and the summary says
    /// why and how to go on (each best effort: the disk may still be full).
    fn abandon(mut self, e: RunError, started: &Instant) -> RunError {
        self.ts.abandon();
        self.wp.abandon();
        self.gs.abandon();
        crate::reserve::release(&mut self.dir);
        let saved = match self.last_good.take() {
            Some((state, header)) => self
                .dir
                .claim(crate::checkpoint::FILE)
                .map_err(|e| e.to_string())
                .and_then(|path| crate::checkpoint::write(&path, &header, &state))
                .map(|()| header.step),
            None => Err("no step was computed".into()),
        };
        let out = self.opts.out_dir.display();
        let first = match e {
            RunError::Io(_) => "free space (or raise the file-size limit)",
            _ => "move what is in the way",
        };
        let how = match saved {
            Ok(step) => format!(
                "{e}. The state of step {step} (t = {} s) is in checkpoint.bin: {first}, then `sloshsph run --resume {out}` continues from it",
                sloshsph_case::numbers::short(self.loaded.resolved().time_of(step))
            ),
            Err(why) => format!(
                "{e}. No checkpoint could be written ({why}): {first}, then run the case again with `--out {out} --force`"
            ),
        };
        let summary = self.make_summary(Outcome::Failed(how.clone()), started);
        if let Ok(path) = self.dir.claim("summary.json") {
            let _ = output::json_text(&summary).and_then(|t| crate::run_dir::write_atomic(&path, &t));
        }
        match e {
            RunError::Io(_) => RunError::Io(how),
            other => other,
        }
    }

    /// Steps per batch: GPU_BATCH on the GPU (one submission each); on the CPU at most about
    /// 2¹⁹ particle-steps, so that a batch of a large case stays short and Ctrl-C acts soon
    /// (the stop flag is read between batches). Depends on the case only, never on timing.
    fn batch_len(&self) -> u64 {
        let n = self.sim.layout().particles().max(1) as u64;
        if self.sim.is_cpu() { ((1u64 << 19) / n).clamp(1, BATCH_STEPS as u64) } else { BATCH_STEPS as u64 }
    }

    /// The step loop from step `n`.
    fn steps(&mut self, mut n: u64, started: &Instant) -> Result<Outcome, RunError> {
        let (case, r) = (&self.loaded.case, &self.loaded.resolved());
        let steps = r.steps;
        let progress = Progress::new(self.opts.quiet, self.first_step, steps, case.time.end);
        let mut last_report = Instant::now();
        let mut batch = Vec::with_capacity(BATCH_STEPS);
        // Steps 0 … steps − 1 advance the state; step `steps` is computed for its probes and
        // snapshot only: the state at time.end, the run's last row (its advance is never used).
        let outcome = loop {
            if n > steps {
                break Outcome::Completed;
            }
            let end = self.batch_end(n);
            // The state at the start of each batch is kept (on the host), so that a failure
            // inside the batch can leave the last good state behind as the checkpoint.
            let state = match step_state(self.sim.as_mut(), &self.loaded.resolved(), n) {
                Ok(s) => s,
                Err(m) => break Outcome::Failed(m),
            };
            let header = self.header(n)?;
            self.last_good = Some((state, header));
            batch.clear();
            let res = self.sim.compute_batch((end - n) as usize, &mut batch);
            self.record(n, &batch)?;
            if let Err(e) = res {
                break self.fail_from_last_good(e)?;
            }
            // Snapshots every snapshot interval, and at the run's last step whatever the interval
            // (so that the state at time.end is always there, also when it is not a multiple).
            let last = end - 1;
            if self.loaded.resolved().snapshot_every.is_some_and(|k| last.is_multiple_of(k) || last == steps) {
                self.write_snapshot(last)?;
            }
            n = end;
            progress.update(n.min(steps), r.time_of(n.min(steps)), started, &mut last_report);
            if let Some(o) = self.checkpoint_if_due(n, steps)? {
                break o;
            }
        };
        progress.finish();
        Ok(outcome)
    }

    /// The end of the batch from step `n`: at most `batch_len` steps, ending at the next
    /// snapshot step (so that its state can be read) and at the next checkpoint step; the last
    /// batch ends after step `steps`, the state at time.end.
    fn batch_end(&self, n: u64) -> u64 {
        let (case, r) = (&self.loaded.case, &self.loaded.resolved());
        let mut end = (r.steps + 1).min(n + self.batch_len());
        if let Some(k) = r.snapshot_every {
            let next = n.div_ceil(k) * k;
            if next < end {
                end = next + 1;
            }
        }
        if let Some(k) = n.checked_div(case.output.checkpoint_every) {
            end = end.min((k + 1) * case.output.checkpoint_every);
        }
        end
    }

    /// Feeds the probes of the batch from step `n` to the time window and writes the output
    /// rows whose window is complete.
    fn record(&mut self, n: u64, batch: &[StepProbes]) -> Result<(), String> {
        let r = &self.loaded.resolved();
        for (i, probes) in batch.iter().enumerate() {
            let step = n + i as u64;
            // The steps between the output steps' windows have no probes (`ProbeSteps`).
            if !self.probe_steps.wants(step) {
                continue;
            }
            self.history.window.push(step, probes);
            if self.probe_steps.is_output(step) {
                self.history.pending.push_back(Pending {
                    step,
                    t: r.time_of(step),
                    a_x: self.sim.body_x(step),
                    surface: self.columns.surface(&probes.column_top),
                    kinetic_energy: probes.kinetic_energy,
                    gauges: probes.gauges.clone(),
                    wall_force: probes.wall_force.clone(),
                });
            }
            while self.history.pending.front().is_some_and(|pd| self.history.window.ready(pd.step, step)) {
                let pd = self.history.pending.pop_front().expect("just checked");
                self.emit(&pd)?;
            }
        }
        Ok(())
    }

    /// A step failed: the state at the start of its batch becomes the checkpoint.
    fn fail_from_last_good(&mut self, e: StepError) -> Result<Outcome, RunError> {
        let (state, header) = self.last_good.as_ref().expect("set before the batch");
        let path = self.dir.claim(crate::checkpoint::FILE)?;
        crate::checkpoint::write(&path, header, state)?;
        Ok(Outcome::Failed(format!(
            "{}. The last good state (step {}, t = {} s) is in {}: `sloshsph run --resume {} --set KEY=VALUE` continues from it with a changed case",
            e.describe(&self.loaded.case),
            header.step,
            sloshsph_case::numbers::short(self.loaded.resolved().time_of(header.step)),
            path.display(),
            self.opts.out_dir.display()
        )))
    }

    /// At step boundary `n`: writes the periodic checkpoint, or on Ctrl-C / SIGTERM the
    /// checkpoint and stops (Some: the loop ends).
    fn checkpoint_if_due(&mut self, n: u64, steps: u64) -> Result<Option<Outcome>, RunError> {
        let ck_every = self.loaded.case.output.checkpoint_every;
        let stop = STOP.load(Ordering::SeqCst);
        if n >= steps || !(stop || (ck_every > 0 && n.is_multiple_of(ck_every))) {
            return Ok(None);
        }
        let state = match step_state(self.sim.as_mut(), &self.loaded.resolved(), n) {
            Ok(s) => s,
            Err(m) => return Ok(Some(Outcome::Failed(m))),
        };
        let header = self.header(n)?;
        let path = self.dir.claim(crate::checkpoint::FILE)?;
        crate::checkpoint::write(&path, &header, &state)?;
        if !stop {
            return Ok(None);
        }
        self.say(format!(
            "interrupted at step {n} (t = {} s): checkpoint written; continue with --resume {}",
            sloshsph_case::numbers::short(self.loaded.resolved().time_of(n)),
            self.opts.out_dir.display()
        ));
        Ok(Some(Outcome::Interrupted))
    }

    /// Writes the rows of output step `pd` to both CSV files and flushes them.
    fn emit(&mut self, pd: &Pending) -> Result<(), String> {
        let force = |pd: &Pending, k: usize| pd.wall_force.get(k).map(|&f| f as f64);
        let pw = self.history.window.mean(pd.step);
        let dx = self.loaded.case.particles.spacing;
        let (nl, nr) = (self.n_left, self.n_right);
        let load = |r: std::ops::Range<usize>| pw[r].iter().sum::<f64>() * dx;
        let hs = &self.housner;
        let slope = pd.surface.slope;
        let dim = self.loaded.resolved().dim;
        let loads = BaseLoads::of(dim, &pd.wall_force);
        let at = |g: usize, c: Component| wall_loads::at(dim, g, c);
        self.ts.row(&TimeseriesRow {
            step: pd.step,
            t: pd.t,
            a_x: pd.a_x,
            eta_left: pd.surface.eta_left,
            eta_right: pd.surface.eta_right,
            theta: slope,
            front: pd.surface.front,
            force_left: load(0..nl),
            force_right: load(nl..nl + nr),
            force_roof: load(nl + nr..pw.len()),
            housner_force_left: hs.wall_force(pd.a_x, slope, Side::Left),
            housner_force_right: hs.wall_force(pd.a_x, slope, Side::Right),
            kinetic_energy: pd.kinetic_energy,
            mass: self.sim.layout().fluid_mass(),
            gauge_left: self.gauge_eta(pd, 0),
            gauge_right: self.gauge_eta(pd, 1),
            particle_force_left: force(pd, at(wall_loads::LEFT, Component::Fx)).map(|f| -f),
            particle_force_right: force(pd, at(wall_loads::RIGHT, Component::Fx)),
            particle_force_floor: force(pd, at(wall_loads::FLOOR, Component::Fy)).map(|f| -f),
            particle_force_roof: force(pd, at(wall_loads::ROOF, Component::Fy)),
            base_shear: (!pd.wall_force.is_empty())
                .then(|| pd.wall_force.iter().step_by(wall_loads::components(dim)).map(|&f| f as f64).sum()),
            base_shear_z: loads.map(|l| l.base_shear_z),
            side_force_x: loads.map(|l| l.side_force_x),
            side_force_z: loads.map(|l| l.side_force_z),
            floor_load: loads.map(|l| l.floor_load),
            overturning_x: loads.map(|l| l.overturning_x),
            overturning_x_floor: loads.map(|l| l.overturning_x_floor),
            overturning_z: loads.map(|l| l.overturning_z),
            overturning_z_floor: loads.map(|l| l.overturning_z_floor),
        })?;
        for (k, &y) in self.wall_y.iter().enumerate() {
            let side = if k < nl { Side::Left } else { Side::Right };
            let xc = side.sign() * hs.half_width;
            self.wp.row(&WallPressureRow {
                step: pd.step,
                t: pd.t,
                wall: if k < nl { "left" } else { "right" },
                y,
                p: pw[k],
                p_housner: hs.total(pd.a_x, slope, xc, y),
            })?;
        }
        let depth = self.loaded.case.fluid.depth;
        let three_d = self.loaded.case.tank.shape.dim() == 3;
        for (gauge, (&y, &[x, z])) in pd.gauges.iter().zip(&self.loaded.resolved().gauge_points).enumerate() {
            let z = three_d.then_some(z);
            self.gs.row(&GaugeRow { step: pd.step, t: pd.t, gauge, x, z, eta: y as f64 - depth })?;
        }
        self.ts.flush()?;
        self.wp.flush()?;
        self.gs.flush()
    }

    /// The elevation above the fill level at gauge k of output step `pd`.
    fn gauge_eta(&self, pd: &Pending, k: usize) -> f64 {
        pd.gauges.get(k).map_or(f64::NAN, |&y| y as f64 - self.loaded.case.fluid.depth)
    }

    /// The checkpoint header of the run at step boundary `step`; flushes the CSV files so that
    /// their recorded lengths and checksums hold every row written so far.
    fn header(&mut self, step: u64) -> Result<crate::checkpoint::Header, String> {
        self.ts.flush()?;
        self.wp.flush()?;
        self.gs.flush()?;
        let h = &self.history;
        let ((tl, th), (wl, wh), (gl, gh)) = (self.ts.committed(), self.wp.committed(), self.gs.committed());
        Ok(crate::checkpoint::Header {
            version: crate::checkpoint::VERSION,
            run_id: self.dir.run_id(),
            case_file: self.loaded.file.clone(),
            overrides: self.loaded.overrides.clone(),
            case: self.loaded.case.pinned(),
            dt: self.loaded.resolved().dt,
            step,
            n_particles: self.sim.layout().particles() as u64,
            window: h.window.samples(),
            pending: serde_json::to_value(h.pending.iter().collect::<Vec<_>>()).map_err(|e| e.to_string())?,
            vtk_index: h.vtk_index.clone(),
            timeseries_len: tl,
            timeseries_hash: th,
            wall_pressure_len: wl,
            wall_pressure_hash: wh,
            gauges_len: gl,
            gauges_hash: gh,
            record_hash: self.record_hash,
        })
    }

    fn make_summary(&self, o: Outcome, started: &Instant) -> Summary {
        let wall = started.elapsed().as_secs_f64();
        let (sim, case) = (&self.sim, &self.loaded.case);
        let layout = sim.layout();
        let (status, message) = match o {
            Outcome::Completed => ("completed", None),
            Outcome::Interrupted => ("interrupted", None),
            Outcome::Failed(m) => ("failed", Some(m)),
        };
        let r = &self.resolved;
        // The step `steps` computed for the state at time.end is not a step done.
        let done = sim.step().min(self.loaded.resolved().steps);
        Summary {
            case_file: self.loaded.file.clone(),
            overrides: self.loaded.overrides.clone(),
            case: case.clone(),
            backend: sim.describe(),
            backend_note: self.backend_note.clone(),
            threads: self.opts.threads,
            resolved: *r,
            counts: Counts { fluid: layout.n_fluid, wall: layout.n_wall, total: layout.particles() },
            steps_planned: self.loaded.resolved().steps,
            steps_done: done,
            t_end: self.loaded.resolved().time_of(done),
            wall_seconds: wall,
            // Only the steps this process ran (a resumed run starts at its checkpoint's step).
            particle_steps_per_second: ((done - self.first_step) as f64 * layout.particles() as f64) / wall.max(1e-9),
            status: status.into(),
            message,
            profile: sim.profile(),
            design: crate::design::for_run(&self.opts.out_dir, case)
                .map_err(|e| self.say(format!("no design quantities: {e}")))
                .ok(),
        }
    }

    /// Writes `summary.json` and says how the run ended.
    fn summary(mut self, o: Outcome, started: &Instant) -> Result<Summary, RunError> {
        crate::reserve::release(&mut self.dir);
        let summary = self.make_summary(o, started);
        let path = self.dir.claim("summary.json")?;
        crate::run_dir::write_atomic(&path, &output::json_text(&summary)?)?;
        if let Some(prof) = &summary.profile {
            let total: f64 = prof.iter().map(|(_, t)| t).sum();
            self.say("GPU time per step by pass (timestamp queries, last step of each batch):".into());
            for (name, t) in prof {
                self.say(format!("  {name:<20} {:9.1} µs  {:5.1} %", t * 1e6, 100.0 * t / total.max(1e-30)));
            }
            self.say(format!("  {:<20} {:9.1} µs", "total", total * 1e6));
        }
        let ran = summary.steps_done - self.first_step;
        let resumed = if self.first_step > 0 {
            format!(", from the checkpoint's step {} to {},", self.first_step, summary.steps_done)
        } else {
            String::new()
        };
        self.say(format!(
            "{} {ran} steps{resumed} in {:.1} s ({:.2e} particle-steps/s); outputs in {}",
            summary.status,
            summary.wall_seconds,
            summary.particle_steps_per_second,
            self.opts.out_dir.display()
        ));
        Ok(summary)
    }

    /// Writes the snapshot of `step` (CSV, and VTK with its collections).
    fn write_snapshot(&mut self, step: u64) -> Result<(), RunError> {
        let s = self.sim.snapshot()?;
        let parts: Vec<SnapshotParticle> = (0..s.pos.len())
            .map(|i| SnapshotParticle {
                id: i as u32,
                x: s.pos[i][0],
                y: s.pos[i][1],
                z: s.pos[i][2],
                vx: s.vel[i][0],
                vy: s.vel[i][1],
                vz: s.vel[i][2],
                rho: s.rho[i],
                p: s.p[i],
                kind: s.kind[i],
            })
            .collect();
        let path = self.dir.claim(&output::snapshot_name(step))?;
        crate::run_dir::write_atomic(&path, &output::snapshot_csv(s.dim, &parts))?;
        if !self.loaded.case.output.vtk {
            return Ok(());
        }
        let (fluid_name, walls_name) = crate::vtk::snapshot_names(step);
        for (kind, name) in [(sloshsph_facade::KIND_FLUID, &fluid_name), (sloshsph_facade::KIND_WALL, &walls_name)] {
            let idx: Vec<usize> = (0..s.pos.len()).filter(|&i| s.kind[i] == kind).collect();
            let pos: Vec<[f32; 3]> = idx.iter().map(|&i| s.pos[i]).collect();
            let vel: Vec<[f32; 3]> = idx.iter().map(|&i| s.vel[i]).collect();
            let rho: Vec<f32> = idx.iter().map(|&i| s.rho[i]).collect();
            let p: Vec<f32> = idx.iter().map(|&i| s.p[i]).collect();
            let id: Vec<u32> = idx.iter().map(|&i| i as u32).collect();
            let text = crate::vtk::vtu(&crate::vtk::VtuPoints { pos: &pos, vel: &vel, rho: &rho, p: &p, id: &id });
            let path = self.dir.claim(name)?;
            crate::run_dir::write_atomic(&path, text.as_bytes())?;
        }
        let t = self.loaded.resolved().time_of(step);
        let index = &mut self.history.vtk_index;
        index.push((t, fluid_name, walls_name));
        let fluid: Vec<(f64, String)> = index.iter().map(|(t, f, _)| (*t, f.clone())).collect();
        let walls: Vec<(f64, String)> = index.iter().map(|(t, _, w)| (*t, w.clone())).collect();
        for (name, entries) in [("fluid.pvd", fluid), ("walls.pvd", walls)] {
            let path = self.dir.claim(name)?;
            crate::run_dir::write_atomic(&path, crate::vtk::pvd(&entries).as_bytes())?;
        }
        Ok(())
    }
}

/// Progress: a bar with simulated time, steps per second and ETA on a terminal; a plain line
/// every few seconds otherwise (CI logs); nothing with --quiet.
enum Progress {
    Quiet,
    Bar {
        bar: indicatif::ProgressBar,
        first: u64,
    },
    /// `first`: the step this process started from; rates and the ETA count only the steps
    /// it ran (a resumed run starts at its checkpoint's step).
    Lines {
        first: u64,
        steps: u64,
    },
}

impl Progress {
    fn new(quiet: bool, first: u64, steps: u64, t_end: f64) -> Self {
        use std::io::IsTerminal;
        if quiet {
            Progress::Quiet
        } else if std::io::stderr().is_terminal() {
            let bar = indicatif::ProgressBar::new(steps);
            let style = indicatif::ProgressStyle::with_template("{bar:40.cyan/blue} {percent:>3}%  {msg}  ETA {eta}")
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar());
            bar.set_style(style);
            bar.set_position(first);
            bar.set_message(format!("t = 0.000/{t_end} s"));
            Progress::Bar { bar, first }
        } else {
            Progress::Lines { first, steps }
        }
    }

    fn update(&self, n: u64, t: f64, started: &Instant, last: &mut Instant) {
        match self {
            Progress::Quiet => {}
            Progress::Bar { bar, first } => {
                bar.set_position(n);
                let rate = (n - first) as f64 / started.elapsed().as_secs_f64().max(1e-9);
                bar.set_message(format!("t = {t:.3} s  {} steps/s", three_digits(rate)));
            }
            Progress::Lines { first, steps } => {
                if last.elapsed().as_secs_f64() > 2.0 || n == *steps {
                    *last = Instant::now();
                    let rate = (n - first) as f64 / started.elapsed().as_secs_f64().max(1e-9);
                    crate::note!(
                        "  t = {t:7.3} s  step {n:>8}/{steps}  {:5.1}%  {:>8} steps/s  ETA {:6.1} s",
                        100.0 * n as f64 / *steps as f64,
                        three_digits(rate),
                        (*steps - n) as f64 / rate
                    );
                }
            }
        }
    }

    fn finish(&self) {
        if let Progress::Bar { bar, .. } = self {
            bar.finish_and_clear();
        }
    }
}

/// A rate with three significant digits (a 3-D run on the CPU makes a few steps per second:
/// "2.37", not "2"); whole numbers from 100 up.
fn three_digits(rate: f64) -> String {
    match rate {
        r if !r.is_finite() => "-".to_string(),
        r if r >= 99.95 => format!("{r:.0}"),
        r if r >= 9.995 => format!("{r:.1}"),
        r => format!("{r:.2}"),
    }
}

/// Advances the pending step and reads the state at that boundary; a device failure comes back
/// as the run's failure message.
fn step_state(sim: &mut dyn Solver, r: &sloshsph_case::Resolved, step: u64) -> Result<StateBytes, String> {
    sim.state().map_err(|detail| device_failure(r, step, detail))
}

/// The message of a device that failed between steps (reading the state back).
fn device_failure(r: &sloshsph_case::Resolved, step: u64, detail: String) -> String {
    StepError { step, t: r.time_of(step), fault: Fault::Device, acoustic_cfl: r.acoustic_cfl, detail: Some(detail) }
        .to_string()
}

#[cfg(test)]
mod tests {
    #[test]
    fn rates_keep_three_significant_digits() {
        assert_eq!(super::three_digits(2.371), "2.37");
        assert_eq!(super::three_digits(0.5), "0.50");
        assert_eq!(super::three_digits(86.24), "86.2");
        assert_eq!(super::three_digits(688.6), "689");
        assert_eq!(super::three_digits(f64::INFINITY), "-");
    }
}
