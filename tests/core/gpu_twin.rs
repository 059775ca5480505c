//! The GPU passes against their CPU twins on a software adapter: bit for bit. They run on
//! lavapipe (Vulkan) where wgpu sees it, otherwise on llvmpipe (GL), and skip with one printed line
//! where wgpu sees no adapter at all (`tests/common/gpu.rs`; `.ci/run` installs lavapipe and sets
//! SLOSHSPH_REQUIRE_VULKAN=1, so CI runs them on Vulkan). Every wgpu call runs on the binary's
//! GPU thread (`common::gpu::on_gpu_thread`).

use sloshsph2d as lib;
use sloshsph2d::engine::gpu::pipelines::Pass;
use sloshsph2d::engine::gpu::scan::GpuScan;
use sloshsph2d::passes::grid_scan::grid_scan;
use sloshsph2d::schemes::ono2007;
use sloshsph2d::shared::dim::vector;
use sloshsph2d::solver::Simulation;

use crate::common;

include!("twin.rs");

type Run = (Vec<StepProbes>, sloshsph2d::engine::backend::ParticleSnapshot);

fn run_paper(choice: &BackendChoice, steps: usize) -> Run {
    run_case(common::paper(&["time.settling=0.3"]).case, choice, steps)
}

fn run_case(case: Case, choice: &BackendChoice, steps: usize) -> Run {
    let mut sim = Simulation::new(&case, choice).unwrap();
    let mut probes = vec![];
    sim.compute_batch(steps, &mut probes).unwrap();
    (probes, sim.backend.snapshot().unwrap())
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
        let text = include_str!("../../cases/paper-tank-delta-sph.toml");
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
        let pass = Pass::new(d, &sloshsph2d::passes::grid_scan::PASS, DEFAULT_WORKGROUP);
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
            let (p, state, inputs) = random_particles(n, n as u64, ono2007::SCHEME, 1);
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
            ("baffled-tank", include_str!("../../cases/baffled-tank.toml"), &[][..]),
            ("dam-break", include_str!("../../cases/dam-break.toml"), &[][..]),
            ("baffled-tank, ono2007", include_str!("../../cases/baffled-tank.toml"), &paper[..]),
            ("dam-break, ono2007", include_str!("../../cases/dam-break.toml"), &paper[..]),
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
        let (p, state, inputs) = random_particles(500, 5, ono2007::SCHEME, 1);
        let start = Start { scheme: ono2007::SCHEME, params: p, state: &state, inputs: &inputs, steps: 0 };
        let mut gpu = GpuEngine::new(ctx, &start, 4, DEFAULT_WORKGROUP);
        let mut out = vec![];
        gpu.compute_steps(&[vector(0.0, -9.8).into()], &mut out).unwrap();
        gpu.device().destroy();
        let e = gpu.compute_steps(&[vector(0.0, -9.8).into(), vector(0.0, -9.8).into()], &mut out).unwrap_err();
        assert_eq!(e.fault, sloshsph_facade::Fault::Device);
        assert!(e.detail.is_some());
        assert!(gpu.snapshot().is_err());
        let msg = sloshsph_facade::StepError { step: 1, t: 0.001, fault: e.fault, acoustic_cfl: 1.0, detail: e.detail }
            .to_string();
        assert!(msg.contains("--backend cpu") && msg.contains("lost"), "{msg}");
    });
}
