//! The `sloshsph` command line (the binary, src/main.rs), parsed once for both dimensions: each
//! command runs its case on the core of the case's dimension (`crate::cores`).

use crate::exit;
use crate::run::{RunOptions, run_case};
use clap::{Parser, Subcommand, ValueEnum};
use sloshsph_case::Case;
use sloshsph_facade::BackendChoice;
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::{Arc, Mutex};

/// One example a command, in the order of `Command` (the order a newcomer uses them).
const EXAMPLES: &str = "\
Examples, one a command, in the order a newcomer uses them:
  sloshsph run cases/ono2007-sloshing.toml
  sloshsph report runs/ono2007-sloshing
  sloshsph compare runs/ono2007-sloshing runs/paper-tank-delta-sph
  sloshsph study spacing cases/ono2007-sloshing.toml --factors 1,2,4
  sloshsph sweep cases/sweeps/paper-frequency-response.toml
  sloshsph check cases/cylinder-lab.toml
  sloshsph bench --backend cpu --factors 1,2,4
  sloshsph adapters

The run writes runs/ono2007-sloshing/, its report runs/ono2007-sloshing/report/report.md.
Every command and option: docs/commands.md, or `sloshsph COMMAND --help`.";

#[derive(Parser)]
#[command(
    name = "sloshsph",
    version,
    about = "SPH sloshing in liquid-storage tanks, with wall loads against Housner (1957)",
    after_help = EXAMPLES
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Clone, Copy, ValueEnum)]
enum Backend {
    /// A hardware GPU when there is one, otherwise the CPU (says which it took).
    Auto,
    /// wgpu compute shaders; software adapters (lavapipe, llvmpipe) accepted.
    Gpu,
    /// The CPU backend (parallel over particles).
    Cpu,
}

impl Backend {
    fn choice(self, adapter: Option<String>, profile: bool, workgroup: u32) -> BackendChoice {
        match self {
            // An adapter named is an adapter asked for: it runs there or exits 3.
            Backend::Auto if adapter.is_some() => BackendChoice::Gpu { adapter, profile, workgroup },
            Backend::Auto => BackendChoice::Auto { adapter },
            Backend::Gpu => BackendChoice::Gpu { adapter, profile, workgroup },
            Backend::Cpu => BackendChoice::Cpu,
        }
    }
}

#[derive(Subcommand)]
enum Study {
    /// Run CASE at dx/k for each k and give every design quantity with its discretisation
    /// error (observed order, Richardson extrapolation, GCI) at the finest level.
    Spacing {
        /// The case file (TOML) to refine.
        #[arg(value_name = "CASE")]
        case: PathBuf,
        /// Refinement factors k, increasing: each level at spacing dx/k with h/dx kept, a fixed
        /// dt scaled by 1/k (a "cfl" dt resolved at each level), the output intervals in time kept.
        #[arg(long, value_delimiter = ',', default_value = "1,2,4")]
        factors: Vec<u32>,
        /// Output directory (default: the case's output.directory + "-spacing").
        #[arg(long)]
        out: Option<PathBuf>,
        /// Where the runs compute (as for `run`).
        #[arg(long, value_enum, default_value = "auto")]
        backend: Backend,
        /// Override a case field (as for `run`).
        #[arg(long = "set", value_name = "KEY=VALUE")]
        set: Vec<String>,
        /// Replace the run files of earlier studies in the output directory.
        #[arg(long)]
        force: bool,
        /// Continue the study in the output directory (interrupted, or with a failed level
        /// removed): completed levels are kept, an interrupted level resumes from its checkpoint.
        #[arg(long, conflicts_with = "force")]
        resume: bool,
        /// Print nothing but errors and warnings.
        #[arg(long)]
        quiet: bool,
    },
}

#[derive(Clone, Copy, ValueEnum)]
enum BenchWhich {
    /// wgpu compute shaders only.
    Gpu,
    /// The CPU backend only.
    Cpu,
    /// Both, GPU first.
    Both,
}

