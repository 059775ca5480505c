//! The state at time.end is written: the last row of every CSV and the final snapshot are those
//! of t = time.end (docs/outputs.md, "When the rows and snapshots are"), also when time.end is
//! not a whole number of output intervals, and a resumed run writes the same bytes.

use super::*;
use std::fs;

/// The (step, t) of the last row of a CSV file.
fn last_row(path: &Path) -> (u64, f64) {
    let text = fs::read_to_string(path).unwrap();
    let mut cells = text.lines().last().unwrap().split(',');
    (cells.next().unwrap().parse().unwrap(), cells.next().unwrap().parse().unwrap())
}

/// time.end = 0.5 wrote its last row at t = 0.49 and its last snapshot at step 499; now both are
/// at step 500, t = 0.5, and at step 505 for time.end = 0.505; an interrupted run resumed to
/// time.end has the same last rows and snapshot as one that was not.
#[test]
fn the_last_row_and_snapshot_are_the_state_at_time_end() {
    let d = sloshsph::tempdir::tempdir().unwrap();
    let dir = d.path();
    for (end, step) in [("0.5", 500u64), ("0.505", 505)] {
        let name = format!("end-{end}");
        tiny_run(dir, &name, end);
        let run = dir.join(&name);
        let t: f64 = end.parse().unwrap();
        for csv in ["timeseries.csv", "wall_pressure.csv", "gauges.csv"] {
            assert_eq!(last_row(&run.join(csv)), (step, t), "{name}/{csv}");
        }
        assert!(run.join(format!("particles/{step:06}.csv")).is_file(), "{name}: no snapshot at time.end");
        let pvd = fs::read_to_string(run.join("fluid.pvd")).unwrap();
        assert!(pvd.contains(&format!("particles/fluid_{step:06}.vtu")), "{name}: {pvd}");
        let s: serde_json::Value =
            serde_json::from_str(&fs::read_to_string(run.join("summary.json")).unwrap()).unwrap();
        assert_eq!((s["steps_done"].as_u64(), s["t_end"].as_f64()), (Some(step), Some(t)), "{name}");
    }
    let extra = ["--set", "particles.spacing=0.05", "--set", "output.snapshot_interval=0.5"];
    let (a, b) = (dir.join("whole"), dir.join("resumed"));
    let o = crate::reliability_util::run_paper(
        &a,
        &[extra[0], extra[1], extra[2], extra[3], "--set", "time.end=1.2", "--set", "time.settling=0.2"],
    );
    assert!(o.status.success(), "{}", text(&o));
    crate::reliability_util::interrupted_after(&b, "1.2", &extra, 20);
    let o = cmd_in(dir, &["run", "--resume", b.to_str().unwrap(), "--backend", "cpu", "--quiet"], 120);
    assert!(o.status.success(), "{}", text(&o));
    for f in ["timeseries.csv", "wall_pressure.csv", "gauges.csv", "particles/001200.csv", "fluid.pvd"] {
        assert!(fs::read(a.join(f)).unwrap() == fs::read(b.join(f)).unwrap(), "{f} differs after the resume");
    }
}
