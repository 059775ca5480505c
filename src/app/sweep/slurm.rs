//! Slurm: a job-array script (`SWEEP_DIR/slurm/array-K.sh`) whose task i runs
//! `sloshsph sweep run-one SWEEP_DIR --index i`, submitted with
//! `sbatch --array=<points not done>%M`; the job ids are kept in `SWEEP_DIR/slurm/jobs.json`
//! so that `sweep status` can ask squeue and sacct about them and a resubmission leaves out what
//! is done, queued or running. GPU partitions (`--gres gpu…`, or a partition whose sinfo lists a
//! gpu gres) get `--gres=gpu:1` and `--backend gpu`.

use super::manifest::Manifest;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

pub struct SlurmOptions {
    pub partition: Option<String>,
    /// Most array tasks running at once (`%M`).
    pub max_running: Option<usize>,
    /// `--gres`; None: gpu:1 when the partition has GPUs.
    pub gres: Option<String>,
    /// CPUs per task (and run threads).
    pub threads: usize,
    pub backend: String,
    /// Extra `#SBATCH` lines, e.g. `--time=01:00:00`.
    pub extra: Vec<String>,
    pub exe: PathBuf,
}

#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct Submission {
    pub job_id: String,
    pub array: String,
    pub script: String,
}

fn jobs_path(dir: &Path) -> PathBuf {
    dir.join("slurm").join("jobs.json")
}

pub fn submissions(dir: &Path) -> Result<Vec<Submission>, String> {
    let p = jobs_path(dir);
    if !p.exists() {
        return Ok(vec![]);
    }
    let text = crate::run_files::read_text(&p, sloshsph_case::bounded::MAX_JSON_BYTES)?;
    serde_json::from_str(&text).map_err(|e| format!("{}: {e}", p.display()))
}

/// `0-3,7,9-10`: the indices as ranges.
pub fn array_spec(indices: &[usize]) -> String {
    let mut parts = Vec::new();
    let mut k = 0;
    while k < indices.len() {
        let start = indices[k];
        let mut end = start;
        while k + 1 < indices.len() && indices[k + 1] == end + 1 {
            k += 1;
            end = indices[k];
        }
        parts.push(if end > start { format!("{start}-{end}") } else { start.to_string() });
        k += 1;
    }
    parts.join(",")
}

/// Quotes a string for bash.
fn sh(s: &str) -> String {
    format!("'{}'", s.replace('\'', "'\\''"))
}

/// Whether the partition's nodes list a gpu gres (sinfo); false when sinfo cannot tell.
fn partition_has_gpus(partition: Option<&str>) -> bool {
    let mut c = Command::new("sinfo");
    c.args(["-h", "-o", "%G"]);
    if let Some(p) = partition {
        c.args(["-p", p]);
    }
    c.output().is_ok_and(|o| o.status.success() && String::from_utf8_lossy(&o.stdout).contains("gpu"))
}

/// The job-array script for the sweep in `dir` (absolute).
pub fn script(dir: &Path, m: &Manifest, o: &SlurmOptions, gres: Option<&str>) -> String {
    let gpu = gres.is_some_and(|g| g.contains("gpu"));
    let backend = if gpu { "gpu" } else { o.backend.as_str() };
    let mut s = String::from("#!/bin/bash\n");
    s += &format!(
        "#SBATCH --job-name={}\n",
        m.name.chars().filter(|c| c.is_ascii_alphanumeric() || "._-".contains(*c)).collect::<String>()
    );
    s += &format!("#SBATCH --output={}/logs/slurm-%A_%a.out\n", dir.display());
    s += "#SBATCH --ntasks=1\n";
    s += &format!("#SBATCH --cpus-per-task={}\n", o.threads);
    if let Some(p) = &o.partition {
        s += &format!("#SBATCH --partition={p}\n");
    }
    if let Some(g) = gres {
        s += &format!("#SBATCH --gres={g}\n");
    }
    for e in &o.extra {
        s += &format!("#SBATCH {e}\n");
    }
    s += &format!(
        "# Written by `sloshsph sweep --scheduler slurm`: task i runs point i of {}/sweep.json.\n",
        dir.display()
    );
    s += &format!(
        "exec {} sweep run-one {} --index \"$SLURM_ARRAY_TASK_ID\" --threads \"${{SLURM_CPUS_PER_TASK:-{}}}\" --backend {backend}\n",
        sh(&o.exe.display().to_string()),
        sh(&dir.display().to_string()),
        o.threads
    );
    s
}