// The commands, in the order `--help` lists them: the order a newcomer uses them (`EXAMPLES`).
#[derive(Subcommand)]
enum Command {
    /// Run a case file and write its outputs.
    Run(RunArgs),
    /// Write RUN_DIR/report/: the paper's figures and a table of numbers from a finished run;
    /// what the run cannot give is listed with the reason.
    Report {
        /// The run's output directory (holding summary.json and timeseries.csv).
        #[arg(value_name = "RUN_DIR")]
        run_dir: PathBuf,
    },
    /// Overlay runs of one tank (e.g. the two schemes): wave height and left-wall load against
    /// linear theory, with per-period peaks (compare.md).
    Compare {
        /// Two or more run directories.
        #[arg(required = true, num_args = 1..)]
        run_dirs: Vec<PathBuf>,
        /// Where to write the figures and compare.md (default: ./compare).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Replace the files of an earlier comparison in the output directory.
        #[arg(long)]
        force: bool,
    },
    /// Studies: `study spacing CASE --factors 1,2,4`.
    Study {
        #[command(subcommand)]
        study: Study,
    },
    /// Sweeps: `sweep SWEEP.toml` runs every point (locally or as a Slurm job array);
    /// `sweep run-one`, `sweep status`, `sweep collect` (docs/sweeps.md).
    Sweep(crate::sweep::cli::SweepArgs),
    /// Validate a case without running it and print what a run would do.
    Check(CheckArgs),
    /// Particle-steps per second of each backend on the paper's tank refined by factors k.
    Bench(BenchArgs),
    /// List the adapters wgpu sees, with backend and device type.
    Adapters,
}

#[derive(clap::Args)]
struct RunArgs {
    /// The case file (TOML; docs/case-format.md); not with --resume.
    #[arg(required_unless_present = "resume", value_name = "CASE")]
    case: Option<PathBuf>,
    /// Continue the run in RUN_DIR from its checkpoint.bin (same backend and adapter for
    /// bit-identical results).
    #[arg(long, value_name = "RUN_DIR", conflicts_with_all = ["case", "out", "force"])]
    resume: Option<PathBuf>,
    /// Output directory (default: the case's output.directory).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Where the run computes.
    #[arg(long, value_enum, default_value = "auto")]
    backend: Backend,
    /// Pick the GPU adapter whose name contains NAME (see `sloshsph adapters`).
    #[arg(long, value_name = "NAME")]
    adapter: Option<String>,
    /// Print per-pass GPU times from timestamp queries (GPU backend).
    #[arg(long)]
    profile: bool,
    /// Workgroup size of the GPU particle passes.
    #[arg(long, default_value_t = sloshsph_facade::DEFAULT_WORKGROUP, value_parser = clap::value_parser!(u32).range(1..=256))]
    workgroup: u32,
    /// Override a case field: --set time.end=3.0 (repeatable; same validation as the file).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    set: Vec<String>,
    /// Worker threads for the CPU backend (default: all cores).
    #[arg(long)]
    threads: Option<usize>,
    /// Replace the run files in a non-empty output directory.
    #[arg(long)]
    force: bool,
    /// Print nothing but errors and warnings.
    #[arg(long)]
    quiet: bool,
    /// Write the report (`sloshsph report`) at the end of the run.
    #[arg(long)]
    report: bool,
}

#[derive(clap::Args)]
struct CheckArgs {
    /// The case file (TOML; docs/case-format.md).
    #[arg(value_name = "CASE")]
    case: PathBuf,
    /// Override a case field: --set time.end=3.0 (repeatable; as for `run`).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    set: Vec<String>,
    /// Also open a GPU adapter and check its limits.
    #[arg(long)]
    gpu: bool,
    /// Open the GPU adapter whose name contains NAME (implies --gpu; see `sloshsph adapters`).
    #[arg(long, value_name = "NAME")]
    adapter: Option<String>,
}

