//! The command line: a short run writes every output; bad input fails clearly and loses nothing.

use std::path::Path;
use std::process::Command;

use crate::common;

fn sloshsph() -> Command {
    Command::new(env!("CARGO_BIN_EXE_sloshsph"))
}

fn header(path: &Path) -> Vec<String> {
    let text = std::fs::read_to_string(path).unwrap();
    text.lines().next().unwrap().split(',').map(str::to_string).collect()
}

#[test]
fn short_run_writes_every_output() {
    let dir = sloshsph::tempdir::tempdir().unwrap();
    let out = dir.path().join("run");
    let st = sloshsph()
        .args(["run", "cases/ono2007-sloshing.toml", "--backend", "cpu", "--quiet", "--out"])
        .arg(&out)
        .args(["--set", "time.end=0.3", "--set", "time.settling=0.1", "--set", "output.snapshot_interval=0.1"])
        .status()
        .unwrap();
    assert!(st.success());
    let ts = header(&out.join("timeseries.csv"));
    for col in [
        "t",
        "eta_left",
        "eta_right",
        "theta",
        "force_left",
        "force_right",
        "housner_force_left",
        "housner_force_right",
        "kinetic_energy",
        "mass",
    ] {
        assert!(ts.iter().any(|c| c == col), "timeseries.csv lacks {col}: {ts:?}");
    }
    let rows = std::fs::read_to_string(out.join("timeseries.csv")).unwrap().lines().count() - 1;
    assert_eq!(rows, 31, "one row per 0.01 s from t = 0 to time.end = 0.3 s, both included");
    let wp = header(&out.join("wall_pressure.csv"));
    assert_eq!(wp, ["step", "t", "wall", "y", "p", "p_housner"]);
    let wp_rows = std::fs::read_to_string(out.join("wall_pressure.csv")).unwrap().lines().count() - 1;
    assert_eq!(wp_rows, 31 * 100, "50 inner-layer particles per side wall");
    let snaps: Vec<String> = std::fs::read_dir(out.join("particles"))
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    // Every 0.1 s (steps 0, 100, 200) and the state at time.end (step 300, t = 0.3 s).
    assert_eq!(snaps.iter().filter(|s| s.ends_with(".csv")).count(), 4, "{snaps:?}");
    assert_eq!(snaps.iter().filter(|s| s.ends_with(".vtu")).count(), 8, "{snaps:?}");
    assert!(out.join("particles/000100.csv").exists());
    assert!(out.join("particles/000300.csv").exists(), "no snapshot at time.end: {snaps:?}");
    assert!(std::fs::read_to_string(out.join("fluid.pvd")).unwrap().contains("particles/fluid_000300.vtu"));
    let snap = std::fs::read_to_string(out.join("particles/000000.csv")).unwrap();
    assert_eq!(snap.lines().next().unwrap(), "id,x,y,vx,vy,rho,p,kind");
    assert_eq!(snap.lines().count() - 1, 1250 + 636);
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["status"], "completed");
    assert_eq!(summary["counts"]["fluid"], 1250);
    assert_eq!(summary["counts"]["wall"], 636);
    assert_eq!(summary["steps_done"], 300);
    assert!((summary["resolved"]["h"].as_f64().unwrap() - 0.026).abs() < 1e-12);

    // A second run into the same directory is refused and leaves the results alone.
    let before = std::fs::read(out.join("timeseries.csv")).unwrap();
    let o = sloshsph()
        .args(["run", "cases/ono2007-sloshing.toml", "--quiet", "--out"])
        .arg(&out)
        .args(["--set", "time.end=0.05", "--set", "time.settling=0.01"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("not empty"));
    assert_eq!(std::fs::read(out.join("timeseries.csv")).unwrap(), before);
    // With --force it runs.
    let st = sloshsph()
        .args(["run", "cases/ono2007-sloshing.toml", "--quiet", "--force", "--out"])
        .arg(&out)
        .args(["--set", "time.end=0.05", "--set", "time.settling=0.01"])
        .status()
        .unwrap();
    assert!(st.success());
}

