//! A real single-node Slurm (run by `.ci/run`:
//! `cargo test --release --test slurm -- --ignored --nocapture`): installs Debian's slurm-wlm and
//! munge when missing, writes a munge key and a minimal slurm.conf for this host in a temporary
//! directory, starts munged, slurmctld and slurmd there (as root, daemonised, their pid, spool,
//! state and log files in that directory), runs a 4-point sweep through `--scheduler slurm` and
//! the same sweep locally, checks that both give byte-identical run directories, resubmits (only
//! what is missing runs), collects, and stops the daemons (SIGTERM by pid file, SIGKILL after
//! 10 s). With CI=true a Slurm that cannot be started fails the test; elsewhere it says why and
//! skips.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::time::{Duration, Instant};

fn say(m: &str) {
    eprintln!("[slurm test] {m}");
}

fn run(cmd: &mut Command) -> Result<Output, String> {
    let o = cmd.output().map_err(|e| format!("{cmd:?}: {e}"))?;
    if o.status.success() {
        Ok(o)
    } else {
        Err(format!(
            "{cmd:?} exited {}: {}{}",
            o.status,
            String::from_utf8_lossy(&o.stdout),
            String::from_utf8_lossy(&o.stderr)
        ))
    }
}

fn have(tool: &str) -> bool {
    Command::new("sh").args(["-c", &format!("command -v {tool}")]).output().is_ok_and(|o| o.status.success())
}

/// The daemons of one test, stopped when dropped.
struct Cluster {
    dir: sloshsph::tempdir::TempDir,
    conf: PathBuf,
}

impl Cluster {
    fn path(&self, name: &str) -> PathBuf {
        self.dir.path().join(name)
    }

    fn slurm(&self, tool: &str) -> Command {
        let mut c = Command::new(tool);
        c.env("SLURM_CONF", &self.conf);
        c
    }

    fn logs(&self) {
        for f in ["munged.log", "slurmctld.log", "slurmd.log"] {
            let text = std::fs::read_to_string(self.path(f)).unwrap_or_default();
            let tail: Vec<&str> = text.lines().rev().take(15).collect();
            say(&format!("--- last lines of {f}:"));
            for l in tail.iter().rev() {
                eprintln!("    {l}");
            }
        }
    }
}

impl Drop for Cluster {
    fn drop(&mut self) {
        for name in ["slurmd", "slurmctld", "munged"] {
            let pidfile = self.path(&format!("{name}.pid"));
            let Some(pid) = std::fs::read_to_string(&pidfile).ok().and_then(|s| s.trim().parse::<i32>().ok()) else {
                continue;
            };
            say(&format!("stopping {name} (pid {pid} from {}) with SIGTERM", pidfile.display()));
            // SAFETY: kill(2) on the pid the daemon this test started wrote into its pid file.
            unsafe { libc::kill(pid, libc::SIGTERM) };
            let t0 = Instant::now();
            while Path::new(&format!("/proc/{pid}")).exists() && t0.elapsed() < Duration::from_secs(10) {
                std::thread::sleep(Duration::from_millis(100));
            }
            if Path::new(&format!("/proc/{pid}")).exists() {
                say(&format!("{name} still running after 10 s: SIGKILL"));
                // SAFETY: as above.
                unsafe { libc::kill(pid, libc::SIGKILL) };
            }
        }
    }
}

fn free_port() -> u16 {
    std::net::TcpListener::bind("0.0.0.0:0").and_then(|l| l.local_addr()).map(|a| a.port()).unwrap_or(16817)
}

fn install() -> Result<(), String> {
    if have("slurmctld") && have("slurmd") && have("munged") && have("sbatch") {
        return Ok(());
    }
    say("installing slurm-wlm and munge (apt-get update; apt-get install)");
    run(Command::new("apt-get").args(["update", "-qq"]))?;
    run(Command::new("apt-get")
        .args(["install", "-y", "-qq", "slurm-wlm", "munge"])
        .env("DEBIAN_FRONTEND", "noninteractive"))?;
    Ok(())
}

