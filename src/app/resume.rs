//! What `run --resume DIR` accepts: a locked run directory whose checkpoint belongs to its run,
//! passes its checksum, and whose every header field agrees with the case and the files on disk.
//! All of it is checked here, before any file is touched (docs/reliability.md).

use crate::checkpoint::{self, Header};
use crate::exit::RunError;
use crate::output::Pending;
use crate::run_dir::RunDir;
use sloshsph_case::{Case, LoadedCase};
use sloshsph_facade::{ProbeSteps, StateBytes};
use std::path::Path;

/// A validated resume: the directory (locked), the case to continue and the checkpoint.
pub struct ResumePlan {
    pub dir: RunDir,
    pub loaded: LoadedCase,
    pub header: Header,
    pub state: StateBytes,
    pub pending: Vec<Pending>,
}

fn bad(m: String) -> RunError {
    RunError::BadInput(m)
}

/// Validates `dir` for `--resume` with `overrides` (only `scheme.*` and `time.end`).
pub fn plan(dir: &Path, overrides: &[String]) -> Result<ResumePlan, RunError> {
    let rd = RunDir::open(dir)?;
    let ck = dir.join(checkpoint::FILE);
    if !rd.wrote(checkpoint::FILE) || !ck.exists() {
        return Err(bad(no_checkpoint(dir)));
    }
    let (mut header, state) = checkpoint::read(&ck).map_err(bad)?;
    let name = ck.display().to_string();
    if header.run_id != rd.run_id() {
        return Err(bad(format!("{name} belongs to another run than the one in {}", dir.display())));
    }
    let original = header.case.clone();
    original.validate().map_err(|(f, m)| bad(format!("{name}: case field `{f}`: {m}")))?;
    let original_dt = sloshsph_case::Resolved::of(&original).dt;
    if header.dt.to_bits() != original_dt.to_bits() {
        return Err(bad(format!(
            "{name}: dt {} does not match its case's dt {}",
            sloshsph_case::numbers::short(header.dt),
            sloshsph_case::numbers::short(original_dt)
        )));
    }
    let loaded = changed_case(&header, overrides)?;
    let (case, r) = (&loaded.case, &loaded.resolved());
    if r.dt.to_bits() != header.dt.to_bits() {
        return Err(bad(format!(
            "these overrides change the time step from {} s to {} s (dt = \"cfl\" follows c0 = √(γB/ρ0)); the checkpoint's step {} is t = step · dt only at {} s: add --set time.dt={} to keep it",
            sloshsph_case::numbers::short(header.dt),
            sloshsph_case::numbers::short(r.dt),
            header.step,
            sloshsph_case::numbers::short(header.dt),
            // Exact: the pinned dt must give the checkpoint's bits.
            header.dt
        )));
    }
    // At step `steps` the state at time.end is still to be measured: that is left to run.
    if header.step > r.steps {
        return Err(bad(format!(
            "the checkpoint is at step {} (t = {} s); time.end = {} s is step {}: nothing is left to run (give a later time.end)",
            header.step,
            sloshsph_case::numbers::short(header.step as f64 * header.dt),
            sloshsph_case::numbers::short(case.time.end),
            r.steps
        )));
    }
    check_particles(&name, &state, &original)?;
    let pending = check_history(&name, &header, &original)?;
    check_csv(dir, "timeseries.csv", header.timeseries_len, header.timeseries_hash, &rd)?;
    check_csv(dir, "wall_pressure.csv", header.wall_pressure_len, header.wall_pressure_hash, &rd)?;
    check_csv(dir, "gauges.csv", header.gauges_len, header.gauges_hash, &rd)?;
    check_record(&name, &header, case)?;
    header.case = case.clone();
    Ok(ResumePlan { dir: rd, loaded, header, state, pending })
}

/// The error for a directory without a checkpoint: a completed run says so.
fn no_checkpoint(dir: &Path) -> String {
    let summary = crate::run_files::read_json(&dir.join("summary.json")).ok();
    match summary {
        Some(s) if s["status"] == "completed" => format!(
            "the run in {} completed (step {} of {}): there is nothing to resume; start a new run for a longer time",
            dir.display(),
            s["steps_done"],
            s["steps_planned"]
        ),
        _ => format!("{} holds no checkpoint.bin of its run: nothing to resume", dir.display()),
    }
}

