//! The report on a short run: every figure is written, and table values recomputed here from the
//! CSV files agree with report.md; a run too short for a figure or table gets a report that says
//! what it left out, why, and what run would make it.

use std::path::Path;
use std::process::Command;

fn table_value(md: &str, key: &str) -> String {
    let line =
        md.lines().find(|l| l.starts_with(&format!("| {key} |"))).unwrap_or_else(|| panic!("no row {key:?} in\n{md}"));
    line.split('|').nth(2).unwrap().trim().to_string()
}

fn csv_rows(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(str::to_string).collect();
    (header, lines.map(|l| l.split(',').map(str::to_string).collect()).collect())
}

fn col(header: &[String], name: &str) -> usize {
    header.iter().position(|h| h == name).unwrap()
}

/// A number printed as a signed zero ("-0", "-0.0000", "+0.0"), which the reports never print.
fn signed_zero(text: &str) -> Option<String> {
    let b = text.as_bytes();
    (0..b.len()).find_map(|i| {
        let signed = (b[i] == b'-' || b[i] == b'+') && b.get(i + 1) == Some(&b'0');
        let after_number = i > 0 && (b[i - 1].is_ascii_alphanumeric() || b[i - 1] == b'.');
        if !signed || after_number {
            return None;
        }
        let rest: String = text[i + 1..].chars().take_while(|c| c.is_ascii_digit() || *c == '.').collect();
        rest.chars()
            .all(|c| c == '0' || c == '.')
            .then(|| text[i.saturating_sub(30)..(i + 12).min(text.len())].to_string())
    })
}

/// Every Markdown table of `md` has a row under its header.
fn no_empty_table(md: &str) {
    let lines: Vec<&str> = md.lines().collect();
    for (k, l) in lines.iter().enumerate() {
        if l.starts_with("|---") {
            let next = lines.get(k + 1).unwrap_or(&"");
            assert!(next.starts_with("| "), "a table with only its header (line {}):\n{md}", k + 1);
        }
    }
}

fn run_paper(out: &Path, sets: &[&str]) -> std::process::Output {
    let mut c = Command::new(env!("CARGO_BIN_EXE_sloshsph"));
    c.args(["run", "cases/ono2007-sloshing.toml", "--backend", "cpu", "--out"]).arg(out);
    for s in sets {
        c.args(["--set", s]);
    }
    let o = c.output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    o
}

fn report_of(run: &Path) -> (String, String) {
    let o = Command::new(env!("CARGO_BIN_EXE_sloshsph")).arg("report").arg(run).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let md = std::fs::read_to_string(run.join("report/report.md")).unwrap();
    (String::from_utf8_lossy(&o.stdout).into_owned(), md)
}