#[derive(clap::Args)]
struct BenchArgs {
    /// The case to refine.
    #[arg(long, default_value = "cases/ono2007-sloshing.toml")]
    case: PathBuf,
    /// Override a field of the base case (as for `run`), e.g. a coarser particles.spacing.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    set: Vec<String>,
    /// The backends to measure.
    #[arg(long, value_enum, default_value = "both")]
    backend: BenchWhich,
    /// Refinement factors: spacing dx/k, h scaled, dt/k.
    #[arg(long, value_delimiter = ',', default_value = "1,2,4,8,16,32")]
    factors: Vec<u32>,
    /// Timed steps per size (after the warm-up).
    #[arg(long, default_value_t = 200)]
    steps: u64,
    /// Untimed steps per size before the timed ones.
    #[arg(long, default_value_t = 20)]
    warmup: u64,
    /// CSV of results; the plot is written beside it as .svg.
    #[arg(long, default_value = "bench.csv")]
    out: PathBuf,
    /// Pick the GPU adapter whose name contains NAME (see `sloshsph adapters`).
    #[arg(long, value_name = "NAME")]
    adapter: Option<String>,
    /// Workgroup size of the GPU particle passes.
    #[arg(long, default_value_t = sloshsph_facade::DEFAULT_WORKGROUP, value_parser = clap::value_parser!(u32).range(1..=256))]
    workgroup: u32,
    /// Worker threads for the CPU backend (default: all cores).
    #[arg(long)]
    threads: Option<usize>,
    /// Skip CPU sizes estimated to take longer than this, s.
    #[arg(long, default_value_t = 60.0)]
    cpu_limit: f64,
    /// Print per pass its time, dispatches a step, the bytes it must move a particle and the
    /// fraction of the memory bandwidth it reaches (also written as FILE.passes.csv).
    #[arg(long)]
    profile: bool,
    /// The memory bandwidth the profile compares with, GB/s (default: the host's, measured, for
    /// the CPU backend; give the device's for a GPU, e.g. 3350 for an H100 SXM).
    #[arg(long, value_name = "GB/S")]
    bandwidth: Option<f64>,
}

/// A rayon pool that joins its worker threads when dropped, before main returns. The GPU backend
/// on llvmpipe GL makes EGL calls on a worker; libglvnd frees a thread's EGL state as the thread
/// exits, and a worker still exiting while the process exits races libglvnd's own teardown: runs
/// that had completed aborted with `double free or corruption` (upstream wgpu #4285).
struct JoinedPool {
    pool: Option<rayon::ThreadPool>,
    workers: Arc<Mutex<Vec<std::thread::JoinHandle<()>>>>,
}

impl JoinedPool {
    fn new(threads: usize) -> Result<Self, rayon::ThreadPoolBuildError> {
        let workers = Arc::new(Mutex::new(Vec::new()));
        let spawned = workers.clone();
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .spawn_handler(move |thread| {
                let handle = std::thread::Builder::new().spawn(move || thread.run())?;
                spawned.lock().unwrap_or_else(|e| e.into_inner()).push(handle);
                Ok(())
            })
            .build()?;
        Ok(JoinedPool { pool: Some(pool), workers })
    }

    fn install<R: Send>(&self, f: impl FnOnce() -> R + Send) -> R {
        self.pool.as_ref().expect("the pool lives until dropped").install(f)
    }
}

impl Drop for JoinedPool {
    fn drop(&mut self) {
        // Dropping the pool tells its workers to finish; then wait until they have exited.
        drop(self.pool.take());
        let handles = std::mem::take(&mut *self.workers.lock().unwrap_or_else(|e| e.into_inner()));
        for h in handles {
            let _ = h.join();
        }
    }
}

/// Loads and validates a case; on error prints it (file, line, field) and gives exit status 2.
/// Prints the case's warnings.
fn load_case(path: &std::path::Path, set: &[String]) -> Result<sloshsph_case::LoadedCase, ExitCode> {
    let loaded = Case::load(path, set).map_err(|e| {
        crate::note!("error: {e}");
        ExitCode::from(exit::BAD_INPUT)
    })?;
    for w in loaded.warnings() {
        crate::note!("warning: {w}");
    }
    for (field, message) in loaded.case.warnings() {
        crate::note!("warning: {}: {field}: {message}", path.display());
    }
    Ok(loaded)
}

