//! `study spacing`: every level is the plain run at its spacing (h, dt, steps, output steps),
//! in 2-D and 3-D; the error estimate of a hydrostatic column, whose exact load is known; a
//! failed level keeps the others; Ctrl-C (also where a script left SIGINT ignored) stops the
//! study with no half-written level and no staging directory, and `--resume` finishes it;
//! `report` and `compare` name the levels; bad factors are refused before anything runs.

use crate::reliability_util::{PAPER, sloshsph, stderr};
use std::io::{BufRead, BufReader};
use std::path::Path;
use std::process::{Command, Stdio};

fn json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))).unwrap()
}

fn run(args: &[&str], out: &Path, sets: &[&str]) -> std::process::Output {
    let mut c = sloshsph();
    c.args(args).arg("--out").arg(out).args(["--backend", "cpu"]);
    for s in sets {
        c.args(["--set", s]);
    }
    c.output().unwrap()
}

/// The `step` and `t` columns of a run's timeseries.csv.
fn output_steps(dir: &Path) -> Vec<(String, String)> {
    let text = std::fs::read_to_string(dir.join("timeseries.csv")).unwrap();
    text.lines()
        .skip(1)
        .map(|l| l.split(',').take(2).map(str::to_string).collect::<Vec<_>>())
        .map(|v| (v[0].clone(), v[1].clone()))
        .collect()
}

/// Level k of a study and a plain `run` with `--set` the spacing (and fixed step) of dx/k
/// agree on h, dt, the step count and every output step, and their time series are the same
/// bytes; the study prints each level's h and dt. 2-D: the paper's scheme with its fixed dt
/// (and its time window, counted in steps, scaled with it); 3-D: δ-SPH with dt = "cfl".
#[test]
fn every_level_is_the_plain_run_at_its_spacing() {
    let d = sloshsph::tempdir::tempdir().unwrap();
    let paper_2d = ["time.end=0.06", "time.settling=0.02", "output.snapshot_interval=0"];
    let tank_3d = ["time.end=0.1", "time.settling=0.05", "output.snapshot_interval=0"];
    // (case, --set of both levels, what the study prints for dx/2, --set of dx/1 and of dx/2)
    type Study<'a> = (&'a str, &'a [&'a str], &'a str, [&'a [&'a str]; 2]);
    let cases: [Study; 2] = [
        (
            PAPER,
            &paper_2d,
            "h = 0.0130 m, dt = 5.000e-4 s",
            [&["particles.spacing=0.02"], &["particles.spacing=0.01", "time.dt=0.0005", "output.time_window=40"]],
        ),
        (
            "cases/paper-tank-3d.toml",
            &tank_3d,
            "h = 0.1000 m, dt = 1.111e-3 s",
            [&["particles.spacing=0.1"], &["particles.spacing=0.05"]],
        ),
    ];
    for (i, (case, sets, printed, plain)) in cases.iter().enumerate() {
        let study = d.path().join(format!("study{i}"));
        let base: Vec<&str> = sets.iter().chain(plain[0]).copied().collect();
        let o = run(&["study", "spacing", case, "--factors", "1,2"], &study, &base);
        assert!(o.status.success(), "{}", stderr(&o));
        assert!(stderr(&o).contains(printed), "{}", stderr(&o));
        for (k, level_sets) in [1, 2].iter().zip(plain) {
            let dir = d.path().join(format!("plain{i}-{k}"));
            let all: Vec<&str> = sets.iter().chain(level_sets.iter()).copied().collect();
            let o = run(&["run", case, "--quiet"], &dir, &all);
            assert!(o.status.success(), "{}", stderr(&o));
            let level = study.join(format!("k{k}"));
            let (s, p) = (json(&level.join("summary.json")), json(&dir.join("summary.json")));
            for key in ["h", "dt"] {
                assert_eq!(s["resolved"][key], p["resolved"][key], "{case} dx/{k}: {key}");
            }
            assert_eq!(s["steps_planned"], p["steps_planned"], "{case} dx/{k}: steps");
            assert_eq!(output_steps(&level), output_steps(&dir), "{case} dx/{k}: output steps");
            let bytes = |d: &Path| std::fs::read(d.join("timeseries.csv")).unwrap();
            assert!(bytes(&level) == bytes(&dir), "{case} dx/{k}: the time series differ");
        }
        let record = json(&study.join("spacing.json"));
        assert_eq!(record["levels"][1]["h"], json(&study.join("k2/summary.json"))["resolved"]["h"]);
    }
}