/// The case of the checkpoint with the resume's overrides applied; only `scheme.*`, `time.end`
/// and a `time.dt` equal to the checkpoint's may change.
fn changed_case(header: &Header, overrides: &[String]) -> Result<LoadedCase, RunError> {
    for o in overrides {
        let (key, value) = o.split_once('=').map_or((o.as_str(), ""), |(k, v)| (k.trim(), v.trim()));
        // The checkpointed state holds the fields of its scheme: another kind has other fields.
        if key == "scheme.kind" && value.trim_matches('"') != header.case.scheme.kind.name() {
            return Err(bad(format!(
                "--set {o}: on --resume the scheme's kind cannot change: the checkpoint holds the particle state of {:?}; start a new run with the other scheme",
                header.case.scheme.kind.name()
            )));
        }
        let same_dt = key == "time.dt" && value.parse::<f64>().is_ok_and(|v| v.to_bits() == header.dt.to_bits());
        if !(key.starts_with("scheme.") || key == "time.end" || same_dt) {
            return Err(bad(format!(
                "--set {o}: on --resume only scheme.* and time.end may change (the particles and the probe history are kept){}",
                if key == "time.dt" {
                    format!("; time.dt may only be pinned to the checkpoint's {} s", header.dt)
                } else {
                    String::new()
                }
            )));
        }
    }
    if overrides.is_empty() {
        return Ok(LoadedCase::new(header.case.clone(), &header.case_file, "", &header.overrides));
    }
    let text = toml::to_string(&header.case).map_err(|e| bad(format!("checkpoint case: {e}")))?;
    let name = format!("{} (from the checkpoint)", header.case_file);
    let changed = Case::from_text(&name, &text, overrides).map_err(|e| bad(e.to_string()))?;
    let all: Vec<String> = header.overrides.iter().chain(overrides).cloned().collect();
    Ok(LoadedCase::new(changed.case, &header.case_file, "", &all))
}

/// The particle state matches the case's set-up: count, kinds by id, finite values (the core
/// of the case's dimension checks it).
fn check_particles(name: &str, s: &StateBytes, case: &Case) -> Result<(), RunError> {
    crate::cores::of(case).check_state(case, s).map_err(|e| bad(format!("{name}: {e}")))
}

/// The steps a time window of half-width `half` holds before step `step`: the last 2N + 1 whose
/// probes are read, in order.
fn window_steps(step: u64, half: u64, read: ProbeSteps) -> Vec<u64> {
    let mut steps: Vec<u64> = (0..step).rev().filter(|&s| read.wants(s)).take((2 * half + 1) as usize).collect();
    steps.reverse();
    steps
}

