#![allow(dead_code)]
use sloshsph_case::{Case, LoadedCase};

pub mod gpu;

pub const PAPER: &str = include_str!("../../cases/ono2007-sloshing.toml");

pub fn paper(overrides: &[&str]) -> LoadedCase {
    let o: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    Case::from_text("cases/ono2007-sloshing.toml", PAPER, &o).expect("paper case is valid")
}

/// Ordinary least squares y = a + b x: (slope b, intercept a, R²).
pub fn linear_fit(x: &[f64], y: &[f64]) -> (f64, f64, f64) {
    let n = x.len() as f64;
    let mx = x.iter().sum::<f64>() / n;
    let my = y.iter().sum::<f64>() / n;
    let sxy: f64 = x.iter().zip(y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = x.iter().map(|a| (a - mx) * (a - mx)).sum();
    let syy: f64 = y.iter().map(|b| (b - my) * (b - my)).sum();
    let b = sxy / sxx;
    (b, my - b * mx, sxy * sxy / (sxx * syy))
}

/// The 2-D core's parameters of a case on a grid of `n` particles, with the case's kernel.
pub fn params(
    l: &LoadedCase,
    grid: &sloshsph2d::shared::params::GridGeometry,
    n: usize,
    probes: sloshsph2d::shared::params::ProbeLayout,
) -> sloshsph2d::shared::params::SimParams {
    let kernel = sloshsph2d::schemes::of_kind(l.case.scheme.kind).kernel;
    sloshsph2d::shared::params::SimParams::new((&l.case, &l.resolved()), kernel, grid, n, probes)
}

/// A case from its text and `--set` overrides (the test's own shipped case).
pub fn case_of(name: &str, text: &str, overrides: &[&str]) -> Case {
    let o: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    Case::from_text(name, text, &o).unwrap_or_else(|e| panic!("{name} is valid: {e}")).case
}

/// Runs `steps` steps of a solver (either core's); the solver and the probes of every step.
pub fn run_steps<S: sloshsph_facade::Solver>(mut sim: S, steps: usize) -> (S, Vec<sloshsph_facade::StepProbes>) {
    let mut probes = Vec::with_capacity(steps);
    sim.compute_batch(steps, &mut probes).expect("the run does not blow up");
    (sim, probes)
}

/// The mean of a sequence.
pub fn mean(v: impl Iterator<Item = f64>) -> f64 {
    let (s, n) = v.fold((0.0, 0usize), |(s, n), x| (s + x, n + 1));
    s / n as f64
}

/// Runs `steps` steps twice from the same start, reading every step's probes and then those of
/// `read` only (as a run does, `ProbeSteps::of_run`): the checkpointed state after them and the
/// probes of the steps read are the same bit for bit, so the work a backend leaves out on the
/// unread steps (the probes, the wall particles' loads) is work only the probes need. `mk`
/// builds the solver; the second one is returned (its last step is unread when `steps − 1` is).
pub fn assert_unread_probes_change_nothing<S: sloshsph_facade::Solver>(
    mk: impl Fn() -> S,
    steps: usize,
    read: sloshsph_facade::ProbeSteps,
) -> S {
    let (mut all, every) = run_steps(mk(), steps);
    let mut some = mk();
    some.set_probe_steps(read);
    let (mut some, probes) = run_steps(some, steps);
    let read_steps: Vec<usize> = (0..steps).filter(|&k| read.wants(k as u64)).collect();
    assert!(read_steps.len() > 1 && read_steps.len() < steps / 2, "the test reads a few steps");
    for k in read_steps {
        assert!(probe_bits(&every[k]) == probe_bits(&probes[k]), "the probes of step {k}");
    }
    let (a, b) = (all.state().expect("state"), some.state().expect("state"));
    assert!(a == b, "the checkpointed state after {steps} steps differs");
    some
}

/// Every value of a step's probes as bits (so that ±0 and NaN count as they are).
fn probe_bits(p: &sloshsph_facade::StepProbes) -> Vec<u64> {
    let f32s = p.wall_pressure.iter().chain(&p.column_top).chain(&p.gauges).chain(&p.wall_force);
    let lens = [p.wall_pressure.len(), p.column_top.len(), p.gauges.len(), p.wall_force.len()];
    let bits = f32s.map(|x| x.to_bits() as u64).chain([p.kinetic_energy.to_bits()]);
    bits.chain(lens.map(|n| n as u64)).collect()
}

/// After a step whose probes nobody reads, the CPU engine of simulation `$sim` (of core crate
/// `$core`) holds no wall particle load: the skip of `assert_unread_probes_change_nothing`
/// happened.
#[allow(unused_macros)]
macro_rules! assert_walls_left_out {
    ($core:ident, $sim:expr) => {{
        use $core::engine::cpu::CpuEngine;
        use $core::shared::dim::Vector;
        use $core::shared::params::KIND_FLUID;
        let cpu = $sim.backend.as_any().and_then(|b| b.downcast_ref::<CpuEngine>()).expect("the CPU engine");
        let (acc, kind): (&[Vector], &[u32]) = (cpu.field("acc"), cpu.field("kind"));
        let walls: Vec<Vector> = acc.iter().zip(kind).filter(|(_, k)| **k != KIND_FLUID).map(|(a, _)| *a).collect();
        assert!(!walls.is_empty() && walls.iter().all(|a| *a == Vector::ZERO), "wall loads on an unread step");
    }};
}
