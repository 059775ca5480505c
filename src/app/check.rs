//! `sloshsph check CASE`: validates a case without running it and says what a run would do.

use sloshsph_case::excitation::Forcing;
use sloshsph_case::numbers::{derived, excerpt, short};
use sloshsph_case::{Case, ExcitationKind, LoadedCase, NegativePressure, Resolved};
use std::fmt::Write as _;

/// The time-step limits of a case, s.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepLimits {
    /// 0.25 h / c₀ (Courant 0.25 on the acoustic speed)
    pub acoustic: f64,
    /// 0.125 h² ρ0 / μ
    pub viscous: f64,
    /// 0.25 √(h / |f|max), f the largest body force
    pub force: f64,
}

pub fn step_limits((case, r): (&Case, &Resolved), max_force: f64) -> StepLimits {
    let h = r.h;
    StepLimits {
        acoustic: 0.25 * h / r.acoustic_speed,
        viscous: if case.fluid.viscosity > 0.0 {
            0.125 * h * h * case.fluid.density / case.fluid.viscosity
        } else {
            f64::INFINITY
        },
        force: 0.25 * (h / max_force.max(1e-12)).sqrt(),
    }
}

/// The largest acoustic Courant number c₀·dt/h at which the clamped scheme has run the paper's
/// 12 s case (its own dt = 10⁻³ s, c₀·dt/h = 1.024; docs/scheme.md, "Stability").
pub const TESTED_ACOUSTIC_CFL: f64 = 1.03;

/// Warnings about the scheme's stability, each with its reason: none for a case inside what
/// docs/scheme.md measured (the shipped cases).
pub fn stability_warnings((case, r): (&Case, &Resolved)) -> Vec<String> {
    let cfl = r.acoustic_cfl;
    let mut w = Vec::new();
    match case.scheme.negative_pressure {
        NegativePressure::Keep => w.push(
            "scheme.negative_pressure = \"keep\" (the paper read literally) blew up within 0.6 s at every dt tried, \
             c₀·dt/h from 0.10 to 1.02 (docs/scheme.md); \"clamp\" is the stable choice"
                .to_string(),
        ),
        NegativePressure::Clamp if cfl > TESTED_ACOUSTIC_CFL => w.push(format!(
            "c₀·dt/h = {} is above {TESTED_ACOUSTIC_CFL}, the largest acoustic Courant number at which \
             scheme.negative_pressure = \"clamp\" has been shown stable (docs/scheme.md): a smaller time.dt, or \
             time.dt = \"cfl\", is safer",
            derived(cfl)
        )),
        NegativePressure::Clamp => {}
    }
    w
}

/// Why a dt above the acoustic limit (`ratio` = dt / (0.25 h/c₀) > 1) is or is not a concern:
/// the limit is a Courant number of 0.25, and the scheme's tested range is c₀·dt/h ≤ 1.03.
fn above_acoustic_limit((case, r): (&Case, &Resolved), ratio: f64) -> Option<String> {
    if ratio <= 1.0 {
        return None;
    }
    let cfl = r.acoustic_cfl;
    let verdict = if case.scheme.negative_pressure == NegativePressure::Clamp && cfl <= TESTED_ACOUSTIC_CFL {
        format!(
            "within {TESTED_ACOUSTIC_CFL}, the largest c0·dt/h at which the clamped scheme has run stably (the paper's 12 s case at its own dt = 1e-3 s, c0·dt/h = 1.024; docs/scheme.md, \"Stability\")"
        )
    } else {
        "outside what docs/scheme.md measured as stable: see the warning below".to_string()
    };
    Some(format!(
        "({}× acoustic: the limit 0.25 h/c0 is an acoustic Courant number of 0.25; this dt gives c0·dt/h = {}, {verdict})",
        derived(ratio),
        derived(cfl)
    ))
}

