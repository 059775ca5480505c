//! The `sweep` command line: `sweep SWEEP.toml [...]`, `sweep run-one`, `sweep status`,
//! `sweep collect`.

use super::manifest::{Manifest, State};
use super::{EXIT_BAD_INPUT, EXIT_FAILED, EXIT_INTERRUPTED};
use clap::{Args, Subcommand, ValueEnum};
use sloshsph_facade::BackendChoice;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

#[derive(Args)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
pub struct SweepArgs {
    #[command(subcommand)]
    pub action: Option<SweepAction>,
    /// The sweep file (TOML; docs/sweeps.md).
    #[arg(required = true, value_name = "SWEEP.toml")]
    pub sweep: Option<PathBuf>,
    /// The sweep directory (default: runs/<the sweep's name>).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Points run at once on this machine (default: the number of cores).
    #[arg(long)]
    pub jobs: Option<usize>,
    /// Where the points run.
    #[arg(long, value_enum, default_value = "local")]
    pub scheduler: Scheduler,
    /// Slurm partition.
    #[arg(long)]
    pub partition: Option<String>,
    /// Slurm: most array tasks running at once (`--array=…%M`).
    #[arg(long, value_name = "M")]
    pub max_running: Option<usize>,
    /// Slurm `--gres` (e.g. gpu:1, which also selects the GPU backend); default: gpu:1 on a
    /// partition whose nodes list GPUs.
    #[arg(long)]
    pub gres: Option<String>,
    /// Threads per run (default: cores / jobs locally, 1 CPU per task under Slurm).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Where each run computes (as for `run`).
    #[arg(long, value_enum, default_value = "auto")]
    pub backend: SweepBackend,
    /// Slurm: an extra sbatch option for the script, e.g. --sbatch=--time=02:00:00 (repeatable).
    #[arg(long = "sbatch", value_name = "OPTION", allow_hyphen_values = true)]
    pub sbatch: Vec<String>,
    /// Expand the sweep and write its manifest and run directories' names, run nothing.
    #[arg(long)]
    pub prepare_only: bool,
    /// Override a case field of every point, replacing the sweep file's `set` of that key
    /// (repeatable; same validation as `run --set`), e.g. --set particles.spacing=0.05 --set
    /// time.end=4 to try a sweep quickly; the overrides go into the manifest, so give such a
    /// trial its own --out.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
}

#[derive(Subcommand)]
pub enum SweepAction {
    /// Run one point of a prepared sweep (what each local job and Slurm array task does).
    RunOne {
        /// The sweep directory (holding sweep.json).
        dir: PathBuf,
        /// The point's index (as `sweep status` lists them, from 0).
        #[arg(long)]
        index: usize,
        /// Threads (default: $SLURM_CPUS_PER_TASK, else all cores).
        #[arg(long)]
        threads: Option<usize>,
        /// Where the run computes (as for `run`).
        #[arg(long, value_enum, default_value = "auto")]
        backend: SweepBackend,
    },
    /// The state of every point (run directories, and squeue/sacct for Slurm submissions).
    Status {
        /// The sweep directory (holding sweep.json).
        dir: PathBuf,
    },
    /// Write SWEEP_DIR/sweep.csv and the figures in SWEEP_DIR/plots/.
    Collect {
        /// The sweep directory (holding sweep.json).
        dir: PathBuf,
    },
}

#[derive(Clone, Copy, ValueEnum)]
pub enum Scheduler {
    /// On this machine, --jobs points at once.
    Local,
    /// As a Slurm job array (sbatch).
    Slurm,
}

#[derive(Clone, Copy, ValueEnum)]
pub enum SweepBackend {
    /// A hardware GPU when there is one, otherwise the CPU.
    Auto,
    /// wgpu compute shaders; software adapters accepted.
    Gpu,
    /// The CPU backend.
    Cpu,
}

