//! The GPU passes against their CPU twins on a software adapter: bit for bit. They run on
//! lavapipe (Vulkan) where wgpu sees it, otherwise on llvmpipe (GL), and skip with one printed line
//! where wgpu sees no adapter at all (`tests/common/gpu.rs`; `.ci/run` installs lavapipe and sets
//! SLOSHSPH_REQUIRE_VULKAN=1, so CI runs them on Vulkan). Every wgpu call runs on the binary's
//! GPU thread (`common::gpu::on_gpu_thread`).

use sloshsph::backend::{Backend, CpuBackend};
use sloshsph::case::Case;
use sloshsph::cpu::{CpuMode, CpuSolver, StepProbes, grid_scan};
use sloshsph::gpu::context::{GpuContext, open};
use sloshsph::gpu::pipelines::scan_pass;
use sloshsph::gpu::scan::GpuScan;
use sloshsph::gpu::{DEFAULT_WORKGROUP, GpuSolver, PassArrays};
use sloshsph::params::{GridGeometry, KIND_FLUID, KIND_WALL, SimParams};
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

/// Parameters, positions, velocities, kinds and watched ids of a random particle set.
type Particles = (SimParams, Vec<[f32; 2]>, Vec<[f32; 2]>, Vec<u32>, Vec<u32>);

/// `n` particles at random in a box with random velocities, every fifth one a wall particle.
fn random_particles(n: usize, seed: u64) -> Particles {
    let case = common::paper(&[]).case;
    let dx = 0.02f32;
    // Side so that the mean spacing is about dx.
    let side = (n as f32).sqrt() * dx;
    let mut r = Lcg(seed);
    let pos: Vec<[f32; 2]> = (0..n).map(|_| [0.1 + side * r.next(), 0.1 + side * r.next()]).collect();
    let kind: Vec<u32> = (0..n).map(|i| if i % 5 == 4 { KIND_WALL } else { KIND_FLUID }).collect();
    let vel: Vec<[f32; 2]> =
        (0..n).map(|i| if kind[i] == KIND_WALL { [0.0, 0.0] } else { [r.next() - 0.5, r.next() - 0.5] }).collect();
    let grid = GridGeometry::covering([0.0, 0.0], [side as f64 + 0.3, side as f64 + 0.3], 2.0 * case.h());
    let mut p = SimParams::new(&case, &grid, n);
    let watched: Vec<u32> = (0..n as u32).filter(|i| i % 5 == 4).take(40).collect();
    p.n_watched = watched.len() as u32;
    p.n_columns = 9;
    p.inv_column_width = 9.0 / side;
    // Random overlaps give huge pressures: a small step keeps every particle in the box.
    p.dt = 1e-6;
    // Random overlaps give densities far outside any physical band: no blow-up detection here.
    p.density_min = 0.0;
    p.density_max = f32::MAX;
    // Keep the negative pressures: exercise both branches of the EOS.
    p.clamp_negative = 0;
    (p, pos, vel, kind, watched)
}

fn cpu_arrays(s: &CpuSolver) -> PassArrays {
    let st = &s.state;
    PassArrays {
        pos: st.pos.clone(),
        vel: st.vel.clone(),
        vpred: st.vpred.clone(),
        kind: st.kind.clone(),
        id: st.id.clone(),
        cell: st.cell.clone(),
        cell_count: st.cell_count.clone(),
        cell_start: st.cell_start.clone(),
        sorted: st.sorted.clone(),
        index_of_id: st.index_of_id.clone(),
        rho_sum: st.rho_sum.clone(),
        rho: st.rho.clone(),
        stress: st.stress.clone(),
        acc: st.acc.clone(),
        energy_partials: sloshsph::cpu::probes::kinetic_energy_partials(&st.vpred, &st.kind).to_vec(),
    }
}

fn bits<T: bytemuck::Pod>(v: &[T]) -> Vec<u32> {
    bytemuck::cast_slice::<T, u32>(v).to_vec()
}

