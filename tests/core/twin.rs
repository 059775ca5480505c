// The twin tests both cores share: helpers and the two generic tests (each dispatch of each
// scheme's recording on random input; batches against op by op). Included by
// tests/core/gpu_twin.rs (`use sloshsph2d as lib`) and tests/core/gpu_twin_3d.rs
// (`use sloshsph3d as lib`), so that one source proves the 2-D and the 3-D passes.

use sloshsph_facade::Solver as _;
use sloshsph_case::Case;
use lib::shared::dim::{DIM, Vector, vector3};
use lib::engine::backend::Backend;
use lib::engine::cpu::{CpuEngine, CpuMode};
use lib::engine::gpu::context::{GpuContext, open};
use lib::engine::gpu::{FieldReader, GpuEngine, decode_order};
use sloshsph_facade::DEFAULT_WORKGROUP;
use lib::engine::{ProbeInputs, Start};
use lib::fields::StepState;
use lib::shared::params::{Drive, GridGeometry, KIND_FLUID, KIND_WALL, ProbeLayout, SimParams};
use lib::fields::REDUCE;
use lib::passes::flow::kinetic_energy_partials;
use sloshsph_facade::StepProbes;
use lib::passes::wall_loads::{SUMS, wall_force_partials};
use lib::schemes::recording::Op;
use lib::schemes::Scheme;
use sloshsph_facade::BackendChoice;
use std::sync::OnceLock;

/// The adapter's name for `--adapter` ("vulkan" or "gl"), set once the test is on the GPU thread.
fn adapter() -> &'static str {
    common::gpu::adapter().expect("gpu_test runs only where there is an adapter")
}

/// One device for every test of this file, on the adapter `common::gpu` chose; never dropped.
fn device() -> GpuContext {
    static CTX: OnceLock<GpuContext> = OnceLock::new();
    CTX.get_or_init(|| open(Some(adapter()), false, 64 << 20, false).expect("the adapter common::gpu chose opens"))
        .clone()
}

/// Runs a test body on the GPU thread, or returns (skipped, with one line printed) where wgpu
/// sees no adapter.
fn gpu_test(body: impl FnOnce() + Send + 'static) {
    if common::gpu::adapter().is_some() {
        common::gpu::on_gpu_thread(body);
    }
}

fn gpu_choice() -> BackendChoice {
    BackendChoice::Gpu { adapter: Some(adapter().into()), profile: false, workgroup: DEFAULT_WORKGROUP }
}

struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> f32 {
        self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((self.0 >> 40) as f32) / (1u64 << 24) as f32
    }
}

/// Parameters, the step state (id order) and probe inputs of a random particle set.
type Particles = (SimParams, StepState, ProbeInputs);

/// The schemes of this build: both in 2-D, δ-SPH in 3-D (the paper's scheme is 2-D).
const SCHEMES: &[Scheme] = lib::schemes::ALL;

/// `n` particles at random in a box with random velocities (and for δ-SPH densities), every
/// fifth one a wall particle; probes: 40 watched wall particles, random face points, 3 gauges;
/// the neighbour walk reaching `reach` cells on each side.
fn random_particles(n: usize, seed: u64, scheme: Scheme, reach: u32) -> Particles {
    let kind_key = format!("scheme.kind=\"{}\"", scheme.name);
    let o = [kind_key, "time.dt=\"cfl\"".to_string()];
    let l = Case::from_text("paper", common::PAPER, &o).expect("the paper case is valid");
    let dx = 0.02f32;
    // Side so that the mean spacing is about dx.
    let side = (n as f32).powf(1.0 / DIM as f32) * dx;
    let mut r = Lcg(seed);
    let point = |r: &mut Lcg| vector3(0.1 + side * r.next(), 0.1 + side * r.next(), 0.1 + side * r.next());
    let pos: Vec<Vector> = (0..n).map(|_| point(&mut r)).collect();
    let kind: Vec<u32> = (0..n).map(|i| if i % 5 == 4 { KIND_WALL } else { KIND_FLUID }).collect();
    let vel: Vec<Vector> = (0..n)
        .map(|i| if kind[i] == KIND_WALL { Vector::ZERO } else { vector3(r.next() - 0.5, r.next() - 0.5, r.next() - 0.5) })
        .collect();
    let grid = GridGeometry::reaching([0.0; DIM], [side as f64 + 0.3; DIM], 2.0 * l.resolved().h, reach);
    let watched: Vec<u32> = (0..n as u32).filter(|i| i % 5 == 4).take(40).collect();
    let face_pts = watched.iter().map(|_| point(&mut r)).collect();
    let gauge_x = [0.1 + 0.2 * side, 0.1 + 0.5 * side, 0.1 + 0.9 * side];
    let layout = ProbeLayout {
        watched: watched.len() as u32,
        columns: 9,
        column_width: side as f64 / 9.0,
        gauges: gauge_x.len() as u32,
        gauge_bottom: 0.1,
        gauge_top: 0.1 + side as f64,
        gauge_step: 0.01,
    };
    let mut p = SimParams::new((&l.case, &l.resolved()), scheme.kernel, &grid, n, layout);
    p.tank_width = 0.1 + 0.5 * side;
    p.tank_height = 0.1 + 0.5 * side;
    // 3-D: a box with its faces inside the cloud (every wall group gets particles).
    p.tank_depth_z = 0.1 + 0.5 * side;
    p.tank_shape = if DIM == 3 { 1 } else { 0 };
    // Random overlaps give huge pressures: a small step keeps every particle in the box.
    p.dt = 1e-6;
    // Random overlaps give densities far outside any physical band: no blow-up detection here.
    p.density_min = 0.0;
    p.density_max = f32::MAX;
    // Keep the negative pressures: exercise both branches of the EOS.
    p.clamp_negative = 0;
    let rho: Vec<f32> = (0..n).map(|_| 1000.0 * (1.0 + 0.02 * (r.next() - 0.5))).collect();
    let init = lib::schemes::InitialParticles { pos, vel, kind, rho };
    let gauge_pts = gauge_x.iter().map(|&x| vector3(x, 0.0, 0.1 + 0.4 * side)).collect();
    let inputs = ProbeInputs { watched, face_pts, gauge_pts };
    (p, (scheme.initial_state)(&init), inputs)
}

