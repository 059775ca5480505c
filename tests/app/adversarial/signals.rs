//! `study` obeys the signal rules of `run` (docs/reliability.md, "Ctrl-C and SIGTERM").

use super::*;
use std::fs;

/// Starts `study spacing` of the tiny paper case at factors 1 and 2 into `dir/st` through
/// `bash -c SCRIPT` (which ends with `exec "$0" "$@"`), waits until its first level has written
/// a few rows, sends `signal` and returns its output.
fn study_signalled(dir: &Path, script: &str, signal: &str) -> Output {
    let bin = std::env::var("SLOSHSPH_BIN").unwrap_or_else(|_| env!("CARGO_BIN_EXE_sloshsph").to_string());
    let p = paper();
    let mut args = vec!["study", "spacing", p.as_str(), "--factors", "1,2", "--out", "st", "--backend", "cpu"];
    args.extend(["--quiet", "--set", "time.end=20"]);
    args.extend(TINY);
    let child = Command::new("bash")
        .current_dir(dir)
        .args(["-c", script, &bin])
        .args(&args)
        .env("XDG_RUNTIME_DIR", std::env::temp_dir())
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let t0 = Instant::now();
    while fs::read_to_string(dir.join("st/k1/timeseries.csv")).map_or(0, |s| s.lines().count()) < 5 {
        assert!(t0.elapsed() < Duration::from_secs(60), "the study wrote no rows");
        std::thread::sleep(Duration::from_millis(10));
    }
    assert!(Command::new("kill").args([signal, &child.id().to_string()]).status().unwrap().success());
    let t0 = Instant::now();
    let mut child = child;
    while child.try_wait().unwrap().is_none() {
        if t0.elapsed() > Duration::from_secs(60) {
            let _ = child.kill();
            panic!("the study did not stop within 60 s of {signal}");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    child.wait_with_output().unwrap()
}

/// SIGINT or SIGTERM to `study`: exit 130, the level it was running keeps its summary
/// ("interrupted") and checkpoint, and no `.sloshsph-staging` is left (it left a level without
/// either, and the staging directory behind); started with SIGINT ignored, as a script's
/// background job is, `kill -INT` still stops it (it ran to the end with exit 0).
#[test]
#[ignore = "study's signal handling comes with its level loop's rewrite; enable it then"]
fn study_obeys_the_signal_rules() {
    for (script, signal) in
        [("exec \"$0\" \"$@\"", "-INT"), ("exec \"$0\" \"$@\"", "-TERM"), ("trap '' INT; exec \"$0\" \"$@\"", "-INT")]
    {
        let d = sloshsph::tempdir::tempdir().unwrap();
        let dir = d.path();
        let o = study_signalled(dir, script, signal);
        assert_eq!(o.status.code(), Some(130), "{script} {signal}: {}", text(&o));
        let s: serde_json::Value =
            serde_json::from_str(&fs::read_to_string(dir.join("st/k1/summary.json")).unwrap()).unwrap();
        assert_eq!(s["status"], "interrupted", "{script} {signal}");
        assert!(dir.join("st/k1/checkpoint.bin").is_file(), "{script} {signal}: no checkpoint");
        assert!(!dir.join("st/.sloshsph-staging").exists(), "{script} {signal}: staging left behind");
    }
}
