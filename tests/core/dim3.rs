//! The 3-D build against theory on short coarse runs (CPU backend): the upright cylinder's
//! settled column (floor load, floor pressure), its free sloshing period against ω₁ of linear
//! potential flow, the box's settled column, and what a 3-D case refuses. The full-resolution
//! numbers are in docs/validation.md.

use sloshsph::theory::cylinder::CylinderTank;
use sloshsph_case::Case;
use sloshsph_case::Resolved;
use sloshsph_facade::Solver as _;
use sloshsph_facade::StepProbes;
use sloshsph_facade::wall_loads::BaseLoads;
use sloshsph3d::passes::wall_loads::{GROUPS, SUMS};
use sloshsph3d::solver::Simulation;

use crate::common;

const CYLINDER: &str = include_str!("../../cases/cylinder-lab.toml");
const BOX: &str = include_str!("../../cases/paper-tank-3d.toml");

fn case(text: &str, overrides: &[&str]) -> Case {
    common::case_of("case", text, overrides)
}

/// Runs `steps` steps on the CPU; the probes of every step.
fn run(c: &Case, steps: usize) -> (Simulation, Vec<StepProbes>) {
    common::run_steps(Simulation::cpu(c), steps)
}

use common::mean;

/// The lab cylinder at D/dx = 16 (dx = 0.0625 m, 1 608 fluid particles), settled for 0.8 s,
/// one period of resonant shaking (A = 4 mm), then free sloshing to 4.4 s. With h = 1.5 dx, not
/// the default 2 dx: at this spacing a support of 4 dx would span half the depth.
fn coarse_cylinder() -> Case {
    case(
        CYLINDER,
        &[
            "particles.spacing=0.0625",
            "scheme.h_over_dx=1.5",
            "tank.height=0.625",
            "time.settling=0.8",
            "time.end=4.4",
            "excitation.amplitude=0.004",
            "excitation.duration=1.072",
            "output.gauge_points=[[0.5, 0.5]]",
        ],
    )
}

/// Over the last 0.2 s of the settling: the floor carries the fluid's weight within 1 %
/// (measured +0.3 %), and the floor's inner wall particles near the axis carry the
/// hydrostatic pressure of the level the centre gauge reads within 1 %. Then, after the
/// shaking, the free sloshing's period at the +x gauge is within 3.5 % of 2π/ω₁ (measured
/// −2.2 % at this resolution; −0.3 % at D/dx = 20, docs/validation.md).
#[test]
fn cylinder_carries_its_weight_and_sloshes_at_its_first_frequency() {
    let c = coarse_cylinder();
    let dt = Resolved::of(&c).dt;
    let settle = (c.time.settling / dt).round() as usize;
    let (mut sim, probes) = run(&c, settle);
    let last = &probes[settle - (0.2 / dt) as usize..];
    let weight = sim.layout.fluid_mass() * c.gravity;
    let floor = mean(last.iter().map(|p| BaseLoads::of(3, &p.wall_force).expect("3-D loads").floor_load));
    assert!((floor / weight - 1.0).abs() < 0.01, "floor load {floor} N against the weight {weight} N");
    let level = mean(last.iter().map(|p| p.gauges[2] as f64));
    let snap = sim.snapshot().unwrap();
    let dx = c.particles.spacing as f32;
    let centre: Vec<f64> = (0..snap.pos.len())
        .filter(|&i| snap.kind[i] != 0 && (snap.pos[i][1] + 0.5 * dx).abs() < 1e-4)
        .filter(|&i| ((snap.pos[i][0] - 0.5).powi(2) + (snap.pos[i][2] - 0.5).powi(2)).sqrt() < 0.15)
        .map(|i| snap.p[i] as f64)
        .collect();
    let hydro = c.fluid.density * c.gravity * (level + 0.5 * dx as f64);
    let p = mean(centre.iter().copied());
    assert!((p / hydro - 1.0).abs() < 0.01, "floor pressure {p} Pa near the axis against ρ g (η + dx/2) = {hydro} Pa");

    let steps = Resolved::of(&c).steps as usize - settle;
    let mut rest = Vec::new();
    sim.compute_batch(steps, &mut rest).expect("the run does not blow up");
    let from = ((c.time.settling + 1.072) / dt) as usize - settle;
    let pts: Vec<(f64, f64)> =
        rest[from..].iter().enumerate().map(|(k, p)| ((k + from + settle) as f64 * dt, p.gauges[1] as f64)).collect();
    let period = sloshsph::harmonics::mean_period(&pts).expect("the surface sloshes");
    let tank = CylinderTank { rho: 1000.0, g: c.gravity, radius: 0.5, depth: 0.5, modes: 1 };
    let t1 = tank.natural_period(1);
    assert!((period / t1 - 1.0).abs() < 0.035, "free sloshing period {period} s against 2π/ω₁ = {t1} s");
}

