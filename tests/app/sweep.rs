//! Local sweeps: an interrupted sweep continues where it stopped (finished points skipped, the
//! interrupted one resumed from its checkpoint) and ends byte-identical to an uninterrupted one;
//! a sweep directory belongs to one sweep file; bad sweep files name the line.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

fn sloshsph() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_sloshsph"));
    c.current_dir(env!("CARGO_MANIFEST_DIR"));
    c
}

fn case() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("cases/ono2007-sloshing.toml")
}

/// Four points of the paper tank at its own spacing, 0.9 s each (about a second of work), so
/// that the sweep can be stopped while a point runs.
fn write_sweep(dir: &Path, name: &str) -> PathBuf {
    let text = format!(
        "name = \"{name}\"\ncase = \"{}\"\nset = [\"time.end=0.9\", \"time.settling=0.3\", \"output.snapshot_interval=0.3\"]\n\
         [[axis]]\nkey = \"excitation.omega\"\nvalues = [0.9, 1.0, 1.1, 1.2]\nunit = \"omega1\"\n",
        case().display()
    );
    let p = dir.join(format!("{name}.toml"));
    std::fs::write(&p, text).unwrap();
    p
}

/// The run directory of point `index` (a path that does not exist before the point starts).
fn run_dir(out: &Path, index: usize) -> PathBuf {
    std::fs::read_dir(out.join("runs"))
        .into_iter()
        .flatten()
        .map(|e| e.unwrap().path())
        .find(|p| p.file_name().unwrap().to_string_lossy().starts_with(&format!("{index:03}-")))
        .unwrap_or_else(|| out.join("runs").join(format!("{index:03}-not-started")))
}

fn status_of(run: &Path) -> String {
    let text = std::fs::read_to_string(run.join("summary.json")).unwrap_or_default();
    serde_json::from_str::<serde_json::Value>(&text)
        .map(|v| v["status"].as_str().unwrap_or("").to_string())
        .unwrap_or_default()
}

/// Every file of every run directory equal, summary.json apart from its wall time fields.
fn same_runs(a: &Path, b: &Path) {
    for i in 0..4 {
        let (ra, rb) = (run_dir(a, i), run_dir(b, i));
        for rel in
            ["timeseries.csv", "wall_pressure.csv", "particles/000600.csv", "particles/fluid_000600.vtu", "fluid.pvd"]
        {
            assert!(
                std::fs::read(ra.join(rel)).unwrap() == std::fs::read(rb.join(rel)).unwrap(),
                "point {i}: {rel} differs"
            );
        }
        let strip = |p: &Path| {
            let mut v: serde_json::Value =
                serde_json::from_slice(&std::fs::read(p.join("summary.json")).unwrap()).unwrap();
            let o = v.as_object_mut().unwrap();
            o.remove("wall_seconds");
            o.remove("particle_steps_per_second");
            v
        };
        assert_eq!(strip(&ra), strip(&rb), "point {i}: summary.json differs beyond its wall time");
    }
}

