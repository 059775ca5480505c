//! Messages that are true and short.

use super::*;
use std::fs;

/// A 50 MiB NUL-filled record: a short error (it printed a 100 MB line); a value of 1e300
/// is said as 1e300, not as 301 digits.
#[test]
fn errors_stay_short() {
    let d = sloshsph::tempdir::tempdir().unwrap();
    let dir = d.path();
    fs::write(dir.join("nul.csv"), vec![0u8; 50 << 20]).unwrap();
    let p = paper();
    let f = format!("excitation.file={}", dir.join("nul.csv").display());
    let o = cmd_in(
        dir,
        &["check", &p, "--set", "excitation.kind=record", "--set", &f, "--set", "excitation.format=csv"],
        60,
    );
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o).len() < 2000, "{} bytes", text(&o).len());
    let o = cmd_in(dir, &["check", &p, "--set", "scheme.b=1e300"], 60);
    assert_eq!(o.status.code(), Some(2));
    assert!(!text(&o).contains("000000000000"), "{}", text(&o));
    let o = cmd_in(dir, &["check", &p, "--set", "output.snapshot_interval=1e300"], 60);
    assert!(!text(&o).contains("18446744073709551615"), "{}", text(&o));
}

/// `study --factors 1,1`: refused as a factor given twice, not as "not empty, pass --force".
#[test]
fn a_repeated_factor_is_named() {
    let d = sloshsph::tempdir::tempdir().unwrap();
    let p = paper();
    let o = cmd_in(d.path(), &["study", "spacing", &p, "--factors", "1,1", "--out", "st", "--backend", "cpu"], 60);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(text(&o).contains("twice"), "{}", text(&o));
}

/// A resumed run's rate, ETA and step count are those of the steps it ran.
#[test]
fn a_resumed_run_counts_only_its_own_steps() {
    let d = sloshsph::tempdir::tempdir().unwrap();
    let dir = d.path();
    crate::reliability_util::interrupted_after(&dir.join("r"), "3", &["--set", "particles.spacing=0.05"], 200);
    let o = cmd_in(dir, &["run", "--resume", "r", "--backend", "cpu"], 120);
    assert!(o.status.success(), "{}", text(&o));
    let t = text(&o);
    let line = t.lines().find(|l| l.starts_with("completed ")).unwrap_or_else(|| panic!("{t}"));
    let ran: u64 = line.split_whitespace().nth(1).unwrap().parse().unwrap();
    assert!(ran < 3000, "{line}");
    assert!(line.contains("from the checkpoint's step"), "{line}");
    assert!(line.contains("to 3000"), "{line}");
    assert_eq!(
        ran + line.split("step ").nth(1).unwrap().split_whitespace().next().unwrap().parse::<u64>().unwrap(),
        3000,
        "{line}"
    );
}

/// `text` with the version in "llvmpipe (LLVM 15.0.6, 256 bits)" left out (it differs between
/// Mesa builds).
fn without_versions(text: &str) -> String {
    let mut out = String::new();
    let mut rest = text;
    while let Some(i) = rest.find("llvmpipe (") {
        out.push_str(&rest[..i + "llvmpipe".len()]);
        rest = &rest[i + "llvmpipe (".len()..];
        rest = rest.find(')').map_or("", |j| &rest[j + 1..]);
    }
    out + rest
}

/// The `auto` line a tiny run prints, with `env` set.
fn auto_note(dir: &Path, out: &str, env: &[(&str, &str)]) -> String {
    let p = paper();
    let mut args = vec!["run", p.as_str(), "--out", out, "--set", "time.end=0.05"];
    args.extend(TINY);
    let mut cmd = sloshsph();
    cmd.current_dir(dir).args(&args);
    for (k, v) in env {
        cmd.env(k, v);
    }
    let o = bounded(&mut cmd, 120).unwrap();
    assert!(o.status.success(), "{}", text(&o));
    text(&o).lines().find(|l| l.starts_with("auto:")).unwrap_or_default().to_string()
}

