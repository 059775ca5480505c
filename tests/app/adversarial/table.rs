//! docs/reliability.md's tables against behaviour: every exit code of "Exit codes" is produced
//! by a scenario here with that code, and every row of "What was tried" that a scenario here
//! knows (by its input cell) gives the code its "now" cell starts with.

use super::*;
use std::fs;

fn reliability_md() -> String {
    fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/reliability.md")).unwrap()
}

/// The rows of the first table after the heading `heading`, as cells.
fn table_after(md: &str, heading: &str) -> Vec<Vec<String>> {
    let rest = &md[md.find(heading).unwrap_or_else(|| panic!("no {heading}"))..];
    rest.lines().skip_while(|l| !l.starts_with('|')).take_while(|l| l.starts_with('|')).skip(2).map(split_row).collect()
}

/// The cells of a table row (`\|` inside a cell is a `|`).
fn split_row(line: &str) -> Vec<String> {
    let guarded = line.replace("\\|", "\u{0}");
    let inner = guarded.trim().trim_start_matches('|').trim_end_matches('|');
    inner.split('|').map(|c| c.trim().replace('\u{0}', "|")).collect()
}

/// The tiny paper run's arguments with `extra`.
fn tiny(out: &str, end: &str, extra: &[&str]) -> Vec<String> {
    let mut v: Vec<String> = ["run", &paper(), "--out", out, "--backend", "cpu", "--quiet"].map(String::from).into();
    v.extend(["--set".into(), format!("time.end={end}")]);
    v.extend(TINY.iter().chain(extra).map(|s| s.to_string()));
    v
}

fn run(dir: &Path, args: &[String]) -> Output {
    cmd_in(dir, &args.iter().map(String::as_str).collect::<Vec<_>>(), 120)
}

/// A scenario: sets up what it needs in `dir` and returns the command's output.
type Scenario = fn(&Path) -> Output;

fn ok_run(dir: &Path) -> Output {
    run(dir, &tiny("ok", "0.1", &[]))
}

fn blow_up(dir: &Path) -> Output {
    run(dir, &tiny("blow", "1", &["--set", "time.dt=5e-3"]))
}

fn bad_input(dir: &Path) -> Output {
    cmd_in(dir, &["check", &paper(), "--set", "particles.spacing=-1"], 60)
}

fn no_adapter(dir: &Path) -> Output {
    cmd_in(dir, &["check", &paper(), "--adapter", "zzz-no-such-adapter"], 60)
}

fn size_limit(dir: &Path) -> Output {
    let bin = std::env::var("SLOSHSPH_BIN").unwrap_or_else(|_| env!("CARGO_BIN_EXE_sloshsph").to_string());
    let mut cmd = Command::new("bash");
    cmd.current_dir(dir).args(["-c", "ulimit -f 20; exec \"$0\" \"$@\"", &bin]).args(tiny("uf", "2", &[]));
    bounded(cmd.env("XDG_RUNTIME_DIR", std::env::temp_dir()), 120).expect("the run did not end")
}

fn busy(dir: &Path) -> Output {
    assert!(ok_run(dir).status.success());
    let lock = fs::File::open(dir.join("ok/.sloshsph.lock")).unwrap();
    lock.lock().unwrap();
    let o = run(dir, &[tiny("ok", "0.1", &[]), vec!["--force".into()]].concat());
    drop(lock);
    o
}

fn interrupted(dir: &Path) -> Output {
    let child = sloshsph()
        .current_dir(dir)
        .args(tiny("int", "5", &[]))
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let t0 = Instant::now();
    while fs::read_to_string(dir.join("int/timeseries.csv")).map_or(0, |s| s.lines().count()) < 5
        && t0.elapsed() < Duration::from_secs(60)
    {
        std::thread::sleep(Duration::from_millis(10));
    }
    assert!(Command::new("kill").args(["-TERM", &child.id().to_string()]).status().unwrap().success());
    child.wait_with_output().unwrap()
}

fn compare_into_input(dir: &Path) -> Output {
    for r in ["a", "b"] {
        assert!(run(dir, &tiny(r, "0.1", &[])).status.success());
    }
    cmd_in(dir, &["compare", "a", "b", "--out", "a", "--force"], 60)
}

fn compare_into_run(dir: &Path) -> Output {
    for r in ["e", "f", "d"] {
        assert!(run(dir, &tiny(r, "0.1", &[])).status.success());
    }
    cmd_in(dir, &["compare", "e", "f", "--out", "d", "--force"], 60)
}

fn study_into_run(dir: &Path) -> Output {
    assert!(run(dir, &tiny("d", "0.1", &[])).status.success());
    let p = paper();
    let mut a = vec!["study", "spacing", p.as_str(), "--factors", "1", "--out", "d", "--force", "--backend", "cpu"];
    a.extend(["--set", "time.end=0.1"]);
    a.extend(TINY);
    cmd_in(dir, &a, 60)
}

fn rows_out_of_order(dir: &Path) -> Output {
    assert!(run(dir, &tiny("r", "0.2", &[])).status.success());
    let ts = dir.join("r/timeseries.csv");
    let mut lines: Vec<String> = fs::read_to_string(&ts).unwrap().lines().map(str::to_string).collect();
    lines.swap(5, 9);
    fs::write(&ts, lines.join("\n") + "\n").unwrap();
    cmd_in(dir, &["report", "r"], 60)
}