/// `--threads` (`crate::threads`), or exit status 2.
fn thread_count(threads: Option<usize>) -> Result<usize, ExitCode> {
    crate::threads::count(threads).map_err(|e| fail(exit::BAD_INPUT, e))
}

fn fail(code: u8, message: impl std::fmt::Display) -> ExitCode {
    crate::note!("error: {message}");
    ExitCode::from(code)
}

/// The first Ctrl-C / SIGTERM asks the run to checkpoint and stop after the current batch; a
/// second one ends the process at once with 130. Whole-file outputs (checkpoint, summary,
/// snapshots) are written through a rename, so they are the old or the new file; a CSV may end
/// in part of a row past the last checkpoint, which `--resume` cuts off.
fn install_signal_handler() {
    let handler = || {
        if crate::run::STOP.swap(true, std::sync::atomic::Ordering::SeqCst) {
            crate::note!("second interrupt: exiting now (resume from the last checkpoint, if any)");
            // SAFETY: _exit ends the process without running exit handlers or destructors,
            // which could run while the other threads still use the libraries they tear down.
            unsafe { libc::_exit(exit::INTERRUPTED as i32) };
        }
    };
    if let Err(e) = ctrlc::set_handler(handler) {
        crate::note!("warning: cannot catch Ctrl-C / SIGTERM ({e}); an interrupted run will not checkpoint");
    }
}

/// "wrote FILE", then what the report or comparison left out, one line each, with the reason.
fn print_written(w: &crate::written::Written) {
    crate::say!("wrote {}", w.path.display());
    for item in &w.left_out {
        crate::say!("left out: {item}");
    }
}

/// `sloshsph report DIR`: DIR must be a run directory (its manifest and lock); the report's
/// files are staged, then each moved into DIR/report/ and recorded in the run's manifest (so
/// that `--force` removes them); a file there that the run did not write stops it. Returns the
/// path of report.md in DIR and what the report left out.
fn report_in(run_dir: &std::path::Path) -> Result<crate::written::Written, (u8, String)> {
    let code = |e: crate::exit::RunError| (e.exit_code(), e.to_string());
    let mut owner = crate::run_dir::RunDir::open(run_dir).map_err(code)?;
    // The run's files are input: an edited one is refused before anything is written.
    let record = crate::run_files::read_run(run_dir).map_err(|e| (exit::BAD_INPUT, e))?;
    let stage = crate::staging::Staging::new(&mut owner).map_err(code)?;
    let staged = match crate::report::report(run_dir, record, stage.path()) {
        Ok(s) => s,
        Err(e) => return Err(stage.discard(&mut owner, e)),
    };
    stage.publish(&mut owner).map_err(code)?;
    Ok(crate::written::Written { path: run_dir.join("report").join("report.md"), left_out: staged.left_out })
}

/// `sloshsph compare DIR… --out OUT`: OUT is owned as a run's directory is (empty, or with
/// `--force` the files of the earlier comparison replaced); the files are staged, then moved in.
/// Returns the path of compare.md in OUT and what the comparison left out.
fn compare_in(
    run_dirs: &[PathBuf],
    out: &std::path::Path,
    force: bool,
) -> Result<crate::written::Written, (u8, String)> {
    let code = |e: crate::exit::RunError| (e.exit_code(), e.to_string());
    // The inputs first: a run that cannot be read is refused before OUT is touched.
    for d in run_dirs {
        crate::compare::RunSeries::load(d).map_err(|e| (exit::BAD_INPUT, e))?;
    }
    let mut owner =
        crate::run_dir::RunDir::create(out, crate::run_dir::Kind::Compare, force, run_dirs).map_err(code)?;
    let stage = crate::staging::Staging::new(&mut owner).map_err(code)?;
    let staged = match crate::compare::compare(run_dirs, stage.path()) {
        Ok(s) => s,
        Err(e) => return Err(stage.discard(&mut owner, (exit::BAD_INPUT, e))),
    };
    stage.publish(&mut owner).map_err(code)?;
    Ok(crate::written::Written { path: out.join("compare.md"), left_out: staged.left_out })
}