/// The probe history: the time window's last steps before the checkpoint, one pressure per
/// watched wall particle; the pending rows at output steps in order; the VTK index of snapshots.
fn check_history(name: &str, h: &Header, case: &Case) -> Result<Vec<Pending>, RunError> {
    let err = |m: String| bad(format!("{name}: {m}"));
    let watched = crate::cores::of(case).layout(case).watched();
    let half = case.output.time_window as u64;
    let r = sloshsph_case::Resolved::of(case);
    let every = r.output_every;
    // The window holds the last 2N + 1 steps whose probes the run reads (fewer near the start);
    // a checkpoint of an earlier version holds the last 2N + 1 steps.
    let expect = [window_steps(h.step, half, ProbeSteps::of_run(case)), window_steps(h.step, half, ProbeSteps::ALL)];
    let steps: Vec<u64> = h.window.iter().map(|(s, _)| *s).collect();
    if !expect.contains(&steps) {
        return Err(err(format!(
            "{} time-window samples at steps {:?} before step {}, the window holds steps {:?}",
            h.window.len(),
            steps.iter().take(3).collect::<Vec<_>>(),
            h.step,
            expect[0].iter().take(3).collect::<Vec<_>>()
        )));
    }
    for (k, (step, v)) in h.window.iter().enumerate() {
        if v.len() != watched || !v.iter().all(|x| x.is_finite()) {
            return Err(err(format!(
                "time-window sample {k} (step {step}, {} values) does not fit {watched} wall probes",
                v.len(),
            )));
        }
    }
    let pending: Vec<Pending> =
        serde_json::from_value(h.pending.clone()).map_err(|e| err(format!("pending rows: {e}")))?;
    let mut last = None;
    for p in &pending {
        let ok = p.step < h.step && p.step.is_multiple_of(every) && last.is_none_or(|l| p.step > l);
        if !ok || p.t.to_bits() != (p.step as f64 * h.dt).to_bits() {
            return Err(err(format!("pending row at step {} does not fit the output steps before {}", p.step, h.step)));
        }
        last = Some(p.step);
    }
    let snap = r.snapshot_every;
    for (t, fluid, walls) in &h.vtk_index {
        let step = fluid
            .strip_prefix("particles/fluid_")
            .and_then(|s| s.strip_suffix(".vtu"))
            .and_then(|s| s.parse::<u64>().ok());
        let ok = step.is_some_and(|s| {
            s < h.step
                && snap.is_some_and(|k| s.is_multiple_of(k))
                && *fluid == format!("particles/fluid_{s:06}.vtu")
                && *walls == format!("particles/walls_{s:06}.vtu")
                && t.to_bits() == (s as f64 * h.dt).to_bits()
        });
        if !ok {
            return Err(err(format!("VTK index entry ({t}, {fluid:?}, {walls:?}) is not a snapshot of this run")));
        }
    }
    Ok(pending)
}

/// The CSV holds at least the checkpoint's length, and its first bytes have the recorded checksum
/// (the rows written by this run up to the checkpoint).
fn check_csv(dir: &Path, rel: &str, len: u64, hash: u64, rd: &RunDir) -> Result<(), RunError> {
    let path = dir.join(rel);
    let meta = std::fs::symlink_metadata(&path).map_err(|e| bad(format!("cannot resume: {}: {e}", path.display())))?;
    if !rd.wrote(rel) || !meta.is_file() {
        return Err(bad(format!("cannot resume: {} is not the run's own file", path.display())));
    }
    if meta.len() < len {
        return Err(bad(format!(
            "cannot resume: {} holds {} bytes, the checkpoint recorded {len}: the file was cut or replaced",
            path.display(),
            meta.len()
        )));
    }
    let prefix = sloshsph_case::bounded::read_prefix(&path, len)
        .map_err(|e| RunError::Io(format!("{}: {e}", path.display())))?;
    if crate::checksum::fnv1a(&prefix) != hash {
        return Err(bad(format!(
            "cannot resume: the first {len} bytes of {} differ from those the checkpoint recorded: the file was changed",
            path.display()
        )));
    }
    Ok(())
}

/// A record excitation reads the same file as when the checkpoint was written.
fn check_record(name: &str, h: &Header, case: &Case) -> Result<(), RunError> {
    let now = record_hash(case).map_err(|e| bad(format!("cannot resume: {e}")))?;
    if now != h.record_hash {
        return Err(bad(format!(
            "cannot resume: the record file {} differs from the one the run in {name} started with",
            case.excitation.file.as_deref().unwrap_or("")
        )));
    }
    sloshsph_case::excitation::Forcing::from_case(case).map_err(|e| bad(format!("cannot resume: {e}")))?;
    Ok(())
}

/// The checksum of a record case's record file.
pub fn record_hash(case: &Case) -> Result<Option<u64>, String> {
    if case.excitation.kind != sloshsph_case::ExcitationKind::Record {
        return Ok(None);
    }
    let file = case.excitation.file.as_deref().unwrap_or("");
    let text =
        sloshsph_case::records::read_regular_text(Path::new(file), 512 << 20).map_err(|e| format!("{file}: {e}"))?;
    Ok(Some(crate::checksum::fnv1a(text.as_bytes())))
}
