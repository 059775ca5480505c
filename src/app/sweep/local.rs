//! Local execution: up to `jobs` points at once, each a `sloshsph sweep run-one` child with
//! cores/jobs threads, its output in `SWEEP_DIR/logs/NNN-label.log`. Completed and failed points
//! are skipped, interrupted ones resumed from their checkpoints. Ctrl-C or SIGTERM stops starting
//! points and passes SIGTERM on to the running ones, which write checkpoints and stop; running
//! the sweep again continues from there.

use super::manifest::{Manifest, State};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

/// Set by Ctrl-C / SIGTERM in the sweep process.
static STOP: AtomicBool = AtomicBool::new(false);
/// Process ids of the running children, for passing a SIGTERM on.
static CHILDREN: Mutex<Vec<u32>> = Mutex::new(Vec::new());

/// What the local sweep did.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Tally {
    pub total: usize,
    /// Already completed before this execution.
    pub skipped: usize,
    pub completed: usize,
    pub failed: usize,
    pub interrupted: usize,
    /// Points another process was running (their run directory's lock was held) until the
    /// grace below ran out: running, not failed.
    pub busy: usize,
    /// Points another process (a second sweep into the same directory) completed while this
    /// one ran: found completed when their turn came, not counted as this sweep's.
    pub elsewhere: usize,
}

/// How long a point whose run directory is locked by another process is retried, once a
/// second: long enough for the children of a killed sweep to checkpoint and stop.
const BUSY_GRACE: Duration = Duration::from_secs(10);

pub struct LocalOptions {
    pub jobs: usize,
    /// Threads per run; None: cores / jobs (at least 1).
    pub threads: Option<usize>,
    /// `--backend` passed to each point.
    pub backend: String,
    /// The sloshsph executable the children run.
    pub exe: PathBuf,
}

/// Runs every point that is not done; returns the tally.
pub fn run(dir: &Path, m: &Manifest, opts: &LocalOptions) -> Result<Tally, String> {
    install_handler();
    let states = super::states(dir, m);
    let mut tally = Tally { total: m.points.len(), ..Tally::default() };
    let mut todo: Vec<usize> = Vec::new();
    for (i, s) in states.iter().enumerate() {
        match s {
            State::Completed => tally.skipped += 1,
            State::Failed(_) => tally.failed += 1,
            _ => todo.push(i),
        }
    }
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let jobs = opts.jobs.max(1).min(todo.len().max(1));
    let threads = opts.threads.unwrap_or((cores / jobs).max(1));
    crate::note!(
        "sweep {}: {} points, {} completed before, {} failed before, {} to run: {jobs} at a time with {threads} thread(s) each ({cores} cores)",
        m.name,
        m.points.len(),
        tally.skipped,
        tally.failed,
        todo.len()
    );
    let started = Instant::now();
    let mut queue = Queue { todo: todo.into_iter().map(|i| (i, None, started)).collect() };
    let mut running: Vec<(usize, Child, Option<Instant>)> = Vec::new();
    loop {
        while running.len() < jobs && !STOP.load(Ordering::SeqCst) {
            let Some((i, busy_since)) = queue.next_ready() else { break };
            // Another sweep may have completed it meanwhile (then its run-one finds it done).
            if super::manifest::state(&m.run_dir(dir, i)) == State::Completed {
                tally.elsewhere += 1;
                progress(m, &tally, running.len(), &started, i, "completed by another process");
                continue;
            }
            let child = spawn(dir, m, i, threads, opts)?;
            CHILDREN.lock().unwrap_or_else(|e| e.into_inner()).push(child.id());
            running.push((i, child, busy_since));
        }
        if running.is_empty() && (queue.todo.is_empty() || STOP.load(Ordering::SeqCst)) {
            break;
        }
        std::thread::sleep(Duration::from_millis(50));
        let mut k = 0;
        while k < running.len() {
            // The list stays locked from reaping to removal, so a SIGTERM is never sent to a
            // reaped (and possibly reused) process id.
            let status = {
                let mut pids = CHILDREN.lock().unwrap_or_else(|e| e.into_inner());
                let st = running[k].1.try_wait().map_err(|e| format!("waiting for a run: {e}"))?;
                let id = running[k].1.id();
                if st.is_some() {
                    pids.retain(|&p| p != id);
                }
                st
            };
            let Some(status) = status else {
                k += 1;
                continue;
            };
            let (i, _child, busy_since) = running.swap_remove(k);
            if status.code() == Some(crate::exit::BUSY as i32) {
                let since = busy_since.unwrap_or_else(Instant::now);
                if since.elapsed() < BUSY_GRACE {
                    queue.todo.push((i, Some(since), Instant::now() + Duration::from_secs(1)));
                    continue;
                }
            }
            let what = outcome(dir, m, i, status, &mut tally);
            progress(m, &tally, running.len(), &started, i, &what);
        }
    }
    if STOP.load(Ordering::SeqCst) {
        tally.interrupted += queue.todo.len();
    }
    Ok(tally)
}

/// The points still to start: (index, when it was first found busy, not before when); a busy
/// one waits a second between tries.
struct Queue {
    todo: Vec<(usize, Option<Instant>, Instant)>,
}

impl Queue {
    fn next_ready(&mut self) -> Option<(usize, Option<Instant>)> {
        let now = Instant::now();
        let k = self.todo.iter().position(|&(_, _, not_before)| now >= not_before)?;
        let (i, since, _) = self.todo.remove(k);
        Some((i, since))
    }
}

