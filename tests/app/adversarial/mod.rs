//! The adversarial suite: each scenario is an input a careless or hostile user can give any
//! command (a closed pipe, a FIFO or a device where a file is expected, a planted link, a
//! foreign file in an output directory, an edited manifest, a huge or concurrent sweep, values
//! that vanish in single precision), with the outcome docs/reliability.md promises. Every
//! command runs under a time limit, so a hang fails the test instead of the test run. A new
//! command gets its row in the scenario lists here.

mod dimensions;
mod edited;
mod ends;
mod limits;
mod links;
mod nonregular;
mod nonsense;
mod ownership;
mod pipes;
mod signals;
mod sweeps;
mod table;
mod words;

use crate::reliability_util::sloshsph;
use std::path::Path;
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

/// Runs `cmd` with no standard input, killing it after `secs`: None when it had to be killed.
pub fn bounded(cmd: &mut Command, secs: u64) -> Option<Output> {
    let mut child = cmd.stdin(Stdio::null()).stdout(Stdio::piped()).stderr(Stdio::piped()).spawn().unwrap();
    let t0 = Instant::now();
    while child.try_wait().unwrap().is_none() {
        if t0.elapsed() > Duration::from_secs(secs) {
            let _ = child.kill();
            let _ = child.wait();
            return None;
        }
        std::thread::sleep(Duration::from_millis(10));
    }
    Some(child.wait_with_output().unwrap())
}

/// `sloshsph ARGS…` in `dir`, bounded to `secs`; panics (naming the command) when it hangs.
pub fn cmd_in(dir: &Path, args: &[&str], secs: u64) -> Output {
    bounded(sloshsph().current_dir(dir).args(args), secs)
        .unwrap_or_else(|| panic!("`sloshsph {}` did not end within {secs} s", args.join(" ")))
}

pub fn text(o: &Output) -> String {
    format!("{}{}", String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr))
}

/// The paper case, absolute (commands run in scratch directories).
pub fn paper() -> String {
    format!("{}/{}", env!("CARGO_MANIFEST_DIR"), crate::reliability_util::PAPER)
}

/// The case of a tiny run: 200 fluid particles.
pub const TINY: [&str; 4] = ["--set", "particles.spacing=0.05", "--set", "time.settling=0.1"];

/// A completed tiny run into `dir/name` (end `end` s).
pub fn tiny_run(dir: &Path, name: &str, end: &str) {
    let p = paper();
    let mut args = vec!["run", p.as_str(), "--backend", "cpu", "--quiet", "--out", name, "--set"];
    let e = format!("time.end={end}");
    args.push(&e);
    args.extend(TINY);
    let o = cmd_in(dir, &args, 120);
    assert!(o.status.success(), "{}", text(&o));
}

/// A sweep file over two frequencies of the tiny paper case, to `end` s.
pub fn sweep_file(dir: &Path, case: &str, end: &str) -> std::path::PathBuf {
    let f = dir.join("s.toml");
    std::fs::write(
        &f,
        format!(
            "name = \"s\"\ncase = \"{case}\"\nset = [\"time.end={end}\", \"particles.spacing=0.05\", \"time.settling=0.1\", \"output.checkpoint_every=100\"]\n[[axis]]\nkey = \"excitation.omega\"\nvalues = [3.0, 4.0]\n"
        ),
    )
    .unwrap();
    f
}

pub fn mkfifo(p: &Path) {
    assert!(Command::new("mkfifo").arg(p).status().unwrap().success());
}
