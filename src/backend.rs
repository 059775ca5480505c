//! What the run driver asks of a backend: batches of steps, per-step probes, snapshots.
//! The CPU solver and the GPU solver both implement it.

use crate::cpu::{CpuSolver, Fault, StepProbes};

/// Particle state by id at the last computed step: positions, velocities (vₙ), densities,
/// pressures, kinds.
#[derive(Clone, Debug, PartialEq)]
pub struct ParticleSnapshot {
    pub pos: Vec<[f32; 2]>,
    pub vel: Vec<[f32; 2]>,
    pub rho: Vec<f32>,
    pub p: Vec<f32>,
    pub kind: Vec<u32>,
}

/// The state at a step boundary (every computed step advanced), by id: what a checkpoint holds.
#[derive(Clone, Debug, PartialEq)]
pub struct BoundaryState {
    pub pos: Vec<[f32; 2]>,
    /// v_{n−½}, the leap-frog half-step velocity
    pub vel: Vec<[f32; 2]>,
    /// vₙ predicted for the viscous terms
    pub vpred: Vec<[f32; 2]>,
    pub kind: Vec<u32>,
}

/// A step of a batch that stopped the run: its index in the batch, why, and for a device fault
/// what the device said.
#[derive(Clone, Debug, PartialEq)]
pub struct BatchFailure {
    pub index: usize,
    pub fault: Fault,
    pub detail: Option<String>,
}

pub trait Backend {
    /// One line saying what runs: backend, device or threads.
    fn describe(&self) -> String;

    /// For each body force: advance the previous step (if one was computed), then compute the
    /// step and its probes, appended to `out`. The last step is left computed, not advanced, so
    /// that `snapshot` reads its state. On failure `out` holds the steps before it.
    fn compute_steps(&mut self, bodies: &[[f32; 2]], out: &mut Vec<StepProbes>) -> Result<(), BatchFailure>;

    /// The state of the last computed step, by id (Err: the device failed).
    fn snapshot(&mut self) -> Result<ParticleSnapshot, String>;

    /// Advances the last computed step if it is not yet: the state then sits at a step boundary.
    fn advance_pending(&mut self) -> Result<(), String>;

    /// The state at a step boundary (call `advance_pending` first), by id.
    fn boundary_state(&mut self) -> Result<BoundaryState, String>;

    /// Per-pass seconds per step, when the backend was asked to profile.
    fn profile(&self) -> Option<Vec<(String, f64)>> {
        None
    }
}

/// The CPU backend: `CpuSolver` with the watched wall particles.
pub struct CpuBackend {
    pub solver: CpuSolver,
    pub watched: Vec<u32>,
    pub threads: usize,
    /// The last computed step is not advanced yet.
    pending: bool,
}

impl CpuBackend {
    pub fn new(solver: CpuSolver, watched: Vec<u32>) -> Self {
        CpuBackend { solver, watched, threads: rayon::current_num_threads(), pending: false }
    }
}

impl Backend for CpuBackend {
    fn describe(&self) -> String {
        format!("cpu ({} threads)", self.threads)
    }

    fn compute_steps(&mut self, bodies: &[[f32; 2]], out: &mut Vec<StepProbes>) -> Result<(), BatchFailure> {
        for (index, &body) in bodies.iter().enumerate() {
            self.advance_pending().expect("the CPU backend cannot fail to advance");
            self.solver.compute(body).map_err(|fault| BatchFailure { index, fault, detail: None })?;
            self.pending = true;
            let mut p = StepProbes { wall_pressure: vec![], column_top: vec![], kinetic_energy: 0.0 };
            self.solver.probe(&self.watched, &mut p);
            out.push(p);
        }
        Ok(())
    }

    fn advance_pending(&mut self) -> Result<(), String> {
        if self.pending {
            self.solver.advance();
            self.pending = false;
        }
        Ok(())
    }

    fn boundary_state(&mut self) -> Result<BoundaryState, String> {
        let s = &self.solver;
        Ok(BoundaryState {
            pos: s.by_id(&s.state.pos),
            vel: s.by_id(&s.state.vel),
            vpred: s.by_id(&s.state.vpred),
            kind: s.by_id(&s.state.kind),
        })
    }

    fn profile(&self) -> Option<Vec<(String, f64)>> {
        let (sum, steps) = self.solver.timers.as_ref()?;
        let steps = (*steps).max(1) as f64;
        Some(crate::gpu::PASS_NAMES.iter().zip(sum).map(|(n, s)| (n.to_string(), s / steps)).collect())
    }

    fn snapshot(&mut self) -> Result<ParticleSnapshot, String> {
        let s = &self.solver;
        let st = &s.state;
        Ok(ParticleSnapshot {
            pos: s.by_id(&st.pos),
            vel: s.by_id(&st.vpred),
            rho: s.by_id(&st.rho),
            p: s.by_id(&st.stress.iter().map(|x| x[3]).collect::<Vec<_>>()),
            kind: s.by_id(&st.kind),
        })
    }
}
