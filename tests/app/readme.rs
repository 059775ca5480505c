//! The README's front door stays true: its two commands are the paper's case and the test command
//! CI runs, its case list is the cases/ folder, and `sloshsph --help` lists the commands in the
//! order a newcomer uses them, each with an example that names files which exist.

use std::path::Path;
use std::process::Command;

fn read(path: &str) -> String {
    let full = Path::new(env!("CARGO_MANIFEST_DIR")).join(path);
    std::fs::read_to_string(&full).unwrap_or_else(|e| panic!("{path}: {e}"))
}

/// The README's code lines (indented by four spaces) that start with `start`.
fn commands<'a>(readme: &'a str, start: &str) -> Vec<&'a str> {
    readme.lines().filter_map(|l| l.strip_prefix("    ")).filter(|l| l.starts_with(start)).collect()
}

/// The part of `md` from the heading `heading` to the next heading of its level.
fn section<'a>(md: &'a str, heading: &str) -> &'a str {
    let start = md.find(&format!("\n{heading}\n")).unwrap_or_else(|| panic!("no section {heading:?}"));
    let rest = &md[start + heading.len() + 2..];
    &rest[..rest.find("\n## ").unwrap_or(rest.len())]
}

#[test]
fn the_readme_runs_the_paper_case_and_the_test_command_ci_runs() {
    let readme = read("README.md");
    let run = commands(&readme, "cargo run --release -- run ");
    assert_eq!(run, ["cargo run --release -- run cases/ono2007-sloshing.toml"], "the README's run command");
    let case = read("cases/ono2007-sloshing.toml");
    assert!(case.contains("directory = \"runs/ono2007-sloshing\""), "the case writes where the README says");
    assert!(readme.contains("`runs/ono2007-sloshing/`") && readme.contains("runs/ono2007-sloshing/report/report.md"));
    let test = commands(&readme, "cargo test");
    assert_eq!(test.len(), 1, "one test command in the README: {test:?}");
    let ci = read(".ci/run");
    assert!(ci.lines().any(|l| l.trim() == test[0]), "`.ci/run` does not run the README's `{}`", test[0]);
}

#[test]
fn the_readme_lists_every_case_and_only_cases_that_exist() {
    let readme = read("README.md");
    let cases = section(&readme, "## Cases");
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut files: Vec<String> = std::fs::read_dir(root.join("cases"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".toml"))
        .collect();
    files.sort();
    assert!(files.len() >= 8, "the cases were read: {files:?}");
    for file in &files {
        assert!(cases.contains(&format!("`cases/{file}`")), "README's Cases does not list cases/{file}");
    }
    let listed = cases.split('`').skip(1).step_by(2).filter(|w| w.starts_with("cases/") && w.ends_with(".toml"));
    for case in listed {
        assert!(root.join(case).is_file(), "README's Cases lists {case}, which does not exist");
    }
}

#[test]
fn help_lists_the_commands_in_the_order_a_newcomer_uses_them_with_an_example_each() {
    let o = Command::new(env!("CARGO_BIN_EXE_sloshsph")).arg("--help").output().unwrap();
    assert!(o.status.success());
    let help = format!("\n{}", String::from_utf8_lossy(&o.stdout));
    let listed: Vec<&str> = section(&help, "Commands:")
        .lines()
        .take_while(|l| l.starts_with("  "))
        .filter_map(|l| l.split_whitespace().next())
        .filter(|c| *c != "help")
        .collect();
    let order = ["run", "report", "compare", "study", "sweep", "check", "bench", "adapters"];
    assert_eq!(listed, order, "the commands of `sloshsph --help`:\n{help}");
    let examples: Vec<&str> = help.lines().filter_map(|l| l.trim().strip_prefix("sloshsph ")).collect();
    let first_words: Vec<&str> = examples.iter().filter_map(|e| e.split_whitespace().next()).collect();
    assert_eq!(first_words, order, "one example a command, in that order:\n{help}");
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    for word in examples.iter().flat_map(|e| e.split_whitespace()).filter(|w| w.starts_with("cases/")) {
        assert!(root.join(word).is_file(), "`sloshsph --help` shows {word}, which does not exist");
    }
}