fn start() -> Result<Cluster, String> {
    // SAFETY: geteuid has no preconditions.
    if unsafe { libc::geteuid() } != 0 {
        return Err("the daemons need root".into());
    }
    install()?;
    let dir = sloshsph::tempdir::tempdir().map_err(|e| e.to_string())?;
    let d = dir.path().to_path_buf();
    let conf = d.join("slurm.conf");
    let cluster = Cluster { dir, conf: conf.clone() };
    let p = |n: &str| d.join(n).display().to_string();
    say(&format!("temporary directory {}", d.display()));
    run(Command::new("mungekey").args(["--create", "--keyfile", &p("munge.key")]))?;
    run(Command::new("chmod").args(["0400", &p("munge.key")]))?;
    let socket = p("munge.socket");
    say("starting munged");
    run(Command::new("munged").args([
        "--force",
        &format!("--socket={socket}"),
        &format!("--key-file={}", p("munge.key")),
        &format!("--pid-file={}", p("munged.pid")),
        &format!("--log-file={}", p("munged.log")),
        &format!("--seed-file={}", p("munged.seed")),
    ]))?;
    let host = String::from_utf8_lossy(&run(Command::new("hostname").arg("-s"))?.stdout).trim().to_string();
    let node = String::from_utf8_lossy(&run(Command::new("slurmd").arg("-C"))?.stdout)
        .lines()
        .next()
        .unwrap_or("")
        .to_string();
    if !node.starts_with("NodeName=") {
        return Err(format!("slurmd -C printed no node line: {node:?}"));
    }
    for sub in ["state", "spool"] {
        std::fs::create_dir_all(d.join(sub)).map_err(|e| e.to_string())?;
    }
    let text = format!(
        "ClusterName=sloshci\nSlurmctldHost={host}\nSlurmUser=root\nSlurmdUser=root\nAuthType=auth/munge\nAuthInfo=socket={socket}\nCredType=cred/munge\n\
         SlurmctldPort={}\nSlurmdPort={}\nStateSaveLocation={}\nSlurmdSpoolDir={}\nSlurmctldPidFile={}\nSlurmdPidFile={}\n\
         SlurmctldLogFile={}\nSlurmdLogFile={}\nProctrackType=proctrack/linuxproc\nTaskPlugin=task/none\n\
         SelectType=select/cons_tres\nSelectTypeParameters=CR_CPU\nSchedulerType=sched/backfill\nReturnToService=2\nMpiDefault=none\n\
         JobAcctGatherType=jobacct_gather/none\nAccountingStorageType=accounting_storage/none\nJobCompType=jobcomp/none\n\
         {node} State=UNKNOWN\nPartitionName=ci Nodes={host} Default=YES MaxTime=INFINITE State=UP\n",
        free_port(),
        free_port(),
        p("state"),
        p("spool"),
        p("slurmctld.pid"),
        p("slurmd.pid"),
        p("slurmctld.log"),
        p("slurmd.log"),
    );
    std::fs::write(&conf, &text).map_err(|e| e.to_string())?;
    say(&format!("slurm.conf:\n{text}"));
    say("starting slurmctld and slurmd");
    run(cluster.slurm("slurmctld").args(["-c", "-f"]).arg(&conf))?;
    run(cluster.slurm("slurmd").args(["-f"]).arg(&conf))?;
    wait_idle(&cluster, &host).inspect_err(|_| cluster.logs())?;
    Ok(cluster)
}

fn wait_idle(c: &Cluster, host: &str) -> Result<(), String> {
    let t0 = Instant::now();
    loop {
        let o = c.slurm("sinfo").args(["-h", "-o", "%T"]).output().map_err(|e| e.to_string())?;
        let st = String::from_utf8_lossy(&o.stdout).trim().to_string();
        if st.starts_with("idle") || st.starts_with("mixed") {
            say(&format!("node {host} is {st} after {:.1} s", t0.elapsed().as_secs_f64()));
            return Ok(());
        }
        if st.contains("down") || st.contains("drain") {
            let _ = c.slurm("scontrol").args(["update", &format!("nodename={host}"), "state=resume"]).output();
        }
        if t0.elapsed() > Duration::from_secs(90) {
            return Err(format!("the node is not idle after 90 s (sinfo: {st:?})"));
        }
        std::thread::sleep(Duration::from_millis(500));
    }
}

fn sloshsph(c: &Cluster) -> Command {
    let mut cmd = c.slurm(env!("CARGO_BIN_EXE_sloshsph"));
    cmd.current_dir(env!("CARGO_MANIFEST_DIR"));
    cmd
}

/// Waits until every point of the sweep is completed (or fails after 5 min).
fn wait_done(c: &Cluster, dir: &Path, n: usize) {
    let t0 = Instant::now();
    loop {
        let o = sloshsph(c).args(["sweep", "status"]).arg(dir).output().unwrap();
        let text = String::from_utf8_lossy(&o.stdout).to_string();
        if text.contains(&format!("{n} points: {n} completed")) {
            say(&format!("all {n} points completed after {:.1} s:\n{text}", t0.elapsed().as_secs_f64()));
            return;
        }
        if t0.elapsed() > Duration::from_secs(300) {
            c.logs();
            panic!("the array did not finish in 5 min:\n{text}");
        }
        std::thread::sleep(Duration::from_millis(500));
    }
}

const SWEEP: &str = r#"name = "slurm-ci"
case = "CASE"
set = ["particles.spacing=0.05", "time.end=0.6", "time.settling=0.2", "output.snapshot_interval=0.3"]
[[axis]]
key = "excitation.omega"
from = 0.8
to = 1.2
points = 4
unit = "omega1"
"#;

