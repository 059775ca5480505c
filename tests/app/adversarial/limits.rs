//! A write that cannot be made — a file-size limit, a full disk — stops the run with exit 4,
//! whole CSV rows and a summary that says how to go on, and leaves a run that resumes to the
//! same bytes as an uninterrupted one once there is room again.

use super::*;
use crate::reliability_util::files;
use std::fs;

/// The run of both tests: 2 s of the tiny paper case (its CSVs outgrow 20 KiB early).
fn run_args(out: &str) -> Vec<String> {
    let mut v: Vec<String> = ["run", &paper(), "--backend", "cpu", "--quiet", "--out", out].map(String::from).into();
    for s in ["particles.spacing=0.05", "time.settling=0.01", "time.end=2"] {
        v.extend(["--set".to_string(), s.to_string()]);
    }
    v
}

/// `bin ARGS` through `bash -c SCRIPT` in `dir`, bounded; the script ends with `exec "$0" "$@"`.
fn through_bash(dir: &Path, script: &str, args: &[String]) -> Output {
    let bin = std::env::var("SLOSHSPH_BIN").unwrap_or_else(|_| env!("CARGO_BIN_EXE_sloshsph").to_string());
    let mut cmd = Command::new("bash");
    cmd.current_dir(dir).args(["-c", script, &bin]).args(args).env("XDG_RUNTIME_DIR", std::env::temp_dir());
    bounded(&mut cmd, 120).expect("the run did not end")
}

/// What a stopped run must leave: exit 4, CSVs of whole rows, no temporary file, a failed
/// summary saying how to go on; then, resumed (or rerun, as the summary says) with room, the
/// outputs of the uninterrupted run `reference`.
fn stopped_then_continued(dir: &Path, o: &Output, run: &Path, reference: &Path) {
    assert_eq!(o.status.code(), Some(4), "{:?}: {}", o.status, text(o));
    for (name, bytes) in files(run) {
        assert!(!name.to_string_lossy().ends_with(".tmp"), "{} left behind", name.display());
        if name.extension().is_some_and(|x| x == "csv") && !name.starts_with("particles") {
            let t = String::from_utf8(bytes).unwrap();
            let commas = t.lines().next().map_or(0, |l| l.matches(',').count());
            assert!(t.is_empty() || t.ends_with('\n'), "{} ends in part of a row", name.display());
            assert!(t.lines().all(|l| l.matches(',').count() == commas), "{}: a torn row", name.display());
        }
    }
    let s: serde_json::Value = serde_json::from_str(&fs::read_to_string(run.join("summary.json")).unwrap()).unwrap();
    assert_eq!(s["status"], "failed");
    let message = s["message"].as_str().unwrap();
    let resumable = run.join("checkpoint.bin").exists();
    assert!(message.contains(if resumable { "--resume" } else { "--force" }), "{message}");
    let o = if resumable {
        cmd_in(dir, &["run", "--resume", run.to_str().unwrap(), "--backend", "cpu", "--quiet"], 120)
    } else {
        let mut args = run_args(run.to_str().unwrap());
        args.push("--force".into());
        cmd_in(dir, &args.iter().map(String::as_str).collect::<Vec<_>>(), 120)
    };
    assert!(o.status.success(), "{}", text(&o));
    for f in ["timeseries.csv", "wall_pressure.csv", "gauges.csv", "fluid.pvd", "particles/002000.csv"] {
        assert!(fs::read(reference.join(f)).unwrap() == fs::read(run.join(f)).unwrap(), "{f} differs");
    }
}

/// `ulimit -f 20`: the run ended by SIGXFSZ (status 153) with wall_pressure.csv cut mid-row, no
/// checkpoint and no summary; now exit 4, whole rows, and a run that continues identically.
#[test]
fn a_file_size_limit_stops_the_run_with_whole_rows() {
    let d = sloshsph::tempdir::tempdir().unwrap();
    let dir = d.path();
    let args = run_args("ref");
    assert!(cmd_in(dir, &args.iter().map(String::as_str).collect::<Vec<_>>(), 120).status.success());
    let o = through_bash(dir, "ulimit -f 20; exec \"$0\" \"$@\"", &run_args("uf"));
    stopped_then_continued(dir, &o, &dir.join("uf"), &dir.join("ref"));
}

/// A full disk (a 200 KiB tmpfs, mounted in a user namespace; skipped where none can be made):
/// the run wrote no checkpoint or summary; now its reserve gives them room, and the run copied
/// to a disk with room resumes identically.
#[test]
fn a_full_disk_leaves_a_run_that_resumes() {
    let d = sloshsph::tempdir::tempdir().unwrap();
    let dir = d.path();
    fs::create_dir(dir.join("small")).unwrap();
    let probe = Command::new("unshare")
        .args(["--user", "--map-root-user", "--mount", "mount", "-t", "tmpfs", "-o", "size=200k", "tmpfs"])
        .arg(dir.join("small"))
        .output();
    if !probe.is_ok_and(|o| o.status.success()) {
        eprintln!("a_full_disk_leaves_a_run_that_resumes skipped: no user namespace to mount a small tmpfs in");
        return;
    }
    let args = run_args("ref");
    assert!(cmd_in(dir, &args.iter().map(String::as_str).collect::<Vec<_>>(), 120).status.success());
    // The tmpfs lasts as long as the namespace: the run's files are copied out before it ends.
    let script =
        "mount -t tmpfs -o size=200k tmpfs small || exit 99; \"$0\" \"$@\"; rc=$?; cp -a small/r full; exit $rc";
    let bin = std::env::var("SLOSHSPH_BIN").unwrap_or_else(|_| env!("CARGO_BIN_EXE_sloshsph").to_string());
    let mut cmd = Command::new("unshare");
    cmd.current_dir(dir)
        .args(["--user", "--map-root-user", "--mount", "bash", "-c", script, &bin])
        .args(run_args("small/r"))
        .env("XDG_RUNTIME_DIR", std::env::temp_dir());
    let o = bounded(&mut cmd, 120).expect("the run did not end");
    stopped_then_continued(dir, &o, &dir.join("full"), &dir.join("ref"));
}
