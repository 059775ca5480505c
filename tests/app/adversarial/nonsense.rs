//! Inputs that are nonsense are refused with the field and the reason (exit 2, or 3 for an
//! adapter that cannot start), before anything runs.

use super::*;
use std::fs;

fn refused(dir: &Path, args: &[&str], want: &str) {
    let o = cmd_in(dir, args, 120);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {}", text(&o));
    assert!(text(&o).contains(want), "{args:?}: {}", text(&o));
}

/// Records: a K-NET scale factor that overflows, an AT2 velocity series, a CSV without header.
#[test]
fn nonsense_records_are_refused_at_load() {
    let d = sloshsph::tempdir::tempdir().unwrap();
    let dir = d.path();
    let knet = "Origin Time       2000/01/01 00:00:00\nSampling Freq(Hz) 100Hz\nScale Factor      1e300(gal)/1e-300\nMemo.\n1 2 3 4 5 6 7 8\n";
    fs::write(dir.join("k.txt"), knet).unwrap();
    let at2 = "PEER\nline2\nVELOCITY TIME SERIES IN UNITS OF CM/S\nNPTS=  4, DT= .0100 SEC\n1.0 2.0 3.0 4.0\n";
    fs::write(dir.join("v.AT2"), at2).unwrap();
    fs::write(dir.join("nh.csv"), "0.0,0.1\n0.01,0.2\n0.02,0.3\n").unwrap();
    let p = paper();
    for (file, format, want) in
        [("k.txt", "knet", "scale factor"), ("v.AT2", "at2", "velocity"), ("nh.csv", "csv", "header")]
    {
        let f = format!("excitation.file={}", dir.join(file).display());
        let fm = format!("excitation.format={format}");
        refused(dir, &["check", &p, "--set", "excitation.kind=record", "--set", &f, "--set", &fm], want);
    }
}

/// Case values: terms that vanish or overflow in single precision, a start of NaN/∞/−1, an
/// output interval below the CFL step of δ-SPH, a roof baffle in an open tank, a `--set` with a
/// line break.
#[test]
fn nonsense_case_values_are_refused() {
    let d = sloshsph::tempdir::tempdir().unwrap();
    let dir = d.path();
    let p = paper();
    let delta = format!("{}/cases/paper-tank-delta-sph.toml", env!("CARGO_MANIFEST_DIR"));
    let baffled = format!("{}/cases/baffled-tank.toml", env!("CARGO_MANIFEST_DIR"));
    for (case, set, want) in [
        (&p, "scheme.phi_factor=1e300", "scheme.phi_factor"),
        (&p, "scheme.free_surface_beta=1e-300", "scheme.free_surface_beta"),
        (&p, "excitation.start=nan", "excitation.start"),
        (&p, "excitation.start=inf", "excitation.start"),
        (&p, "excitation.start=-1", "excitation.start"),
        (&delta, "output.timeseries_interval=1e-9", "output.timeseries_interval"),
        (&p, "name=\"x\"\ngravity=1", "line break"),
    ] {
        refused(dir, &["check", case, "--set", set], want);
    }
    let roof = "tank.baffles=[{attach=\"roof\",position=0.5,length=0.2,thickness=0.04}]";
    refused(dir, &["check", &baffled, "--set", "tank.top=open", "--set", roof], "open tank");
}

/// `--resume --set scheme.kind=delta-sph` of an ono2007 checkpoint: refused (exit 2, was 3 with
/// a byte count), the checkpoint unchanged; `sweep run-one --threads 64` refused as `run` is.
#[test]
fn nonsense_resume_and_threads_are_refused() {
    let d = sloshsph::tempdir::tempdir().unwrap();
    let dir = d.path();
    crate::reliability_util::interrupted_run(&dir.join("r"), "20", &["--set", "particles.spacing=0.05"]);
    let before = fs::read(dir.join("r/checkpoint.bin")).unwrap();
    refused(dir, &["run", "--resume", "r", "--backend", "cpu", "--set", "scheme.kind=delta-sph"], "scheme's kind");
    assert_eq!(fs::read(dir.join("r/checkpoint.bin")).unwrap(), before);
    let s = sweep_file(dir, &paper(), "0.2");
    let o = cmd_in(dir, &["sweep", s.to_str().unwrap(), "--out", "sw", "--prepare-only"], 60);
    assert!(o.status.success(), "{}", text(&o));
    refused(dir, &["sweep", "run-one", "sw", "--index", "0", "--threads", "100000"], "--threads");
}

/// A sweep point whose label cannot be a file name is refused by `--prepare-only`.
#[test]
fn a_label_too_long_for_a_file_name_is_refused() {
    let d = sloshsph::tempdir::tempdir().unwrap();
    let dir = d.path();
    let long = "x".repeat(260);
    let f = dir.join("l.toml");
    fs::write(&f, format!("name = \"l\"\ncase = \"{}\"\n[[axis]]\nkey = \"name\"\nvalues = [\"{long}\"]\n", paper()))
        .unwrap();
    refused(dir, &["sweep", f.to_str().unwrap(), "--out", "sw", "--prepare-only"], "label");
}

/// An adapter that cannot start: `check --adapter zzz` and `run --adapter zzz` (default backend)
/// exit 3, where they exited 0.
#[test]
fn a_named_adapter_that_cannot_start_exits_3() {
    let d = sloshsph::tempdir::tempdir().unwrap();
    let dir = d.path();
    let p = paper();
    let o = cmd_in(dir, &["check", &p, "--adapter", "zzz-no-such-adapter"], 60);
    assert_eq!(o.status.code(), Some(3), "{}", text(&o));
    let mut args =
        vec!["run", p.as_str(), "--out", "r", "--quiet", "--adapter", "zzz-no-such-adapter", "--set", "time.end=0.1"];
    args.extend(TINY);
    let o = cmd_in(dir, &args, 60);
    assert_eq!(o.status.code(), Some(3), "{}", text(&o));
    assert!(!dir.join("r").exists(), "the output directory was touched");
}
