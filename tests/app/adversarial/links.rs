//! Temporary files and outputs are created exclusively and never through a link.

use super::*;
use std::fs;
use std::os::unix::fs::symlink;

/// A `particles/000000.csv.tmp` link planted in a run directory: the run with `--force`
/// leaves the victim alone (the snapshot CSV was written into it) and stops (exit 2).
#[test]
fn a_planted_snapshot_tmp_link_is_never_written_through() {
    let d = sloshsph::tempdir::tempdir().unwrap();
    let dir = d.path();
    // An earlier run without snapshots: its manifest lists no snapshot, so `--force` leaves a
    // link of that name alone and the new run must not write through it.
    let p = paper();
    let mut first = vec!["run", p.as_str(), "--out", "r", "--backend", "cpu", "--quiet", "--set", "time.end=0.2"];
    first.extend(["--set", "output.snapshot_interval=0"]);
    first.extend(TINY);
    assert!(cmd_in(dir, &first, 120).status.success());
    fs::write(dir.join("victim"), "victim\n").unwrap();
    symlink(dir.join("victim"), dir.join("r/particles/000000.csv.tmp")).unwrap();
    let mut args =
        vec!["run", p.as_str(), "--out", "r", "--backend", "cpu", "--quiet", "--force", "--set", "time.end=0.2"];
    args.extend(TINY);
    let o = cmd_in(dir, &args, 120);
    assert_eq!(fs::read_to_string(dir.join("victim")).unwrap(), "victim\n");
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
}

/// On `--resume`, links planted as the temporary files of the summary, the manifest and the
/// checkpoint: the resumed run completes and every victim is unchanged.
#[test]
fn planted_tmp_links_on_resume_leave_their_targets_alone() {
    let d = sloshsph::tempdir::tempdir().unwrap();
    let dir = d.path();
    for tmp in ["summary.json.tmp", ".sloshsph-manifest.json.tmp", "checkpoint.bin.tmp"] {
        let r = dir.join(format!("r-{tmp}"));
        crate::reliability_util::interrupted_run(&r, "3", &["--set", "particles.spacing=0.05"]);
        let victim = dir.join(format!("victim-{tmp}"));
        fs::write(&victim, "victim\n").unwrap();
        symlink(&victim, r.join(tmp)).unwrap();
        let o = cmd_in(dir, &["run", "--resume", r.to_str().unwrap(), "--backend", "cpu", "--quiet"], 120);
        assert!(o.status.success(), "{tmp}: {}", text(&o));
        assert_eq!(fs::read_to_string(&victim).unwrap(), "victim\n", "{tmp}");
    }
}

/// A dangling `.sloshsph.lock` link: refused (exit 2), and no file is created where it points.
#[test]
fn a_dangling_lock_link_creates_nothing_outside() {
    let d = sloshsph::tempdir::tempdir().unwrap();
    let dir = d.path();
    fs::create_dir(dir.join("r")).unwrap();
    symlink(dir.join("elsewhere"), dir.join("r/.sloshsph.lock")).unwrap();
    let p = paper();
    let mut args =
        vec!["run", p.as_str(), "--out", "r", "--backend", "cpu", "--quiet", "--force", "--set", "time.end=0.2"];
    args.extend(TINY);
    let o = cmd_in(dir, &args, 60);
    assert!(!dir.join("elsewhere").exists(), "{}", text(&o));
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
}