/// How point `i` ended, counted in the tally. The run directory says how; the exit status only
/// adds to it (a process can die at exit, e.g. in a graphics driver's teardown, after its run
/// completed and wrote everything).
fn outcome(dir: &Path, m: &Manifest, i: usize, status: std::process::ExitStatus, tally: &mut Tally) -> String {
    let log = log_path(dir, m, i);
    if status.code() == Some(crate::exit::BUSY as i32) {
        tally.busy += 1;
        return format!("running in another process (its run directory is locked; see {})", log.display());
    }
    let (what, count) = match (super::manifest::state(&m.run_dir(dir, i)), status.success()) {
        (State::Completed, true) => ("completed".to_string(), &mut tally.completed),
        (State::Completed, false) => {
            (format!("completed (the process then exited with {status}; see {})", log.display()), &mut tally.completed)
        }
        (State::Resumable(_), _) if status.code() == Some(130) => {
            ("interrupted (checkpoint written)".to_string(), &mut tally.interrupted)
        }
        (State::Failed(why), _) => (format!("FAILED: {why}"), &mut tally.failed),
        (_, _) => (format!("FAILED ({status}; see {})", log.display()), &mut tally.failed),
    };
    *count += 1;
    what
}

fn log_path(dir: &Path, m: &Manifest, i: usize) -> PathBuf {
    dir.join("logs").join(format!("{i:03}-{}.log", m.points[i].label))
}

fn spawn(dir: &Path, m: &Manifest, i: usize, threads: usize, opts: &LocalOptions) -> Result<Child, String> {
    let log_file = log_path(dir, m, i);
    let log = match crate::exclusive::open_existing(&log_file, true) {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => crate::exclusive::create_new(&log_file),
        other => other,
    }
    .map_err(|e| format!("cannot open {}: {e}", log_file.display()))?;
    let err = log.try_clone().map_err(|e| format!("{}: {e}", log_file.display()))?;
    let mut cmd = Command::new(&opts.exe);
    stop_with_parent(&mut cmd);
    cmd.args(["sweep", "run-one"])
        .arg(dir)
        .args(["--index", &i.to_string(), "--threads", &threads.to_string(), "--backend", &opts.backend])
        .stdin(Stdio::null())
        .stdout(log)
        .stderr(err)
        .spawn()
        .map_err(|e| format!("cannot start {}: {e}", opts.exe.display()))
}

/// One line per finished point: counts, elapsed time and an estimate of the time left.
fn progress(m: &Manifest, t: &Tally, running: usize, started: &Instant, i: usize, what: &str) {
    let done_now = t.completed + t.failed + t.interrupted;
    let finished = t.skipped + t.elsewhere + t.completed + t.failed;
    let elapsed = started.elapsed().as_secs_f64();
    let left = t.total.saturating_sub(finished + t.interrupted);
    let eta = if t.completed > 0 && !STOP.load(Ordering::SeqCst) {
        format!(", about {:.0} s left", elapsed / done_now as f64 * left as f64)
    } else {
        String::new()
    };
    crate::note!(
        "[{finished}/{}] point {i:03} ({}) {what} — {} completed, {} failed, {running} running, {:.1} s elapsed{eta}",
        t.total,
        m.points[i].label,
        t.skipped + t.elsewhere + t.completed,
        t.failed,
        elapsed
    );
}

/// Ctrl-C / SIGTERM: stop starting points and pass SIGTERM on to the running ones.
fn install_handler() {
    let res = ctrlc::set_handler(|| {
        STOP.store(true, Ordering::SeqCst);
        for &pid in CHILDREN.lock().unwrap_or_else(|e| e.into_inner()).iter() {
            terminate(pid);
        }
    });
    if let Err(e) = res {
        crate::note!("warning: cannot catch Ctrl-C / SIGTERM ({e}): an interrupted sweep will not checkpoint its runs");
    }
}

/// A child gets SIGTERM when the sweep process dies, also by SIGKILL (it then checkpoints and
/// stops, as on Ctrl-C), so that a killed sweep leaves no run going on behind it. The sweep
/// spawns its children from the main thread, which lives as long as the process.
#[cfg(target_os = "linux")]
fn stop_with_parent(cmd: &mut Command) {
    use std::os::unix::process::CommandExt;
    let parent = std::process::id() as libc::pid_t;
    // SAFETY: prctl, getppid and raise are async-signal-safe; nothing else runs between fork
    // and exec.
    unsafe {
        cmd.pre_exec(move || {
            libc::prctl(libc::PR_SET_PDEATHSIG, libc::SIGTERM);
            // The parent died before prctl: stop now.
            if libc::getppid() != parent {
                libc::raise(libc::SIGTERM);
            }
            Ok(())
        });
    }
}

#[cfg(not(target_os = "linux"))]
fn stop_with_parent(_cmd: &mut Command) {}

#[cfg(unix)]
fn terminate(pid: u32) {
    // SAFETY: kill(2) on a child this process started and has not reaped (see `run`).
    unsafe {
        libc::kill(pid as libc::pid_t, libc::SIGTERM);
    }
}

#[cfg(not(unix))]
fn terminate(_pid: u32) {}

/// Whether the sweep was interrupted.
pub fn stopped() -> bool {
    STOP.load(Ordering::SeqCst)
}
