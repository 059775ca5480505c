//! `sloshsph study spacing CASE --factors 1,2,4`: the case at dx/k for each factor k
//! (`levels`), each an ordinary run in OUT/k<k>/, then the error of every design quantity from
//! the levels (`quantities`, `gci`): `spacing.md` with its figures (`table`) and `spacing.json`
//! (`record`, rewritten after each level). A level that fails keeps the others; Ctrl-C or
//! SIGTERM stops the running level as it stops `run` (a checkpoint, no half-written file) and
//! starts no other; `--resume` continues such a study. docs/outputs.md, "Spacing study".

pub mod gci;
pub mod levels;
pub mod quantities;
pub mod record;
pub mod table;

use crate::exit::RunError;
use crate::run::{RunOptions, Summary};
use crate::run_dir::RunDir;
use record::{LevelRecord, StudyRecord};
use sloshsph_case::{Case, LoadedCase};
use sloshsph_facade::BackendChoice;
use std::path::{Path, PathBuf};
use std::sync::atomic::Ordering;

/// What `study spacing` was asked.
pub struct StudyOptions {
    pub factors: Vec<u32>,
    pub out: PathBuf,
    pub backend: BackendChoice,
    /// Replace the run files of an earlier study (each level's, as `run --force`).
    pub force: bool,
    pub quiet: bool,
    /// Continue the study in `out`: keep its completed levels, resume an interrupted one.
    pub resume: bool,
}

/// How a study ended (its table is written in every case).
#[derive(Debug, PartialEq)]
pub enum StudyEnd {
    Completed,
    /// These levels failed (a blow-up); the others completed.
    Failed(Vec<u32>),
    /// Interrupted during (or before) the level of this factor.
    Interrupted(u32),
}

/// Runs the study of `base` at `levels` (factor, case) into `owner` (the study's directory,
/// OUT), writing spacing.json after each level and spacing.md with its figures at the end.
pub fn spacing(
    base: &LoadedCase,
    levels: &[(u32, LoadedCase)],
    opts: &StudyOptions,
    owner: &mut RunDir,
) -> Result<StudyEnd, RunError> {
    let earlier = if opts.resume { record::read(&opts.out) } else { None };
    let mut rec = StudyRecord {
        case_file: base.file.clone(),
        overrides: base.overrides.clone(),
        factors: opts.factors.clone(),
        levels: levels.iter().map(|(k, l)| planned(*k, l)).collect(),
        quantities: Vec::new(),
    };
    let mut end = StudyEnd::Completed;
    for (i, (k, level)) in levels.iter().enumerate() {
        if crate::run::STOP.load(Ordering::SeqCst) {
            end = StudyEnd::Interrupted(*k);
            break;
        }
        let prior = earlier.as_ref().and_then(|e| e.levels.iter().find(|l| l.k == *k));
        rec.levels[i] = run_level(level, &rec.levels[i], prior, opts)?;
        save(owner, &rec)?;
        match rec.levels[i].status.as_str() {
            "completed" => {}
            "interrupted" => {
                end = StudyEnd::Interrupted(*k);
                break;
            }
            _ => {
                if let StudyEnd::Failed(v) = &mut end {
                    v.push(*k);
                } else {
                    end = StudyEnd::Failed(vec![*k]);
                }
            }
        }
    }
    finish(base, levels, &mut rec, opts, owner)?;
    Ok(end)
}

/// The record of a level before it runs.
fn planned(k: u32, level: &LoadedCase) -> LevelRecord {
    let r = level.resolved();
    LevelRecord {
        k,
        dir: format!("k{k}"),
        dx: level.case.particles.spacing,
        h: r.h,
        dt: r.dt,
        steps: r.steps,
        output_every: r.output_every,
        overrides: level.overrides.clone(),
        status: "not run".into(),
        message: None,
        particles: None,
        wall_seconds: None,
        load_average: None,
        run_id: None,
    }
}

/// Writes spacing.json into the study's directory (whole, through a rename).
fn save(owner: &mut RunDir, rec: &StudyRecord) -> Result<(), RunError> {
    let text = crate::output::json_text(rec)?;
    let path = owner.claim(record::FILE)?;
    crate::run_dir::write_atomic(&path, &text).map_err(RunError::Io)
}

/// What a level's directory holds when a study is resumed.
enum LevelState {
    /// Nothing yet: the level runs.
    Fresh,
    /// A run that cannot be continued (killed before its first checkpoint): it starts again.
    Restart,
    /// A run with a checkpoint: it resumes.
    Interrupted,
    /// A finished run (completed or failed), kept as it is.
    Finished(Ended),
}