/// Submits the points of `todo` (not done, not queued); returns the submission.
pub fn submit(dir: &Path, m: &Manifest, todo: &[usize], o: &SlurmOptions) -> Result<Submission, String> {
    let dir = std::path::absolute(dir).map_err(|e| e.to_string())?;
    let gres = o.gres.clone().or_else(|| partition_has_gpus(o.partition.as_deref()).then(|| "gpu:1".to_string()));
    let mut subs = submissions(&dir)?;
    let sdir = dir.join("slurm");
    std::fs::create_dir_all(&sdir).map_err(|e| format!("cannot create {}: {e}", sdir.display()))?;
    let script_path = sdir.join(format!("array-{}.sh", subs.len()));
    crate::exclusive::write_atomic(&script_path, script(&dir, m, o, gres.as_deref()).as_bytes())?;
    let mut array = array_spec(todo);
    if let Some(mr) = o.max_running {
        array += &format!("%{mr}");
    }
    let out = Command::new("sbatch")
        .args(["--parsable", &format!("--array={array}")])
        .arg(&script_path)
        .output()
        .map_err(|e| format!("cannot run sbatch: {e} (is Slurm installed here?)"))?;
    if !out.status.success() {
        return Err(format!(
            "sbatch --array={array} {} failed: {}",
            script_path.display(),
            String::from_utf8_lossy(&out.stderr).trim()
        ));
    }
    let text = String::from_utf8_lossy(&out.stdout);
    let job_id = text.trim().split(';').next().unwrap_or("").to_string();
    if job_id.is_empty() {
        return Err(format!("sbatch printed no job id ({text:?})"));
    }
    let sub = Submission { job_id, array, script: script_path.display().to_string() };
    subs.push(sub.clone());
    let p = jobs_path(&dir);
    let text = serde_json::to_string_pretty(&subs).map_err(|e| e.to_string())? + "\n";
    crate::exclusive::write_atomic(&p, text.as_bytes())?;
    Ok(sub)
}

/// Array task states (point index → Slurm state) of the sweep's jobs: from squeue for queued and
/// running tasks, from sacct for finished ones (where accounting is kept). Notes say what could
/// not be asked.
pub fn task_states(dir: &Path) -> Result<(BTreeMap<usize, String>, Vec<String>), String> {
    let mut states = BTreeMap::new();
    let mut notes = Vec::new();
    for sub in submissions(dir)? {
        match Command::new("sacct").args(["-n", "-P", "-X", "-j", &sub.job_id, "--format=JobID,State"]).output() {
            Ok(o) if o.status.success() => {
                for line in String::from_utf8_lossy(&o.stdout).lines() {
                    if let Some((id, st)) = line.split_once('|')
                        && let Some(task) = id.split('_').nth(1).and_then(|t| t.parse::<usize>().ok())
                    {
                        states.insert(task, st.to_string());
                    }
                }
            }
            Ok(o) => notes.push(format!("sacct (job {}): {}", sub.job_id, String::from_utf8_lossy(&o.stderr).trim())),
            Err(e) => notes.push(format!("sacct: {e}")),
        }
        match Command::new("squeue").args(["-h", "-r", "-j", &sub.job_id, "-o", "%K %T"]).output() {
            Ok(o) if o.status.success() => {
                for line in String::from_utf8_lossy(&o.stdout).lines() {
                    if let Some((task, st)) = line.trim().split_once(' ')
                        && let Ok(task) = task.parse::<usize>()
                    {
                        states.insert(task, st.to_string());
                    }
                }
            }
            // A job that left the queue long ago is unknown to squeue: not an error.
            Ok(_) => {}
            Err(e) => notes.push(format!("squeue: {e}")),
        }
    }
    Ok((states, notes))
}

/// Whether a Slurm state means the task is still queued or running.
pub fn active(state: &str) -> bool {
    ["PENDING", "RUNNING", "CONFIGURING", "COMPLETING", "REQUEUED", "RESIZING", "SUSPENDED"]
        .iter()
        .any(|s| state.starts_with(s))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn array_specs() {
        assert_eq!(array_spec(&[0, 1, 2, 3]), "0-3");
        assert_eq!(array_spec(&[1, 3, 4, 5, 9]), "1,3-5,9");
        assert_eq!(array_spec(&[]), "");
    }

    #[test]
    fn shell_quoting() {
        assert_eq!(sh("a b"), "'a b'");
        assert_eq!(sh("it's"), "'it'\\''s'");
    }
}