/// docs/gpu.md's example `auto` lines are those a run prints, with and without a Vulkan driver
/// (on a machine without a hardware GPU).
#[test]
fn the_gpu_doc_shows_the_auto_note_as_printed() {
    let d = sloshsph::tempdir::tempdir().unwrap();
    let doc = without_versions(&std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/gpu.md")).unwrap());
    let no_vk = [("VK_ICD_FILENAMES", "/nonexistent.json"), ("VK_DRIVER_FILES", "/nonexistent.json")];
    for (out, env) in [("a", &[][..]), ("b", &no_vk[..])] {
        let note = auto_note(d.path(), out, env);
        if note.contains("a hardware GPU is present") {
            continue;
        }
        assert!(doc.contains(&without_versions(&note)), "docs/gpu.md does not show the line printed here: {note}");
    }
}

/// With no Vulkan driver the `auto` note names the GL adapter wgpu sees (llvmpipe) and the CPU
/// backend, not "wgpu sees no adapter" (when wgpu sees none at all, it says so).
#[test]
fn the_auto_note_names_what_wgpu_sees() {
    let d = sloshsph::tempdir::tempdir().unwrap();
    let dir = d.path();
    let adapters = bounded(
        sloshsph()
            .args(["adapters"])
            .env("VK_ICD_FILENAMES", "/nonexistent.json")
            .env("VK_DRIVER_FILES", "/nonexistent.json"),
        60,
    )
    .unwrap();
    let listed = String::from_utf8_lossy(&adapters.stdout).into_owned();
    let p = paper();
    let mut args = vec!["run", p.as_str(), "--out", "r", "--set", "time.end=0.05"];
    args.extend(TINY);
    let o = bounded(
        sloshsph()
            .current_dir(dir)
            .args(&args)
            .env("VK_ICD_FILENAMES", "/nonexistent.json")
            .env("VK_DRIVER_FILES", "/nonexistent.json"),
        120,
    )
    .unwrap();
    assert!(o.status.success(), "{}", text(&o));
    let note = text(&o).lines().find(|l| l.starts_with("auto:")).unwrap_or_default().to_string();
    assert!(note.ends_with("using the CPU backend"), "{note}");
    if let Some(gl) = listed.lines().find(|l| l.contains("— backend Gl")) {
        let name = gl.split(" — ").next().unwrap();
        assert!(note.contains(name) && note.contains("on GL"), "{note} (adapters: {listed})");
        assert!(!note.contains("sees no adapter"), "{note}");
    } else {
        assert!(note.contains("sees no adapter"), "{note} (adapters: {listed})");
    }
}

/// The longest run of digits in `text`.
fn longest_digits(text: &str) -> usize {
    text.split(|c: char| !c.is_ascii_digit()).map(str::len).max().unwrap_or(0)
}

/// Numbers are said with a few significant digits and an exponent: `time.cfl = 1e300` (301
/// digits), `particles.spacing = 1e-300`, `fluid.density = 1e-30` ("51820354229067512.00×
/// acoustic"), `tank.width = 1e30` (a 33-digit site count), `bench --steps 2⁶⁴ − 1`, and c0 of
/// `check` (22.135944); ω = 1e30 is blamed on ω, not on the amplitude's line; a 20-digit
/// integer is too large, not "invalid type: string".
#[test]
fn numbers_in_messages_are_short() {
    let d = sloshsph::tempdir::tempdir().unwrap();
    let dir = d.path();
    let p = paper();
    for set in ["time.cfl=1e300", "particles.spacing=1e-300", "fluid.density=1e-30", "tank.width=1e30"] {
        let o = cmd_in(dir, &["check", &p, "--set", set], 60);
        assert!(longest_digits(&text(&o)) < 12, "{set}: {}", text(&o));
    }
    let o = cmd_in(dir, &["check", &p], 60);
    assert!(text(&o).contains("c0 = 26.63 m/s") && longest_digits(&text(&o)) < 7, "{}", text(&o));
    let o = cmd_in(dir, &["check", &p, "--set", "excitation.omega=1e30"], 60);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o).contains("field `excitation.omega`") && !text(&o).contains("amplitude"), "{}", text(&o));
    for set in ["time.end=18446744073709551615", "output.time_window=18446744073709551615"] {
        let o = cmd_in(dir, &["check", &p, "--set", set], 60);
        assert_eq!(o.status.code(), Some(2));
        assert!(text(&o).contains("too large") && !text(&o).contains("invalid type"), "{set}: {}", text(&o));
    }
    let bench = ["bench", "--case", &p, "--backend", "cpu", "--factors", "1", "--out", "b.csv"];
    let o = cmd_in(dir, &[&bench[..], &["--steps", "18446744073709551615"]].concat(), 30);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(!text(&o).contains("18446744073709551616") && !dir.join("b.csv").exists(), "{}", text(&o));
}