#[test]
fn a_killed_sweep_reruns_only_what_is_missing() {
    let tmp = sloshsph::tempdir::tempdir().unwrap();
    let sweep = write_sweep(tmp.path(), "kill");
    let (cut, whole) = (tmp.path().join("cut"), tmp.path().join("whole"));
    let mut child = sloshsph()
        .arg("sweep")
        .arg(&sweep)
        .arg("--out")
        .arg(&cut)
        .args(["--jobs", "1", "--threads", "1", "--backend", "cpu"])
        .spawn()
        .unwrap();
    // Stop the sweep once point 0 is finished and point 1 has written rows.
    let t0 = Instant::now();
    loop {
        let first_done = status_of(&run_dir(&cut, 0)) == "completed";
        if first_done && run_dir(&cut, 1).join("timeseries.csv").metadata().is_ok_and(|m| m.len() > 2000) {
            break;
        }
        assert!(t0.elapsed() < Duration::from_secs(300), "the sweep did not reach point 1");
        std::thread::sleep(Duration::from_millis(10));
    }
    // SAFETY: kill(2) on the child this test started and has not yet waited for.
    unsafe { libc::kill(child.id() as libc::pid_t, libc::SIGTERM) };
    let st = child.wait().unwrap();
    assert_eq!(st.code(), Some(130), "an interrupted sweep exits 130");
    let first = run_dir(&cut, 0).join("summary.json");
    let before = (std::fs::read(&first).unwrap(), first.metadata().unwrap().modified().unwrap());
    assert_eq!(status_of(&run_dir(&cut, 1)), "interrupted", "point 1 wrote its checkpoint");
    assert!(run_dir(&cut, 1).join("checkpoint.bin").exists());
    assert!(!run_dir(&cut, 2).join("timeseries.csv").exists(), "point 2 never started");

    let o = sloshsph()
        .arg("sweep")
        .arg(&sweep)
        .arg("--out")
        .arg(&cut)
        .args(["--jobs", "2", "--threads", "1", "--backend", "cpu"])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr).to_string();
    assert!(o.status.success(), "{err}");
    assert!(err.contains("1 completed before") && err.contains("3 to run"), "{err}");
    let log1 = std::fs::read_to_string(
        cut.join("logs").join(format!("{}.log", run_dir(&cut, 1).file_name().unwrap().to_string_lossy())),
    )
    .unwrap();
    assert!(log1.contains("point 1 (omega-1w1): interrupted"), "point 1 was resumed from its checkpoint:\n{log1}");
    let after = (std::fs::read(&first).unwrap(), first.metadata().unwrap().modified().unwrap());
    assert!(before == after, "the finished point 0 was not run again");

    let o = sloshsph()
        .arg("sweep")
        .arg(&sweep)
        .arg("--out")
        .arg(&whole)
        .args(["--jobs", "2", "--threads", "1", "--backend", "cpu"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    same_runs(&cut, &whole);
    // collect ran at the end: one row per point, and the figure.
    assert_eq!(std::fs::read_to_string(cut.join("sweep.csv")).unwrap().lines().count(), 5);
    assert!(cut.join("plots/frequency-response.png").exists());
}

#[test]
fn a_sweep_directory_belongs_to_one_sweep_file() {
    let tmp = sloshsph::tempdir::tempdir().unwrap();
    let a = write_sweep(tmp.path(), "a");
    let b = write_sweep(tmp.path(), "b");
    let out = tmp.path().join("out");
    let prep = |s: &Path| sloshsph().arg("sweep").arg(s).arg("--out").arg(&out).arg("--prepare-only").output().unwrap();
    let o = prep(&a);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(String::from_utf8_lossy(&o.stdout).contains("runs/003-omega-1.2w1"));
    let manifest = std::fs::read(out.join("sweep.json")).unwrap();
    assert!(prep(&a).status.success(), "the same sweep file again is fine");
    let o = prep(&b);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        String::from_utf8_lossy(&o.stderr).contains("was prepared from another sweep file"),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert_eq!(std::fs::read(out.join("sweep.json")).unwrap(), manifest, "the manifest is untouched");
    // A non-empty directory that is no sweep directory is refused and left alone.
    let other = tmp.path().join("other");
    std::fs::create_dir_all(&other).unwrap();
    std::fs::write(other.join("notes.txt"), "mine").unwrap();
    let o = sloshsph().arg("sweep").arg(&a).arg("--out").arg(&other).arg("--prepare-only").output().unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(std::fs::read_to_string(other.join("notes.txt")).unwrap(), "mine");
    // run-one of a point that does not exist.
    let o = sloshsph().args(["sweep", "run-one"]).arg(&out).args(["--index", "9"]).output().unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("no point 9"));
}

#[test]
fn bad_sweep_files_name_the_line_and_field() {
    let tmp = sloshsph::tempdir::tempdir().unwrap();
    let cases = [
        ("name = \"x\"\ncase = \"C\"\n[[axis]]\nkey = \"excitation.omega\"\nvalues = [1.0]\ncolour = 3\n", ":6:"),
        ("name = \"x\"\ncase = \"C\"\n[[axis]]\nkey = \"fluid.depth\"\nvalues = [0.5, -0.5]\n", "field `fluid.depth`"),
        ("name = \"x\"\ncase = \"C\"\n[[axis]]\nkey = \"fluid.depth\"\n", "axis[0].values"),
        (
            "name = \"x\"\ncase = \"C\"\n[[axis]]\nrecords = [{ file = \"none.AT2\", format = \"at2\" }]\npga = 1.0\n",
            "none.AT2",
        ),
    ];
    for (k, (text, want)) in cases.iter().enumerate() {
        let p = tmp.path().join(format!("bad{k}.toml"));
        std::fs::write(&p, text.replace("C", &case().display().to_string())).unwrap();
        let o = sloshsph()
            .arg("sweep")
            .arg(&p)
            .arg("--out")
            .arg(tmp.path().join(format!("o{k}")))
            .arg("--prepare-only")
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{err}");
        assert!(err.contains(want) && err.contains(&format!("bad{k}.toml")), "case {k}: {err}");
    }
}

