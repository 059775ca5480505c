//! What docs/outputs.md and docs/commands.md tell a user matches what the program does: the
//! columns of every output file, every command-line flag, and the warnings `run` and `check` give.

use std::collections::BTreeSet;
use std::path::Path;
use std::process::Command;

fn sloshsph() -> Command {
    Command::new(env!("CARGO_BIN_EXE_sloshsph"))
}

fn read(path: &str) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{path}: {e}"))
}

/// The `names` in backticks of `text` that are plain column names (no dots, slashes or spaces).
fn backticked(text: &str) -> BTreeSet<String> {
    text.split('`')
        .skip(1)
        .step_by(2)
        .filter(|w| !w.is_empty() && w.chars().all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_'))
        .map(str::to_string)
        .collect()
}

fn header(path: &Path) -> BTreeSet<String> {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    text.lines().next().unwrap().split(',').map(str::to_string).collect()
}

/// docs/outputs.md's bullet for `file` in its "The files of a run" section, up to the next bullet.
fn files_bullet<'a>(md: &'a str, file: &str) -> &'a str {
    let files = &md[md.find("## The files of a run").expect("docs/outputs.md has a The files of a run section")..];
    let start = files.find(&format!("- `{file}`")).unwrap_or_else(|| panic!("docs/outputs.md: no bullet for {file}"));
    let rest = &files[start + 2..];
    &rest[..rest.find("\n- ").unwrap_or(rest.len())]
}

/// docs/outputs.md's row for `file` in its "Columns" table.
fn outputs_md_row<'a>(md: &'a str, file: &str) -> &'a str {
    md.lines()
        .find(|l| l.starts_with(&format!("| `{file}` |")) || l.starts_with(&format!("| `{file} |")))
        .unwrap_or_else(|| panic!("docs/outputs.md: no row for {file} in its Columns table"))
}

#[test]
fn outputs_md_lists_the_columns_a_run_writes() {
    let dir = sloshsph::tempdir::tempdir().unwrap();
    let out = dir.path().join("run");
    let st = sloshsph()
        .args(["run", "cases/ono2007-sloshing.toml", "--backend", "cpu", "--quiet", "--out"])
        .arg(&out)
        .args(["--set", "time.end=0.03", "--set", "time.settling=0.01", "--set", "output.snapshot_interval=0.01"])
        .status()
        .unwrap();
    assert!(st.success());
    let outputs = read("docs/outputs.md");
    for (file, written) in [
        ("timeseries.csv", out.join("timeseries.csv")),
        ("wall_pressure.csv", out.join("wall_pressure.csv")),
        ("gauges.csv", out.join("gauges.csv")),
        ("particles/NNNNNN.csv", out.join("particles/000010.csv")),
    ] {
        let columns = header(&written);
        let in_bullet: BTreeSet<String> =
            backticked(files_bullet(&outputs, file)).intersection(&columns).cloned().collect();
        assert_eq!(in_bullet, columns, "docs/outputs.md's {file} bullet against the columns a run writes");
        let listed = backticked(outputs_md_row(&outputs, file));
        assert_eq!(listed, columns, "docs/outputs.md's {file} row against the columns a run writes");
    }
}

/// The same for a 3-D run (the lab cylinder, coarse): docs/outputs.md's "(3-D)" rows list the
/// columns it writes.
#[test]
fn outputs_md_lists_the_columns_a_3d_run_writes() {
    let dir = sloshsph::tempdir::tempdir().unwrap();
    let out = dir.path().join("run");
    let st = sloshsph()
        .args(["run", "cases/cylinder-lab.toml", "--backend", "cpu", "--quiet", "--out"])
        .arg(&out)
        .args(["--set", "particles.spacing=0.0625", "--set", "tank.height=0.625", "--set", "time.end=0.03"])
        .args(["--set", "time.settling=0.01", "--set", "output.snapshot_interval=0.01"])
        .status()
        .unwrap();
    assert!(st.success());
    let outputs = read("docs/outputs.md");
    let mut snapshots: Vec<_> = std::fs::read_dir(out.join("particles"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "csv"))
        .collect();
    snapshots.sort();
    for (file, written) in [
        ("timeseries.csv", out.join("timeseries.csv")),
        ("gauges.csv", out.join("gauges.csv")),
        ("particles/NNNNNN.csv", snapshots[1].clone()),
    ] {
        let row = outputs_md_row(&outputs, &format!("{file}` (3-D)"));
        assert_eq!(
            backticked(row),
            header(&written),
            "docs/outputs.md's 3-D {file} row against the columns a run writes"
        );
    }
}

/// The `--flags` of a subcommand's help.
fn flags(args: &[&str]) -> BTreeSet<String> {
    let o = sloshsph().args(args).arg("--help").output().unwrap();
    assert!(o.status.success());
    String::from_utf8_lossy(&o.stdout)
        .split_whitespace()
        .filter_map(|w| w.strip_prefix("--"))
        .map(|w| w.trim_end_matches(|c: char| !(c.is_ascii_alphanumeric() || c == '-')))
        .filter(|w| !w.is_empty() && *w != "help")
        .map(|w| format!("--{w}"))
        .collect()
}