/// A 0.5 s run of the paper's case only settles: its report draws Figs. 3/4 from the last
/// snapshot (saying so), and says on stdout and at the top of report.md that Figs. 5–8 and the
/// tables are left out, why, and how long a run makes them; the run says why it has no design
/// quantities. A run that ends 0.8 s into the shaking draws Figs. 5 and 8 and says why the
/// per-period tables and Figs. 6/7 are missing. No table is left with only its header, and no
/// number prints as a signed zero.
#[test]
fn a_short_run_s_report_names_what_it_left_out_and_why() {
    for (text, found) in [("= -0.0000", true), ("-0 N", true), ("+0.0 mm", true), ("-0.0083", false), ("1.5e-3", false)]
    {
        assert_eq!(signed_zero(text).is_some(), found, "{text}");
    }
    let dir = sloshsph::tempdir::tempdir().unwrap();
    let settling = dir.path().join("settling");
    let o = run_paper(&settling, &["time.end=0.5"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("no design quantities: the run's output ends at t = 0.5 s, before the shaking starts at t = 2 s")
            && err.contains("time.end ≥ 2 s gives them"),
        "{err}"
    );
    let (stdout, md) = report_of(&settling);
    let why = "Figs. 5–8 and the per-period tables: its output ends at t = 0.5 s, before the shaking starts at t = 2 s; \
               a run with time.end ≥ 3.19 s (one forcing period of shaking, T = 1.183 s) makes Figs. 5 and 8 and the tables";
    assert!(stdout.contains(&format!("left out: {why}")), "{stdout}");
    let listed = md.split("## Left out of this report").nth(1).expect("a Left out section");
    assert!(listed.trim_start().starts_with(&format!("- {why}")), "{md}");
    assert!(
        md.contains(
            "| hydrostatic snapshot t (s) | 0.500 (the last snapshot: the run ends before the settling does) |"
        ),
        "{md}"
    );
    let figs: Vec<String> = std::fs::read_dir(settling.join("report"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".png"))
        .collect();
    assert_eq!(figs.len(), 2, "Figs. 3 and 4 only: {figs:?}");
    no_empty_table(&md);
    assert_eq!(signed_zero(&md), None, "{md}");

    let shaken = dir.path().join("shaken");
    run_paper(&shaken, &["time.settling=0.2", "time.end=1.0", "particles.spacing=0.05"]);
    let (stdout, md) = report_of(&shaken);
    for f in ["fig5_wave_height.png", "fig8_wall_load_left.png", "fig8_wall_load_right.png"] {
        assert!(shaken.join("report").join(f).is_file(), "{f}");
    }
    assert!(md.contains("No per-period tables: the run ends at t = 1 s, 0.80 s into the shaking, before one forcing period (T = 1.183 s from t = 0.2 s) is complete; a run with time.end ≥ 1.39 s gives them"), "{md}");
    for left in [
        "Figs. 6 and 7 at 3 s of shaking: the run ends at t = 1 s",
        "time.end ≥ 3.2 s draws them",
        "Figs. 6 and 7 at 7 s",
    ] {
        assert!(stdout.contains(left) && md.contains(left), "{left}: {stdout}");
    }
    no_empty_table(&md);
    assert_eq!(signed_zero(&md), None, "{md}");
}

#[test]
fn report_writes_every_figure_and_numbers_that_recompute() {
    let dir = sloshsph::tempdir::tempdir().unwrap();
    let out = dir.path().join("run");
    // Settling cut to 0.2 s; the run reaches 7 s of shaking, with snapshots every 0.2 s.
    let st = Command::new(env!("CARGO_BIN_EXE_sloshsph"))
        .args(["run", "cases/ono2007-sloshing.toml", "--backend", "cpu", "--quiet", "--report", "--out"])
        .arg(&out)
        .args(["--set", "time.settling=0.2", "--set", "time.end=7.25", "--set", "output.snapshot_interval=0.2"])
        .status()
        .unwrap();
    assert!(st.success());
    let rep = out.join("report");
    for f in [
        "fig3_hydrostatic_field.png",
        "fig4_hydrostatic_scatter.png",
        "fig5_wave_height.png",
        "fig6_pressure_3s.png",
        "fig6_pressure_7s.png",
        "fig7_housner_3s.png",
        "fig7_housner_7s.png",
        "fig8_wall_load_left.png",
        "fig8_wall_load_right.png",
    ] {
        let bytes = std::fs::read(rep.join(f)).unwrap_or_else(|_| panic!("{f} missing"));
        assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "{f} is not a PNG");
        assert!(bytes.len() > 5_000, "{f} is suspiciously small");
    }
    let md = std::fs::read_to_string(rep.join("report.md")).unwrap();
    for f in ["fig3", "fig5", "fig8_wall_load_left"] {
        assert!(md.contains(&format!("]({f}")), "report.md does not embed {f}");
    }

    // Fig. 4 from the snapshot at the end of settling (step 200): depth below the mean column top.
    let (h, rows) = csv_rows(&out.join("particles/000200.csv"));
    let (cx, cy, cp, ck) = (col(&h, "x"), col(&h, "y"), col(&h, "p"), col(&h, "kind"));
    let fluid: Vec<(f64, f64, f64)> = rows
        .iter()
        .filter(|r| r[ck] == "fluid")
        .map(|r| (r[cx].parse().unwrap(), r[cy].parse().unwrap(), r[cp].parse().unwrap()))
        .collect();
    let mut top = [f64::NEG_INFINITY; 25];
    for &(x, y, _) in &fluid {
        let c = ((x / 0.04).floor().max(0.0) as usize).min(24);
        top[c] = top[c].max(y);
    }
    let level = top.iter().sum::<f64>() / 25.0 + 0.01;
    let pts: Vec<(f64, f64)> = fluid.iter().map(|&(_, y, p)| (1000.0 * 9.8 * (level - y), p)).collect();
    let n = pts.len() as f64;
    let mx = pts.iter().map(|p| p.0).sum::<f64>() / n;
    let my = pts.iter().map(|p| p.1).sum::<f64>() / n;
    let slope =
        pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum::<f64>() / pts.iter().map(|p| (p.0 - mx).powi(2)).sum::<f64>();
    let reported: f64 = table_value(&md, "Fig. 4 slope of p_SPH on ρgh").parse().unwrap();
    assert!((reported - slope).abs() < 1e-4, "slope {reported} against {slope}");

    // First forcing period's peak-to-peak ratio on the left wall from timeseries.csv.
    let (h, rows) = csv_rows(&out.join("timeseries.csv"));
    let (ct, cf, chf) = (col(&h, "t"), col(&h, "force_left"), col(&h, "housner_force_left"));
    let period = 2.0 * std::f64::consts::PI / 5.311;
    let seg: Vec<(f64, f64)> = rows
        .iter()
        .filter(|r| {
            let t: f64 = r[ct].parse().unwrap();
            (0.2..0.2 + period).contains(&t)
        })
        .map(|r| (r[cf].parse().unwrap(), r[chf].parse().unwrap()))
        .collect();
    let p2p = |f: &dyn Fn(&(f64, f64)) -> f64| {
        seg.iter().map(f).fold(f64::MIN, f64::max) - seg.iter().map(f).fold(f64::MAX, f64::min)
    };
    let ratio = p2p(&|r| r.0) / p2p(&|r| r.1);
    let line = md.lines().find(|l| l.starts_with("| left | 1 |")).expect("a first-period row");
    let reported: f64 = line.split('|').nth(5).unwrap().trim().parse().unwrap();
    assert!((reported - ratio).abs() < 1e-3, "p2p ratio {reported} against {ratio}");
}