/// Compares every array, naming the first pass whose output differs.
fn assert_same(gpu: &PassArrays, cpu: &PassArrays, when: &str) {
    let checks: [(&str, Vec<u32>, Vec<u32>); 15] = [
        ("grid_count (cell)", bits(&gpu.cell), bits(&cpu.cell)),
        ("grid_count (histogram)", bits(&gpu.cell_count), bits(&cpu.cell_count)),
        ("grid_scan", bits(&gpu.cell_start), bits(&cpu.cell_start)),
        ("grid_scatter + cell_sort", bits(&gpu.sorted), bits(&cpu.sorted)),
        ("reorder (id)", bits(&gpu.id), bits(&cpu.id)),
        ("reorder (kind)", bits(&gpu.kind), bits(&cpu.kind)),
        ("reorder (index_of_id)", bits(&gpu.index_of_id), bits(&cpu.index_of_id)),
        ("reorder / leapfrog (pos)", bits(&gpu.pos), bits(&cpu.pos)),
        ("reorder / leapfrog (vel)", bits(&gpu.vel), bits(&cpu.vel)),
        ("reorder / leapfrog (vpred)", bits(&gpu.vpred), bits(&cpu.vpred)),
        ("density", bits(&gpu.rho_sum), bits(&cpu.rho_sum)),
        ("surface_eos_strain (rho)", bits(&gpu.rho), bits(&cpu.rho)),
        ("surface_eos_strain (stress)", bits(&gpu.stress), bits(&cpu.stress)),
        ("force", bits(&gpu.acc), bits(&cpu.acc)),
        ("probes (energy partial sums)", bits(&gpu.energy_partials), bits(&cpu.energy_partials)),
    ];
    for (pass, g, c) in checks {
        assert_eq!(g.len(), c.len(), "{when}: {pass}: lengths");
        if let Some(k) = g.iter().zip(&c).position(|(a, b)| a != b) {
            panic!("{when}: {pass} differs first at element {k} of {}: gpu {:#x} cpu {:#x}", g.len(), g[k], c[k]);
        }
    }
}

fn assert_same_probes(g: &[StepProbes], c: &[StepProbes], when: &str) {
    assert_eq!(g.len(), c.len());
    for (k, (a, b)) in g.iter().zip(c).enumerate() {
        assert_eq!(bits(&a.wall_pressure), bits(&b.wall_pressure), "{when}: probes (walls), step {k}");
        assert_eq!(bits(&a.column_top), bits(&b.column_top), "{when}: probes (columns), step {k}");
        assert_eq!(a.kinetic_energy.to_bits(), b.kinetic_energy.to_bits(), "{when}: probes (energy), step {k}");
    }
}

/// Every pass on random input, one step and then four more (leap-frog included).
#[test]
fn each_pass_matches_its_cpu_twin_on_random_input() {
    gpu_test(|| {
        // Two particle counts, and two workgroup sizes: the results must not depend on either.
        for (n, seed, wg) in [(3000usize, 1u64, DEFAULT_WORKGROUP), (777, 2, 64)] {
            let (p, pos, vel, kind, watched) = random_particles(n, seed);
            let mut gpu = GpuSolver::new(device(), p, &pos, &vel, &kind, &watched, 8, wg);
            // The twins as written (the CPU backend's listed formulation is checked against them in
            // tests/determinism.rs).
            let mut twin = CpuSolver::new(p, pos.clone(), vel.clone(), kind.clone());
            twin.mode = CpuMode::Twin;
            let mut cpu = CpuBackend::new(twin, watched.clone());
            let bodies = [[0.3f32, -9.8f32]];
            let (mut pg, mut pc) = (vec![], vec![]);
            gpu.compute_steps(&bodies, &mut pg).unwrap();
            cpu.compute_steps(&bodies, &mut pc).unwrap();
            assert_same(&gpu.pass_arrays(), &cpu_arrays(&cpu.solver), &format!("n = {n}, first step"));
            assert_same_probes(&pg, &pc, "first step");
            let bodies = [[0.1f32, -9.8f32], [-0.2, -9.8], [0.0, -9.8], [0.4, -9.8]];
            gpu.compute_steps(&bodies, &mut pg).unwrap();
            cpu.compute_steps(&bodies, &mut pc).unwrap();
            assert_same(&gpu.pass_arrays(), &cpu_arrays(&cpu.solver), &format!("n = {n}, after 5 steps"));
            assert_same_probes(&pg, &pc, "5 steps");
        }
    });
}