/// Every file of each run directory is byte-identical, summary.json apart from its wall time
/// fields.
fn same_runs(a: &Path, b: &Path) {
    let entries = |d: &Path| {
        let mut v: Vec<_> = std::fs::read_dir(d.join("runs")).unwrap().map(|e| e.unwrap().file_name()).collect();
        v.sort();
        v
    };
    // runs/ holds the run directories and each point's lock file (`.NNN-label.lock`,
    // docs/reliability.md): both sweeps must have the same entries; the run directories are compared.
    assert_eq!(entries(a), entries(b), "the two sweeps have other entries in runs/");
    let mut n = 0;
    for name in entries(a) {
        if !a.join("runs").join(&name).is_dir() {
            continue;
        }
        let (ra, rb) = (a.join("runs").join(&name), b.join("runs").join(&name));
        let mut files = vec![];
        for f in std::fs::read_dir(&ra).unwrap() {
            let p = f.unwrap().path();
            if p.is_dir() {
                files.extend(std::fs::read_dir(&p).unwrap().map(|e| e.unwrap().path()));
            } else {
                files.push(p);
            }
        }
        for f in files {
            let rel = f.strip_prefix(&ra).unwrap();
            let (x, y) = (std::fs::read(&f).unwrap(), std::fs::read(rb.join(rel)).unwrap());
            if rel == Path::new("summary.json") {
                let strip = |t: &[u8]| {
                    let mut v: serde_json::Value = serde_json::from_slice(t).unwrap();
                    let o = v.as_object_mut().unwrap();
                    o.remove("wall_seconds");
                    o.remove("particle_steps_per_second");
                    v
                };
                assert_eq!(strip(&x), strip(&y), "{} differs beyond its wall time", rel.display());
            } else if rel == Path::new(".sloshsph-manifest.json") {
                // Every run has its own id (docs/reliability.md); the files it lists must agree.
                let files = |t: &[u8]| serde_json::from_slice::<serde_json::Value>(t).unwrap()["files"].clone();
                assert_eq!(files(&x), files(&y), "{} lists other files", rel.display());
            } else {
                assert!(
                    x == y,
                    "{}/{} differs between the local and the Slurm sweep",
                    name.to_string_lossy(),
                    rel.display()
                );
            }
            n += 1;
        }
    }
    say(&format!("{n} files compared: the local and the Slurm run directories are identical"));
}

#[test]
#[ignore = "starts Slurm daemons (root, apt): run by .ci/run with --ignored"]
fn a_sweep_through_a_single_node_slurm_matches_the_local_sweep() {
    let ci = std::env::var("CI").is_ok_and(|v| v == "true" || v == "1");
    let cluster = match start() {
        Ok(c) => c,
        Err(e) if ci => panic!("Slurm could not be started, and CI=true requires this test: {e}"),
        Err(e) => {
            say(&format!("SKIPPED: Slurm could not be started here ({e}); with CI=true this fails"));
            return;
        }
    };
    let sweep = cluster.path("sweep.toml");
    let case = Path::new(env!("CARGO_MANIFEST_DIR")).join("cases/ono2007-sloshing.toml");
    std::fs::write(&sweep, SWEEP.replace("CASE", &case.display().to_string())).unwrap();
    let (local, slurm) = (cluster.path("local"), cluster.path("slurm"));

    say("the sweep locally, --jobs 2 --threads 1 --backend cpu (no GPU adapter probe)");
    let o = sloshsph(&cluster)
        .args(["sweep"])
        .arg(&sweep)
        .arg("--out")
        .arg(&local)
        .args(["--jobs", "2", "--threads", "1", "--backend", "cpu"])
        .output()
        .unwrap();
    eprintln!("{}", String::from_utf8_lossy(&o.stderr));
    assert!(o.status.success());

    say("the sweep through Slurm: --scheduler slurm --partition ci --max-running 2");
    let submit = || {
        let o = sloshsph(&cluster)
            .args(["sweep"])
            .arg(&sweep)
            .arg("--out")
            .arg(&slurm)
            .args(["--scheduler", "slurm", "--partition", "ci", "--max-running", "2", "--backend", "cpu"])
            .output()
            .unwrap();
        let text = String::from_utf8_lossy(&o.stdout).to_string();
        eprintln!("{text}{}", String::from_utf8_lossy(&o.stderr));
        assert!(o.status.success(), "submission failed");
        text
    };
    assert!(submit().contains("(array 0-3%2"), "the first submission is the whole array");
    wait_done(&cluster, &slurm, 4);
    let script = std::fs::read_to_string(slurm.join("slurm/array-0.sh")).unwrap();
    assert!(script.contains("sweep run-one") && script.contains("$SLURM_ARRAY_TASK_ID"), "{script}");
    same_runs(&local, &slurm);

    say("resubmitting a finished sweep submits nothing; after removing one run, only that one");
    assert!(submit().contains("nothing to submit"));
    let gone = std::fs::read_dir(slurm.join("runs"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .find(|p| p.to_string_lossy().contains("/002-"))
        .unwrap();
    std::fs::remove_dir_all(&gone).unwrap();
    assert!(submit().contains("(array 2%2"));
    wait_done(&cluster, &slurm, 4);
    same_runs(&local, &slurm);

    let o = sloshsph(&cluster).args(["sweep", "collect"]).arg(&slurm).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let csv = std::fs::read_to_string(slurm.join("sweep.csv")).unwrap();
    assert_eq!(csv.lines().count(), 5, "{csv}");
    assert!(slurm.join("plots/frequency-response.png").exists());
    say("collected sweep.csv and plots/frequency-response.png; stopping the daemons");
}
