//! Input that must be refused (exit 2, the field named) or warned about, and the caps on what a
//! small input may ask for (docs/reliability.md, "Caps").

use crate::reliability_util::*;
use std::fs;

fn check(extra: &[&str]) -> std::process::Output {
    sloshsph().args(["check", PAPER]).args(extra).output().unwrap()
}

fn refused(o: &std::process::Output, field: &str) {
    assert_eq!(o.status.code(), Some(2), "{}", stderr(o));
    assert!(stderr(o).contains(field), "expected {field:?} in: {}", stderr(o));
}

/// a baffle covering the whole fill leaves no fluid: check and run refuse it.
#[test]
fn a_case_without_fluid_is_refused() {
    let d = sloshsph::tempdir::tempdir().unwrap();
    let case = fs::read_to_string(PAPER).unwrap().replace(
        "wall_layers = 3               # three layers of fixed wall particles (section 2(4))",
        "wall_layers = 3\nbaffles = [{ attach = \"floor\", position = 0.5, length = 0.6, thickness = 1.0 }]",
    );
    let path = d.path().join("nofluid.toml");
    fs::write(&path, case).unwrap();
    let o = sloshsph().arg("check").arg(&path).output().unwrap();
    refused(&o, "no fluid");
    let out = d.path().join("run");
    let o = sloshsph()
        .arg("run")
        .arg(&path)
        .args(["--backend", "cpu", "--quiet", "--out"])
        .arg(&out)
        .args(SHORT)
        .output()
        .unwrap();
    refused(&o, "no fluid");
    assert!(!out.join("summary.json").exists());
}

/// a run of 0 steps is refused, not written as header-less CSVs.
#[test]
fn a_run_of_zero_steps_is_refused() {
    refused(&check(&["--set", "time.end=1e-4", "--set", "time.settling=0"]), "time.end");
}

/// wall particles count towards the particle cap: a thin, very long tank is refused by
/// `check` before anything is allocated.
#[test]
fn a_thin_long_tank_is_refused_by_the_particle_cap() {
    refused(
        // 32·10⁶ lattice sites (under the site cap), 2.2·10⁸ particles with the wall layers.
        &check(&[
            "--set",
            "tank.width=640000",
            "--set",
            "tank.height=0.02",
            "--set",
            "fluid.depth=0.02",
            "--set",
            "time.end=0.01",
            "--set",
            "time.settling=0",
        ]),
        "particles",
    );
}

/// absurd thread counts are refused, not started.
#[test]
fn a_huge_thread_count_is_refused() {
    let d = sloshsph::tempdir::tempdir().unwrap();
    let o = run_paper(&d.path().join("o"), &["--threads", "100000"]);
    refused(&o, "--threads");
}

/// a FIFO as the case file is refused without blocking.
#[test]
fn a_fifo_case_file_is_refused() {
    let d = sloshsph::tempdir::tempdir().unwrap();
    let fifo = d.path().join("case.toml");
    assert!(std::process::Command::new("mkfifo").arg(&fifo).status().unwrap().success());
    let o = sloshsph().arg("check").arg(&fifo).output().unwrap();
    refused(&o, "regular file");
}

fn record_case(dir: &std::path::Path, file: &str, format: &str, extra: &str) -> std::path::PathBuf {
    let case = fs::read_to_string(PAPER).unwrap().replace(
        "kind = \"sinusoid\"             # inertial force A ω² sin(ω (t − settling))",
        &format!("kind = \"record\"\nfile = \"{file}\"\nformat = \"{format}\"\n{extra}"),
    );
    let case =
        case.replace("amplitude = 0.0093            # m\n", "").replace("omega = 5.311                 # rad/s\n", "");
    let path = dir.join("case.toml");
    fs::write(&path, case).unwrap();
    path
}

/// /dev/zero and a FIFO as record files are refused without reading.
#[test]
fn device_and_fifo_records_are_refused() {
    let d = sloshsph::tempdir::tempdir().unwrap();
    let c = record_case(d.path(), "/dev/zero", "csv", "");
    refused(&sloshsph().arg("check").arg(&c).output().unwrap(), "regular file");
    let fifo = d.path().join("rec.csv");
    assert!(std::process::Command::new("mkfifo").arg(&fifo).status().unwrap().success());
    let c = record_case(d.path(), "rec.csv", "csv", "");
    refused(&sloshsph().arg("check").arg(&c).output().unwrap(), "regular file");
}

/// values that overflow or vanish in single precision are refused with their field.
#[test]
fn single_precision_overflow_is_refused() {
    refused(&check(&["--set", "fluid.density=1e-300"]), "fluid.density");
    refused(&check(&["--set", "scheme.b=1e300"]), "scheme.b");
    let d = sloshsph::tempdir::tempdir().unwrap();
    fs::write(d.path().join("rec.csv"), "t,a\n0,0\n0.5,1e40\n1,0\n").unwrap();
    let c = record_case(d.path(), "rec.csv", "csv", "units = \"m/s2\"");
    refused(&sloshsph().arg("check").arg(&c).output().unwrap(), "excitation");
}