fn run_paper(choice: &BackendChoice, steps: usize) -> (Vec<StepProbes>, sloshsph::backend::ParticleSnapshot) {
    let case: Case = common::paper(&["time.settling=0.3"]).case;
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

/// The multi-level scan at lengths around the block size and beyond two levels.
#[test]
fn scan_matches_at_awkward_sizes() {
    gpu_test(|| {
        let ctx = device();
        let d = &ctx.device;
        let pass = scan_pass(d);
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
            // The twin scans n − 1 counts into n starts (its last entry is the total).
            let mut want = vec![0u32; n as usize];
            grid_scan(&input[..n as usize - 1], &mut want);
            assert_eq!(got, want, "n = {n}");
        }
    });
}

/// The whole grid sort (count, scan, scatter, cell sort, reorder) at awkward particle counts.
#[test]
fn grid_sort_matches_at_awkward_sizes() {
    gpu_test(|| {
        for n in [1usize, 255, 256, 257, 65_537] {
            let (p, pos, vel, kind, watched) = random_particles(n, n as u64);
            let mut gpu = GpuSolver::new(device(), p, &pos, &vel, &kind, &watched, 1, DEFAULT_WORKGROUP);
            let mut cpu = CpuBackend::new(CpuSolver::new(p, pos.clone(), vel.clone(), kind.clone()), watched.clone());
            let (mut a, mut b) = (vec![], vec![]);
            gpu.compute_steps(&[[0.0, -9.8]], &mut a).unwrap();
            cpu.compute_steps(&[[0.0, -9.8]], &mut b).unwrap();
            assert_same(&gpu.pass_arrays(), &cpu_arrays(&cpu.solver), &format!("n = {n}"));
        }
    });
}

/// llvmpipe on OpenGL (16 storage buffers per stage, no subgroups) runs the passes too; it gives
/// the CPU's bits on the paper case, so the test holds it to that. Skipped where wgpu sees no GL
/// adapter.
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
/// the CPU's bits too.
#[test]
fn baffled_tank_and_dam_break_gpu_equals_cpu() {
    gpu_test(|| {
        let _ = device();
        for (file, text) in [
            ("baffled-tank", include_str!("../cases/baffled-tank.toml")),
            ("dam-break", include_str!("../cases/dam-break.toml")),
        ] {
            let case = Case::from_text(file, text, &["time.settling=0.02".into()]).unwrap().case;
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
        let ctx = open(Some(adapter()), false, 64 << 20, false).expect("the adapter opens a second device");
        let (p, pos, vel, kind, watched) = random_particles(500, 5);
        let mut gpu = GpuSolver::new(ctx, p, &pos, &vel, &kind, &watched, 4, DEFAULT_WORKGROUP);
        let mut out = vec![];
        gpu.compute_steps(&[[0.0, -9.8]], &mut out).unwrap();
        gpu.device().destroy();
        let e = gpu.compute_steps(&[[0.0, -9.8], [0.0, -9.8]], &mut out).unwrap_err();
        assert_eq!(e.fault, sloshsph::cpu::Fault::Device);
        assert!(e.detail.is_some());
        assert!(gpu.snapshot().is_err());
        let msg =
            sloshsph::simulation::StepError { step: 1, t: 0.001, fault: e.fault, acoustic_cfl: 1.0, detail: e.detail }
                .to_string();
        assert!(msg.contains("--backend cpu") && msg.contains("lost"), "{msg}");
    });
}
