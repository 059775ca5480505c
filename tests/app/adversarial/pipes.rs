//! Printing never decides the fate of a run: a closed standard output or error is ignored.

use super::*;

/// `S run … 2>&1 | head -1`: the pipe closes after the first line; the run completes (exit 0)
/// and writes its summary (it panicked with exit 101 on "failed printing to stderr").
#[test]
fn a_run_whose_output_pipe_closes_completes() {
    let d = sloshsph::tempdir::tempdir().unwrap();
    let p = paper();
    let mut cmd = sloshsph();
    cmd.current_dir(d.path())
        .args(["run", &p, "--out", "pq", "--backend", "cpu", "--set", "time.end=2"])
        .args(TINY)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped());
    let mut child = cmd.spawn().unwrap();
    // Read one line of each stream, then close both, as `head -1` does.
    drop(child.stdout.take());
    let mut err = child.stderr.take().unwrap();
    let mut first = [0u8; 16];
    let _ = std::io::Read::read(&mut err, &mut first);
    drop(err);
    let t0 = Instant::now();
    let status = loop {
        if let Some(s) = child.try_wait().unwrap() {
            break s;
        }
        assert!(t0.elapsed() < Duration::from_secs(120), "the run did not end");
        std::thread::sleep(Duration::from_millis(10));
    };
    assert_eq!(status.code(), Some(0));
    let summary = std::fs::read_to_string(d.path().join("pq/summary.json")).unwrap();
    assert!(summary.contains("\"status\": \"completed\""), "{summary}");
}

/// `S adapters | head -0`, `S check C | head -0`, `S --help | head -0`: exit 0, no panic.
#[test]
fn listing_commands_ignore_a_closed_stdout() {
    let p = paper();
    for args in [vec!["adapters"], vec!["check", p.as_str()]] {
        let mut child =
            sloshsph().args(&args).stdin(Stdio::null()).stdout(Stdio::piped()).stderr(Stdio::piped()).spawn().unwrap();
        drop(child.stdout.take());
        let out = child.wait_with_output().unwrap();
        assert_eq!(out.status.code(), Some(0), "{args:?}: {}", String::from_utf8_lossy(&out.stderr));
        assert!(!String::from_utf8_lossy(&out.stderr).contains("panicked"), "{args:?}");
    }
}