/// Each malformed case exits non-zero (2) with a message naming the file and the field, and
/// writes nothing.
#[test]
fn bad_cases_are_refused_with_the_field_named() {
    let p = common::PAPER;
    let cases: Vec<(&str, String, &str)> = vec![
        ("missing field", p.replace("width = 1.0", ""), "tank.width"),
        ("unknown key", p.replace("wall_layers = 3", "wall_layers = 3\ncolour = \"red\""), "tank.colour"),
        ("negative spacing", p.replace("spacing = 0.02 ", "spacing = -0.02 "), "particles.spacing"),
        ("fill deeper than the tank", p.replace("depth = 0.5 ", "depth = 1.5 "), "fluid.depth"),
        ("spacing does not divide the tank", p.replace("spacing = 0.02 ", "spacing = 0.03 "), "tank.width"),
        ("h smaller than the spacing", p.replace("h_over_dx = 1.3", "h_over_dx = 0.8"), "scheme.h_over_dx"),
        ("zero dt", p.replace("dt = 1.0e-3", "dt = 0.0"), "time.dt"),
        ("negative dt", p.replace("dt = 1.0e-3", "dt = -1.0e-3"), "time.dt"),
        ("wrong type", p.replace("end = 12.0", "end = \"long\""), "time.end"),
        ("unknown scheme", p.replace("kind = \"ono2007\"", "kind = \"sph2000\""), "scheme.kind"),
        ("gamma not allowed", p.replace("gamma = 7", "gamma = 0"), "scheme.gamma"),
        (
            "settling damping with the paper's scheme",
            p.replace("settling = 2.0 ", "settling = 2.0\nsettling_damping = 5.0 "),
            "time.settling_damping",
        ),
        ("delta out of range", p.replace("gamma = 7", "gamma = 7\ndelta = 2.0"), "scheme.delta"),
        ("a gauge outside the tank", p.replace("wave_strip = 2 ", "wave_strip = 2\ngauges = [1.5] "), "output.gauges"),
        (
            "beta out of range",
            p.replace("free_surface_beta = 0.95", "free_surface_beta = 1.5"),
            "scheme.free_surface_beta",
        ),
        ("too few wall layers", p.replace("wall_layers = 3", "wall_layers = 1"), "tank.wall_layers"),
        ("sinusoid without omega", p.replace("omega = 5.311", ""), "excitation.omega"),
        ("negative viscosity", p.replace("viscosity = 1.0e-3", "viscosity = -1.0"), "fluid.viscosity"),
        (
            "output interval below dt",
            p.replace("timeseries_interval = 0.01", "timeseries_interval = 0.0001"),
            "output.timeseries_interval",
        ),
        ("syntax error", p.replace("height = 1.0 ", "height = = 1.0 "), "tank.height"),
        (
            "baffle off the lattice",
            p.replace(
                "wall_layers = 3 ",
                "baffles = [{ attach = \"floor\", position = 0.5, length = 0.2, thickness = 0.03 }]\nwall_layers = 3 ",
            ),
            "tank.baffles[0]",
        ),
        (
            "fluid block outside the tank",
            p.replace("viscosity = 1.0e-3 ", "viscosity = 1.0e-3\nblocks = [{ x = [0.0, 1.2], y = [0.0, 0.5] }] "),
            "fluid.blocks[0]",
        ),
        ("record without a file", p.replace("kind = \"sinusoid\"", "kind = \"record\""), "excitation.file"),
    ];
    let dir = sloshsph::tempdir::tempdir().unwrap();
    for (what, text, field) in &cases {
        assert_ne!(text, p, "{what}: the replacement must change the case");
        let file = dir.path().join("bad.toml");
        std::fs::write(&file, text).unwrap();
        let out = dir.path().join("out");
        let o = sloshsph().arg("run").arg(&file).arg("--out").arg(&out).output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{what}: {err}");
        assert!(err.contains(field), "{what}: message does not name `{field}`: {err}");
        assert!(err.contains("bad.toml"), "{what}: message does not name the file: {err}");
        assert!(!err.contains("panicked"), "{what}: {err}");
        assert!(!out.exists(), "{what}: nothing may be written");
    }
    // The line number points at the offending key.
    let text = p.replace("spacing = 0.02 ", "spacing = -0.02 ");
    let line = text.lines().position(|l| l.starts_with("spacing")).unwrap() + 1;
    let file = dir.path().join("bad.toml");
    std::fs::write(&file, &text).unwrap();
    let o = sloshsph().arg("run").arg(&file).output().unwrap();
    assert!(
        String::from_utf8_lossy(&o.stderr).contains(&format!("bad.toml:{line}:")),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    // A bad --set names the override.
    let o = sloshsph().args(["run", "cases/ono2007-sloshing.toml", "--set", "time.dt=-1"]).output().unwrap();
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("time.dt") && err.contains("--set"), "{err}");
    // A missing file.
    let o = sloshsph().args(["run", "cases/no-such-case.toml"]).output().unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("no-such-case.toml"));
}