/// The dam break's report: the front against time (metres–seconds and Z–T, with Ritter's bound)
/// and snapshots of the collapse, no hydrostatic figures; the front table recomputes from
/// timeseries.csv.
#[test]
fn dam_break_report_gives_the_front_against_time_and_the_collapse() {
    let dir = sloshsph::tempdir::tempdir().unwrap();
    let out = dir.path().join("run");
    let st = Command::new(env!("CARGO_BIN_EXE_sloshsph"))
        .args(["run", "cases/dam-break.toml", "--backend", "cpu", "--quiet", "--report", "--out"])
        .arg(&out)
        .args(["--set", "time.end=0.31", "--set", "output.snapshot_interval=0.05"])
        .status()
        .unwrap();
    assert!(st.success());
    let rep = out.join("report");
    let names: Vec<String> =
        std::fs::read_dir(&rep).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    for f in ["fig1_front_position.png", "fig2_front_dimensionless.png"] {
        assert!(names.iter().any(|n| n == f), "{f} missing: {names:?}");
    }
    assert_eq!(names.iter().filter(|n| n.starts_with("fig3_collapse_")).count(), 6, "{names:?}");
    assert!(!names.iter().any(|n| n.contains("hydrostatic")), "no hydrostatic figure for a collapse: {names:?}");
    let md = std::fs::read_to_string(rep.join("report.md")).unwrap();
    assert!(md.contains("Ritter") && md.contains("2√(gH)"), "{md}");
    assert_eq!(table_value(&md, "Ritter's front speed 2√(gH) (m/s)"), format!("{:.3}", 2.0 * (9.81f64 * 0.6).sqrt()));
    let (h, rows) = csv_rows(&out.join("timeseries.csv"));
    let (ct, cf) = (col(&h, "t"), col(&h, "front"));
    let series: Vec<(f64, f64)> = rows.iter().map(|r| (r[ct].parse().unwrap(), r[cf].parse().unwrap())).collect();
    let table: Vec<Vec<f64>> = md
        .lines()
        .skip_while(|l| !l.starts_with("| t (s) | T"))
        .skip(2)
        .take_while(|l| l.starts_with("| "))
        .map(|l| l.split('|').skip(1).take(4).map(|v| v.trim().parse().unwrap()).collect())
        .collect();
    assert_eq!(table.len(), 4, "rows at t = 0, 0.1, 0.2, 0.3 s:\n{md}");
    for row in &table {
        let (t, big_t, front, z) = (row[0], row[1], row[2], row[3]);
        let near = series.iter().min_by(|a, b| (a.0 - t).abs().total_cmp(&(b.0 - t).abs())).unwrap();
        assert!((near.1 - front).abs() < 0.006, "front at t = {t}: {front} against {}", near.1);
        assert!((big_t - t * (2.0 * 9.81f64 / 0.3).sqrt()).abs() < 0.006, "T at t = {t}");
        assert!((z - front / 0.3).abs() < 0.02, "Z at t = {t}");
    }
    // The column is released: the front moves, never faster than Ritter's 2√(gH).
    assert!(table[3][2] > table[0][2] + 0.2, "{table:?}");
    assert!(table[3][2] - 0.3 <= 2.0 * (9.81f64 * 0.6).sqrt() * table[3][0], "{table:?}");
}