/// An error quotes at most 80 characters of an input, then its length: a 300-digit `--set`
/// value (a 680-byte message), a case name of 10 MB (a 10 MB message), a 40 163-byte sweep label.
#[test]
fn inputs_are_quoted_as_excerpts() {
    let d = sloshsph::tempdir::tempdir().unwrap();
    let dir = d.path();
    let p = paper();
    let digits = format!("particles.spacing=0.{}1", "0".repeat(300));
    let o = cmd_in(dir, &["check", &p, "--set", &digits], 60);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o).len() < 400 && longest_digits(&text(&o)) < 90, "{}", text(&o));
    let case = fs::read_to_string(&p).unwrap();
    let big_name = case.replacen("name = \"ono2007-sloshing\"", &format!("name = \"{}\"", "x".repeat(10_000_000)), 1);
    let big_width = case.replacen("width = 1.0", &format!("width = \"{}\"", "y".repeat(10_000_000)), 1);
    for (file, text_of) in [("name.toml", big_name), ("width.toml", big_width)] {
        fs::write(dir.join(file), text_of).unwrap();
        let o = cmd_in(dir, &["check", file], 60);
        assert!(text(&o).len() < 3000, "{file}: {} bytes", text(&o).len());
        assert!(text(&o).contains("(10000"), "{file}: {}", text(&o));
    }
    let f = dir.join("l.toml");
    let long = "z".repeat(40_000);
    fs::write(&f, format!("name = \"l\"\ncase = \"{p}\"\n[[axis]]\nkey = \"name\"\nvalues = [\"{long}\"]\n")).unwrap();
    let o = cmd_in(dir, &["sweep", f.to_str().unwrap(), "--out", "sw", "--prepare-only"], 60);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o).len() < 1000 && text(&o).contains("bytes)"), "{}", text(&o));
}

/// After a blow-up the remedy fits the case: `scheme.negative_pressure = "clamp"` is offered to
/// the literal scheme only, not to the clamped case that already uses it; the report of a run
/// that ends 0.01 s into the shaking does not say it ends before the shaking starts.
#[test]
fn remedies_and_reasons_fit_the_run() {
    let d = sloshsph::tempdir::tempdir().unwrap();
    let dir = d.path();
    let p = paper();
    for (np, clamp_offered) in [("clamp", false), ("keep", true)] {
        let mut args = vec!["run", p.as_str(), "--out", np, "--backend", "cpu", "--quiet", "--set", "time.dt=5e-3"];
        let set = format!("scheme.negative_pressure=\"{np}\"");
        args.extend(["--set", &set, "--set", "time.end=2"]);
        args.extend(TINY);
        let o = cmd_in(dir, &args, 120);
        assert_eq!(o.status.code(), Some(1), "{np}: {}", text(&o));
        assert_eq!(text(&o).contains("negative_pressure = \"clamp\""), clamp_offered, "{np}: {}", text(&o));
    }
    let mut args = vec!["run", p.as_str(), "--out", "short", "--backend", "cpu", "--quiet"];
    args.extend(["--set", "particles.spacing=0.05", "--set", "time.settling=0.01", "--set", "time.end=0.02"]);
    assert!(cmd_in(dir, &args, 60).status.success());
    let o = cmd_in(dir, &["report", "short"], 120);
    assert!(o.status.success(), "{}", text(&o));
    assert!(!text(&o).contains("before the shaking starts"), "{}", text(&o));
}

/// Two sweeps of four points into one directory at once: each counts only the points it ran
/// (each said "4 completed (0 before)" though each ran 2), so the two counts add up to four.
#[test]
fn two_sweeps_into_one_directory_count_only_their_own_points() {
    let d = sloshsph::tempdir::tempdir().unwrap();
    let dir = d.path();
    let f = dir.join("four.toml");
    fs::write(
        &f,
        format!(
            "name = \"four\"\ncase = \"{}\"\nset = [\"time.end=0.6\", \"particles.spacing=0.05\", \"time.settling=0.1\"]\n[[axis]]\nkey = \"excitation.omega\"\nvalues = [3.0, 3.5, 4.0, 4.5]\n",
            paper()
        ),
    )
    .unwrap();
    let args = ["sweep", f.to_str().unwrap(), "--out", "sw", "--jobs", "1", "--threads", "1", "--backend", "cpu"];
    let first = sloshsph().current_dir(dir).args(args).stdout(Stdio::piped()).stderr(Stdio::piped()).spawn().unwrap();
    std::thread::sleep(Duration::from_millis(300));
    let second = cmd_in(dir, &args, 300);
    let first = first.wait_with_output().unwrap();
    let own = |o: &Output| -> usize {
        let t = text(o);
        let line = t.lines().find(|l| l.starts_with("sweep done: ")).unwrap_or_else(|| panic!("{t}"));
        let nums: Vec<usize> =
            line.split(|c: char| !c.is_ascii_digit()).filter(|s| !s.is_empty()).map(|s| s.parse().unwrap()).collect();
        // "N completed (B before[, E by another process]), F failed…"
        let elsewhere = if line.contains("by another process") { nums[2] } else { 0 };
        nums[0] - nums[1] - elsewhere
    };
    assert_eq!(first.status.code(), Some(0), "{}", text(&first));
    assert!(matches!(second.status.code(), Some(0 | 5)), "{}", text(&second));
    assert_eq!(own(&first) + own(&second), 4, "first: {}\nsecond: {}", text(&first), text(&second));
}