/// Runs (or resumes, or keeps) one level and returns its record.
fn run_level(
    level: &LoadedCase,
    planned: &LevelRecord,
    prior: Option<&LevelRecord>,
    opts: &StudyOptions,
) -> Result<LevelRecord, RunError> {
    let dir = opts.out.join(&planned.dir);
    // A level's directory is a real one inside the study's: through a link the level would
    // write (and with --force delete) a run the study did not make.
    crate::run_dir::refuse_non_directory(&dir).map_err(RunError::BadInput)?;
    let state = if opts.resume { level_state(&dir, level)? } else { LevelState::Fresh };
    let mut rec = planned.clone();
    if !opts.quiet {
        let factors: Vec<String> = opts.factors.iter().map(u32::to_string).collect();
        crate::note!(
            "study level dx/{} (factors {}): dx = {} m, h = {:.4} m, dt = {:.3e} s, {} steps, a row every {} steps, in {}",
            rec.k,
            factors.join(", "),
            rec.dx,
            rec.h,
            rec.dt,
            rec.steps,
            rec.output_every,
            dir.display()
        );
    }
    let run = RunOptions {
        out_dir: dir.clone(),
        force: opts.force || matches!(state, LevelState::Restart),
        quiet: opts.quiet,
        threads: rayon::current_num_threads(),
        backend: opts.backend.clone(),
    };
    let started = record::load_average();
    let ended = match state {
        LevelState::Finished(s) => {
            let id = crate::run_dir::RunDir::run_id_of(&dir)?;
            rec.load_average = prior.filter(|p| p.run_id.is_some() && p.run_id == id).and_then(|p| p.load_average);
            if !opts.quiet {
                crate::note!(
                    "  kept: the run in {} is {} (from an earlier start of this study)",
                    dir.display(),
                    s.status
                );
            }
            s
        }
        LevelState::Interrupted => Ended::of(crate::run::resume_run(&run, &[])?),
        LevelState::Fresh | LevelState::Restart => Ended::of(crate::run::run_case(level, &run)?),
    };
    if rec.load_average.is_none() {
        rec.load_average = started.zip(record::load_average()).map(|(a, b)| [a, b]);
    }
    rec.status = ended.status;
    rec.message = ended.message;
    rec.particles = Some(ended.counts.total);
    rec.wall_seconds = Some(ended.wall_seconds);
    rec.run_id = crate::run_dir::RunDir::run_id_of(&dir)?;
    Ok(rec)
}

/// What the study keeps of a level's summary.json.
#[derive(serde::Deserialize)]
struct Ended {
    status: String,
    message: Option<String>,
    counts: EndedCounts,
    wall_seconds: f64,
}

#[derive(serde::Deserialize)]
struct EndedCounts {
    total: usize,
}

impl Ended {
    fn of(s: Summary) -> Ended {
        Ended {
            status: s.status,
            message: s.message,
            counts: EndedCounts { total: s.counts.total },
            wall_seconds: s.wall_seconds,
        }
    }
}

/// The state of a level's directory on `--resume`; a run there of another case is refused.
fn level_state(dir: &Path, level: &LoadedCase) -> Result<LevelState, RunError> {
    let empty = std::fs::read_dir(dir).map_or(true, |mut d| d.next().is_none());
    if empty {
        return Ok(LevelState::Fresh);
    }
    let checkpoint = dir.join(crate::checkpoint::FILE).exists();
    let summary = dir.join("summary.json");
    let case_of_run: Option<Case> = if summary.exists() {
        let s = crate::run_files::read_json(&summary).map_err(RunError::BadInput)?;
        Some(
            serde_json::from_value(s["case"].clone())
                .map_err(|e| RunError::BadInput(format!("{}: case: {e}", summary.display())))?,
        )
    } else if checkpoint {
        Some(crate::checkpoint::read(&dir.join(crate::checkpoint::FILE)).map_err(RunError::BadInput)?.0.case)
    } else {
        None
    };
    if let Some(c) = &case_of_run
        && c.pinned() != level.case.pinned()
    {
        return Err(RunError::BadInput(format!(
            "{} holds a run of another case than this study's level (the case file or the --set values changed since): --resume continues the same study; start it again with --force, or choose another --out",
            dir.display()
        )));
    }
    if !summary.exists() {
        return Ok(if checkpoint { LevelState::Interrupted } else { LevelState::Restart });
    }
    let s: Ended = read_summary(&summary)?;
    Ok(match s.status.as_str() {
        "interrupted" if checkpoint => LevelState::Interrupted,
        "interrupted" => LevelState::Restart,
        _ => LevelState::Finished(s),
    })
}

/// A level's summary.json.
fn read_summary(path: &Path) -> Result<Ended, RunError> {
    let v = crate::run_files::read_json(path).map_err(RunError::BadInput)?;
    serde_json::from_value(v).map_err(|e| RunError::BadInput(format!("{}: {e}", path.display())))
}

/// The estimates from the completed levels, spacing.json with them, spacing.md and its figures.
fn finish(
    base: &LoadedCase,
    levels: &[(u32, LoadedCase)],
    rec: &mut StudyRecord,
    opts: &StudyOptions,
    owner: &mut RunDir,
) -> Result<(), RunError> {
    let mut done = Vec::new();
    for (l, (_, level)) in rec.levels.iter().zip(levels).filter(|(l, _)| l.status == "completed") {
        let rows: Vec<crate::output::TimeseriesRow> =
            crate::run_files::read_csv(&opts.out.join(&l.dir).join("timeseries.csv")).map_err(RunError::Io)?;
        let measured = quantities::measure(&level.case, level.resolved().excitation_start, &rows);
        done.push(table::Done { level: l.clone(), measured, rows });
    }
    rec.quantities = table::quantities(rec, &done);
    let stage = crate::staging::Staging::new(owner)?;
    let md = table::markdown(base, rec, &done, stage.path()).map_err(RunError::Io)?;
    let path = stage.path().join("spacing.md");
    std::fs::write(&path, md).map_err(|e| RunError::Io(format!("cannot write {}: {e}", path.display())))?;
    stage.publish(owner)?;
    save(owner, rec)
}