impl SweepBackend {
    fn name(self) -> &'static str {
        match self {
            SweepBackend::Auto => "auto",
            SweepBackend::Gpu => "gpu",
            SweepBackend::Cpu => "cpu",
        }
    }

    fn choice(self) -> BackendChoice {
        match self {
            SweepBackend::Auto => BackendChoice::Auto { adapter: None },
            SweepBackend::Gpu => {
                BackendChoice::Gpu { adapter: None, profile: false, workgroup: sloshsph_facade::DEFAULT_WORKGROUP }
            }
            SweepBackend::Cpu => BackendChoice::Cpu,
        }
    }
}

fn fail(code: u8, m: impl std::fmt::Display) -> ExitCode {
    crate::note!("error: {m}");
    ExitCode::from(code)
}

pub fn main(args: SweepArgs) -> ExitCode {
    match args.action {
        Some(SweepAction::RunOne { dir, index, threads, backend }) => run_one(&dir, index, threads, backend),
        Some(SweepAction::Status { dir }) => status(&dir),
        Some(SweepAction::Collect { dir }) => match super::collect::collect(&dir) {
            Ok(paths) => {
                for p in paths {
                    crate::say!("wrote {}", p.display());
                }
                ExitCode::SUCCESS
            }
            Err(e) => fail(e.exit_code(), e),
        },
        None => sweep(args),
    }
}

fn run_one(dir: &Path, index: usize, threads: Option<usize>, backend: SweepBackend) -> ExitCode {
    let threads =
        match crate::threads::count(threads.or_else(|| std::env::var("SLURM_CPUS_PER_TASK").ok()?.parse().ok())) {
            Ok(t) => t,
            Err(e) => return fail(EXIT_BAD_INPUT, e),
        };
    if let Err(e) = ctrlc::set_handler(|| crate::run::STOP.store(true, std::sync::atomic::Ordering::SeqCst)) {
        crate::note!("warning: cannot catch Ctrl-C / SIGTERM ({e}); an interrupted run will not checkpoint");
    }
    match super::run_one(dir, index, threads, backend.choice()) {
        Ok(o) => ExitCode::from(o.exit_code()),
        Err((code, m)) => fail(code, m),
    }
}

fn sweep(args: SweepArgs) -> ExitCode {
    let file = args.sweep.clone().expect("clap requires the sweep file");
    let name = match super::spec::Sweep::load(&file) {
        Ok(s) => s.spec.name,
        Err(e) => return fail(EXIT_BAD_INPUT, e),
    };
    let out = args.out.clone().unwrap_or_else(|| PathBuf::from("runs").join(&name));
    let m = match super::prepare(&file, &args.set, &out) {
        Ok(m) => m,
        Err(e) => return fail(EXIT_BAD_INPUT, e),
    };
    if args.jobs == Some(0) || args.threads == Some(0) || args.max_running == Some(0) {
        return fail(EXIT_BAD_INPUT, "--jobs, --threads and --max-running must be at least 1");
    }
    if let Err(e) = args.threads.map_or(Ok(0), |t| crate::threads::count(Some(t))) {
        return fail(EXIT_BAD_INPUT, e);
    }
    crate::note!(
        "sweep {}: {} points in {} (manifest {})",
        m.name,
        m.points.len(),
        out.display(),
        out.join(super::manifest::FILE).display()
    );
    if args.prepare_only {
        for p in &m.points {
            crate::say!("{:3} {} {}", p.index, p.dir, p.overrides.join(" "));
        }
        return ExitCode::SUCCESS;
    }
    let exe = match std::env::current_exe() {
        Ok(e) => e,
        Err(e) => return fail(EXIT_FAILED, format!("cannot find this executable: {e}")),
    };
    match args.scheduler {
        Scheduler::Local => local(&out, &m, &args, exe),
        Scheduler::Slurm => slurm(&out, &m, &args, exe),
    }
}