/// a K-NET scale factor of 1e300 overflows the record: refused.
#[test]
fn a_knet_scale_overflow_is_refused() {
    let d = sloshsph::tempdir::tempdir().unwrap();
    let knet = fs::read_to_string("tests/data/small.NS").unwrap();
    let scaled: String = knet
        .lines()
        .map(|l| if l.starts_with("Scale Factor") { "Scale Factor  1e300(gal)/1".to_string() } else { l.to_string() })
        .collect::<Vec<_>>()
        .join("\n");
    fs::write(d.path().join("rec.NS"), scaled + "\n").unwrap();
    let c = record_case(d.path(), "rec.NS", "knet", "");
    let o = sloshsph().arg("check").arg(&c).output().unwrap();
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
}

/// a key given twice with --set is refused instead of the last one winning.
#[test]
fn a_duplicate_set_key_is_refused() {
    refused(&check(&["--set", "time.end=1", "--set", "time.end=2"]), "twice");
}

/// a --set type error names the override and its field, not the whole list.
#[test]
fn a_set_type_error_names_its_field() {
    let o = check(&["--set", "time.end=1.0", "--set", "tank.width=\"wide\""]);
    assert_eq!(o.status.code(), Some(2));
    let e = stderr(&o);
    assert!(e.contains("tank.width") && !e.contains("time.end=1.0"), "{e}");
}

/// time.cfl with a fixed dt, and intervals rounded to whole steps, are said.
#[test]
fn ignored_and_rounded_settings_are_warned_about() {
    let o = check(&["--set", "time.cfl=0.5", "--set", "output.timeseries_interval=0.0105"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(e.contains("warning") && e.contains("time.cfl"), "{e}");
    assert!(e.contains("output.timeseries_interval") && e.contains("rounded"), "{e}");
}

/// bench does not overwrite an existing --out.
#[test]
fn bench_refuses_an_existing_out() {
    let d = sloshsph::tempdir::tempdir().unwrap();
    let out = d.path().join("bench.csv");
    fs::write(&out, "mine\n").unwrap();
    let o = sloshsph()
        .args(["bench", "--backend", "cpu", "--factors", "1", "--steps", "1", "--warmup", "0", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    refused(&o, "exists");
    assert_eq!(fs::read_to_string(&out).unwrap(), "mine\n");
}

/// a study whose refined case is invalid is bad input (2), before anything runs.
#[test]
fn study_input_errors_exit_2() {
    let d = sloshsph::tempdir::tempdir().unwrap();
    let o = sloshsph()
        .args(["study", "spacing", PAPER, "--backend", "cpu", "--quiet", "--factors", "1,1000", "--out"])
        .arg(d.path().join("s"))
        .output()
        .unwrap();
    refused(&o, "factor 1000");
    assert!(!d.path().join("s/k1").exists());
}

/// --backend gpu --adapter vulkan without a Vulkan driver: exit 3, names the package.
#[test]
fn a_missing_vulkan_adapter_exits_3_and_names_the_package() {
    let d = sloshsph::tempdir::tempdir().unwrap();
    let o = sloshsph()
        .env("VK_ICD_FILENAMES", "/nonexistent.json")
        .env("VK_DRIVER_FILES", "/nonexistent.json")
        .args(["run", PAPER, "--backend", "gpu", "--adapter", "vulkan", "--quiet", "--out"])
        .arg(d.path().join("o"))
        .args(SHORT)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(3), "{}", stderr(&o));
    assert!(stderr(&o).contains("mesa-vulkan-drivers"), "{}", stderr(&o));
    assert!(!d.path().join("o").exists(), "a backend that cannot start touched the output directory");
}

/// a record missing on resume is bad input (2), without the CPU-backend advice.
#[test]
fn a_record_missing_on_resume_is_bad_input() {
    let d = sloshsph::tempdir::tempdir().unwrap();
    let rec: String = std::iter::once("t,a\n".to_string())
        .chain((0..400).map(|i| format!("{},{}\n", i as f64 * 0.01, (i as f64 * 0.3).sin())))
        .collect();
    fs::write(d.path().join("rec.csv"), rec).unwrap();
    let c = record_case(d.path(), "rec.csv", "csv", "units = \"m/s2\"");
    let o = d.path().join("run");
    let child = sloshsph()
        .arg("run")
        .arg(&c)
        .args(["--backend", "cpu", "--quiet", "--set", "time.end=3.0", "--set", "time.settling=0.2", "--out"])
        .arg(&o)
        .spawn()
        .unwrap();
    interrupt_after_rows(child, &o, 5, "-TERM");
    fs::remove_file(d.path().join("rec.csv")).unwrap();
    let out = resume(&o, &[]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(!stderr(&out).contains("--backend cpu"), "{}", stderr(&out));
}
