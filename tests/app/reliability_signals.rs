//! the first Ctrl-C acts within a short batch on the CPU backend, and a
//! second one ends the process at once (130) without half-written whole-file outputs.

use crate::reliability_util::*;
use std::io::{BufRead, BufReader};
use std::process::{Child, Command, Stdio};

/// A large tank (about 6·10⁵ particles): one CPU step takes a noticeable time.
fn start_large(out: &std::path::Path) -> Child {
    let mut child = sloshsph()
        .args(["run", PAPER, "--backend", "cpu", "--out"])
        .arg(out)
        .args(["--set", "tank.width=12", "--set", "tank.height=6", "--set", "fluid.depth=5"])
        .args(["--set", "particles.spacing=0.01", "--set", "time.dt=\"cfl\"", "--set", "time.end=0.5"])
        .args(["--set", "time.settling=0.1", "--set", "output.snapshot_interval=0"])
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // The run prints its "case …" line once the signal handler is in place and stepping starts.
    let mut lines = BufReader::new(child.stderr.take().unwrap()).lines();
    loop {
        let l = lines.next().expect("the run printed its case line").unwrap();
        if l.starts_with("case ") {
            break;
        }
    }
    std::thread::spawn(move || for _ in lines {});
    child
}

fn signal(child: &Child, sig: &str) {
    assert!(Command::new("kill").args([sig, &child.id().to_string()]).status().unwrap().success());
}

#[test]
fn the_first_interrupt_stops_a_large_cpu_run_within_a_few_steps() {
    let d = sloshsph::tempdir::tempdir().unwrap();
    let out = d.path().join("big");
    let mut child = start_large(&out);
    signal(&child, "-INT");
    assert_eq!(child.wait().unwrap().code(), Some(130));
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(s["status"], "interrupted");
    let done = s["steps_done"].as_u64().unwrap();
    assert!(done < 16, "stopped only after {done} steps");
    assert!(out.join("checkpoint.bin").exists());
}

/// Each `kill` is a process of its own, so on a loaded machine the first interrupt's orderly stop
/// (checkpoint, summary) can finish before the second arrives: then the second was not tested,
/// and the run is tried again, up to three times.
#[test]
fn a_second_interrupt_exits_at_once_leaving_no_half_written_file() {
    let d = sloshsph::tempdir::tempdir().unwrap();
    for attempt in 0..3 {
        let out = d.path().join(format!("big{attempt}"));
        let mut child = start_large(&out);
        signal(&child, "-INT");
        signal(&child, "-INT");
        assert_eq!(child.wait().unwrap().code(), Some(130));
        if out.join("summary.json").exists() {
            eprintln!("attempt {attempt}: the orderly stop ended before the second interrupt arrived");
            continue;
        }
        // The run did not get to its summary; the checkpoint, if one was written, is whole.
        if out.join("checkpoint.bin").exists() {
            sloshsph::checkpoint::read(&out.join("checkpoint.bin")).unwrap();
        }
        return;
    }
    panic!("in three runs the second interrupt never arrived before the run's summary");
}