fn local(out: &Path, m: &Manifest, args: &SweepArgs, exe: PathBuf) -> ExitCode {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let opts = super::local::LocalOptions {
        jobs: args.jobs.unwrap_or(cores),
        threads: args.threads,
        backend: args.backend.name().to_string(),
        exe,
    };
    let t = match super::local::run(out, m, &opts) {
        Ok(t) => t,
        Err(e) => return fail(EXIT_FAILED, e),
    };
    if super::local::stopped() || t.interrupted > 0 {
        crate::note!("sweep interrupted: run the same command again to continue (finished points are kept)");
        return ExitCode::from(EXIT_INTERRUPTED);
    }
    let elsewhere = if t.elsewhere > 0 { format!(", {} by another process", t.elsewhere) } else { String::new() };
    crate::note!(
        "sweep done: {} completed ({} before{elsewhere}), {} failed{}",
        t.skipped + t.elsewhere + t.completed,
        t.skipped,
        t.failed,
        if t.busy > 0 { format!(", {} running in another process", t.busy) } else { String::new() }
    );
    match super::collect::collect(out) {
        Ok(paths) => paths.iter().for_each(|p| crate::say!("wrote {}", p.display())),
        Err(e) => return fail(e.exit_code(), format!("collect: {e}")),
    }
    if t.failed > 0 {
        ExitCode::from(EXIT_FAILED)
    } else if t.busy > 0 {
        fail(
            crate::exit::BUSY,
            format!(
                "{} point(s) are running in another process (a second sweep, or the runs of a killed one): `sweep status` shows them; run the sweep again once they are done",
                t.busy
            ),
        )
    } else {
        ExitCode::SUCCESS
    }
}

fn slurm(out: &Path, m: &Manifest, args: &SweepArgs, exe: PathBuf) -> ExitCode {
    let (tasks, notes) = match super::slurm::task_states(out) {
        Ok(x) => x,
        Err(e) => return fail(EXIT_FAILED, e),
    };
    for n in notes {
        crate::note!("note: {n}");
    }
    let states = super::states(out, m);
    let todo: Vec<usize> = (0..m.points.len())
        .filter(|&i| states[i].needs_run() && !tasks.get(&i).is_some_and(|s| super::slurm::active(s)))
        .collect();
    if todo.is_empty() {
        crate::say!(
            "nothing to submit: every point is done, failed, queued or running (sloshsph sweep status {})",
            out.display()
        );
        return ExitCode::SUCCESS;
    }
    let opts = super::slurm::SlurmOptions {
        partition: args.partition.clone(),
        max_running: args.max_running,
        gres: args.gres.clone(),
        threads: args.threads.unwrap_or(1),
        backend: args.backend.name().to_string(),
        extra: args.sbatch.clone(),
        exe,
    };
    match super::slurm::submit(out, m, &todo, &opts) {
        Ok(s) => {
            crate::say!("submitted job {} (array {}, script {})", s.job_id, s.array, s.script);
            crate::say!(
                "watch it with `sloshsph sweep status {}`, then `sloshsph sweep collect {}`",
                out.display(),
                out.display()
            );
            ExitCode::SUCCESS
        }
        Err(e) => fail(EXIT_FAILED, e),
    }
}

fn status(dir: &Path) -> ExitCode {
    let m = match Manifest::read(dir) {
        Ok(m) => m,
        Err(e) => return fail(EXIT_BAD_INPUT, e),
    };
    let (tasks, notes) = super::slurm::task_states(dir).unwrap_or_else(|e| (Default::default(), vec![e]));
    let states = super::states(dir, &m);
    let mut counts: std::collections::BTreeMap<&str, usize> = Default::default();
    for (i, s) in states.iter().enumerate() {
        *counts.entry(s.name()).or_default() += 1;
        let slurm = tasks.get(&i).map(|t| format!("  slurm: {t}")).unwrap_or_default();
        let why = if let State::Failed(w) = s { format!("  ({w})") } else { String::new() };
        crate::say!("{i:3}  {:<40} {:<11}{slurm}{why}", m.points[i].label, s.name());
    }
    for n in notes {
        crate::say!("note: {n}");
    }
    let line: Vec<String> = counts.iter().map(|(k, v)| format!("{v} {k}")).collect();
    crate::say!("{} points: {}", m.points.len(), line.join(", "));
    ExitCode::SUCCESS
}