/// `sloshsph compare` on short runs of both schemes on the paper's tank: the two figures and
/// compare.md with one row per run and forcing period, the ratios recomputing from the peaks.
#[test]
fn compare_overlays_both_schemes_against_linear_theory() {
    let dir = sloshsph::tempdir::tempdir().unwrap();
    let run = |case: &str, out: &Path, end: &str| {
        let st = Command::new(env!("CARGO_BIN_EXE_sloshsph"))
            .args(["run", case, "--backend", "cpu", "--quiet", "--out"])
            .arg(out)
            .args(["--set", "particles.spacing=0.05", "--set", "time.settling=0.5", "--set", end])
            .args(["--set", "output.snapshot_interval=0"])
            .status()
            .unwrap();
        assert!(st.success(), "{case}");
    };
    let (a, b, short) = (dir.path().join("paper"), dir.path().join("delta"), dir.path().join("short"));
    run("cases/ono2007-sloshing.toml", &a, "time.end=1.75");
    // A run without a complete forcing period (T = 1.183 s from 0.5 s): named, not dropped.
    run("cases/ono2007-sloshing.toml", &short, "time.end=1.0");
    let damping = "time.settling_damping=5";
    let st = Command::new(env!("CARGO_BIN_EXE_sloshsph"))
        .args(["run", "cases/paper-tank-delta-sph.toml", "--backend", "cpu", "--quiet", "--out"])
        .arg(&b)
        .args(["--set", "particles.spacing=0.05", "--set", "time.settling=0.5", "--set", "time.end=1.75"])
        .args(["--set", "output.snapshot_interval=0", "--set", damping])
        .status()
        .unwrap();
    assert!(st.success());
    let out = dir.path().join("cmp");
    let o = Command::new(env!("CARGO_BIN_EXE_sloshsph"))
        .arg("compare")
        .args([&a, &b, &short])
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let why = "no complete forcing period (T = 1.183 s from t = 0.5 s): its last output row is at t = 1 s; a run with time.end ≥ 1.69 s has one";
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(stdout.contains("left out: ono2007-sloshing (ono2007)") && stdout.contains(why), "{stdout}");
    for f in ["compare_wave_height.png", "compare_wall_load.png", "compare.md"] {
        assert!(out.join(f).is_file(), "{f}");
    }
    let md = std::fs::read_to_string(out.join("compare.md")).unwrap();
    let rows: Vec<Vec<&str>> = md
        .lines()
        .filter(|l| l.starts_with("| ") && l.contains("| 1 |"))
        .map(|l| l.split('|').map(str::trim).collect())
        .collect();
    assert_eq!(rows.len(), 2, "one first-period row per run: {md}");
    let missing = md.split("Not in the table:").nth(1).expect("the short run is named under the table");
    assert!(missing.contains(&short.display().to_string()) && missing.contains(why), "{md}");
    assert!(rows[0][1].contains("ono2007") && rows[1][1].contains("delta-sph"), "{md}");
    for r in &rows {
        let (sph, lin, ratio): (f64, f64, f64) = (r[4].parse().unwrap(), r[5].parse().unwrap(), r[6].parse().unwrap());
        // The table prints the peaks to 0.1 mm and the ratio to 0.001: the ratio of the printed
        // peaks can differ from the printed ratio by their rounding, no more.
        let rounding = ratio * (0.5e-4 / sph + 0.5e-4 / lin) + 0.5e-3;
        assert!((sph / lin - ratio).abs() <= rounding, "{r:?}");
    }
    // A missing run directory is refused (exit 2), naming it.
    let o =
        Command::new(env!("CARGO_BIN_EXE_sloshsph")).arg("compare").arg(dir.path().join("nosuch")).output().unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("nosuch"));
}

