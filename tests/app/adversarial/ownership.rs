//! The manifest-and-`--force` rule of `run` holds for every command that writes: a file it did
//! not write is never replaced, nothing is written through a symlinked directory, and an edited
//! manifest cannot make `--force` delete the lock.

use super::*;
use std::fs;
use std::os::unix::fs::symlink;

/// `report RUN` with `report/` a link to a directory of the user's, then with a report.md of
/// the user's in a real `report/`: refused (exit 2), the user's files unchanged, nothing added.
#[test]
fn report_never_replaces_a_foreign_file_or_writes_through_a_link() {
    let d = sloshsph::tempdir::tempdir().unwrap();
    let dir = d.path();
    tiny_run(dir, "r", "0.3");
    fs::create_dir(dir.join("mine")).unwrap();
    fs::write(dir.join("mine/report.md"), "mine\n").unwrap();
    symlink(dir.join("mine"), dir.join("r/report")).unwrap();
    let o = cmd_in(dir, &["report", "r"], 120);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert_eq!(fs::read_dir(dir.join("mine")).unwrap().count(), 1);
    assert_eq!(fs::read_to_string(dir.join("mine/report.md")).unwrap(), "mine\n");
    fs::remove_file(dir.join("r/report")).unwrap();
    fs::create_dir(dir.join("r/report")).unwrap();
    fs::write(dir.join("r/report/report.md"), "mine\n").unwrap();
    let o = cmd_in(dir, &["report", "r"], 120);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert_eq!(fs::read_to_string(dir.join("r/report/report.md")).unwrap(), "mine\n");
    // Its own report it replaces: a second report of a clean directory succeeds twice.
    fs::remove_file(dir.join("r/report/report.md")).unwrap();
    for _ in 0..2 {
        let o = cmd_in(dir, &["report", "r"], 120);
        assert!(o.status.success(), "{}", text(&o));
    }
}

/// `study spacing` and `compare` into a directory holding a foreign spacing.md / compare.md:
/// refused (exit 2), the file unchanged; `sweep collect` with sweep.csv a link to a foreign file:
/// refused, the target unchanged.
#[test]
fn study_compare_and_collect_never_replace_foreign_files() {
    let d = sloshsph::tempdir::tempdir().unwrap();
    let dir = d.path();
    let p = paper();
    fs::create_dir(dir.join("st")).unwrap();
    fs::write(dir.join("st/spacing.md"), "mine\n").unwrap();
    let mut args = vec!["study", "spacing", p.as_str(), "--factors", "1", "--out", "st", "--backend", "cpu", "--quiet"];
    args.extend(["--set", "time.end=0.2"]);
    args.extend(TINY);
    for force in [false, true] {
        let mut a = args.clone();
        if force {
            a.push("--force");
        }
        let o = cmd_in(dir, &a, 120);
        assert_eq!(o.status.code(), Some(2), "{}", text(&o));
        assert_eq!(fs::read_to_string(dir.join("st/spacing.md")).unwrap(), "mine\n");
    }
    tiny_run(dir, "a", "0.3");
    tiny_run(dir, "b", "0.3");
    fs::create_dir(dir.join("cmp")).unwrap();
    fs::write(dir.join("cmp/compare.md"), "mine\n").unwrap();
    let o = cmd_in(dir, &["compare", "a", "b", "--out", "cmp"], 120);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert_eq!(fs::read_to_string(dir.join("cmp/compare.md")).unwrap(), "mine\n");
    let s = sweep_file(dir, &p, "0.2");
    let o = cmd_in(dir, &["sweep", s.to_str().unwrap(), "--out", "sw", "--prepare-only"], 60);
    assert!(o.status.success(), "{}", text(&o));
    fs::write(dir.join("victim.csv"), "mine\n").unwrap();
    symlink(dir.join("victim.csv"), dir.join("sw/sweep.csv")).unwrap();
    let o = cmd_in(dir, &["sweep", "collect", "sw"], 60);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert_eq!(fs::read_to_string(dir.join("victim.csv")).unwrap(), "mine\n");
}

/// A manifest edited to list `.sloshsph.lock`: `--force` refuses it (exit 2) and deletes
/// nothing, so a run holding the lock is never joined by a second one.
#[test]
fn a_manifest_listing_the_lock_is_refused() {
    let d = sloshsph::tempdir::tempdir().unwrap();
    let dir = d.path();
    tiny_run(dir, "r", "0.2");
    let m = dir.join("r/.sloshsph-manifest.json");
    let text0 = fs::read_to_string(&m).unwrap();
    let edited = text0.replacen("\"files\": [", "\"files\": [\n    \".sloshsph.lock\",", 1);
    assert_ne!(edited, text0);
    fs::write(&m, &edited).unwrap();
    let before = crate::reliability_util::files(&dir.join("r"));
    let p = paper();
    let mut args =
        vec!["run", p.as_str(), "--out", "r", "--backend", "cpu", "--quiet", "--force", "--set", "time.end=0.2"];
    args.extend(TINY);
    let o = cmd_in(dir, &args, 60);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(dir.join("r/.sloshsph.lock").exists());
    assert_eq!(crate::reliability_util::files(&dir.join("r")), before);
}

/// `--force` deletes only what the same command wrote there before: `compare A B --out A`
/// (or `B`) never deletes the runs it reads, `compare`/`study --out D --force` never delete a
/// finished run D, and `run --out SWEEP_DIR --force` never touches a sweep's directory; each is
/// refused (exit 2) with every file left as it was. Its own earlier directory a command replaces.
#[test]
fn force_never_deletes_an_input_or_another_commands_directory() {
    use crate::reliability_util::files;
    let d = sloshsph::tempdir::tempdir().unwrap();
    let dir = d.path();
    for r in ["a", "b", "d"] {
        tiny_run(dir, r, "0.2");
    }
    let refused = |args: &[&str], victim: &str| {
        let before = files(&dir.join(victim));
        let o = cmd_in(dir, args, 120);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", text(&o));
        assert_eq!(files(&dir.join(victim)), before, "{args:?} changed {victim}");
    };
    refused(&["compare", "a", "b", "--out", "a", "--force"], "a");
    refused(&["compare", "a", "b", "--out", "b", "--force"], "b");
    refused(&["compare", "a", "b", "--out", "d", "--force"], "d");
    let p = paper();
    let mut study = vec!["study", "spacing", p.as_str(), "--factors", "1", "--out", "d", "--force", "--backend", "cpu"];
    study.extend(["--quiet", "--set", "time.end=0.2"]);
    study.extend(TINY);
    refused(&study, "d");
    let s = sweep_file(dir, &p, "0.1");
    let o = cmd_in(dir, &["sweep", s.to_str().unwrap(), "--out", "sw", "--jobs", "1", "--backend", "cpu"], 120);
    assert!(o.status.success(), "{}", text(&o));
    let mut run = vec!["run", p.as_str(), "--out", "sw", "--force", "--backend", "cpu", "--quiet"];
    run.extend(["--set", "time.end=0.1"]);
    run.extend(TINY);
    refused(&run, "sw");
    // A comparison replaces its own earlier comparison.
    for _ in 0..2 {
        let o = cmd_in(dir, &["compare", "a", "b", "--out", "cmp", "--force"], 120);
        assert!(o.status.success(), "{}", text(&o));
    }
    refused(&["compare", "a", "cmp", "--out", "cmp", "--force"], "cmp");
}