/// Runs the command line.
pub fn main() -> ExitCode {
    // Mesa's software drivers complain on stderr when XDG_RUNTIME_DIR is unset (harmless); give
    // them the temporary directory. Done first, while the process has a single thread.
    if std::env::var_os("XDG_RUNTIME_DIR").is_none() {
        // SAFETY: no other thread exists yet, so nothing reads the environment concurrently.
        unsafe { std::env::set_var("XDG_RUNTIME_DIR", std::env::temp_dir()) };
    }
    // A file-size limit (`ulimit -f`) would kill the process mid-row with SIGXFSZ: ignored, the
    // write fails with EFBIG instead and the run stops as on a full disk (exit 4, whole rows).
    // SAFETY: setting a signal to SIG_IGN, before any other thread exists.
    unsafe { libc::signal(libc::SIGXFSZ, libc::SIG_IGN) };
    let cli = Cli::parse();
    match cli.command {
        Command::Sweep(args) => crate::sweep::cli::main(args),
        Command::Check(args) => cmd_check(args),
        Command::Adapters => {
            let list = crate::cores::of_dim(2).adapters();
            if list.is_empty() {
                crate::say!("wgpu sees no adapter; the CPU backend (--backend cpu) still runs");
            }
            for a in list {
                crate::say!("{a}");
            }
            ExitCode::SUCCESS
        }
        Command::Bench(args) => cmd_bench(args),
        Command::Study { study } => cmd_study(study),
        Command::Compare { run_dirs, out, force } => {
            let out = out.unwrap_or_else(|| PathBuf::from("compare"));
            match compare_in(&run_dirs, &out, force) {
                Ok(w) => {
                    print_written(&w);
                    ExitCode::SUCCESS
                }
                Err((code, e)) => fail(code, e),
            }
        }
        Command::Report { run_dir } => match report_in(&run_dir) {
            Ok(w) => {
                print_written(&w);
                ExitCode::SUCCESS
            }
            Err((code, e)) => fail(code, e),
        },
        Command::Run(args) => cmd_run(args),
    }
}

/// `sloshsph run`: a case from start to end, or `--resume RUN_DIR`.
fn cmd_run(
    RunArgs { case, resume, out, backend, adapter, profile, workgroup, set, threads, force, quiet, report }: RunArgs,
) -> ExitCode {
    let loaded = match &case {
        Some(c) => match load_case(c, &set) {
            Ok(l) => Some(l),
            Err(code) => return code,
        },
        None => None,
    };
    let threads = match thread_count(threads) {
        Ok(t) => t,
        Err(code) => return code,
    };
    let pool = match JoinedPool::new(threads) {
        Ok(p) => p,
        Err(e) => return fail(exit::FAILED, format!("cannot start {threads} threads: {e}")),
    };
    let out_dir = match (&resume, &loaded) {
        (Some(dir), _) => dir.clone(),
        (None, Some(l)) => out.unwrap_or_else(|| PathBuf::from(&l.case.output.directory)),
        (None, None) => unreachable!("clap requires a case or --resume"),
    };
    let backend = backend.choice(adapter, profile, workgroup);
    let opts = RunOptions { out_dir, force, quiet, threads, backend };
    install_signal_handler();
    let result = pool.install(|| match &loaded {
        Some(l) => run_case(l, &opts),
        None => crate::run::resume_run(&opts, &set),
    });
    match result {
        Ok(s) if s.status == "completed" => {
            if report {
                match report_in(&opts.out_dir) {
                    Ok(w) => {
                        crate::note!("report: {}", w.path.display());
                        for item in w.left_out.iter().filter(|_| !opts.quiet) {
                            crate::note!("report: left out: {item}");
                        }
                    }
                    Err((code, e)) => {
                        return fail(code, format!("the run completed but its report failed: {e}"));
                    }
                }
            }
            ExitCode::SUCCESS
        }
        Ok(s) if s.status == "interrupted" => ExitCode::from(exit::INTERRUPTED),
        Ok(s) => fail(exit::FAILED, s.message.unwrap_or_default()),
        Err(e) => fail(e.exit_code(), e),
    }
}

