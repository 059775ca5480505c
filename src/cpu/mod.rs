//! The CPU backend: one Rust twin per GPU pass (same name, inputs, outputs, loop order and
//! arithmetic order), run in the order of DESIGN.md §3 over structure-of-arrays state that is
//! reordered into cell order every step. Parallel over particles with rayon; every value a
//! particle gets depends only on its neighbours in a fixed order, so the result does not depend
//! on the thread count.

pub mod cell_sort;
pub mod density;
pub mod faults;
pub mod force;
pub mod grid_count;
pub mod grid_scan;
pub mod grid_scatter;
pub mod leapfrog;
pub mod listed;
pub mod neighbours;
pub mod probes;
pub mod reorder;
pub mod surface_eos_strain;

pub use cell_sort::cell_sort;
pub use density::density;
pub use faults::Fault;
pub use force::force;
pub use grid_count::{OutsideGrid, grid_count};
pub use grid_scan::grid_scan;
pub use grid_scatter::grid_scatter;
pub use leapfrog::leapfrog;
pub use probes::{StepProbes, probes};
pub use reorder::reorder;
pub use surface_eos_strain::surface_eos_strain;

use crate::params::SimParams;

/// Particle state and per-step work arrays, all allocated once.
#[derive(Clone, Debug)]
pub struct CpuState {
    // State carried from step to step, in cell order.
    pub pos: Vec<[f32; 2]>,
    /// v_{n−½} (leap-frog half-step velocity)
    pub vel: Vec<[f32; 2]>,
    /// vₙ predicted for the viscous terms
    pub vpred: Vec<[f32; 2]>,
    pub kind: Vec<u32>,
    pub id: Vec<u32>,
    // Derived each step.
    pub cell: Vec<u32>,
    pub cell_count: Vec<u32>,
    pub cell_start: Vec<u32>,
    pub cursor: Vec<u32>,
    pub sorted: Vec<u32>,
    pub index_of_id: Vec<u32>,
    pub rho_sum: Vec<f32>,
    pub rho: Vec<f32>,
    /// (σxx, σyy, σxy, p)
    pub stress: Vec<[f32; 4]>,
    pub acc: Vec<[f32; 2]>,
    /// Neighbour lists and m/ρ of the listed formulation.
    pub lists: listed::NeighbourLists,
    pub vol: Vec<f32>,
    // Scratch for reorder.
    scratch2: Vec<[f32; 2]>,
    scratch1: Vec<u32>,
}

/// How the three neighbour passes run on the CPU.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CpuMode {
    /// The twins as written: each pass walks the grid (the reference the shaders mirror).
    Twin,
    /// One grid walk per step that keeps neighbour lists (`listed`); same bits, faster.
    Listed,
}

/// The CPU solver: state plus parameters, stepping in the pass order of the GPU.
#[derive(Clone, Debug)]
pub struct CpuSolver {
    pub params: SimParams,
    pub state: CpuState,
    pub mode: CpuMode,
    /// Seconds spent per pass (names of `gpu::PASS_NAMES`) and steps timed, when profiling.
    pub timers: Option<(Vec<f64>, u64)>,
    /// True until the first leap-frog step (which kicks by dt/2).
    pub first_step: bool,
}

impl CpuSolver {
    /// Particles in id order (`pos[i]` is particle i).
    pub fn new(params: SimParams, pos: Vec<[f32; 2]>, vel: Vec<[f32; 2]>, kind: Vec<u32>) -> Self {
        let n = pos.len();
        assert_eq!(vel.len(), n);
        assert_eq!(kind.len(), n);
        let nc = params.grid().n_cells();
        let state = CpuState {
            vpred: vel.clone(),
            pos,
            vel,
            kind,
            id: (0..n as u32).collect(),
            cell: vec![0; n],
            cell_count: vec![0; nc],
            cell_start: vec![0; nc + 1],
            cursor: vec![0; nc],
            sorted: vec![0; n],
            index_of_id: (0..n as u32).collect(),
            rho_sum: vec![0.0; n],
            rho: vec![0.0; n],
            stress: vec![[0.0; 4]; n],
            acc: vec![[0.0; 2]; n],
            lists: listed::NeighbourLists::default(),
            vol: vec![0.0; n],
            scratch2: vec![[0.0; 2]; n],
            scratch1: vec![0; n],
        };
        CpuSolver { params, state, mode: CpuMode::Listed, timers: None, first_step: true }
    }