fn repeated_factor(dir: &Path) -> Output {
    cmd_in(dir, &["study", "spacing", &paper(), "--factors", "1,1", "--out", "st", "--backend", "cpu"], 60)
}

fn huge_sweep(dir: &Path) -> Output {
    let f = dir.join("huge.toml");
    let axis = "[[axis]]\nkey = \"excitation.omega\"\nfrom = 1.0\nto = 2.0\npoints = 1000000000000\n";
    fs::write(&f, format!("name = \"huge\"\ncase = \"{}\"\n{axis}", paper())).unwrap();
    cmd_in(dir, &["sweep", f.to_str().unwrap(), "--out", "huge", "--prepare-only"], 30)
}

fn dangling_lock(dir: &Path) -> Output {
    fs::create_dir(dir.join("r")).unwrap();
    std::os::unix::fs::symlink(dir.join("elsewhere"), dir.join("r/.sloshsph.lock")).unwrap();
    run(dir, &[tiny("r", "0.1", &[]), vec!["--force".into()]].concat())
}

fn planted_tmp(dir: &Path, snapshots: &str) -> Output {
    assert!(run(dir, &tiny("r", "0.1", &["--set", snapshots])).status.success());
    fs::write(dir.join("victim"), "victim\n").unwrap();
    std::os::unix::fs::symlink(dir.join("victim"), dir.join("r/particles/000000.csv.tmp")).unwrap();
    let o = run(dir, &[tiny("r", "0.1", &[]), vec!["--force".into()]].concat());
    assert_eq!(fs::read_to_string(dir.join("victim")).unwrap(), "victim\n");
    o
}

fn planted_tmp_no_snapshot(dir: &Path) -> Output {
    planted_tmp(dir, "output.snapshot_interval=0")
}

fn planted_tmp_own_snapshot(dir: &Path) -> Output {
    planted_tmp(dir, "output.snapshot_interval=0.05")
}

fn tiny_density(dir: &Path) -> Output {
    cmd_in(dir, &["check", &paper(), "--set", "fluid.density=1e-30"], 60)
}

/// The scenario of each exit code the table lists.
const CODES: [(u8, Scenario); 7] =
    [(0, ok_run), (1, blow_up), (2, bad_input), (3, no_adapter), (4, size_limit), (5, busy), (130, interrupted)];

/// The scenario of each row of "What was tried" it can try, by the row's input cell.
const ROWS: [(&str, Scenario); 13] = [
    ("`S compare A B --out A --force`", compare_into_input),
    ("`S compare E F --out D --force`, D a finished run", compare_into_run),
    ("`S study spacing C --out D --force`, D a finished run", study_into_run),
    ("`timeseries.csv` rows out of order, `S report RUN`", rows_out_of_order),
    ("`ulimit -f 20`, `S run C --set time.end=2`", size_limit),
    ("`study --factors 1,1`", repeated_factor),
    ("`points = 1000000000000`", huge_sweep),
    ("dangling `.sloshsph.lock` link, `S run … --force`", dangling_lock),
    (
        "`RUN/particles/000000.csv.tmp` → victim, the earlier run wrote no snapshot, `S run … --force`",
        planted_tmp_no_snapshot,
    ),
    (
        "`RUN/particles/000000.csv.tmp` → victim, the earlier run wrote `000000.csv`, `S run … --force`",
        planted_tmp_own_snapshot,
    ),
    ("`fluid.density = 1e-30` in `check`", tiny_density),
    ("`check --adapter zzz`", no_adapter),
    ("`--set excitation.omega=1e30`", |d| cmd_in(d, &["check", &paper(), "--set", "excitation.omega=1e30"], 60)),
];

/// The first number of a cell ("2, victim unchanged" → 2).
fn leading_code(cell: &str) -> Option<u8> {
    cell.split(|c: char| !c.is_ascii_digit()).find(|s| !s.is_empty())?.parse().ok()
}

#[test]
fn the_exit_code_table_matches_behaviour() {
    let md = reliability_md();
    let listed: Vec<u8> = table_after(&md, "## Exit codes").iter().map(|r| r[0].parse().unwrap()).collect();
    assert_eq!(listed, CODES.map(|c| c.0).to_vec(), "the table's codes and the scenarios here differ");
    for (code, scenario) in CODES {
        let d = sloshsph::tempdir::tempdir().unwrap();
        let o = scenario(d.path());
        assert_eq!(o.status.code(), Some(code as i32), "exit {code}: {}", text(&o));
    }
}

#[test]
fn the_rows_of_what_was_tried_match_behaviour() {
    let md = reliability_md();
    let rows = table_after(&md, "### What was tried");
    for (input, scenario) in ROWS {
        let row = rows.iter().find(|r| r[0] == input).unwrap_or_else(|| panic!("no row {input}"));
        let want = leading_code(&row[2]).unwrap_or_else(|| panic!("{input}: no code in {:?}", row[2]));
        let d = sloshsph::tempdir::tempdir().unwrap();
        let o = scenario(d.path());
        assert_eq!(o.status.code(), Some(want as i32), "{input}: the table says {}: {}", row[2], text(&o));
    }
}