/// `sloshsph check CASE`.
fn cmd_check(CheckArgs { case, set, gpu, adapter }: CheckArgs) -> ExitCode {
    let loaded = match load_case(&case, &set) {
        Ok(l) => l,
        Err(code) => return code,
    };
    let gpu_adapter = (gpu || adapter.is_some()).then_some(adapter.as_deref());
    match crate::check::check(&loaded, gpu_adapter) {
        Ok((text, None)) => {
            crate::console::out_text(&text);
            ExitCode::SUCCESS
        }
        Ok((text, Some(gpu))) => {
            crate::console::out_text(&text);
            fail(exit::BACKEND, crate::exit::RunError::Backend(format!("GPU: {gpu}")))
        }
        Err(e) => fail(exit::BAD_INPUT, e),
    }
}

/// `sloshsph bench`.
fn cmd_bench(
    BenchArgs {
        case,
        set,
        backend,
        factors,
        steps,
        warmup,
        out,
        adapter,
        workgroup,
        threads,
        cpu_limit,
        profile,
        bandwidth,
    }: BenchArgs,
) -> ExitCode {
    use crate::bench::{BenchBackend, BenchOptions, bench, table};
    let loaded = match load_case(&case, &set) {
        Ok(l) => l,
        Err(code) => return code,
    };
    if factors.is_empty() || factors.contains(&0) || steps == 0 {
        return fail(exit::BAD_INPUT, "--factors must be positive integers and --steps at least 1");
    }
    let max_steps = sloshsph_case::validate::MAX_STEPS;
    if steps.checked_add(warmup).is_none_or(|n| n as f64 > max_steps) {
        return fail(
            exit::BAD_INPUT,
            format!(
                "--steps {} and --warmup {} make more than the limit of {} steps of one run",
                sloshsph_case::numbers::count(steps as f64),
                sloshsph_case::numbers::count(warmup as f64),
                sloshsph_case::numbers::count(max_steps)
            ),
        );
    }
    if [out.clone(), out.with_extension("svg")].iter().any(|p| std::fs::symlink_metadata(p).is_ok()) {
        return fail(
            exit::BAD_INPUT,
            format!(
                "{} or {} exists: bench does not overwrite; remove it or choose another --out",
                out.display(),
                out.with_extension("svg").display()
            ),
        );
    }
    if let Some(parent) = out.parent().filter(|p| !p.as_os_str().is_empty())
        && !parent.is_dir()
    {
        return fail(exit::BAD_INPUT, format!("{}: no such directory for --out", parent.display()));
    }
    // --profile also writes FILE.passes.csv, a new file as well: refused before the bench runs.
    let passes_csv = out.with_extension("passes.csv");
    if profile && std::fs::symlink_metadata(&passes_csv).is_ok() {
        return fail(
            exit::BAD_INPUT,
            format!("{} exists: bench does not overwrite; remove it or choose another --out", passes_csv.display()),
        );
    }
    let threads = match thread_count(threads) {
        Ok(t) => t,
        Err(code) => return code,
    };
    let backends = match backend {
        BenchWhich::Gpu => vec![BenchBackend::Gpu],
        BenchWhich::Cpu => vec![BenchBackend::Cpu],
        BenchWhich::Both => vec![BenchBackend::Gpu, BenchBackend::Cpu],
    };
    let pool = match JoinedPool::new(threads) {
        Ok(p) => p,
        Err(e) => return fail(exit::FAILED, format!("cannot start {threads} threads: {e}")),
    };
    if bandwidth.is_some_and(|b| !(b.is_finite() && b > 0.0)) {
        return fail(exit::BAD_INPUT, "--bandwidth must be a positive number of GB/s");
    }
    let bandwidth = bandwidth.map(|b| b * 1e9);
    let opts = BenchOptions {
        backends,
        factors,
        steps,
        warmup,
        out,
        adapter,
        workgroup,
        cpu_limit_s: cpu_limit,
        profile,
        bandwidth,
    };
    match pool.install(|| bench(&loaded, &opts)) {
        Ok(rows) => {
            crate::console::out_text(&table(&rows));
            crate::say!("wrote {} and {}", opts.out.display(), opts.out.with_extension("svg").display());
            ExitCode::SUCCESS
        }
        Err(e) if e.contains("adapter") => {
            fail(exit::BACKEND, format!("{e}. The CPU backend runs everywhere: --backend cpu"))
        }
        Err(e) => fail(exit::FAILED, e),
    }
}

