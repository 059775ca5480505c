//! The GPU passes against their CPU twins on a software adapter: bit for bit. They run on
//! lavapipe (Vulkan) where wgpu sees it, otherwise on llvmpipe (GL), and skip with one printed line
//! where wgpu sees no adapter at all (`tests/common/gpu.rs`; `.ci/run` installs lavapipe and sets
//! SLOSHSPH_REQUIRE_VULKAN=1, so CI runs them on Vulkan). Every wgpu call runs on the binary's
//! GPU thread (`common::gpu::on_gpu_thread`).

use sloshsph::case::Case;
use sloshsph::dim::{Vector, vector};
use sloshsph::engine::backend::Backend;
use sloshsph::engine::cpu::{CpuEngine, CpuMode};
use sloshsph::engine::gpu::context::{GpuContext, open};
use sloshsph::engine::gpu::pipelines::Pass;
use sloshsph::engine::gpu::scan::GpuScan;
use sloshsph::engine::gpu::{DEFAULT_WORKGROUP, FieldReader, GpuEngine, decode_order};
use sloshsph::engine::{ProbeInputs, Start};
use sloshsph::fields::StepState;
use sloshsph::params::{Drive, GridGeometry, KIND_FLUID, KIND_WALL, ProbeLayout, SimParams};
use sloshsph::passes::flow::{REDUCE, kinetic_energy_partials};
use sloshsph::passes::grid_scan::grid_scan;
use sloshsph::passes::probes::StepProbes;
use sloshsph::passes::wall_loads::{SUMS, wall_force_partials};
use sloshsph::schemes::recording::Op;
use sloshsph::schemes::{Scheme, delta_sph, ono2007};
use sloshsph::simulation::{BackendChoice, Simulation};
use std::sync::OnceLock;

mod common;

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

const SCHEMES: [Scheme; 2] = [ono2007::SCHEME, delta_sph::SCHEME];

/// `n` particles at random in a box with random velocities (and for δ-SPH densities), every
/// fifth one a wall particle; probes: 40 watched wall particles, random face points, 3 gauges.
fn random_particles(n: usize, seed: u64, scheme: Scheme) -> Particles {
    let kind_key = format!("scheme.kind=\"{}\"", scheme.name);
    let case = common::paper(&[&kind_key, "time.dt=\"cfl\""]).case;
    let dx = 0.02f32;
    // Side so that the mean spacing is about dx.
    let side = (n as f32).sqrt() * dx;
    let mut r = Lcg(seed);
    let pos: Vec<Vector> = (0..n).map(|_| vector(0.1 + side * r.next(), 0.1 + side * r.next())).collect();
    let kind: Vec<u32> = (0..n).map(|i| if i % 5 == 4 { KIND_WALL } else { KIND_FLUID }).collect();
    let vel: Vec<Vector> = (0..n)
        .map(|i| if kind[i] == KIND_WALL { Vector::ZERO } else { vector(r.next() - 0.5, r.next() - 0.5) })
        .collect();
    let grid = GridGeometry::covering([0.0, 0.0], [side as f64 + 0.3, side as f64 + 0.3], 2.0 * case.h());
    let watched: Vec<u32> = (0..n as u32).filter(|i| i % 5 == 4).take(40).collect();
    let face_pts = watched.iter().map(|_| vector(0.1 + side * r.next(), 0.1 + side * r.next())).collect();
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
    let mut p = SimParams::new(&case, &grid, n, layout);
    p.tank_width = 0.1 + 0.5 * side;
    p.tank_height = 0.1 + 0.5 * side;
    // Random overlaps give huge pressures: a small step keeps every particle in the box.
    p.dt = 1e-6;
    // Random overlaps give densities far outside any physical band: no blow-up detection here.
    p.density_min = 0.0;
    p.density_max = f32::MAX;
    // Keep the negative pressures: exercise both branches of the EOS.
    p.clamp_negative = 0;
    let rho: Vec<f32> = (0..n).map(|_| 1000.0 * (1.0 + 0.02 * (r.next() - 0.5))).collect();
    let init = sloshsph::schemes::InitialParticles { pos, vel, kind, rho };
    let inputs = ProbeInputs { watched, face_pts, gauge_x: gauge_x.to_vec() };
    (p, (scheme.initial_state)(&init), inputs)
}