/// A 3-D box that only settles (0.5 s at dx = 0.05 m): the settled floor load and level say
/// they are not measured and why (not "-0 N / 490 N = -0.0000"), and the time-series figures,
/// the peaks table and the plan view are left out with the reason, not drawn on empty axes.
#[test]
fn a_short_3d_report_says_what_it_cannot_measure() {
    let dir = sloshsph::tempdir::tempdir().unwrap();
    let run = dir.path().join("box");
    let st = Command::new(env!("CARGO_BIN_EXE_sloshsph"))
        .args(["run", "cases/paper-tank-3d.toml", "--backend", "cpu", "--quiet", "--out"])
        .arg(&run)
        .args(["--set", "particles.spacing=0.05", "--set", "time.end=0.5"])
        .status()
        .unwrap();
    assert!(st.success());
    let (stdout, md) = report_of(&run);
    let unmeasured = "not measured: no output row in the last 0.2 s of the settling (t = 1.8 … 2 s), the run ends at t = 0.5 s; a run with time.end ≥ 2 s measures it";
    assert!(md.contains(&format!("| settled floor load / particle weight m g | {unmeasured} |")), "{md}");
    assert!(md.contains(&format!("| settled level at the wall gauges − fill | {unmeasured} |")), "{md}");
    let left = "left out: the wave-height, base-shear and overturning-moment figures, the peaks table, the plan view of the free surface and the wall-pressure profile: its output ends at t = 0.5 s, before the shaking starts at t = 2 s";
    assert!(stdout.contains(left), "{stdout}");
    for f in ["base_shear.png", "wave_height_3d.png", "overturning_moment.png", "free_surface.png"] {
        assert!(!run.join("report").join(f).exists(), "{f} drawn without data");
    }
    no_empty_table(&md);
    assert_eq!(signed_zero(&md), None, "{md}");

    // Shaken for 0.3 s: the box, one column of 2 dx deep in z, gets its free surface along x (a
    // plan view would be one row of dots), and no peaks table without a whole forcing period.
    let shaken = dir.path().join("shaken");
    let st = Command::new(env!("CARGO_BIN_EXE_sloshsph"))
        .args(["run", "cases/paper-tank-3d.toml", "--backend", "cpu", "--quiet", "--out"])
        .arg(&shaken)
        .args(["--set", "particles.spacing=0.05", "--set", "time.settling=0.1", "--set", "time.end=0.4"])
        .status()
        .unwrap();
    assert!(st.success());
    let (stdout, md) = report_of(&shaken);
    assert!(shaken.join("report/free_surface.png").is_file() && shaken.join("report/base_shear.png").is_file());
    assert!(md.contains("free_surface.png draws the surface along x, not in plan: The box is 1 column(s)"), "{md}");
    assert!(
        stdout.contains("left out: the peaks table: the run ends at t = 0.4 s, before one forcing period"),
        "{stdout}"
    );
    no_empty_table(&md);
    assert_eq!(signed_zero(&md), None, "{md}");
}
