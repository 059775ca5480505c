//! Sweeps are capped before they are expanded, and a point another process runs is running,
//! not failed; a killed sweep stops its children.

use super::*;
use std::fs;

/// `points = 10¹²`, four axes of 1 000 and `points = 10⁶`: refused at once (exit 2) naming the
/// cap, where they aborted (exit 134) or spent minutes validating.
#[test]
fn sweeps_above_the_cap_are_refused_at_once() {
    let d = sloshsph::tempdir::tempdir().unwrap();
    let dir = d.path();
    let p = paper();
    let axis = |key: &str, n: &str| format!("[[axis]]\nkey = \"{key}\"\nfrom = 1.0\nto = 2.0\npoints = {n}\n");
    let four: String = ["excitation.omega", "excitation.amplitude", "fluid.depth", "time.end"]
        .iter()
        .map(|k| axis(k, "1000"))
        .collect();
    for (name, axes) in [
        ("huge", axis("excitation.omega", "1000000000000")),
        ("four", four),
        ("million", axis("excitation.omega", "1000000")),
    ] {
        let f = dir.join(format!("{name}.toml"));
        fs::write(&f, format!("name = \"{name}\"\ncase = \"{p}\"\n{axes}")).unwrap();
        let t0 = Instant::now();
        let o = cmd_in(dir, &["sweep", f.to_str().unwrap(), "--out", name, "--prepare-only"], 30);
        assert_eq!(o.status.code(), Some(2), "{name}: {}", text(&o));
        assert!(text(&o).contains("10000"), "{name}: {}", text(&o));
        assert!(t0.elapsed() < Duration::from_secs(10), "{name}");
    }
}

/// Two sweeps into one directory at once: neither reports a failed point; the second exits 0
/// (its points completed meanwhile) or 5 (still running in the first), never 1.
#[test]
fn concurrent_sweeps_report_no_false_failures() {
    let d = sloshsph::tempdir::tempdir().unwrap();
    let dir = d.path();
    let s = sweep_file(dir, &paper(), "6");
    let args = ["sweep", s.to_str().unwrap(), "--out", "sw", "--jobs", "2", "--threads", "1", "--backend", "cpu"];
    let first = sloshsph().current_dir(dir).args(args).stdout(Stdio::piped()).stderr(Stdio::piped()).spawn().unwrap();
    std::thread::sleep(Duration::from_millis(500));
    let second = cmd_in(dir, &args, 300);
    let first = first.wait_with_output().unwrap();
    assert_eq!(first.status.code(), Some(0), "{}", text(&first));
    assert!(matches!(second.status.code(), Some(0 | 5)), "{}", text(&second));
    assert!(!text(&second).contains("FAILED"), "{}", text(&second));
}

/// `kill -9` of the sweep process: its children stop (they get SIGTERM, checkpoint and exit),
/// and the sweep run again at once completes every point with no failure.
#[test]
fn a_killed_sweep_stops_its_children_and_reruns_cleanly() {
    let d = sloshsph::tempdir::tempdir().unwrap();
    let dir = d.path();
    let s = sweep_file(dir, &paper(), "8");
    let args = ["sweep", s.to_str().unwrap(), "--out", "sw", "--jobs", "2", "--threads", "1", "--backend", "cpu"];
    let mut parent =
        sloshsph().current_dir(dir).args(args).stdout(Stdio::null()).stderr(Stdio::null()).spawn().unwrap();
    let t0 = Instant::now();
    let runs = || {
        fs::read_dir(dir.join("sw/runs"))
            .map_or(0, |rd| rd.filter(|e| e.as_ref().is_ok_and(|e| e.path().is_dir())).count())
    };
    while runs() < 2 && t0.elapsed() < Duration::from_secs(60) {
        std::thread::sleep(Duration::from_millis(20));
    }
    std::thread::sleep(Duration::from_millis(500));
    parent.kill().unwrap();
    parent.wait().unwrap();
    // The children end within a few seconds of their parent.
    let children_gone = || {
        let out =
            Command::new("pgrep").args(["-f", &format!("run-one {}", dir.join("sw").display())]).output().unwrap();
        out.stdout.is_empty()
    };
    let t1 = Instant::now();
    while !children_gone() && t1.elapsed() < Duration::from_secs(30) {
        std::thread::sleep(Duration::from_millis(50));
    }
    assert!(children_gone(), "the children of the killed sweep still run");
    let o = cmd_in(dir, &args, 300);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    assert!(!text(&o).contains("FAILED"), "{}", text(&o));
}