/// A step's drive: the body force and, on odd steps, a settling damping (exercises δ-SPH's).
fn drive(b: [f32; 2], k: usize) -> Drive {
    Drive { body: vector(b[0], b[1]), damping: if k % 2 == 1 { 5.0 } else { 0.0 } }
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
/// steps (leap-frog included), at two particle counts and two workgroup sizes.
#[test]
fn each_dispatch_matches_its_cpu_twin_on_random_input() {
    gpu_test(|| {
        for (scheme, (n, seed, wg)) in
            SCHEMES.iter().flat_map(|s| [(*s, (3000usize, 1u64, DEFAULT_WORKGROUP)), (*s, (777, 2, 64))])
        {
            let (p, state, inputs) = random_particles(n, seed, scheme);
            let start = Start { scheme, params: p, state: &state, inputs: &inputs, steps: 0 };
            let mut gpu = GpuEngine::new(device(), &start, 8, wg);
            // The twins as the shaders walk (the listed fast path is checked in tests/determinism.rs).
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
        for scheme in SCHEMES {
            let (p, state, inputs) = random_particles(1000, 3, scheme);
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

type Run = (Vec<StepProbes>, sloshsph::engine::backend::ParticleSnapshot);

fn run_paper(choice: &BackendChoice, steps: usize) -> Run {
    run_case(common::paper(&["time.settling=0.3"]).case, choice, steps)
}

fn run_case(case: Case, choice: &BackendChoice, steps: usize) -> Run {
    let mut sim = Simulation::new(&case, choice).unwrap();
    let mut probes = vec![];
    sim.compute_batch(steps, &mut probes).unwrap();
    (probes, sim.snapshot().unwrap())
}

/// The paper case for 500 steps (settling shortened to 0.3 s, so 200 steps shake): particle state
/// and every probe value bit-identical on GPU and CPU; and two GPU runs are bit-identical.
#[test]
fn paper_case_500_steps_gpu_equals_cpu_and_gpu_runs_repeat() {
    gpu_test(|| {
        let gpu_choice = gpu_choice();
        let _ = device();
        let (pg, sg) = run_paper(&gpu_choice, 500);
        let (pc, sc) = run_paper(&BackendChoice::Cpu, 500);
        assert_same_probes(&pg, &pc, "paper case");
        assert_eq!(bits(&sg.pos), bits(&sc.pos), "positions after 500 steps");
        assert_eq!(bits(&sg.vel), bits(&sc.vel), "velocities after 500 steps");
        assert_eq!(bits(&sg.rho), bits(&sc.rho), "densities after 500 steps");
        assert_eq!(bits(&sg.p), bits(&sc.p), "pressures after 500 steps");
        let (pg2, sg2) = run_paper(&gpu_choice, 500);
        assert_same_probes(&pg, &pg2, "second GPU run");
        assert_eq!(sg, sg2);
    });
}

/// The paper tank with the δ-SPH scheme for 500 steps (settling with damping, then 200 steps of
/// shaking): particle state and every probe value bit-identical on GPU and CPU.
#[test]
fn delta_sph_paper_tank_500_steps_gpu_equals_cpu() {
    gpu_test(|| {
        let _ = device();
        let text = include_str!("../cases/paper-tank-delta-sph.toml");
        let o = ["time.settling=0.1016".to_string(), "time.settling_damping=5".to_string()];
        let case = Case::from_text("paper-tank-delta-sph", text, &o).unwrap().case;
        let (pg, sg) = run_case(case.clone(), &gpu_choice(), 500);
        let (pc, sc) = run_case(case, &BackendChoice::Cpu, 500);
        assert_same_probes(&pg, &pc, "δ-SPH paper tank");
        assert!(pc.iter().all(|p| p.wall_force.len() == SUMS && p.gauges.len() == 2));
        assert_eq!(bits(&sg.pos), bits(&sc.pos), "positions after 500 steps");
        assert_eq!(bits(&sg.vel), bits(&sc.vel), "velocities after 500 steps");
        assert_eq!(bits(&sg.rho), bits(&sc.rho), "densities after 500 steps");
        assert_eq!(bits(&sg.p), bits(&sc.p), "pressures after 500 steps");
    });
}

/// The multi-level scan at lengths around the block size and beyond two levels.
#[test]
fn scan_matches_at_awkward_sizes() {
    gpu_test(|| {
        let ctx = device();
        let d = &ctx.device;
        let pass = Pass::new(d, &sloshsph::passes::grid_scan::PASS, DEFAULT_WORKGROUP);
        let mut r = Lcg(9);
        for n in [1u32, 255, 256, 257, 65_537, 1_000_003] {
            let input: Vec<u32> = (0..n).map(|_| (r.next() * 7.0) as u32).collect();
            let mk = |data: Option<&[u32]>, label| {
                use wgpu::util::DeviceExt;
                let usage = wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC | wgpu::BufferUsages::COPY_DST;
                match data {
                    Some(v) => d.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                        label: Some(label),
                        contents: bytemuck::cast_slice(v),
                        usage,
                    }),
                    None => d.create_buffer(&wgpu::BufferDescriptor {
                        label: Some(label),
                        size: 4 * n as u64,
                        usage,
                        mapped_at_creation: false,
                    }),
                }
            };
            let inb = mk(Some(&input), "in");
            let outb = mk(None, "out");
            let scan = GpuScan::new(d, &pass, n, &inb, &outb);
            let read = d.create_buffer(&wgpu::BufferDescriptor {
                label: None,
                size: 4 * n as u64,
                usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            });
            let mut enc = d.create_command_encoder(&Default::default());
            {
                let mut c = enc.begin_compute_pass(&Default::default());
                scan.record(&pass, &mut c);
            }
            enc.copy_buffer_to_buffer(&outb, 0, &read, 0, 4 * n as u64);
            ctx.queue.submit([enc.finish()]);
            read.slice(..).map_async(wgpu::MapMode::Read, |r| r.unwrap());
            d.poll(wgpu::PollType::wait_indefinitely()).unwrap();
            let got: Vec<u32> = bytemuck::cast_slice(&read.slice(..).get_mapped_range().unwrap()).to_vec();
            let mut want = vec![0u32; n as usize];
            grid_scan(&input, &mut want);
            assert_eq!(got, want, "n = {n}");
        }
    });
}

/// The whole grid sort (count, scan, scatter, cell sort, gathers) at awkward particle counts.
#[test]
fn grid_sort_matches_at_awkward_sizes() {
    gpu_test(|| {
        for n in [1usize, 255, 256, 257, 65_537] {
            let (p, state, inputs) = random_particles(n, n as u64, ono2007::SCHEME);
            let start = Start { scheme: ono2007::SCHEME, params: p, state: &state, inputs: &inputs, steps: 0 };
            let mut gpu = GpuEngine::new(device(), &start, 1, DEFAULT_WORKGROUP);
            let mut cpu = CpuEngine::new(&start);
            assert_step_matches(&mut gpu, &mut cpu, drive([0.0, -9.8], 0), &format!("n = {n}"));
        }
    });
}

/// llvmpipe on OpenGL (16 storage buffers per stage, no subgroups) runs the passes too; it gives
/// the CPU's bits on the paper case, so the test holds it to that.
#[test]
fn llvmpipe_gl_runs_and_matches_the_cpu() {
    if !common::gpu::has_gl() {
        // Without any adapter `common::gpu` has already said why the GPU tests skip.
        if common::gpu::adapter().is_some() {
            common::gpu::say("llvmpipe_gl_runs_and_matches_the_cpu skipped: wgpu sees no GL adapter");
        }
        return;
    }
    common::gpu::on_gpu_thread(|| {
        let gl = BackendChoice::Gpu { adapter: Some("gl".into()), profile: false, workgroup: DEFAULT_WORKGROUP };
        let (pg, sg) = run_paper(&gl, 150);
        let (pc, sc) = run_paper(&BackendChoice::Cpu, 150);
        assert_same_probes(&pg, &pc, "llvmpipe GL");
        assert_eq!(bits(&sg.pos), bits(&sc.pos));
        assert_eq!(bits(&sg.p), bits(&sc.p));
    });
}

/// The baffled tank and the dam break (baffles, fluid blocks, a non-paper tank) on the GPU give
/// the CPU's bits too, with δ-SPH (their scheme) and with the paper's.
#[test]
fn baffled_tank_and_dam_break_gpu_equals_cpu() {
    gpu_test(|| {
        let _ = device();
        // Each with its own scheme (δ-SPH) and with the paper's.
        let paper = ["scheme.kind=\"ono2007\"", "scheme.h_over_dx=1.3", "time.settling_damping=0"];
        for (file, text, extra) in [
            ("baffled-tank", include_str!("../cases/baffled-tank.toml"), &[][..]),
            ("dam-break", include_str!("../cases/dam-break.toml"), &[][..]),
            ("baffled-tank, ono2007", include_str!("../cases/baffled-tank.toml"), &paper[..]),
            ("dam-break, ono2007", include_str!("../cases/dam-break.toml"), &paper[..]),
        ] {
            let mut o = vec!["time.settling=0.02".to_string()];
            o.extend(extra.iter().map(|s| s.to_string()));
            let case = Case::from_text(file, text, &o).unwrap().case;
            let gpu = gpu_choice();
            let run = |choice: &BackendChoice| {
                let mut sim = Simulation::new(&case, choice).unwrap();
                let mut p = vec![];
                sim.compute_batch(100, &mut p).unwrap();
                (p, sim.snapshot().unwrap())
            };
            let (pg, sg) = run(&gpu);
            let (pc, sc) = run(&BackendChoice::Cpu);
            assert_same_probes(&pg, &pc, file);
            assert_eq!(bits(&sg.pos), bits(&sc.pos), "{file}: positions");
            assert_eq!(bits(&sg.p), bits(&sc.p), "{file}: pressures");
        }
    });
}

/// Blow-up detection: both backends stop at the same step, naming the same particle and fault.
/// A density band tighter than the flow (ρ/ρ0 ≤ 1.005) trips during settling; the literal scheme
/// (negative pressures kept) blows up on its own.
#[test]
fn both_backends_detect_the_same_blow_up() {
    gpu_test(|| {
        let _ = device();
        let gpu = gpu_choice();
        for overrides in [vec!["scheme.density_band=[0.0, 1.005]"], vec!["scheme.negative_pressure=\"keep\""]] {
            let case = common::paper(&overrides).case;
            let run = |choice: &BackendChoice| {
                let mut sim = Simulation::new(&case, choice).unwrap();
                let mut p = vec![];
                let mut err = None;
                while err.is_none() && sim.step < 1500 {
                    if let Err(e) = sim.compute_batch(100, &mut p) {
                        err = Some(e);
                    }
                }
                (err.expect("the run must blow up"), p.len())
            };
            let (eg, ng) = run(&gpu);
            let (ec, nc) = run(&BackendChoice::Cpu);
            assert_eq!(eg.step, ec.step, "{overrides:?}: step");
            assert_eq!(eg.fault.id(), ec.fault.id(), "{overrides:?}: particle");
            assert_eq!(
                std::mem::discriminant(&eg.fault),
                std::mem::discriminant(&ec.fault),
                "{overrides:?}: {:?} / {:?}",
                eg.fault,
                ec.fault
            );
            assert_eq!(ng, nc, "probes recorded up to the failure");
            assert_eq!(ng as u64, ec.step);
            eprintln!("{overrides:?}: {ec}");
        }
    });
}

/// A lost device (here destroyed on purpose, on a device of its own) gives an error, not a panic.
#[test]
fn a_lost_device_is_an_error_not_a_panic() {
    gpu_test(|| {
        let ctx = open(Some(adapter()), false, 64 << 20, false).expect("the adapter opens");
        let (p, state, inputs) = random_particles(500, 5, ono2007::SCHEME);
        let start = Start { scheme: ono2007::SCHEME, params: p, state: &state, inputs: &inputs, steps: 0 };
        let mut gpu = GpuEngine::new(ctx, &start, 4, DEFAULT_WORKGROUP);
        let mut out = vec![];
        gpu.compute_steps(&[vector(0.0, -9.8).into()], &mut out).unwrap();
        gpu.device().destroy();
        let e = gpu.compute_steps(&[vector(0.0, -9.8).into(), vector(0.0, -9.8).into()], &mut out).unwrap_err();
        assert_eq!(e.fault, sloshsph::faults::Fault::Device);
        assert!(e.detail.is_some());
        assert!(gpu.snapshot().is_err());
        let msg =
            sloshsph::simulation::StepError { step: 1, t: 0.001, fault: e.fault, acoustic_cfl: 1.0, detail: e.detail }
                .to_string();
        assert!(msg.contains("--backend cpu") && msg.contains("lost"), "{msg}");
    });
}
