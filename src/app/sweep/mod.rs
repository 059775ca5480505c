//! `sloshsph sweep`: many runs of one base case — a frequency-response curve, a suite of
//! ground-motion records, a set of fill levels — expanded from a sweep file into ordinary run
//! directories (`SWEEP_DIR/runs/NNN-label/`, each resumable with `run --resume`) and a manifest,
//! then executed on this machine (`local`) or as a Slurm job array (`slurm`), and gathered into
//! `sweep.csv` and figures (`collect`). docs/sweeps.md.
//!
//! Every point runs in its own process, `sloshsph sweep run-one SWEEP_DIR --index I`, locally and
//! under Slurm alike: the runs are isolated (their own thread pool and Ctrl-C/SIGTERM handling)
//! and both schedulers execute exactly the same code for a point.

pub mod cli;
pub mod collect;
pub mod local;
pub mod manifest;
pub mod plot;
pub mod slurm;
pub mod spec;

use crate::exit::RunError;
use crate::run::RunOptions;
use manifest::{Manifest, State};
use sloshsph_case::Case;
use sloshsph_facade::BackendChoice;
use std::path::Path;

/// Exit statuses of the sweep commands (as for `run`): 0 done, 1 a run failed, 2 bad input,
/// 130 interrupted.
pub const EXIT_FAILED: u8 = crate::exit::FAILED;
pub const EXIT_BAD_INPUT: u8 = crate::exit::BAD_INPUT;
pub const EXIT_INTERRUPTED: u8 = crate::exit::INTERRUPTED;

/// Expands the sweep file, with the command line's `set` overrides applied to every point, and
/// writes (or checks) the manifest in `out`.
pub fn prepare(sweep_file: &Path, set: &[String], out: &Path) -> Result<Manifest, String> {
    let sweep = spec::Sweep::load(sweep_file).and_then(|s| s.with_overrides(set)).map_err(|e| e.to_string())?;
    let points = sweep.expand().map_err(|e| e.to_string())?;
    let m = Manifest::from_sweep(&sweep, points)?;
    crate::inputs::refuse_where_inputs_live(out, &[sweep.file.clone(), sweep.case_file.clone()])
        .map_err(|e| e.to_string())?;
    m.prepare(out)?;
    check_layout(out)?;
    Ok(m)
}

/// The sweep directory's `runs/`, `logs/` and `slurm/` are real directories where they exist: a
/// link there would put the points' runs, logs or job scripts outside it (refused, exit 2).
pub fn check_layout(dir: &Path) -> Result<(), String> {
    for sub in ["runs", "logs", "slurm"] {
        crate::run_dir::refuse_non_directory(&dir.join(sub))?;
    }
    Ok(())
}

/// How one point ended: the exit status `run-one` gives.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Outcome {
    Completed,
    AlreadyCompleted,
    Failed,
    Interrupted,
}

impl Outcome {
    pub fn exit_code(self) -> u8 {
        match self {
            Outcome::Completed | Outcome::AlreadyCompleted => 0,
            Outcome::Failed => EXIT_FAILED,
            Outcome::Interrupted => EXIT_INTERRUPTED,
        }
    }
}

/// Runs point `index` of the sweep in `dir` in this process: skips a completed run, resumes an
/// interrupted one from its checkpoint, starts the others (replacing only run files). The error
/// is (exit status, message).
pub fn run_one(dir: &Path, index: usize, threads: usize, backend: BackendChoice) -> Result<Outcome, (u8, String)> {
    let bad = |m: String| (EXIT_BAD_INPUT, m);
    let m = Manifest::read(dir).map_err(bad)?;
    let point = m.points.get(index).ok_or_else(|| {
        bad(format!(
            "{}: no point {index}: the sweep has {} (0 to {})",
            dir.display(),
            m.points.len(),
            m.points.len().saturating_sub(1)
        ))
    })?;
    let run_dir = m.run_dir(dir, index);
    check_layout(dir).map_err(bad)?;
    // The point's own lock, held from before its state is read until its run ends: a second
    // run-one of the point (another sweep) waits its turn as busy (exit 5) instead of reading a
    // state that is about to change and starting the point over.
    let point_lock = dir.join("runs").join(format!(".{}.lock", point.dir.trim_start_matches("runs/")));
    let _held = crate::run_dir::lock_file(&point_lock, &run_dir).map_err(|e| match e {
        RunError::Busy(_) => (e.exit_code(), format!("point {index} is running in another process: {e}")),
        e => (e.exit_code(), format!("point {index}: {e}")),
    })?;
    let state = manifest::state(&run_dir);
    let opts = RunOptions { out_dir: run_dir.clone(), force: true, quiet: false, threads, backend };
    crate::note!("point {index} ({}): {} in {}", point.label, state.name(), run_dir.display());
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads.max(1))
        .build()
        .map_err(|e| (EXIT_FAILED, format!("cannot start {threads} threads: {e}")))?;
    let result = match &state {
        State::Completed => return Ok(Outcome::AlreadyCompleted),
        State::Failed(why) => {
            return Err((
                EXIT_FAILED,
                format!("point {index} failed before ({why}); remove {} to run it again", run_dir.display()),
            ));
        }
        State::Resumable(_) => pool.install(|| crate::run::resume_run(&opts, &[])),
        State::Pending | State::Started => {
            let loaded = Case::load(Path::new(&m.case_file), &m.overrides(index)).map_err(|e| bad(e.to_string()))?;
            pool.install(|| crate::run::run_case(&loaded, &opts))
        }
    };
    match result {
        Ok(s) if s.status == "completed" => Ok(Outcome::Completed),
        Ok(s) if s.status == "interrupted" => Ok(Outcome::Interrupted),
        Ok(s) => {
            crate::note!("point {index} failed: {}", s.message.unwrap_or_default());
            Ok(Outcome::Failed)
        }
        Err(e @ RunError::BadInput(_)) => Err(bad(e.to_string())),
        // Another process runs this point (a second sweep, or a killed sweep's child that is
        // still stopping): it is running, not failed.
        Err(e @ RunError::Busy(_)) => Err((e.exit_code(), format!("point {index} is running in another process: {e}"))),
        Err(e) => Err((EXIT_FAILED, e.to_string())),
    }
}

/// The state of every point: (index, label, state).
pub fn states(dir: &Path, m: &Manifest) -> Vec<State> {
    (0..m.points.len()).map(|i| manifest::state(&m.run_dir(dir, i))).collect()
}
