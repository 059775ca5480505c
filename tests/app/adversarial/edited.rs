//! Run and sweep directories edited by hand are input like any other: every file read back is
//! checked as it was when written (its order, its case, its caps) and refused (exit 2) naming
//! the file and the row, never a panic, a hang or a path outside the directory.

use super::*;
use crate::reliability_util::files;
use std::fs;

/// Copies the run directory `from` to `to` (files only, links as they are not needed here).
fn copy_run(from: &Path, to: &Path) {
    for (rel, bytes) in files(from) {
        fs::create_dir_all(to.join(&rel).parent().unwrap()).unwrap();
        fs::write(to.join(&rel), bytes).unwrap();
    }
}

/// `timeseries.csv` with two rows swapped (inside, and the last two): `report` and `compare`
/// exit 2 naming the file and the row (they panicked, exit 101, or drew the edit); a summary.json whose case says width −1 and spacing 1e-300:
/// `report` exits 2 naming summary.json (an index of 2⁶⁴ − 1 panicked). Nothing is written.
#[test]
fn report_and_compare_refuse_edited_run_files() {
    let d = sloshsph::tempdir::tempdir().unwrap();
    let dir = d.path();
    tiny_run(dir, "good", "0.2");
    copy_run(&dir.join("good"), &dir.join("rows"));
    let ts = dir.join("rows/timeseries.csv");
    let mut lines: Vec<String> = fs::read_to_string(&ts).unwrap().lines().map(str::to_string).collect();
    lines.swap(5, 9);
    fs::write(&ts, lines.join("\n") + "\n").unwrap();
    // The last row before the one above it: the theory's series ended at its step (an index
    // past the end).
    copy_run(&dir.join("good"), &dir.join("tail"));
    let ts = dir.join("tail/timeseries.csv");
    let mut lines: Vec<String> = fs::read_to_string(&ts).unwrap().lines().map(str::to_string).collect();
    let n = lines.len();
    lines.swap(n - 1, n - 2);
    fs::write(&ts, lines.join("\n") + "\n").unwrap();
    let tail_row = format!("timeseries.csv: row {n}");
    copy_run(&dir.join("good"), &dir.join("case"));
    let sj = dir.join("case/summary.json");
    let mut s: serde_json::Value = serde_json::from_str(&fs::read_to_string(&sj).unwrap()).unwrap();
    s["case"]["tank"]["width"] = serde_json::json!(-1.0);
    s["case"]["particles"]["spacing"] = serde_json::json!(1e-300);
    fs::write(&sj, serde_json::to_string_pretty(&s).unwrap()).unwrap();
    for (args, file) in [
        (vec!["report", "rows"], "timeseries.csv: row 7"),
        (vec!["compare", "rows", "good", "--out", "cmp"], "timeseries.csv: row 7"),
        (vec!["compare", "good", "rows", "--out", "cmp"], "timeseries.csv: row 7"),
        (vec!["report", "tail"], tail_row.as_str()),
        (vec!["compare", "tail", "good", "--out", "cmp"], tail_row.as_str()),
        (vec!["report", "case"], "summary.json"),
        (vec!["compare", "good", "case", "--out", "cmp"], "summary.json"),
    ] {
        let run = dir.join(args[1]);
        let before = files(&run);
        let o = cmd_in(dir, &args, 60);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", text(&o));
        assert!(text(&o).contains(file), "{args:?}: {}", text(&o));
        assert_eq!(files(&run), before, "{args:?} changed the run");
        assert!(!dir.join("cmp").exists(), "{args:?} wrote its output");
    }
}

/// A sweep.json edited to 12 000 points: `sweep collect` and `status` refuse it at once (exit 2,
/// naming the cap; collect took 47 s). A point's `dir` edited to `../..`: `run-one` refuses it
/// naming the run directory (it said "running in another process"), and nothing is written
/// outside the sweep directory.
#[test]
fn an_edited_sweep_json_obeys_the_caps_of_preparing() {
    let d = sloshsph::tempdir::tempdir().unwrap();
    let dir = d.path();
    let s = sweep_file(dir, &paper(), "0.1");
    let o = cmd_in(dir, &["sweep", s.to_str().unwrap(), "--out", "sw", "--prepare-only"], 60);
    assert!(o.status.success(), "{}", text(&o));
    let path = dir.join("sw/sweep.json");
    let prepared: serde_json::Value = serde_json::from_str(&fs::read_to_string(&path).unwrap()).unwrap();
    let mut big = prepared.clone();
    let point = big["points"][0].clone();
    big["points"] = serde_json::Value::Array(
        (0..12_000)
            .map(|i| {
                let mut p = point.clone();
                p["index"] = serde_json::json!(i);
                p["dir"] = serde_json::json!(format!("runs/{i:03}-{}", p["label"].as_str().unwrap()));
                p
            })
            .collect(),
    );
    fs::write(&path, serde_json::to_string(&big).unwrap()).unwrap();
    for args in [["sweep", "collect", "sw"], ["sweep", "status", "sw"]] {
        let t0 = Instant::now();
        let o = cmd_in(dir, &args, 30);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", text(&o));
        assert!(text(&o).contains("10000"), "{args:?}: {}", text(&o));
        assert!(t0.elapsed() < Duration::from_secs(10), "{args:?}");
    }
    let mut up = prepared;
    up["points"][0]["dir"] = serde_json::json!("../..");
    fs::write(&path, serde_json::to_string(&up).unwrap()).unwrap();
    let outside: Vec<_> = fs::read_dir(dir).unwrap().map(|e| e.unwrap().file_name()).collect();
    let o = cmd_in(dir, &["sweep", "run-one", "sw", "--index", "0", "--backend", "cpu"], 60);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(text(&o).contains("run directory") && !text(&o).contains("another process"), "{}", text(&o));
    let after: Vec<_> = fs::read_dir(dir).unwrap().map(|e| e.unwrap().file_name()).collect();
    assert_eq!(after, outside, "run-one wrote outside the sweep directory");
}