#[test]
fn commands_md_names_every_command_line_flag() {
    let commands = read("docs/commands.md");
    let usage = &commands[commands.find("## Synopsis").expect("docs/commands.md has a Synopsis section")..];
    let run = flags(&["run"]);
    assert!(run.contains("--workgroup") && run.len() >= 10, "the help was read: {run:?}");
    for sub in [&["run"][..], &["check"], &["report"], &["adapters"], &["study", "spacing"], &["bench"]] {
        for flag in flags(sub) {
            assert!(usage.contains(&flag), "docs/commands.md does not name `{} {flag}`", sub.join(" "));
        }
    }
    // The sweep commands' flags are in docs/sweeps.md.
    let sweeps = read("docs/sweeps.md");
    for sub in [&["sweep"][..], &["sweep", "run-one"], &["sweep", "status"], &["sweep", "collect"]] {
        for flag in flags(sub) {
            assert!(sweeps.contains(&flag), "docs/sweeps.md does not name `{} {flag}`", sub.join(" "));
        }
    }
}

/// Every argument and option of every command has a help string (clap prints an argument without
/// one as its name alone on the line).
#[test]
fn every_argument_has_a_help_string() {
    for sub in [
        &["run"][..],
        &["check"],
        &["report"],
        &["compare"],
        &["adapters"],
        &["study", "spacing"],
        &["bench"],
        &["sweep"],
        &["sweep", "run-one"],
        &["sweep", "status"],
        &["sweep", "collect"],
    ] {
        // The short help: one line per argument, its help after its name.
        let o = sloshsph().args(sub).arg("-h").output().unwrap();
        let help = String::from_utf8_lossy(&o.stdout).into_owned();
        for line in help.lines() {
            // clap's own additions ("[default: …]", "[possible values: …]") are no help.
            let line = line.split("[default:").next().unwrap_or("").split("[possible values:").next().unwrap_or("");
            let line = line.trim();
            let bare = line.starts_with('<') || line.starts_with('[') || line.starts_with("--");
            let words = line.split_whitespace().count();
            let name_only = words == 1 || (words == 2 && line.starts_with("--") && line.contains('<'));
            assert!(!(bare && name_only), "`sloshsph {}`: no help for {line:?}:\n{help}", sub.join(" "));
        }
    }
}

#[test]
fn a_run_shorter_than_the_settling_warns_and_runs() {
    let dir = sloshsph::tempdir::tempdir().unwrap();
    let o = sloshsph()
        .args(["run", "cases/ono2007-sloshing.toml", "--backend", "cpu", "--quiet", "--out"])
        .arg(dir.path().join("run"))
        .args(["--set", "time.end=0.05"])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    for words in ["warning", "cases/ono2007-sloshing.toml", "time.settling", "excitation.kind=none", "settling only"] {
        assert!(err.contains(words), "the warning does not say {words:?}: {err}");
    }
    // Without an excitation a short run is nothing to warn about.
    let o = sloshsph()
        .args(["check", "cases/ono2007-sloshing.toml", "--set", "time.end=0.5", "--set", "excitation.kind=none"])
        .output()
        .unwrap();
    assert!(o.status.success());
    assert!(!String::from_utf8_lossy(&o.stderr).contains("warning"), "no excitation, nothing to warn about");
}

#[test]
fn check_is_quiet_on_the_shipped_cases_and_says_why_when_at_risk() {
    for case in ["cases/ono2007-sloshing.toml", "cases/baffled-tank.toml", "cases/dam-break.toml"] {
        let o = sloshsph().args(["check", case]).output().unwrap();
        assert!(o.status.success(), "{case}");
        let all = format!("{}{}", String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr));
        assert!(!all.contains("warning") && !all.contains("note:"), "{case}: {all}");
    }
    // The paper's dt is 4.097× the acoustic limit: said why that is accepted.
    let o = sloshsph().args(["check", "cases/ono2007-sloshing.toml"]).output().unwrap();
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(out.contains("4.097× acoustic") && out.contains("Courant number of 0.25"), "{out}");
    assert!(out.contains("c0·dt/h = 1.024, within 1.03") && out.contains("docs/scheme.md"), "{out}");
    // The literal scheme blows up: said, with the value spelled as in a case file.
    let o = sloshsph()
        .args(["check", "cases/ono2007-sloshing.toml", "--set", "scheme.negative_pressure=\"keep\""])
        .output()
        .unwrap();
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(out.contains("warning") && out.contains("\"keep\"") && out.contains("blew up"), "{out}");
    assert!(!out.contains("Keep") && !out.contains("Clamp"), "{out}");
    // h = 2 dx (and the 2-D default 2.5 dx) reaches through the baffled tank's 0.04 m plate: said,
    // with the fix.
    let o = sloshsph().args(["check", "cases/baffled-tank.toml", "--set", "scheme.h_over_dx=2.0"]).output().unwrap();
    let all = format!("{}{}", String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr));
    assert!(all.contains("tank.baffles[0].thickness") && all.contains("0.06 m thick"), "{all}");
    // Twice the paper's step is beyond what the clamped scheme was shown stable at.
    let o = sloshsph().args(["check", "cases/ono2007-sloshing.toml", "--set", "time.dt=2.0e-3"]).output().unwrap();
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(out.contains("warning") && out.contains("c₀·dt/h = 2.04") && out.contains("\"clamp\""), "{out}");
}
