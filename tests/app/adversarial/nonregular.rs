//! Every file the program reads goes through one bounded reader: a FIFO or a device where a
//! file is expected is refused (exit 2) before it is opened, never waited on or read forever.

use super::*;
use std::fs;

/// A checkpoint, a sweep file, sweep.json and a point's summary.json replaced by FIFOs, and
/// /dev/zero as the sweep file: each command ends within seconds.
#[test]
fn fifos_and_devices_are_refused_not_waited_on() {
    let d = sloshsph::tempdir::tempdir().unwrap();
    let dir = d.path();
    // --resume with checkpoint.bin a FIFO.
    crate::reliability_util::interrupted_run(&dir.join("r"), "20", &["--set", "particles.spacing=0.05"]);
    fs::remove_file(dir.join("r/checkpoint.bin")).unwrap();
    mkfifo(&dir.join("r/checkpoint.bin"));
    let o = cmd_in(dir, &["run", "--resume", "r", "--backend", "cpu"], 20);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(text(&o).contains("FIFO"), "{}", text(&o));
    // The sweep file a FIFO, then /dev/zero.
    mkfifo(&dir.join("f.toml"));
    for f in ["f.toml", "/dev/zero"] {
        let o = cmd_in(dir, &["sweep", f, "--prepare-only"], 20);
        assert_eq!(o.status.code(), Some(2), "{f}: {}", text(&o));
        assert!(text(&o).contains("not a regular file"), "{f}: {}", text(&o));
    }
    // sweep.json a FIFO: status and collect are refused.
    let s = sweep_file(dir, &paper(), "0.2");
    let o = cmd_in(dir, &["sweep", s.to_str().unwrap(), "--out", "sw", "--prepare-only"], 60);
    assert!(o.status.success(), "{}", text(&o));
    fs::rename(dir.join("sw/sweep.json"), dir.join("sweep.json.kept")).unwrap();
    mkfifo(&dir.join("sw/sweep.json"));
    for action in ["status", "collect"] {
        let o = cmd_in(dir, &["sweep", action, "sw"], 20);
        assert_eq!(o.status.code(), Some(2), "{action}: {}", text(&o));
    }
}

/// A point's summary.json a FIFO: `sweep collect` ends and reads the point as not finished.
#[test]
fn a_fifo_summary_does_not_hang_collect() {
    let d = sloshsph::tempdir::tempdir().unwrap();
    let dir = d.path();
    let s = sweep_file(dir, &paper(), "0.2");
    let o = cmd_in(dir, &["sweep", s.to_str().unwrap(), "--out", "sw", "--jobs", "1", "--backend", "cpu"], 120);
    assert!(o.status.success(), "{}", text(&o));
    let run = fs::read_dir(dir.join("sw/runs")).unwrap().next().unwrap().unwrap().path();
    fs::remove_file(run.join("summary.json")).unwrap();
    mkfifo(&run.join("summary.json"));
    let o = cmd_in(dir, &["sweep", "collect", "sw"], 30);
    assert!(o.status.success(), "{}", text(&o));
}
