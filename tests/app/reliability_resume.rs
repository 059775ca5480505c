//! What `--resume` accepts (docs/reliability.md, "Checkpoints and resume"): a refused resume
//! exits with 2 and changes no file.

use crate::reliability_util::*;
use std::fs;
use std::path::Path;

fn summary(dir: &Path) -> serde_json::Value {
    serde_json::from_str(&fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap()
}

fn refused_unchanged(dir: &Path, extra: &[&str], says: &str) {
    let before = files(dir);
    let out = resume(dir, extra);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(stderr(&out).contains(says), "expected {says:?} in: {}", stderr(&out));
    assert_eq!(files(dir), before, "a refused resume changed files");
}

/// on a dt = "cfl" case a scheme override that changes c0 would change dt under the
/// checkpoint's step count: refused, with the way to pin dt; pinning it resumes.
#[test]
fn resume_refuses_an_override_that_changes_a_cfl_dt() {
    let d = sloshsph::tempdir::tempdir().unwrap();
    let o = d.path().join("db");
    let child = sloshsph()
        .args(["run", "cases/dam-break.toml", "--backend", "cpu", "--quiet", "--out"])
        .arg(&o)
        .args(["--set", "time.end=0.6"])
        .spawn()
        .unwrap();
    interrupt_after_rows(child, &o, 5, "-INT");
    refused_unchanged(&o, &["--set", "scheme.sound_speed=40"], "time step");
    let dt = summary(&o)["resolved"]["dt"].as_f64().unwrap();
    let out = resume(&o, &["--set", "scheme.sound_speed=40", "--set", &format!("time.dt={dt}")]);
    assert!(out.status.success(), "{}", stderr(&out));
    // The time axis never goes back.
    let ts = fs::read_to_string(o.join("timeseries.csv")).unwrap();
    let t: Vec<f64> = ts.lines().skip(1).map(|l| l.split(',').nth(1).unwrap().parse().unwrap()).collect();
    assert!(t.windows(2).all(|w| w[1] > w[0]), "time goes backward");
}

/// a completed run keeps no checkpoint and `--resume` says it completed.
#[test]
fn resume_refuses_a_completed_run() {
    let d = sloshsph::tempdir::tempdir().unwrap();
    let o = d.path().join("O");
    let out = run_paper(&o, &["--set", "output.checkpoint_every=20"]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(!o.join("checkpoint.bin").exists(), "a completed run kept its checkpoint");
    refused_unchanged(&o, &[], "completed");
}

/// a time.end at or before the checkpoint's step is refused; the rows stay.
#[test]
fn resume_refuses_an_end_before_the_checkpoint() {
    let d = sloshsph::tempdir::tempdir().unwrap();
    let o = d.path().join("O");
    interrupted_after(&o, "3.0", &[], 40);
    refused_unchanged(&o, &["--set", "time.end=0.3"], "nothing is left to run");
}

/// a record path is kept absolute: resuming from another working directory reads the
/// same file; a different file put in its place is refused.
#[test]
fn resume_from_another_directory_finds_the_same_record() {
    let d = sloshsph::tempdir::tempdir().unwrap();
    let work = d.path().join("work");
    fs::create_dir_all(&work).unwrap();
    let case = fs::read_to_string(PAPER).unwrap().replace(
        "kind = \"sinusoid\"             # inertial force A ω² sin(ω (t − settling))",
        "kind = \"record\"\nfile = \"rec.csv\"\nformat = \"csv\"\nunits = \"m/s2\"",
    );
    let case =
        case.replace("amplitude = 0.0093            # m\n", "").replace("omega = 5.311                 # rad/s\n", "");
    fs::write(work.join("case.toml"), case).unwrap();
    let rec: String = std::iter::once("t,a\n".to_string())
        .chain((0..400).map(|i| format!("{},{}\n", i as f64 * 0.01, (i as f64 * 0.3).sin())))
        .collect();
    fs::write(work.join("rec.csv"), &rec).unwrap();
    let child = sloshsph()
        .current_dir(d.path())
        .args(["run", "work/case.toml", "--backend", "cpu", "--quiet", "--out", "run"])
        .args(["--set", "time.end=3.0", "--set", "time.settling=0.2"])
        .spawn()
        .unwrap();
    let o = d.path().join("run");
    interrupt_after_rows(child, &o, 5, "-TERM");
    // A file of the same relative name elsewhere: from `work/` "work/rec.csv" does not exist,
    // and ./rec.csv there is another record.
    fs::create_dir_all(work.join("work")).unwrap();
    fs::write(work.join("work/rec.csv"), "t,a\n0,5\n1,5\n").unwrap();
    let copy = d.path().join("copy");
    fs::create_dir_all(&copy).unwrap();
    for (rel, bytes) in files(&o) {
        fs::create_dir_all(copy.join(&rel).parent().unwrap()).unwrap();
        fs::write(copy.join(&rel), bytes).unwrap();
    }
    let out = sloshsph()
        .current_dir(&work)
        .args(["run", "--backend", "cpu", "--quiet", "--resume"])
        .arg(&o)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", stderr(&out));
    // The other file (a constant 5 m/s², a_x = −5) was not read.
    let ts = fs::read_to_string(o.join("timeseries.csv")).unwrap();
    let a_x: Vec<f64> = ts.lines().skip(1).map(|l| l.split(',').nth(2).unwrap().parse().unwrap()).collect();
    assert_eq!(a_x.len(), 301);
    assert!(a_x.iter().all(|a| a.abs() <= 1.0), "the resumed run read another record");
    // The record changed since the checkpoint: refused.
    fs::write(work.join("rec.csv"), rec.replace("0.3", "0.4")).unwrap();
    refused_unchanged(&copy, &[], "record");
}

/// a checkpoint whose particle count does not fit its case is bad input (2), and
/// the message does not blame the backend.
#[test]
fn a_checkpoint_of_another_size_is_bad_input_not_a_backend_error() {
    let d = sloshsph::tempdir::tempdir().unwrap();
    let o = d.path().join("O");
    interrupted_run(&o, "3.0", &[]);
    let ck = o.join("checkpoint.bin");
    let mut bytes = fs::read(&ck).unwrap();
    // Ten particles fewer (a whole number of particle records: the old reader took it).
    bytes.truncate(bytes.len() - 280);
    fs::write(&ck, bytes).unwrap();
    let out = resume(&o, &[]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(!stderr(&out).contains("--backend cpu"), "{}", stderr(&out));
}