/// The benchmark runs both backends at two tiny sizes and writes its CSV and plot (a smoke test:
/// no timing is asserted).
#[test]
fn bench_smoke_test_writes_csv_and_plot() {
    let dir = sloshsph::tempdir::tempdir().unwrap();
    let csv = dir.path().join("bench.csv");
    // Both backends where wgpu sees an adapter (lavapipe, else llvmpipe GL); the CPU alone without.
    let adapter = common::gpu::adapter();
    let o = sloshsph()
        .args(["bench", "--backend", if adapter.is_some() { "both" } else { "cpu" }])
        .args(adapter.iter().flat_map(|a| ["--adapter", a]))
        .args(["--factors", "1,2", "--steps", "4", "--warmup", "2", "--out"])
        .arg(&csv)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    for col in
        ["backend", "particles", "particle_steps_per_second", "mean_neighbours", "gpu_bytes_per_particle", "force_us"]
    {
        assert!(header.contains(&col), "missing {col}");
    }
    let rows: Vec<&str> = lines.collect();
    let gpu_rows = if adapter.is_some() { 2 } else { 0 };
    assert_eq!(rows.len(), 2 + gpu_rows, "{text}");
    assert!(rows.iter().filter(|r| r.starts_with("gpu,")).count() == gpu_rows);
    assert!(rows.iter().filter(|r| r.starts_with("cpu,")).count() == 2);
    // 1 886 particles at k = 1 and 6 236 at k = 2 (fluid 50·25·k², walls of 3 layers).
    assert!(rows.iter().any(|r| r.contains(",1886,")) && rows.iter().any(|r| r.contains(",6236,")));
    let svg = std::fs::read_to_string(dir.path().join("bench.svg")).unwrap();
    assert!(svg.starts_with("<svg") && svg.contains("particles"));
}