/// A step's drive: the body force and, on odd steps, a settling damping (exercises δ-SPH's).
fn drive(b: [f32; 2], k: usize) -> Drive {
    Drive { body: vector3(b[0], b[1], 0.5 * b[0] - 0.1), damping: if k % 2 == 1 { 5.0 } else { 0.0 }, skip_probes: false }
}

fn bits<T: bytemuck::Pod>(v: &[T]) -> Vec<u32> {
    bytemuck::cast_slice::<T, u32>(v).to_vec()
}

/// The bytes of every field an op wrote that the CPU engine holds, after that op.
type Written = Vec<(String, &'static str, Vec<u8>)>;

fn cpu_step(cpu: &mut CpuEngine, body: Drive) -> (Written, StepProbes) {
    let mut log = Vec::new();
    let mut probes = StepProbes::default();
    cpu.step_observed(body, &mut probes, &mut |op, arrays| {
        for f in op.writes() {
            if arrays.decls.iter().any(|d| d.name == f && d.on_cpu()) {
                log.push((op.label(), f, arrays.array(f).bytes().to_vec()));
            }
        }
    })
    .expect("the twins run");
    (log, probes)
}

/// The cell-sorted order is fixed only after `cell_sort`: after `grid_scatter` compare each
/// cell's slots as a set (the GPU's atomics fill a cell in any order).
fn per_cell_sets(sorted: &[u8], start: &[u32]) -> Vec<Vec<u32>> {
    let s: Vec<u32> = bytemuck::pod_collect_to_vec(sorted);
    (0..start.len() - 1)
        .map(|c| {
            let mut seg = s[start[c] as usize..start[c + 1] as usize].to_vec();
            seg.sort();
            seg
        })
        .collect()
}

/// One step on both engines, op by op: after every dispatch, every field the op wrote has the
/// CPU twin's bits. Then the probe outputs of the step.
fn assert_step_matches(gpu: &mut GpuEngine, cpu: &mut CpuEngine, body: Drive, when: &str) {
    let scheme = cpu.scheme;
    let (cpu_log, probes) = cpu_step(cpu, body);
    let mut k = 0;
    let mut start = Vec::new();
    let mut batch_out: Vec<(&str, Vec<u8>)> = Vec::new();
    gpu.step_observed(body, &mut |op: &Op, read: FieldReader| {
        for f in op.writes() {
            if !scheme.fields.iter().any(|d| d.name == f && d.on_cpu()) {
                batch_out.push((f, read(f)));
                continue;
            }
            let (label, field, want) = &cpu_log[k];
            k += 1;
            assert_eq!((label.as_str(), *field), (op.label().as_str(), f), "{when}: the engines ran different ops");
            let got = read(f);
            if f == "cell_start" {
                start = bytemuck::pod_collect_to_vec(&got);
            }
            if label == "grid_scatter" && f == "sorted" {
                assert_eq!(per_cell_sets(&got, &start), per_cell_sets(want, &start), "{when}: grid_scatter (sorted)");
                continue;
            }
            let (g, c): (Vec<u32>, Vec<u32>) = (bytemuck::pod_collect_to_vec(&got), bytemuck::pod_collect_to_vec(want));
            if let Some(e) = g.iter().zip(&c).position(|(a, b)| a != b) {
                panic!(
                    "{when}: {label} wrote {f} differently, first at word {e} of {}: gpu {:#x} cpu {:#x}",
                    g.len(),
                    g[e],
                    c[e]
                );
            }
            assert_eq!(g.len(), c.len(), "{when}: {label}: {f}: lengths");
        }
    })
    .expect("the device answers");
    assert_eq!(k, cpu_log.len(), "{when}: every op of the CPU step was compared");
    assert_probe_outputs(&batch_out, &probes, cpu, when);
}

/// The GPU's probe buffers (slot 0) against the CPU's probes of the same step.
fn assert_probe_outputs(out: &[(&str, Vec<u8>)], probes: &StepProbes, cpu: &CpuEngine, when: &str) {
    let find = |n: &str| out.iter().rev().find(|(k, _)| *k == n).map(|(_, b)| b);
    let get = |n: &str| -> &Vec<u8> { find(n).expect("a probe output") };
    let wall: Vec<f32> = bytemuck::pod_collect_to_vec(get("wall_p"));
    assert_eq!(bits(&wall[..probes.wall_pressure.len()]), bits(&probes.wall_pressure), "{when}: probes (walls)");
    let cols: Vec<u32> = bytemuck::pod_collect_to_vec(get("columns"));
    let tops: Vec<f32> = cols[..probes.column_top.len()].iter().map(|&c| decode_order(c)).collect();
    assert_eq!(bits(&tops), bits(&probes.column_top), "{when}: probes (columns)");
    let energy: Vec<f32> = bytemuck::pod_collect_to_vec(get("energy"));
    let partials = kinetic_energy_partials(cpu.field("vpred"), cpu.field("kind"));
    assert_eq!(bits(&energy[..REDUCE]), bits(&partials), "{when}: probes (energy partial sums)");
    assert_eq!(energy[REDUCE].to_bits(), (probes.kinetic_energy as f32).to_bits(), "{when}: probes (energy)");
    let eta: Vec<f32> = bytemuck::pod_collect_to_vec(get("eta"));
    assert_eq!(bits(&eta[..probes.gauges.len()]), bits(&probes.gauges), "{when}: probes (gauges)");
    assert!(!probes.gauges.is_empty(), "{when}: the gauges ran");
    if let Some(f) = find("wall_force") {
        let f: Vec<f32> = bytemuck::pod_collect_to_vec(f);
        let partials = wall_force_partials(&cpu.params, cpu.field("pos"), cpu.field("kind"), cpu.field("acc"));
        assert_eq!(bits(&f[..REDUCE * SUMS]), bits(&partials.concat()), "{when}: probes (wall-force partial sums)");
        assert_eq!(bits(&f[REDUCE * SUMS..][..SUMS]), bits(&probes.wall_force), "{when}: probes (wall forces)");
    }
    // The CPU's twins returned no fault: no fault word may be set on the GPU either.
    let faults: Vec<u32> = bytemuck::pod_collect_to_vec(get("faults"));
    assert!(faults.iter().all(|&w| w == 0), "{when}: fault words {faults:?}");
}

fn assert_same_probes(g: &[StepProbes], c: &[StepProbes], when: &str) {
    assert_eq!(g.len(), c.len());
    for (k, (a, b)) in g.iter().zip(c).enumerate() {
        assert_eq!(bits(&a.wall_pressure), bits(&b.wall_pressure), "{when}: probes (walls), step {k}");
        assert_eq!(bits(&a.column_top), bits(&b.column_top), "{when}: probes (columns), step {k}");
        assert_eq!(a.kinetic_energy.to_bits(), b.kinetic_energy.to_bits(), "{when}: probes (energy), step {k}");
        assert_eq!(bits(&a.gauges), bits(&b.gauges), "{when}: probes (gauges), step {k}");
        assert_eq!(bits(&a.wall_force), bits(&b.wall_force), "{when}: probes (wall forces), step {k}");
    }
}

/// The generic per-dispatch test: every op of each scheme's recording on random input, five
/// steps (leap-frog included), at two particle counts, two workgroup sizes and both walks (one
/// cell of 2h on each side, two of h).
#[test]
fn each_dispatch_matches_its_cpu_twin_on_random_input() {
    gpu_test(|| {
        let sets = [(3000usize, 1u64, DEFAULT_WORKGROUP, 2u32), (777, 2, 64, 1)];
        for (scheme, (n, seed, wg, reach)) in SCHEMES.iter().flat_map(|s| sets.map(|set| (*s, set))) {
            let (p, state, inputs) = random_particles(n, seed, scheme, reach);
            let start = Start { scheme, params: p, state: &state, inputs: &inputs, steps: 0 };
            let mut gpu = GpuEngine::new(device(), &start, 8, wg);
            // The twins as the shaders walk (the listed fast path is checked in tests/core/determinism.rs).
            let mut cpu = CpuEngine::new(&start);
            cpu.mode = CpuMode::Twin;
            for (k, b) in [[0.3f32, -9.8], [0.1, -9.8], [-0.2, -9.8], [0.0, -9.8], [0.4, -9.8]].iter().enumerate() {
                let when = format!("{}: n = {n}, step {k}", scheme.name);
                assert_step_matches(&mut gpu, &mut cpu, drive(*b, k), &when);
            }
        }
    });
}

/// The same test after batches: the batched encoding and the op-by-op one agree.
#[test]
fn batched_steps_equal_op_by_op_steps() {
    gpu_test(|| {
        for &scheme in SCHEMES {
            // The walk the scheme takes at h = 2 dx (in 3-D δ-SPH, cells of h).
            let (p, state, inputs) = random_particles(1000, 3, scheme, (scheme.walk_reach)(2.0));
            let start = Start { scheme, params: p, state: &state, inputs: &inputs, steps: 0 };
            let mut gpu = GpuEngine::new(device(), &start, 8, DEFAULT_WORKGROUP);
            let mut cpu = CpuEngine::new(&start);
            let drives: Vec<Drive> = (0..7).map(|k| drive([0.05 * k as f32, -9.8], k)).collect();
            let (mut pg, mut pc) = (vec![], vec![]);
            gpu.compute_steps(&drives, &mut pg).unwrap();
            cpu.compute_steps(&drives, &mut pc).unwrap();
            assert_same_probes(&pg, &pc, &format!("{}: batch of 7", scheme.name));
            assert_step_matches(&mut gpu, &mut cpu, drive([0.1, -9.8], 1), "after a batch");
            assert_eq!(gpu.snapshot().unwrap(), cpu.snapshot().unwrap());
        }
    });
}


/// The CPU's lane-blocked δ-SPH walks (listed mode, `delta_force/lanes.rs` and
/// `wall_pressure/lanes.rs`) give the bits of the scalar twins (twin mode), particle by particle:
/// the pressures, the walls' densities, aᵢ and dρᵢ/dt of every step through the settling
/// (damped) and the shaking. No GPU needed.
#[test]
fn cpu_lanes_equal_the_scalar_twins() {
    lanes_equal_the_scalar_twins(&[]);
}

/// As `cpu_lanes_equal_the_scalar_twins` with Monaghan's Π on (α = 0.01, viscous walls): the
/// defaults have α = 0, where the lanes leave Π out.
#[test]
fn cpu_lanes_equal_the_scalar_twins_with_artificial_viscosity() {
    lanes_equal_the_scalar_twins(&["scheme.alpha_pi=0.01", "scheme.wall_viscosity=1"]);
}

fn lanes_equal_the_scalar_twins(overrides: &[&str]) {
    use lib::solver::Simulation;
    let (text, steps) = if DIM == 2 {
        (include_str!("../../cases/paper-tank-delta-sph.toml"), 300)
    } else {
        (include_str!("../../cases/paper-tank-3d.toml"), 200)
    };
    let mut o = vec!["particles.spacing=0.05".to_string(), "time.settling=0.1".to_string()];
    o.extend(overrides.iter().map(|s| s.to_string()));
    let case = Case::from_text("case", text, &o).unwrap().case;
    let sim = Simulation::cpu(&case);
    let engine = sim.backend.as_any().and_then(|b| b.downcast_ref::<CpuEngine>()).expect("a CPU engine");
    let (mut lanes, mut scalar) = (engine.clone(), engine.clone());
    assert_eq!(lanes.mode, CpuMode::Listed);
    scalar.mode = CpuMode::Twin;
    for k in 0..steps {
        let drive = sim.drive(sim.time_of(k));
        lanes.compute(drive).unwrap();
        scalar.compute(drive).unwrap();
        for f in ["press", "rho", "acc", "drho"] {
            let (a, b) = (lanes.arrays.array(f).bytes(), scalar.arrays.array(f).bytes());
            let first = a.iter().zip(b).position(|(x, y)| x != y);
            assert!(a.len() == b.len() && first.is_none(), "{f}, step {k}: first differing byte {first:?}");
        }
    }
}