    /// Bins, sorts and reorders the particles, then computes densities, stresses and
    /// accelerations at the current positions, with body force `body` (m/s²).
    pub fn compute(&mut self, body: [f32; 2]) -> Result<(), Fault> {
        let p = &self.params;
        let s = &mut self.state;
        let mut clock = PassClock::start(self.timers.is_some());
        grid_count(p, &s.pos, &s.id, &mut s.cell, &mut s.cell_count).map_err(|e| Fault::OutsideGrid {
            id: e.id,
            x: e.x,
            y: e.y,
        })?;
        clock.lap(1);
        grid_scan(&s.cell_count, &mut s.cell_start);
        clock.lap(2);
        grid_scatter(&s.cell, &s.cell_start, &mut s.cursor, &mut s.sorted);
        clock.lap(3);
        cell_sort(&s.cell_start, &s.id, &mut s.sorted);
        clock.lap(4);
        for arr in [&mut s.pos, &mut s.vel, &mut s.vpred] {
            reorder(&s.sorted, arr, &mut s.scratch2);
            std::mem::swap(arr, &mut s.scratch2);
        }
        for arr in [&mut s.kind, &mut s.id] {
            reorder(&s.sorted, arr, &mut s.scratch1);
            std::mem::swap(arr, &mut s.scratch1);
        }
        for (k, &i) in s.id.iter().enumerate() {
            s.index_of_id[i as usize] = k as u32;
        }
        clock.lap(5);
        match self.mode {
            CpuMode::Twin => {
                density(p, &s.cell_start, &s.pos, &mut s.rho_sum);
                clock.lap(6);
                surface_eos_strain(p, &s.cell_start, &s.pos, &s.vpred, &s.rho_sum, &mut s.rho, &mut s.stress);
                clock.lap(7);
                force(p, &s.cell_start, &s.pos, &s.vpred, &s.kind, &s.rho, &s.stress, body, &mut s.acc);
                clock.lap(8);
            }
            CpuMode::Listed => {
                listed::density_listed(p, &s.cell_start, &s.pos, &mut s.lists, &mut s.rho_sum);
                listed::volumes(p, &s.rho_sum, &mut s.vol);
                clock.lap(6);
                listed::surface_eos_strain_listed(
                    p,
                    &s.lists,
                    &s.pos,
                    &s.vpred,
                    &s.rho_sum,
                    &s.vol,
                    &mut s.rho,
                    &mut s.stress,
                );
                clock.lap(7);
                listed::force_listed(p, &s.lists, &s.pos, &s.vpred, &s.kind, &s.rho, &s.stress, body, &mut s.acc);
                clock.lap(8);
            }
        }
        clock.add_to(&mut self.timers);
        // The checks of the shaders, in their order: density band, then accelerations.
        if let Some(f) = faults::density_fault(p, &s.id, &s.rho) {
            return Err(f);
        }
        if let Some(f) = faults::acceleration_fault(&s.id, &s.kind, &s.acc) {
            return Err(f);
        }
        Ok(())
    }

    /// The probes of the state last computed.
    pub fn probe(&mut self, watched: &[u32], out: &mut StepProbes) {
        let mut clock = PassClock::start(self.timers.is_some());
        let s = &self.state;
        probes(
            &self.params,
            watched,
            &s.cell_start,
            &s.index_of_id,
            &s.pos,
            &s.vpred,
            &s.kind,
            &s.id,
            &s.rho,
            &s.stress,
            out,
        );
        clock.lap(9);
        clock.add_to(&mut self.timers);
    }

    /// Advances positions and velocities by one leap-frog step with the accelerations last computed.
    pub fn advance(&mut self) {
        let mut clock = PassClock::start(self.timers.is_some());
        let s = &mut self.state;
        leapfrog(&self.params, self.first_step, &s.kind, &s.acc, &mut s.pos, &mut s.vel, &mut s.vpred);
        self.first_step = false;
        clock.lap(0);
        clock.add_to(&mut self.timers);
    }

    /// A copy of one per-particle array in id order.
    pub fn by_id<T: Copy + Default>(&self, arr: &[T]) -> Vec<T> {
        let mut out = vec![T::default(); arr.len()];
        for (k, &i) in self.state.id.iter().enumerate() {
            out[i as usize] = arr[k];
        }
        out
    }
}

/// Wall-clock time per pass, indexed like `gpu::PASS_NAMES` (when profiling).
struct PassClock {
    last: Option<std::time::Instant>,
    laps: [f64; 10],
}

impl PassClock {
    fn start(on: bool) -> Self {
        PassClock { last: on.then(std::time::Instant::now), laps: [0.0; 10] }
    }

    fn lap(&mut self, pass: usize) {
        if let Some(t) = self.last {
            let now = std::time::Instant::now();
            self.laps[pass] += (now - t).as_secs_f64();
            self.last = Some(now);
        }
    }

    fn add_to(&self, timers: &mut Option<(Vec<f64>, u64)>) {
        if let Some((sum, steps)) = timers {
            for (s, l) in sum.iter_mut().zip(self.laps) {
                *s += l;
            }
            if self.laps[1] > 0.0 {
                *steps += 1;
            }
        }
    }
}
