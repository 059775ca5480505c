//! Checkpoints and resume: a run interrupted by SIGTERM and resumed, and a run resumed from a
//! periodic checkpoint, write byte-identical outputs to an uninterrupted run (same backend).

use std::path::Path;
use std::process::Command;
use std::time::{Duration, Instant};

mod common;

fn sloshsph() -> Command {
    Command::new(env!("CARGO_BIN_EXE_sloshsph"))
}

const OUTPUTS: [&str; 6] = [
    "timeseries.csv",
    "wall_pressure.csv",
    "particles/002500.csv",
    "particles/fluid_002500.vtu",
    "fluid.pvd",
    "walls.pvd",
];

fn same_outputs(a: &Path, b: &Path, files: &[&str]) {
    for f in files {
        let (x, y) = (std::fs::read(a.join(f)).unwrap(), std::fs::read(b.join(f)).unwrap());
        assert!(x == y, "{f} differs between {} and {}", a.display(), b.display());
    }
}

fn args(backend: &str, end: &str, extra: &[&str]) -> Vec<String> {
    let mut v: Vec<String> =
        ["--backend", backend, "--quiet", "--set", &format!("time.end={end}"), "--set", "time.settling=0.5"]
            .iter()
            .map(|s| s.to_string())
            .collect();
    v.extend(["--set".to_string(), "output.snapshot_interval=0.5".to_string()]);
    for e in extra {
        v.extend(["--set".to_string(), e.to_string()]);
    }
    v
}

#[test]
fn sigterm_then_resume_is_bit_identical_to_an_uninterrupted_run() {
    let dir = tempfile::tempdir().unwrap();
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

#[test]
fn resume_from_a_periodic_checkpoint_on_the_gpu_is_bit_identical() {
    // lavapipe where there is a Vulkan driver, else llvmpipe GL; skipped without any adapter.
    let Some(adapter) = common::gpu::adapter() else { return };
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (dir.path().join("a"), dir.path().join("b"));
    // Checkpoints every 700 steps: the last one, at step 2100, is left when the run completes.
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
        .arg(&b)
        .args(args("gpu", "2.6", &["output.checkpoint_every=700"]))
        .args(["--adapter", adapter])
        .status()
        .unwrap();
    assert!(st.success());
    let files = ["timeseries.csv", "wall_pressure.csv", "particles/002500.csv", "fluid.pvd"];
    // Checkpointing does not perturb the run…
    same_outputs(&a, &b, &files);
    // … and resuming from step 2100 rewrites the rest identically.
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
    // The rate counts only the 500 steps the resumed process ran (2100 → 2600).
    let own_steps = summary["particle_steps_per_second"].as_f64().unwrap() * summary["wall_seconds"].as_f64().unwrap()
        / summary["counts"]["total"].as_f64().unwrap();
    assert!((own_steps - 500.0).abs() < 1.0, "{own_steps} steps in the rate");
}

#[test]
fn resume_without_a_checkpoint_is_a_clear_error() {
    let dir = tempfile::tempdir().unwrap();
    let o = sloshsph().args(["run", "--resume"]).arg(dir.path()).output().unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("checkpoint"));
}

/// A blow-up leaves the last good state (the start of the failing batch) as the checkpoint:
/// resuming from it unchanged replays the blow-up exactly (same step, same particle); only the
/// scheme and the end time may change on resume.
#[test]
fn blow_up_leaves_the_last_good_state_to_resume_from() {
    let dir = tempfile::tempdir().unwrap();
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
    assert!(state.pos.iter().all(|p| p[0].is_finite() && p[1].is_finite()));
    let o = sloshsph().args(["run", "--resume"]).arg(&out).args(["--set", "time.dt=1e-4"]).output().unwrap();
    assert_eq!(o.status.code(), Some(2));
    let o = sloshsph().args(["run", "--backend", "cpu", "--quiet", "--resume"]).arg(&out).output().unwrap();
    assert_eq!(o.status.code(), Some(1));
    let again = String::from_utf8_lossy(&o.stderr);
    assert!(again.contains("step 438") && again.contains("particle 1172"), "{again}");
}