/// The spacing study runs the case at each factor and writes its tables, record and figures.
#[test]
fn spacing_study_smoke_test() {
    let dir = sloshsph::tempdir::tempdir().unwrap();
    let out = dir.path().join("study");
    let o = sloshsph()
        .args([
            "study",
            "spacing",
            "cases/ono2007-sloshing.toml",
            "--factors",
            "1,2",
            "--backend",
            "cpu",
            "--quiet",
            "--out",
        ])
        .arg(&out)
        .args(["--set", "time.end=0.3", "--set", "time.settling=0.1", "--set", "output.snapshot_interval=0"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let md = std::fs::read_to_string(out.join("spacing.md")).unwrap();
    assert!(md.lines().any(|l| l.starts_with("| dx/1 | 0.02 | 0.02600 |") && l.contains("| 1886 |")), "{md}");
    assert!(md.lines().any(|l| l.starts_with("| dx/2 | 0.01 | 0.01300 |") && l.contains("| 6236 |")), "{md}");
    assert!(md.lines().any(|l| l.starts_with("| settled load, left wall |")), "{md}");
    for f in ["spacing_gauge_left.png", "spacing_load_left.png", "spacing.json", "k1/timeseries.csv", "k2/summary.json"]
    {
        assert!(out.join(f).exists(), "{f}");
    }
}

/// A ground-acceleration record equal to the paper's sinusoid (a_g = −A ω² sin ω t, sampled at
/// the time step) reproduces the sinusoid run; a malformed record is refused naming file and line.
#[test]
fn record_excitation_reproduces_the_sinusoid_and_bad_records_are_refused() {
    let dir = sloshsph::tempdir::tempdir().unwrap();
    let (a, w) = (0.0093f64, 5.311f64);
    let mut csv = String::from("time,acc\n");
    for k in 0..=400 {
        let t = k as f64 * 1e-3;
        csv += &format!("{t},{}\n", -a * w * w * (w * t).sin());
    }
    std::fs::write(dir.path().join("sine.csv"), &csv).unwrap();
    let case = common::PAPER
        .replace("kind = \"sinusoid\"", "kind = \"record\"\nfile = \"sine.csv\"\nformat = \"csv\"\nunits = \"m/s2\"")
        .replace("amplitude = 0.0093 ", "")
        .replace("omega = 5.311 ", "");
    let case =
        case.lines().filter(|l| !l.starts_with("amplitude") && !l.starts_with("omega")).collect::<Vec<_>>().join("\n");
    std::fs::write(dir.path().join("record.toml"), &case).unwrap();
    let run = |file: &Path, out: &Path| {
        sloshsph()
            .arg("run")
            .arg(file)
            .args(["--backend", "cpu", "--quiet", "--out"])
            .arg(out)
            .args(["--set", "time.settling=0.1", "--set", "time.end=0.4", "--set", "output.snapshot_interval=0"])
            .output()
            .unwrap()
    };
    let o = run(&dir.path().join("record.toml"), &dir.path().join("rec"));
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let o = run(Path::new("cases/ono2007-sloshing.toml"), &dir.path().join("sin"));
    assert!(o.status.success());
    let read = |d: &str| {
        let text = std::fs::read_to_string(dir.path().join(d).join("timeseries.csv")).unwrap();
        text.lines()
            .skip(1)
            .map(|l| l.split(',').map(|x| x.parse::<f64>().unwrap_or(f64::NAN)).collect::<Vec<f64>>())
            .collect::<Vec<_>>()
    };
    let (r, s) = (read("rec"), read("sin"));
    assert_eq!(r.len(), s.len());
    for (a, b) in r.iter().zip(&s) {
        assert!((a[2] - b[2]).abs() < 1e-9 * (1.0 + b[2].abs()), "a_x at t = {}: {} against {}", b[1], a[2], b[2]);
        assert!((a[3] - b[3]).abs() < 1e-4, "eta_left at t = {}: {} against {}", b[1], a[3], b[3]);
    }
    // A malformed record: a non-number on line 4 of the CSV.
    std::fs::write(dir.path().join("sine.csv"), "time,acc\n0,0\n0.001,0.1\n0.002,oops\n").unwrap();
    let o = run(&dir.path().join("record.toml"), &dir.path().join("bad"));
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("sine.csv:4:") && err.contains("oops"), "{err}");
    assert!(!dir.path().join("bad").exists());
}

/// Record files in each format (tests/data), read as a case would, and a malformed one of each.
#[test]
fn record_files_in_each_format() {
    use sloshsph_case::records::{G0, Record, RecordFormat, Units};
    let d = Path::new("tests/data");
    let at2 = Record::read(&d.join("small.AT2"), RecordFormat::At2, None, Units::MetresPerSecond2).unwrap();
    assert_eq!(at2.t.len(), 6);
    assert!((at2.t[5] - 0.1).abs() < 1e-12 && (at2.a[1] - 0.02 * G0).abs() < 1e-12);
    let knet = Record::read(&d.join("small.NS"), RecordFormat::Knet, None, Units::MetresPerSecond2).unwrap();
    assert_eq!(knet.a.len(), 8);
    let f = 7845.0 / 8223790.0 * 0.01;
    assert!((knet.a[3] - (1300.0 - 1100.0) * f).abs() < 1e-15, "mean 1100 counts removed");
    let csv = Record::read(&d.join("small.csv"), RecordFormat::Csv, Some("acc_g"), Units::G).unwrap();
    assert!((csv.at(0.015) - 0.0).abs() < 1e-15 && (csv.a[1] - 0.05 * G0).abs() < 1e-12);
    for (file, format, line, what) in [
        ("short.AT2", RecordFormat::At2, None, "6 values where NPTS = 7"),
        ("badscale.NS", RecordFormat::Knet, Some(14), "is not A(gal)/B"),
        ("nonmonotonic.csv", RecordFormat::Csv, Some(4), "does not increase"),
    ] {
        let e = Record::read(&d.join(file), format, None, Units::MetresPerSecond2).unwrap_err();
        assert!(e.file.ends_with(file), "{e}");
        if line.is_some() {
            assert_eq!(e.line, line, "{e}");
        }
        assert!(e.message.contains(what), "{e}");
    }
    // `check` reports a record case with its record.
    let dir = sloshsph::tempdir::tempdir().unwrap();
    std::fs::copy(d.join("small.AT2"), dir.path().join("small.AT2")).unwrap();
    let case = common::PAPER
        .replace("kind = \"sinusoid\"", "kind = \"record\"\nfile = \"small.AT2\"\nformat = \"at2\"\nscale = 2.0")
        .lines()
        .filter(|l| !l.starts_with("amplitude") && !l.starts_with("omega"))
        .collect::<Vec<_>>()
        .join("\n");
    std::fs::write(dir.path().join("at2.toml"), case).unwrap();
    let o = sloshsph().arg("check").arg(dir.path().join("at2.toml")).output().unwrap();
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(out.contains("record") && out.contains("6 samples") && out.contains("scale 2"), "{out}");
}