/// A study of a settled column (the paper's tank halved, δ-SPH, nothing shaking), dx, dx/2,
/// dx/4: the wall load converges at second order (stated tolerance ±0.3) to the exact ρgH²/2,
/// which lies within the finest value ± GCI, and the extrapolated value is within 0.1 % of it.
#[test]
fn the_error_of_a_hydrostatic_column_brackets_its_exact_load() {
    let d = sloshsph::tempdir::tempdir().unwrap();
    let out = d.path().join("column");
    let sets = [
        "time.end=1.0",
        "time.settling=1.0",
        "output.snapshot_interval=0",
        "tank.width=0.5",
        "tank.height=0.5",
        "fluid.depth=0.25",
        "particles.spacing=0.025",
        "excitation.kind=\"none\"",
    ];
    let o = run(&["study", "spacing", "cases/paper-tank-delta-sph.toml", "--factors", "1,2,4", "--quiet"], &out, &sets);
    assert!(o.status.success(), "{}", stderr(&o));
    let exact = 0.5 * 1000.0 * 9.8 * 0.25f64.powi(2);
    let record = json(&out.join("spacing.json"));
    let q = record["quantities"].as_array().unwrap();
    for wall in ["left", "right"] {
        let load = q.iter().find(|x| x["quantity"] == format!("settled load, {wall} wall")).unwrap();
        let e = &load["estimate"];
        let (value, gci, p) = (e["value"].as_f64().unwrap(), e["gci"].as_f64().unwrap(), e["order"].as_f64().unwrap());
        assert_eq!(e["convergence"], "monotone", "{load}");
        assert!((p - 2.0).abs() < 0.3, "{wall}: order {p}");
        assert!((value - exact).abs() <= gci, "{wall}: {value} ± {gci} misses {exact}");
        let ext = e["extrapolated"].as_f64().unwrap();
        assert!((ext - exact).abs() < 1e-3 * exact, "{wall}: extrapolated {ext} against {exact}");
    }
    let md = std::fs::read_to_string(out.join("spacing.md")).unwrap();
    assert!(md.contains("| settled load, left wall |") && md.contains(" ± "), "{md}");
}

/// The paper's scheme with negative pressures kept blows up at dx/2 but not at dx: the study
/// exits 1 naming the failed level, keeps the completed one and tabulates it.
#[test]
fn a_level_that_blows_up_keeps_the_others() {
    let d = sloshsph::tempdir::tempdir().unwrap();
    let out = d.path().join("st");
    let sets = [
        "time.end=0.7",
        "time.settling=0.5",
        "output.snapshot_interval=0",
        "particles.spacing=0.05",
        "scheme.negative_pressure=\"keep\"",
    ];
    let o = run(&["study", "spacing", PAPER, "--factors", "1,2", "--quiet"], &out, &sets);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("level dx/2 failed"), "{}", stderr(&o));
    assert_eq!(json(&out.join("k1/summary.json"))["status"], "completed");
    assert_eq!(json(&out.join("k2/summary.json"))["status"], "failed");
    let levels = json(&out.join("spacing.json"))["levels"].clone();
    assert_eq!((levels[0]["status"].as_str(), levels[1]["status"].as_str()), (Some("completed"), Some("failed")));
    let md = std::fs::read_to_string(out.join("spacing.md")).unwrap();
    assert!(md.lines().any(|l| l.starts_with("| dx/2 |") && l.contains("failed")), "{md}");
}

