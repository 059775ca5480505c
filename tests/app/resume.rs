//! Checkpoints and resume: a run interrupted by SIGTERM or SIGINT, killed after a periodic
//! checkpoint (CPU and GPU), or interrupted twice in a chain, then resumed, writes byte-identical
//! outputs to an uninterrupted run (same backend).

use std::path::Path;
use std::process::Command;
use std::time::{Duration, Instant};

use crate::common;

fn sloshsph() -> Command {
    Command::new(env!("CARGO_BIN_EXE_sloshsph"))
}

/// The files compared, the snapshot of the state at time.end (step 3000, written whatever the
/// interval) among them.
const OUTPUTS: [&str; 8] = [
    "timeseries.csv",
    "wall_pressure.csv",
    "particles/002500.csv",
    "particles/fluid_002500.vtu",
    "particles/003000.csv",
    "particles/fluid_003000.vtu",
    "fluid.pvd",
    "walls.pvd",
];

fn same_outputs(a: &Path, b: &Path, files: &[&str]) {
    for f in files {
        let (x, y) = (std::fs::read(a.join(f)).unwrap(), std::fs::read(b.join(f)).unwrap());
        assert!(x == y, "{f} differs between {} and {}", a.display(), b.display());
    }
}

/// The run's arguments; `backend` is `cpu`, `gpu` or `gpu:ADAPTER`.
fn args(backend: &str, end: &str, extra: &[&str]) -> Vec<String> {
    let (backend, adapter) = backend.split_once(':').map_or((backend, None), |(b, a)| (b, Some(a)));
    let mut v: Vec<String> =
        ["--backend", backend, "--quiet", "--set", &format!("time.end={end}"), "--set", "time.settling=0.5"]
            .iter()
            .map(|s| s.to_string())
            .collect();
    if let Some(a) = adapter {
        v.extend(["--adapter".to_string(), a.to_string()]);
    }
    v.extend(["--set".to_string(), "output.snapshot_interval=0.5".to_string()]);
    for e in extra {
        v.extend(["--set".to_string(), e.to_string()]);
    }
    v
}