/// `sloshsph study spacing CASE`.
fn cmd_study(study: Study) -> ExitCode {
    let Study::Spacing { case, factors, out, backend, set, force, resume, quiet } = study;
    let loaded = match load_case(&case, &set) {
        Ok(l) => l,
        Err(code) => return code,
    };
    if let Err(e) = crate::study::levels::check_factors(&factors) {
        return fail(exit::BAD_INPUT, e);
    }
    // Input errors (a level that is not a valid case) before anything runs.
    let mut levels = Vec::with_capacity(factors.len());
    for &k in &factors {
        match crate::study::levels::level(&loaded, k) {
            Ok(l) => levels.push((k, l)),
            Err(e) => return fail(exit::BAD_INPUT, e),
        }
    }
    let backend = match backend {
        Backend::Auto => BackendChoice::Auto { adapter: None },
        Backend::Gpu => {
            BackendChoice::Gpu { adapter: None, profile: false, workgroup: sloshsph_facade::DEFAULT_WORKGROUP }
        }
        Backend::Cpu => BackendChoice::Cpu,
    };
    let out = out.unwrap_or_else(|| PathBuf::from(format!("{}-spacing", loaded.case.output.directory)));
    let code = |e: crate::exit::RunError| fail(e.exit_code(), e);
    let inputs = crate::inputs::of_case(&loaded);
    let owner = if resume {
        crate::run_dir::RunDir::open_kind(&out, crate::run_dir::Kind::Study)
    } else {
        crate::run_dir::RunDir::create(&out, crate::run_dir::Kind::Study, force, &inputs)
    };
    let mut owner = match owner {
        Ok(o) => o,
        Err(e) => return code(e),
    };
    install_signal_handler();
    let opts = crate::study::StudyOptions { factors, out, backend, force, quiet, resume };
    match crate::study::spacing(&loaded, &levels, &opts, &mut owner) {
        Ok(end) => study_end(&end, &opts, &case, &set),
        Err(e) => code(e),
    }
}

/// What a study says at its end, and its exit code.
fn study_end(
    end: &crate::study::StudyEnd,
    opts: &crate::study::StudyOptions,
    case: &std::path::Path,
    set: &[String],
) -> ExitCode {
    use crate::study::StudyEnd;
    let table = opts.out.join("spacing.md");
    match end {
        StudyEnd::Completed => {
            crate::say!("wrote {}", table.display());
            ExitCode::SUCCESS
        }
        StudyEnd::Failed(ks) => {
            let names: Vec<String> = ks.iter().map(|k| format!("dx/{k}")).collect();
            let (which, says) = if ks.len() == 1 {
                ("level", "its run directory says")
            } else {
                ("levels", "their run directories say")
            };
            fail(
                exit::FAILED,
                format!(
                    "{which} {} failed ({says} why); the other levels are kept and in the table: {}",
                    names.join(", "),
                    table.display()
                ),
            )
        }
        StudyEnd::Interrupted(k) => {
            let sets: String = set.iter().map(|s| format!(" --set {s}")).collect();
            let f: Vec<String> = opts.factors.iter().map(u32::to_string).collect();
            crate::note!(
                "study interrupted at level dx/{k}: the levels before it are kept (table so far: {}); continue with: sloshsph study spacing {} --factors {}{sets} --out {} --resume",
                table.display(),
                case.display(),
                f.join(","),
                opts.out.display()
            );
            ExitCode::from(exit::INTERRUPTED)
        }
    }
}