/// Started from a script that left SIGINT ignored (as a shell does for a background job), the
/// study still stops on SIGINT as `run` does: exit 130, the completed level kept, the running
/// one with its checkpoint and an "interrupted" summary, no staging directory, and a message
/// with the command that continues it. `--resume` then finishes it: the kept level untouched,
/// the interrupted one the same bytes as a plain run, the table written. `report` and
/// `compare` of the levels name them.
#[test]
fn an_interrupted_study_keeps_its_levels_and_resumes() {
    let d = sloshsph::tempdir::tempdir().unwrap();
    let out = d.path().join("st");
    let sets = ["time.end=1.5", "time.settling=0.5", "output.snapshot_interval=0", "particles.spacing=0.05"];
    let bin = std::env::var("SLOSHSPH_BIN").unwrap_or_else(|_| env!("CARGO_BIN_EXE_sloshsph").to_string());
    let mut c = Command::new("sh");
    c.args(["-c", "trap '' INT; exec \"$0\" \"$@\"", &bin, "study", "spacing", PAPER, "--factors", "1,2"]);
    c.args(["--backend", "cpu", "--out"]).arg(&out).env("XDG_RUNTIME_DIR", std::env::temp_dir());
    for s in sets {
        c.args(["--set", s]);
    }
    let mut child = c.stderr(Stdio::piped()).spawn().unwrap();
    let mut lines = BufReader::new(child.stderr.take().unwrap()).lines();
    // The second level's run prints its "case …" line once it is stepping.
    let mut level2 = false;
    for l in lines.by_ref() {
        let l = l.unwrap();
        level2 |= l.starts_with("study level dx/2");
        if level2 && l.starts_with("case ") {
            break;
        }
    }
    assert!(Command::new("kill").args(["-INT", &child.id().to_string()]).status().unwrap().success());
    let rest: Vec<String> = lines.map(|l| l.unwrap()).collect();
    assert_eq!(child.wait().unwrap().code(), Some(130), "{}", rest.join("\n"));
    assert!(rest.iter().any(|l| l.contains("--resume")), "{}", rest.join("\n"));
    assert!(!out.join(".sloshsph-staging").exists());
    assert_eq!(json(&out.join("k1/summary.json"))["status"], "completed");
    assert_eq!(json(&out.join("k2/summary.json"))["status"], "interrupted");
    assert!(out.join("k2/checkpoint.bin").exists());
    assert_eq!(json(&out.join("spacing.json"))["levels"][1]["status"], "interrupted");
    let kept = std::fs::read(out.join("k1/summary.json")).unwrap();
    let o = run(&["study", "spacing", PAPER, "--factors", "1,2", "--resume", "--quiet"], &out, &sets);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(std::fs::read(out.join("k1/summary.json")).unwrap(), kept);
    assert_eq!(json(&out.join("k2/summary.json"))["status"], "completed");
    let plain = d.path().join("plain");
    let level = ["time.end=1.5", "time.settling=0.5", "output.snapshot_interval=0", "particles.spacing=0.025"];
    let level: Vec<&str> = level.into_iter().chain(["time.dt=0.0005", "output.time_window=40"]).collect();
    assert!(run(&["run", PAPER, "--quiet"], &plain, &level).status.success());
    let bytes = |d: &Path| std::fs::read(d.join("timeseries.csv")).unwrap();
    assert!(bytes(&out.join("k2")) == bytes(&plain), "the resumed level differs from the plain run");
    assert!(out.join("spacing.md").exists());
    let o = sloshsph().arg("report").arg(out.join("k2")).output().unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    let report = std::fs::read_to_string(out.join("k2/report/report.md")).unwrap();
    assert!(report.contains("level dx/2") && report.contains("spacing.md"), "{report}");
    let o = sloshsph()
        .arg("compare")
        .arg(out.join("k1"))
        .arg(out.join("k2"))
        .arg("--out")
        .arg(d.path().join("cmp"))
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    let md = std::fs::read_to_string(d.path().join("cmp/compare.md")).unwrap();
    assert!(md.contains("dx/1)") && md.contains("dx/2)"), "{md}");
}

/// Factors out of order are refused (exit 2) naming the factor, before anything is written.
#[test]
fn factors_out_of_order_are_refused_naming_the_factor() {
    let d = sloshsph::tempdir::tempdir().unwrap();
    let out = d.path().join("st");
    let o = run(&["study", "spacing", PAPER, "--factors", "1,4,2"], &out, &[]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("factor 2 follows 4"), "{}", stderr(&o));
    assert!(!out.exists());
}

/// A level directory that is a link (here to another run) is refused with exit 2, also with
/// `--force`, and the run it points at is left as it was: a study writes, and deletes, only
/// inside its own directory.
#[test]
fn a_linked_level_directory_is_refused_and_its_target_left_alone() {
    let d = sloshsph::tempdir::tempdir().unwrap();
    let sets = ["particles.spacing=0.05", "time.settling=0.05", "time.end=0.1", "output.snapshot_interval=0"];
    let (st, elsewhere) = (d.path().join("st"), d.path().join("elsewhere"));
    let o = run(&["study", "spacing", PAPER, "--factors", "1", "--quiet"], &st, &sets);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let o = run(&["run", PAPER, "--quiet"], &elsewhere, &sets);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let before = std::fs::read(elsewhere.join("summary.json")).unwrap();
    std::fs::remove_dir_all(st.join("k1")).unwrap();
    std::os::unix::fs::symlink(&elsewhere, st.join("k1")).unwrap();
    let o = run(&["study", "spacing", PAPER, "--factors", "1", "--quiet", "--force"], &st, &sets);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("is not a directory (a symbolic link"), "{}", stderr(&o));
    assert_eq!(std::fs::read(elsewhere.join("summary.json")).unwrap(), before, "the linked run was changed");
}
