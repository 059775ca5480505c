//! The δ-SPH scheme against theory on short coarse runs of the paper's tank (CPU backend): the
//! settled column carries the hydrostatic wall load and keeps its level, and the wave height at
//! the left wall approaches linear potential flow as the spacing is halved. The full-resolution
//! numbers are in docs/validation.md.

use sloshsph::theory::linear::LinearTank;
use sloshsph_case::Case;
use sloshsph_case::Resolved;
use sloshsph_facade::Solver as _;
use sloshsph_facade::StepProbes;
use sloshsph2d::solver::Simulation;

use crate::common;

const CASE: &str = include_str!("../../cases/paper-tank-delta-sph.toml");

fn case(overrides: &[&str]) -> Case {
    common::case_of("cases/paper-tank-delta-sph.toml", CASE, overrides)
}

/// Runs `steps` steps on the CPU; the probes of every step.
fn run(c: &Case, steps: usize) -> (Simulation, Vec<StepProbes>) {
    common::run_steps(Simulation::cpu(c), steps)
}

use common::mean;

/// dx = 0.025 m (800 fluid particles), 2 s of settling with the case's damping. Over the last
/// 0.2 s: the force on the left wall's particles within 1 % of ρgH²/2 = 1 225 N/m (measured
/// +0.55 % with the 2-D default h = 2.5 dx; +0.34 % at 0.02 m, +0.07 % at 0.01 m), the
/// face-pressure probe within 0.3 % of the wall-particle load (measured −0.06 %), the vertical
/// forces on all walls within 1 % of the fluid's weight, and the gauge at the left wall within
/// dx/4 of the fill level (measured −4.0 mm).
#[test]
fn settled_column_carries_the_hydrostatic_wall_load_and_keeps_its_level() {
    let dx = 0.025;
    let c = case(&["particles.spacing=0.025", "time.end=2.0", "excitation.kind=\"none\""]);
    let steps = Resolved::of(&c).steps as usize;
    let (sim, probes) = run(&c, steps);
    let last = &probes[steps - (0.2 / Resolved::of(&c).dt) as usize..];
    let hydro = 0.5 * 1000.0 * 9.8 * 0.5 * 0.5;
    let left = mean(last.iter().map(|p| -p.wall_force[0] as f64));
    assert!((left / hydro - 1.0).abs() < 0.01, "left-wall particle force {left} N/m against {hydro}");
    let nl = sim.layout.n_left;
    let face = mean(last.iter().map(|p| p.wall_pressure[..nl].iter().map(|&x| x as f64).sum::<f64>() * dx));
    assert!(
        (face / left - 1.0).abs() < 0.003,
        "left-wall face-pressure load {face} N/m against the particle load {left}"
    );
    let weight = sim.layout.fluid_mass() * 9.8;
    let down = mean(last.iter().map(|p| -p.wall_force.iter().skip(1).step_by(2).map(|&f| f as f64).sum::<f64>()));
    assert!((down / weight - 1.0).abs() < 0.01, "vertical force on the walls {down} N/m against the weight {weight}");
    let level = mean(last.iter().map(|p| p.gauges[0] as f64));
    assert!((level - 0.5).abs() < 0.25 * dx, "settled level {level} m against the fill level 0.5 m");
}

/// The first two forcing periods of the paper's resonant shaking (1 s of settling first), at
/// dx = 0.05 and 0.025 m: the RMS difference between the gauge at the left wall (from the fill
/// level) and linear potential flow, over the peak of the linear wave height, falls as dx halves
/// and is below 10 % at 0.025 m (measured 11.0 % and 5.6 % with h = 2.5 dx; 7.0 % and 4.4 % with
/// 2 dx: the larger kernel is coarser at 0.05 m, where its support spans half the depth).
#[test]
fn wave_height_at_the_wall_converges_toward_linear_theory() {
    let omega = 5.311f64;
    let period = 2.0 * std::f64::consts::PI / omega;
    let errors: Vec<f64> = [0.05, 0.025]
        .iter()
        .map(|dx| {
            let spacing = format!("particles.spacing={dx}");
            let end = format!("time.end={}", 1.0 + 2.0 * period);
            let c = case(&[&spacing, &end, "time.settling=1.0"]);
            let steps = Resolved::of(&c).steps as usize;
            let (sim, probes) = run(&c, steps);
            let dt = Resolved::of(&c).dt;
            let forcing: Vec<f64> = (0..steps as u64).map(|k| sim.body_x(k)).collect();
            let tank = LinearTank { rho: 1000.0, g: 9.8, depth: 0.5, width: 1.0, modes: 40 };
            let lin = tank.response(&forcing, dt);
            let shaken = (1.0 / dt) as usize..steps;
            let peak = shaken.clone().map(|k| lin[k].eta_left.abs()).fold(0.0, f64::max);
            let sq = mean(shaken.map(|k| (probes[k].gauges[0] as f64 - 0.5 - lin[k].eta_left).powi(2)));
            sq.sqrt() / peak
        })
        .collect();
    let msg = format!("RMS(η − η_linear)/peak at dx = 0.05, 0.025 m: {errors:?}");
    assert!(errors[1] < errors[0] && errors[1] < 0.10, "{msg}");
    eprintln!("{msg}");
}