/// The cylinder's fluid mass is ρπR²H within 0.5 % at every D/dx from 16 to 50 (measured
/// within 0.05 %: each row holds round(πR²/dx²) particles of ρ dx³, so the rounding is at most
/// 0.5/(π R²/dx²), 0.25 % at D/dx = 16 and 0.6 % at D/dx = 10), and no fluid particle lies
/// closer than dx/4 to the shell or outside the fill.
#[test]
fn cylinder_holds_the_water_its_fill_names() {
    for spacing in [0.0625, 0.05, 0.03125, 0.025, 0.02] {
        let c = case(CYLINDER, &[&format!("particles.spacing={spacing}"), "tank.height=1.0"]);
        let mut sim = Simulation::cpu(&c);
        let nominal = c.fluid.density * std::f64::consts::PI * 0.25 * 0.5;
        let mass = sim.layout.fluid_mass();
        assert!(
            (mass / nominal - 1.0).abs() < 0.005,
            "D/dx = {}: fluid mass {mass} kg against ρπR²H = {nominal} kg",
            1.0 / spacing
        );
        let snap = sim.snapshot().unwrap();
        let nf = sim.layout.n_fluid;
        let farthest = (0..nf)
            .map(|i| ((snap.pos[i][0] as f64 - 0.5).powi(2) + (snap.pos[i][2] as f64 - 0.5).powi(2)).sqrt())
            .fold(0.0, f64::max);
        let top = (0..nf).map(|i| snap.pos[i][1] as f64).fold(0.0, f64::max);
        assert!(
            farthest < 0.5 - 0.25 * spacing,
            "D/dx = {}: a fluid particle {farthest} m from the axis",
            1.0 / spacing
        );
        assert!(top < 0.5, "D/dx = {}: a fluid particle at y = {top} m above the fill", 1.0 / spacing);
    }
}

/// The extruded paper tank at dx = 0.05 m (4 cells across z = 0.2 m), 1 s of settling: the
/// integrated face pressure on the left wall's centre line within 3 % of ρgH²/2 per unit width
/// (as the 2-D test: measured −0.2 %), and the floor load within 1.5 % of the weight (measured
/// +0.9 %: the floor plate reaches under the side walls and takes their corner share). With h =
/// 1.5 dx, not the default 2 dx, whose support of 4 dx would span 40 % of the depth here.
#[test]
fn box_column_carries_the_hydrostatic_wall_load() {
    let c = case(
        BOX,
        &[
            "particles.spacing=0.05",
            "scheme.h_over_dx=1.5",
            "tank.depth_z=0.2",
            "time.end=1.0",
            "excitation.kind=\"none\"",
        ],
    );
    let steps = Resolved::of(&c).steps as usize;
    let (sim, probes) = run(&c, steps);
    let last = &probes[steps - (0.2 / Resolved::of(&c).dt) as usize..];
    assert_eq!((last[0].wall_force.len(), GROUPS.len() * 7), (SUMS, SUMS));
    let per_width = 0.5 * 1000.0 * 9.8 * 0.5 * 0.5;
    let nl = sim.layout.n_left;
    let face = mean(last.iter().map(|p| p.wall_pressure[..nl].iter().map(|&x| x as f64).sum::<f64>() * 0.05));
    let weight = sim.layout.fluid_mass() * c.gravity;
    let floor = mean(last.iter().map(|p| BaseLoads::of(3, &p.wall_force).unwrap().floor_load));
    assert!((face / per_width - 1.0).abs() < 0.03, "left-wall face-pressure load {face} N/m against {per_width} N/m");
    assert!((floor / weight - 1.0).abs() < 0.015, "floor load {floor} N against the weight {weight} N");
}