/// The report `check` prints; `gpu_adapter`: also open the adapter and check its limits (an
/// adapter that cannot be opened comes back beside the report, for exit status 3).
pub fn check(loaded: &LoadedCase, gpu_adapter: Option<Option<&str>>) -> Result<(String, Option<String>), String> {
    let (case, r) = (&loaded.case, &loaded.resolved());
    let forcing = Forcing::from_case(case).map_err(|e| e.to_string())?;
    let core = crate::cores::of(case);
    let layout = core.layout(case);
    if layout.n_fluid == 0 {
        return Err(format!(
            "case {}: no fluid particle is set up (do the baffles or fluid.blocks cover the whole fill?)",
            case.name
        ));
    }
    let n = layout.particles();
    let (dt, steps) = (r.dt, r.steps);
    let fmax = max_body_force((case, r), &forcing);
    let lim = step_limits((case, r), fmax);
    let gpu_bytes = core.gpu_memory_bytes(case);
    let mut s = String::new();
    let _ = writeln!(s, "case {}: valid", excerpt(&case.name));
    let _ = writeln!(s, "particles: {} fluid + {} wall = {n}", layout.n_fluid, layout.n_wall);
    let _ = writeln!(
        s,
        "h = {} m (support {} m), spacing {} m",
        derived(r.h),
        derived(2.0 * r.h),
        short(case.particles.spacing)
    );
    let _ = writeln!(s, "dt = {} s, {steps} steps to t = {} s", derived(dt), short(case.time.end));
    let _ = writeln!(
        s,
        "time-step limits: acoustic 0.25 h/c0 = {} s (c0 = {} m/s), viscous 0.125 h² ρ/μ = {} s, force 0.25 √(h/|f|) = {} s (|f|max = {} m/s²)",
        derived(lim.acoustic),
        derived(r.acoustic_speed),
        derived(lim.viscous),
        derived(lim.force),
        derived(fmax)
    );
    let _ = writeln!(
        s,
        "dt against them: {}× acoustic (c0·dt/h = {}), {}× viscous, {}× force",
        derived(dt / lim.acoustic),
        derived(r.acoustic_cfl),
        derived(dt / lim.viscous),
        derived(dt / lim.force)
    );
    if let Some(why) = above_acoustic_limit((case, r), dt / lim.acoustic) {
        let _ = writeln!(s, "  {why}");
    }
    for w in stability_warnings((case, r)) {
        let _ = writeln!(s, "warning: {w}");
    }
    let _ = writeln!(s, "excitation: {}", excitation_line(case, &forcing));
    let [nx, ny, nz] = layout.grid_cells;
    let cells = nx as u64 * ny as u64 * nz as u64;
    let cpu_bytes = n as u64 * (2 * 8 * 3 + 4 * 6 + 16 + 8 + 4 + 8 + 21 * 12) + cells * 16;
    let _ = writeln!(
        s,
        "memory: GPU ≈ {} MiB ({} B per particle), CPU ≈ {} MiB",
        derived(gpu_bytes as f64 / 1048576.0),
        derived(gpu_bytes as f64 / n as f64),
        derived(cpu_bytes as f64 / 1048576.0)
    );
    let _ = if layout.dim == 3 {
        writeln!(s, "grid: {nx} × {ny} × {nz} cells of {} m", derived(layout.grid_cell))
    } else {
        writeln!(s, "grid: {nx} × {ny} cells of {} m", derived(layout.grid_cell))
    };
    let mut gpu_failure = None;
    if let Some(adapter) = gpu_adapter {
        match core.check_gpu(case, adapter) {
            Ok(ok) => _ = writeln!(s, "GPU: {ok}"),
            Err(e) => gpu_failure = Some(e),
        }
    }
    Ok((s, gpu_failure))
}

/// The largest body force over the run, sampled at the steps (every step up to 10⁶ samples).
fn max_body_force((case, r): (&Case, &Resolved), forcing: &Forcing) -> f64 {
    let (dt, steps) = (r.dt, r.steps);
    let stride = (steps / 1_000_000).max(1);
    let mut fmax = 0.0f64;
    let mut k = 0;
    while k <= steps {
        let t = k as f64 * dt;
        fmax = fmax.max((forcing.a_x(t).powi(2) + case.gravity.powi(2)).sqrt());
        k += stride;
    }
    fmax
}

/// What shakes the tank, in a line.
fn excitation_line(case: &Case, forcing: &Forcing) -> String {
    match (&case.excitation.kind, forcing) {
        (ExcitationKind::Record, Forcing::Record { record, scale, start }) => format!(
            "record {} ({} samples, {} s), scale {}, from t = {} s",
            case.excitation.file.as_deref().unwrap_or(""),
            record.t.len(),
            derived(record.duration()),
            short(*scale),
            short(*start)
        ),
        (ExcitationKind::Sinusoid, _) => format!(
            "sinusoid A = {} m, ω = {} rad/s from t = {} s",
            short(case.excitation.amplitude.unwrap_or(0.0)),
            short(case.excitation.omega.unwrap_or(0.0)),
            short(case.time.settling)
        ),
        _ => "none".to_string(),
    }
}