/// Free sloshing at dx = 0.025 m: the case's resonant forcing (A = 9.3 mm) for two periods, then
/// free to t = 10 s. Half a period after the forcing stops, the left-wall gauge's peak-to-peak
/// height decays with ζ below 0.5 % (measured 0.237 % with h = 2.5 dx, 0.34 % with 2 dx; with the
/// earlier δ-SPH defaults, h = 1.5 dx, α = 0.01 and viscous walls, 0.87 %), and its period lies
/// within 1 % of 2π/ω₁ = 1.1824 s (measured +0.21 %).
#[test]
fn free_sloshing_decays_at_the_low_dissipation_rate() {
    let c = case(&["particles.spacing=0.025", "excitation.duration=2.3662", "time.end=10.0"]);
    let resolved = Resolved::of(&c);
    let steps = resolved.steps as usize;
    let (_, probes) = run(&c, steps);
    let t1 = std::f64::consts::TAU / LinearTank::strip(&c).omega2(1).sqrt();
    let from = c.time.settling + 2.3662 + 0.5 * t1;
    let pts: Vec<(f64, f64)> = (0..steps)
        .map(|k| ((k + 1) as f64 * resolved.dt, probes[k].gauges[0] as f64))
        .filter(|&(t, _)| t >= from)
        .collect();
    let d = sloshsph::harmonics::free_decay(&pts, t1).expect("a free oscillation after the forcing");
    let msg = format!("ζ = {:.3} %, period {:.4} s against 2π/ω₁ = {t1:.4} s", 100.0 * d.zeta_peaks, d.period);
    assert!(d.zeta_peaks > 0.0 && d.zeta_peaks < 0.005, "{msg}");
    assert!((d.period / t1 - 1.0).abs() < 0.01, "{msg}");
    eprintln!("{msg}");
}

/// The wall load is momentum-consistent: in a step of the shaken tank, the forces the fluid gets
/// from everything but the body force, m Σ_fluid (aᵢ − f), and the forces the walls get from the
/// fluid, m Σ_wall a_w, cancel (pair forces are equal and opposite; fluid–fluid pairs cancel
/// among themselves). Asserted within 10⁻⁶ of the fluid's weight (measured 2·10⁻⁸: f32
/// rounding of the pair sums).
#[test]
fn wall_particle_forces_are_equal_and_opposite_to_the_walls_pull_on_the_fluid() {
    use sloshsph2d::engine::cpu::CpuEngine;
    use sloshsph2d::shared::dim::Vector;
    use sloshsph2d::shared::params::KIND_FLUID;
    let c = case(&["particles.spacing=0.05", "time.settling=0.2", "time.end=1.0"]);
    let steps = (0.6 / Resolved::of(&c).dt) as usize;
    let (sim, _) = run(&c, steps);
    let cpu = sim.backend.as_any().and_then(|b| b.downcast_ref::<CpuEngine>()).expect("the CPU engine");
    let (acc, kind): (&[Vector], &[u32]) = (cpu.field("acc"), cpu.field("kind"));
    let t = (steps - 1) as f64 * Resolved::of(&c).dt;
    let body = sim.drive(t).body;
    let m = sim.params.mass as f64;
    let (mut sx, mut sy) = (0.0f64, 0.0f64);
    for (a, &k) in acc.iter().zip(kind) {
        let (ax, ay) = if k == KIND_FLUID { (a.x - body.x, a.y - body.y) } else { (a.x, a.y) };
        sx += m * ax as f64;
        sy += m * ay as f64;
    }
    let weight = sim.layout.fluid_mass() * 9.8;
    assert!(body.x != 0.0, "the tank is being shaken at t = {t}");
    assert!(sx.abs() < 1e-6 * weight && sy.abs() < 1e-6 * weight, "net internal force ({sx}, {sy}) N/m");
    eprintln!("net internal force ({sx:.3e}, {sy:.3e}) N/m against a weight of {weight:.0} N/m");
}

/// A run reads the probes of its output steps only; on the other steps the CPU leaves out the
/// wall particles' loads (`delta_force`) and the probes. Same state and same probes on the steps
/// read as a run reading them all, bit for bit, on a shaken tank (dx = 0.05 m, 80 steps, every
/// 9th step and one on each side of it read).
#[test]
fn steps_whose_probes_nobody_reads_change_nothing_else() {
    let c = case(&["particles.spacing=0.05", "time.settling=0.01"]);
    let read = sloshsph_facade::ProbeSteps { every: 9, half: 1, end: None };
    let sim = common::assert_unread_probes_change_nothing(|| Simulation::cpu(&c), 80, read);
    assert_walls_left_out!(sloshsph2d, sim);
}