/// A 3-D tank runs the δ-SPH scheme only, and a 2-D case does not start in the 3-D build.
#[test]
fn three_d_cases_refuse_what_they_do_not_support() {
    let o = ["scheme.kind=\"ono2007\"".to_string()];
    let e = Case::from_text("c", CYLINDER, &o).unwrap_err();
    assert!(e.to_string().contains("2-D only"), "{e}");
    let o = ["tank.depth_z=0.5".to_string()];
    let e = Case::from_text("c", CYLINDER, &o).unwrap_err();
    assert!(e.to_string().contains("tank.depth_z"), "{e}");
    let paper = Case::from_text("p", include_str!("../../cases/paper-tank-delta-sph.toml"), &[]).unwrap().case;
    let e = Simulation::new(&paper, &sloshsph_facade::BackendChoice::Cpu).err().expect("refused");
    assert!(e.contains("2-D"), "{e}");
}

/// As in 2-D (`delta_sph::steps_whose_probes_nobody_reads_change_nothing_else`), on the lab
/// cylinder at D/dx = 20 with its defaults (h = 2 dx: the lane blocks on cells of h), 40 steps,
/// every 7th read.
#[test]
fn steps_whose_probes_nobody_reads_change_nothing_else() {
    let c = case(CYLINDER, &["particles.spacing=0.05", "time.settling=0.01"]);
    let read = sloshsph_facade::ProbeSteps { every: 7, half: 0, end: None };
    let sim = common::assert_unread_probes_change_nothing(|| Simulation::cpu(&c), 40, read);
    assert_walls_left_out!(sloshsph3d, sim);
}

/// The grid puts the tank's floor (and a box's x = 0 and z = 0 walls) on cell boundaries: no
/// cell along those faces holds both wall and fluid particles, so the pair loops' lane blocks
/// there are all-fluid or all-wall (docs/performance.md, "3-D: the grid on the floor"). Checked
/// for the lab cylinder (3 wall layers, a margin of 7 dx rounded up to 4 cells of h = 2 dx) and
/// the extruded paper tank.
#[test]
fn the_floor_and_the_low_walls_lie_on_cell_boundaries() {
    use sloshsph3d::setup::{Setup, grid};
    use sloshsph3d::shared::params::KIND_FLUID;
    for (c, axes) in [(case(CYLINDER, &[]), vec![1]), (case(BOX, &[]), vec![0, 1, 2])] {
        let r = Resolved::of(&c);
        let g = grid(&c, &r, (sloshsph3d::schemes::delta_sph::SCHEME.walk_reach)(c.h_over_dx()));
        let s = Setup::of(&c, &r);
        for axis in axes {
            let cell_of = |x: f32| ((x - g.origin[axis]) / g.cell).floor() as i64;
            let (mut wall_below, mut fluid_lowest) = (i64::MIN, i64::MAX);
            for (p, &k) in s.pos.iter().zip(&s.kind) {
                let x = p.to_array()[axis];
                if k == KIND_FLUID {
                    fluid_lowest = fluid_lowest.min(cell_of(x));
                } else if x < 0.0 {
                    wall_below = wall_below.max(cell_of(x));
                }
            }
            assert!(
                wall_below < fluid_lowest,
                "{} axis {axis}: the wall below 0 reaches cell {wall_below}, the fluid starts in cell {fluid_lowest}",
                c.name
            );
        }
    }
}
