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

/// The README's example `auto` lines are those a run prints, with and without a Vulkan driver
/// (on a machine without a hardware GPU).
#[test]
fn the_readme_shows_the_auto_note_as_printed() {
    let d = sloshsph::tempdir::tempdir().unwrap();
    let readme = without_versions(&std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/README.md")).unwrap());
    let no_vk = [("VK_ICD_FILENAMES", "/nonexistent.json"), ("VK_DRIVER_FILES", "/nonexistent.json")];
    for (out, env) in [("a", &[][..]), ("b", &no_vk[..])] {
        let note = auto_note(d.path(), out, env);
        if note.contains("a hardware GPU is present") {
            continue;
        }
        assert!(readme.contains(&without_versions(&note)), "README does not show the line printed here: {note}");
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