#[test]
fn sigterm_then_resume_is_bit_identical_to_an_uninterrupted_run() {
    let dir = sloshsph::tempdir::tempdir().unwrap();
    let (a, b) = (dir.path().join("a"), dir.path().join("b"));
    let st = sloshsph()
        .args(["run", "cases/ono2007-sloshing.toml", "--out"])
        .arg(&a)
        .args(args("cpu", "3.0", &[]))
        .status()
        .unwrap();
    assert!(st.success());
    let mut child = sloshsph()
        .args(["run", "cases/ono2007-sloshing.toml", "--out"])
        .arg(&b)
        .args(args("cpu", "3.0", &[]))
        .spawn()
        .unwrap();
    // Interrupt once the run has written some rows.
    let t0 = Instant::now();
    loop {
        let rows = std::fs::read_to_string(b.join("timeseries.csv")).map(|s| s.lines().count()).unwrap_or(0);
        if rows > 60 || t0.elapsed() > Duration::from_secs(60) {
            break;
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    let st = Command::new("kill").args(["-TERM", &child.id().to_string()]).status().unwrap();
    assert!(st.success());
    let code = child.wait().unwrap().code();
    assert_eq!(code, Some(130), "an interrupted run exits with 130");
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(b.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["status"], "interrupted");
    let at = summary["steps_done"].as_u64().unwrap();
    assert!(at > 0 && at < 3000, "interrupted at step {at}");
    assert!(b.join("checkpoint.bin").exists());
    let st = sloshsph().args(["run", "--backend", "cpu", "--quiet", "--resume"]).arg(&b).status().unwrap();
    assert!(st.success());
    same_outputs(&a, &b, &OUTPUTS);
}

/// Starts a run of the paper's case into `out`, waits until `ready(out)` and sends `sig`; returns
/// the exit code.
fn interrupt(
    out: &Path,
    backend: &str,
    end: &str,
    extra: &[&str],
    ready: impl Fn(&Path) -> bool,
    sig: &str,
) -> Option<i32> {
    interrupt_case("cases/ono2007-sloshing.toml", out, backend, end, extra, ready, sig)
}

/// As `interrupt`, for any case file.
fn interrupt_case(
    case: &str,
    out: &Path,
    backend: &str,
    end: &str,
    extra: &[&str],
    ready: impl Fn(&Path) -> bool,
    sig: &str,
) -> Option<i32> {
    let mut child = sloshsph().args(["run", case, "--out"]).arg(out).args(args(backend, end, extra)).spawn().unwrap();
    let t0 = Instant::now();
    while !ready(out) && t0.elapsed() < Duration::from_secs(120) {
        std::thread::sleep(Duration::from_millis(5));
    }
    assert!(Command::new("kill").args([sig, &child.id().to_string()]).status().unwrap().success());
    child.wait().unwrap().code()
}

fn rows(out: &Path) -> usize {
    std::fs::read_to_string(out.join("timeseries.csv")).map(|s| s.lines().count()).unwrap_or(0)
}

#[test]
fn sigint_then_resume_is_bit_identical() {
    let dir = sloshsph::tempdir::tempdir().unwrap();
    let (a, b) = (dir.path().join("a"), dir.path().join("b"));
    let st =
        sloshsph().args(["run", "cases/ono2007-sloshing.toml", "--out"]).arg(&a).args(args("cpu", "3.0", &[])).status();
    assert!(st.unwrap().success());
    assert_eq!(interrupt(&b, "cpu", "3.0", &[], |o| rows(o) > 120, "-INT"), Some(130));
    let st = sloshsph().args(["run", "--backend", "cpu", "--quiet", "--resume"]).arg(&b).status().unwrap();
    assert!(st.success());
    same_outputs(&a, &b, &OUTPUTS);
    assert!(!b.join("checkpoint.bin").exists(), "a completed run keeps no checkpoint");
}

/// SIGKILL (no handler runs) after a periodic checkpoint: the CSVs hold rows past it, which the
/// resume cuts off and rewrites identically.
#[test]
fn sigkill_after_a_periodic_checkpoint_then_resume_is_bit_identical() {
    let case = "cases/ono2007-sloshing.toml";
    killed_and_resumed_equals_uninterrupted(case, "3.0", &[], &["output.checkpoint_every=500"], 100, &OUTPUTS);
}

/// Runs `case` to `end` uninterrupted, and again with `checkpointing` overrides killed (SIGKILL)
/// once it has a checkpoint and more than `after_rows` rows, then resumed: the `files` of the two
/// are byte-identical.
fn killed_and_resumed_equals_uninterrupted(
    case: &str,
    end: &str,
    extra: &[&str],
    checkpointing: &[&str],
    after_rows: usize,
    files: &[&str],
) {
    let dir = sloshsph::tempdir::tempdir().unwrap();
    let (a, b) = (dir.path().join("a"), dir.path().join("b"));
    let st = sloshsph().args(["run", case, "--out"]).arg(&a).args(args("cpu", end, extra)).status();
    assert!(st.unwrap().success());
    let ready = |o: &Path| o.join("checkpoint.bin").exists() && rows(o) > after_rows;
    let with: Vec<&str> = extra.iter().chain(checkpointing).copied().collect();
    let code = interrupt_case(case, &b, "cpu", end, &with, ready, "-KILL");
    assert_eq!(code, None, "killed by a signal");
    let st = sloshsph().args(["run", "--backend", "cpu", "--quiet", "--resume"]).arg(&b).status().unwrap();
    assert!(st.success());
    same_outputs(&a, &b, files);
}

/// A chain: interrupted, resumed and interrupted again, resumed to the end.
#[test]
fn a_chain_of_interrupts_and_resumes_is_bit_identical() {
    let dir = sloshsph::tempdir::tempdir().unwrap();
    let (a, b) = (dir.path().join("a"), dir.path().join("b"));
    let st =
        sloshsph().args(["run", "cases/ono2007-sloshing.toml", "--out"]).arg(&a).args(args("cpu", "3.0", &[])).status();
    assert!(st.unwrap().success());
    assert_eq!(interrupt(&b, "cpu", "3.0", &[], |o| rows(o) > 30, "-TERM"), Some(130));
    let first = rows(&b);
    let mut child = sloshsph().args(["run", "--backend", "cpu", "--quiet", "--resume"]).arg(&b).spawn().unwrap();
    let t0 = Instant::now();
    while rows(&b) < first + 60 && t0.elapsed() < Duration::from_secs(120) {
        std::thread::sleep(Duration::from_millis(5));
    }
    assert!(Command::new("kill").args(["-INT", &child.id().to_string()]).status().unwrap().success());
    assert_eq!(child.wait().unwrap().code(), Some(130));
    let st = sloshsph().args(["run", "--backend", "cpu", "--quiet", "--resume"]).arg(&b).status().unwrap();
    assert!(st.success());
    same_outputs(&a, &b, &OUTPUTS);
}

#[test]
fn resume_from_a_periodic_checkpoint_on_the_gpu_is_bit_identical() {
    // lavapipe where there is a Vulkan driver, else llvmpipe GL; skipped without any adapter.
    let Some(adapter) = common::gpu::adapter() else { return };
    let dir = sloshsph::tempdir::tempdir().unwrap();
    let (a, b) = (dir.path().join("a"), dir.path().join("b"));
    let st = sloshsph()
        .args(["run", "cases/ono2007-sloshing.toml", "--out"])
        .arg(&a)
        .args(args("gpu", "2.6", &[]))
        .args(["--adapter", adapter])
        .status()
        .unwrap();
    assert!(st.success());
    let st = sloshsph()
        .args(["run", "cases/ono2007-sloshing.toml", "--out"])
        .arg(dir.path().join("c"))
        .args(args("gpu", "2.6", &["output.checkpoint_every=700"]))
        .args(["--adapter", adapter])
        .status()
        .unwrap();
    assert!(st.success());
    let files = ["timeseries.csv", "wall_pressure.csv", "particles/002500.csv", "particles/002600.csv", "fluid.pvd"];
    // Checkpointing does not perturb the run…
    same_outputs(&a, &dir.path().join("c"), &files);
    // … and killing it after a checkpoint and resuming rewrites the rest identically.
    let ready = |o: &Path| o.join("checkpoint.bin").exists();
    let on_gpu = format!("gpu:{adapter}");
    assert_eq!(interrupt(&b, &on_gpu, "2.6", &["output.checkpoint_every=700"], ready, "-KILL"), None);
    let st = sloshsph()
        .args(["run", "--backend", "gpu", "--adapter", adapter, "--quiet", "--resume"])
        .arg(&b)
        .status()
        .unwrap();
    assert!(st.success());
    same_outputs(&a, &b, &files);
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(b.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["steps_done"], 2600);
    // The rate counts only the steps the resumed process ran: from its checkpoint (a multiple of
    // 700 steps) to 2600.
    let own_steps = summary["particle_steps_per_second"].as_f64().unwrap() * summary["wall_seconds"].as_f64().unwrap()
        / summary["counts"]["total"].as_f64().unwrap();
    assert!((1..=3).any(|m| (own_steps - (2600.0 - 700.0 * m as f64)).abs() < 1.0), "{own_steps} steps in the rate");
}

#[test]
fn resume_without_a_checkpoint_is_a_clear_error() {
    let dir = sloshsph::tempdir::tempdir().unwrap();
    let o = sloshsph().args(["run", "--resume"]).arg(dir.path()).output().unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("checkpoint"));
}

/// A blow-up leaves the last good state (the start of the failing batch) as the checkpoint:
/// resuming from it unchanged replays the blow-up exactly (same step, same particle); only the
/// scheme and the end time may change on resume.
#[test]
fn blow_up_leaves_the_last_good_state_to_resume_from() {
    let dir = sloshsph::tempdir::tempdir().unwrap();
    let out = dir.path().join("run");
    let o = sloshsph()
        .args(["run", "cases/ono2007-sloshing.toml", "--backend", "cpu", "--quiet", "--out"])
        .arg(&out)
        .args(["--set", "scheme.negative_pressure=\"keep\"", "--set", "time.end=3.0"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(1));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("step 438") && err.contains("particle 1172") && err.contains("last good state (step 385"),
        "{err}"
    );
    let (header, state) = sloshsph::checkpoint::read(&out.join("checkpoint.bin")).unwrap();
    assert_eq!(header.step, 385);
    let fields = sloshsph2d::schemes::of_kind(header.case.scheme.kind).fields;
    let state = sloshsph2d::fields::StepState::decode(fields, &state.bytes).unwrap();
    assert!(state.get::<sloshsph2d::shared::dim::Vector>("pos").iter().all(|p| p.is_finite()));
    let o = sloshsph().args(["run", "--resume"]).arg(&out).args(["--set", "time.dt=1e-4"]).output().unwrap();
    assert_eq!(o.status.code(), Some(2));
    let o = sloshsph().args(["run", "--backend", "cpu", "--quiet", "--resume"]).arg(&out).output().unwrap();
    assert_eq!(o.status.code(), Some(1));
    let again = String::from_utf8_lossy(&o.stderr);
    assert!(again.contains("step 438") && again.contains("particle 1172"), "{again}");
}

/// The δ-SPH scheme (carried density in the checkpoint, gauges.csv among the outputs): SIGKILL
/// after a periodic checkpoint, then resume, gives the uninterrupted run's files byte for byte.
#[test]
fn delta_sph_sigkill_then_resume_is_bit_identical() {
    let files = ["timeseries.csv", "wall_pressure.csv", "gauges.csv", "particles/000800.csv"];
    let (extra, checkpointing) = (["particles.spacing=0.05"], ["output.checkpoint_every=600"]);
    killed_and_resumed_equals_uninterrupted(
        "cases/paper-tank-delta-sph.toml",
        "1.2",
        &extra,
        &checkpointing,
        60,
        &files,
    );
}

/// A 3-D run (the lab cylinder, coarse: 3-D vectors and loads in the checkpoint and the files):
/// SIGKILL after a periodic checkpoint, then resume, gives the uninterrupted run's files byte
/// for byte.
#[test]
fn cylinder_sigkill_then_resume_is_bit_identical() {
    let files = ["timeseries.csv", "wall_pressure.csv", "gauges.csv", "particles/000400.csv"];
    let extra = ["particles.spacing=0.0625", "tank.height=0.625"];
    killed_and_resumed_equals_uninterrupted(
        "cases/cylinder-lab.toml",
        "1.0",
        &extra,
        &["output.checkpoint_every=400"],
        30,
        &files,
    );
}