/// `sweep --set KEY=VALUE`: applied to every point (replacing the sweep file's `set` of that
/// key) and recorded in the manifest; validated as `run --set` is; a key an axis varies is
/// refused; the same directory with other overrides is refused, naming both.
#[test]
fn sweep_set_overrides_every_point() {
    let tmp = sloshsph::tempdir::tempdir().unwrap();
    let sweep = write_sweep(tmp.path(), "quick");
    let out = tmp.path().join("quick");
    let prep = |set: &[&str], out: &Path| {
        let mut c = sloshsph();
        c.arg("sweep").arg(&sweep).arg("--out").arg(out).arg("--prepare-only");
        for s in set {
            c.args(["--set", s]);
        }
        c.output().unwrap()
    };
    let o = prep(&["time.end=0.6", "particles.spacing=0.05"], &out);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let listing = String::from_utf8_lossy(&o.stdout);
    let m: serde_json::Value = serde_json::from_slice(&std::fs::read(out.join("sweep.json")).unwrap()).unwrap();
    let set: Vec<&str> = m["set"].as_array().unwrap().iter().map(|v| v.as_str().unwrap()).collect();
    assert_eq!(
        set,
        ["time.settling=0.3", "output.snapshot_interval=0.3", "time.end=0.6", "particles.spacing=0.05"],
        "{listing}"
    );
    // Each point runs with them: run-one gives the coarse tank to 0.6 s.
    let o =
        sloshsph().args(["sweep", "run-one"]).arg(&out).args(["--index", "0", "--backend", "cpu"]).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let run = run_dir(&out, 0);
    let summary: serde_json::Value = serde_json::from_slice(&std::fs::read(run.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["steps_done"], 600);
    assert_eq!(summary["case"]["particles"]["spacing"], 0.05);
    // Another --set for the same directory is refused, naming both sets of overrides.
    let o = prep(&["time.end=0.7"], &out);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("time.end=0.6") && err.contains("time.end=0.7") && err.contains("--out"), "{err}");
    // Validation as for `run --set`, and no --set of the key an axis varies.
    for (set, want) in [
        ("particles.spacing=-1", "field `particles.spacing`"),
        ("nosuch.key=1", "field `nosuch.key`"),
        ("time.end", "KEY=VALUE"),
        ("excitation.omega=3", "varies excitation.omega"),
    ] {
        let o = prep(&[set], &tmp.path().join("bad"));
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{set}: {err}");
        assert!(err.contains(want), "{set}: {err}");
        assert!(!tmp.path().join("bad").exists(), "{set}: nothing is written");
    }
}

/// A sweep with `levels` runs each point at dx and dx/2 as `study spacing` would (the
/// level's spacing and fixed step replace the `--set` of the same keys), and `collect` gives,
/// on the finest level's row, each SPH design quantity's GCI (two levels: the conservative
/// form) and leaves the coarser row's empty.
#[test]
fn a_sweep_with_levels_gives_each_design_quantity_its_error() {
    let d = sloshsph::tempdir::tempdir().unwrap();
    let text = format!(
        "name = \"lv\"\ncase = \"{}\"\nset = [\"time.end=0.5\", \"time.settling=0.2\", \"output.snapshot_interval=0\"]\nlevels = [1, 2]\n",
        case().display()
    );
    let file = d.path().join("lv.toml");
    std::fs::write(&file, text).unwrap();
    let out = d.path().join("out");
    let o = sloshsph()
        .arg("sweep")
        .arg(&file)
        .arg("--out")
        .arg(&out)
        .args(["--jobs", "1", "--backend", "cpu", "--set", "particles.spacing=0.05"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let summary = |i: usize| -> serde_json::Value {
        serde_json::from_str(&std::fs::read_to_string(run_dir(&out, i).join("summary.json")).unwrap()).unwrap()
    };
    assert_eq!(summary(0)["resolved"]["dt"], 1e-3);
    assert_eq!(
        (summary(1)["resolved"]["dt"].as_f64(), summary(1)["case"]["particles"]["spacing"].as_f64()),
        (Some(5e-4), Some(0.025))
    );
    let csv = std::fs::read_to_string(out.join("sweep.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col =
        |name: &str| header.iter().position(|h| *h == name).unwrap_or_else(|| panic!("no column {name}: {header:?}"));
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    let (gci, conv) = (col("sph_base_shear_gci"), col("sph_base_shear_convergence"));
    assert_eq!((rows[0][col("level")], rows[1][col("level")]), ("1", "2"));
    assert!(rows[0][gci].is_empty(), "{csv}");
    assert!(rows[1][gci].parse::<f64>().is_ok_and(|g| g > 0.0), "{csv}");
    assert_eq!(rows[1][conv], "two-levels");
}
