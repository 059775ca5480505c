//! The GPU passes of the 3-D build against their CPU twins on a software adapter, bit for bit
//! (as tests/core/gpu_twin.rs does for the 2-D build, with the same shared tests): each dispatch of the
//! δ-SPH recording on random 3-D input, batches against op by op, and short runs of the 3-D
//! cases.

use sloshsph3d as lib;

use crate::common;

include!("twin.rs");

/// The lab cylinder and the extruded paper tank, coarse, for 60 steps of settling and shaking in
/// x and z: particle state and every probe value bit-identical on GPU and CPU.
#[test]
fn cylinder_and_box_short_runs_gpu_equal_cpu() {
    use lib::solver::Simulation;
    gpu_test(|| {
        let _ = device();
        let cases = [
            (include_str!("../../cases/cylinder-lab.toml"), "particles.spacing=0.05"),
            (include_str!("../../cases/paper-tank-3d.toml"), "particles.spacing=0.05"),
        ];
        for (text, dx) in cases {
            let o = [dx.to_string(), "time.settling=0.01".to_string(), "output.timeseries_interval=0.01".to_string()];
            let case = Case::from_text("case", text, &o).unwrap().case;
            let run = |choice: &BackendChoice| {
                let mut sim = Simulation::new(&case, choice).unwrap();
                let mut probes = vec![];
                sim.compute_batch(60, &mut probes).unwrap();
                (probes, sim.snapshot().unwrap())
            };
            let (pg, sg) = run(&gpu_choice());
            let (pc, sc) = run(&BackendChoice::Cpu);
            assert_same_probes(&pg, &pc, &case.name);
            assert!(pc.iter().all(|p| p.wall_force.len() == SUMS && p.gauges.len() >= 2));
            assert_eq!(bits(&sg.pos), bits(&sc.pos), "{}: positions", case.name);
            assert_eq!(bits(&sg.vel), bits(&sc.vel), "{}: velocities", case.name);
            assert_eq!(bits(&sg.rho), bits(&sc.rho), "{}: densities", case.name);
        }
    });
}
