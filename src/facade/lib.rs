//! The dimension-free facade between the application (`src/app`, built once) and the two builds
//! of the solver core (`src/core`, built as `sloshsph2d` and `sloshsph3d`).
//!
//! The application asks a core (`SolverCore`, one per dimension) to set a case up and to start a
//! `Solver` on a backend; everything that crosses is plain data: per-step probe values, particle
//! snapshots with three components per vector, and the checkpointed particle state as bytes.
//! Nothing here depends on the dimension except through `Layout::dim`.

pub mod fault;
pub mod probes;
pub mod wall_loads;

pub use fault::{Fault, StepError};
pub use probes::StepProbes;

use sloshsph_case::{Case, SchemeKind};

/// The particle kinds, as the snapshots and the state carry them.
pub const KIND_FLUID: u32 = 0;
pub const KIND_WALL: u32 = 1;

/// Steps per GPU submission (the GPU's probe buffers hold this many steps).
pub const BATCH_STEPS: usize = 128;

/// Default workgroup size of the GPU particle passes: 256 was the fastest of 32, 64, 128 and 256
/// on lavapipe (docs/performance.md); not yet measured on a hardware GPU.
pub const DEFAULT_WORKGROUP: u32 = 256;

/// Which backend to run on (docs/design.md, "Backends").
#[derive(Clone, Debug, PartialEq)]
pub enum BackendChoice {
    /// A hardware GPU when wgpu sees one, otherwise the CPU.
    Auto {
        adapter: Option<String>,
    },
    /// wgpu, software adapters accepted.
    Gpu {
        adapter: Option<String>,
        profile: bool,
        workgroup: u32,
    },
    Cpu,
}

/// What a case sets up, known before a step is run: particle counts, the watched wall
/// particles, the grid and the particle mass.
#[derive(Clone, Debug, PartialEq)]
pub struct Layout {
    /// 2 or 3.
    pub dim: usize,
    pub n_fluid: usize,
    pub n_wall: usize,
    /// Watched inner-layer wall particles: left wall, right wall, roof (in this order in every
    /// per-step wall-pressure vector).
    pub n_left: usize,
    pub n_right: usize,
    pub n_roof: usize,
    /// The height y of each watched particle of the left, then the right wall, m.
    pub wall_y: Vec<f64>,
    /// Cells of the neighbour grid along x, y, z (z = 1 in 2-D), and the cell size, m.
    pub grid_cells: [u32; 3],
    pub grid_cell: f64,
    /// Mass of one particle: kg per metre of width in 2-D, kg in 3-D.
    pub particle_mass: f64,
}

impl Layout {
    pub fn particles(&self) -> usize {
        self.n_fluid + self.n_wall
    }

    /// Total fluid mass: kg/m in 2-D, kg in 3-D.
    pub fn fluid_mass(&self) -> f64 {
        self.n_fluid as f64 * self.particle_mass
    }

    /// Every watched wall particle (left, right, roof).
    pub fn watched(&self) -> usize {
        self.n_left + self.n_right + self.n_roof
    }
}

/// Particle state by id at the last computed step; vectors as (x, y, z), z = 0 in 2-D.
#[derive(Clone, Debug, PartialEq)]
pub struct Snapshot {
    pub dim: usize,
    pub pos: Vec<[f32; 3]>,
    /// The velocity vₙ of the computed step.
    pub vel: Vec<[f32; 3]>,
    pub rho: Vec<f32>,
    pub p: Vec<f32>,
    pub kind: Vec<u32>,
}

/// The step state a checkpoint holds, as the core encodes it: every checkpointed field of the
/// scheme in declared order, each a little-endian array by particle id.
#[derive(Clone, Debug, PartialEq)]
pub struct StateBytes {
    pub particles: u64,
    pub bytes: Vec<u8>,
}

/// What one pass of a scheme's step costs at the least, for the profile: its dispatches a step and
/// the bytes it must move a particle if every array it binds is streamed once (each read-only
/// array read once, each written array written once; neighbour reads assumed to hit the cache).
#[derive(Clone, Debug, PartialEq)]
pub struct PassCost {
    pub name: &'static str,
    pub dispatches: u32,
    pub bytes_per_particle: f64,
}

/// A checkpoint to start from: its state and the steps done.
#[derive(Clone, Copy, Debug)]
pub struct Restore<'a> {
    pub state: &'a StateBytes,
    pub step: u64,
}

/// The steps whose probes a run reads: the output steps (multiples of `every`, and the run's
/// last step `end`, whose state at time.end is its last row) and the `half` steps on each side
/// of them that their time windows average. The CPU backend computes the probes of these steps
/// only (the probes are about a tenth of a small tank's step); the other steps' probes are left
/// empty. The GPU computes every step's (one dispatch list per batch).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ProbeSteps {
    pub every: u64,
    pub half: u64,
    pub end: Option<u64>,
}

impl ProbeSteps {
    /// Every step (tests and diagnostics read them all).
    pub const ALL: ProbeSteps = ProbeSteps { every: 1, half: 0, end: None };

    /// The steps a run of `case` reads: every `output.timeseries_interval` and its last step,
    /// ± `output.time_window`.
    pub fn of_run(case: &Case) -> Self {
        let r = sloshsph_case::Resolved::of(case);
        ProbeSteps { every: r.output_every, half: case.output.time_window as u64, end: Some(r.steps) }
    }

    /// Whether step `step`'s probes are read.
    pub fn wants(&self, step: u64) -> bool {
        let every = self.every.max(1);
        let r = step % every;
        let near_end = self.end.is_some_and(|end| step <= end && step + self.half >= end);
        r <= self.half || every - r <= self.half || near_end
    }

    /// Whether step `step` has an output row: a multiple of `every`, or the last step.
    pub fn is_output(&self, step: u64) -> bool {
        step.is_multiple_of(self.every.max(1)) || self.end == Some(step)
    }
}

/// A case running on a backend, stepped in batches.
pub trait Solver {
    /// One line saying what runs: the backend and its device or threads.
    fn describe(&self) -> String;

    /// Whether this is the CPU backend (its batches are sized by the particle count).
    fn is_cpu(&self) -> bool;

    /// Why `auto` chose what it chose (None for an explicit choice).
    fn note(&self) -> Option<String>;

    fn layout(&self) -> &Layout;

    /// Steps computed so far (the last computed step is `step() − 1`).
    fn step(&self) -> u64;

    /// The body force along x of step k, m/s² (the time series' `a_x`).
    fn body_x(&self, step: u64) -> f64;

    /// Computes the next `n` steps, appending their probes; on failure `out` holds the steps
    /// before the one that failed, and `step()` is that step.
    fn compute_batch(&mut self, n: usize, out: &mut Vec<StepProbes>) -> Result<(), StepError>;

    /// The steps whose probes are read from now on (`ProbeSteps::ALL` until set).
    fn set_probe_steps(&mut self, steps: ProbeSteps);

    /// The state of the last computed step, by id.
    fn snapshot(&mut self) -> Result<Snapshot, String>;

    /// The step state at the boundary after the last computed step (advancing it first).
    fn state(&mut self) -> Result<StateBytes, String>;

    /// Starts timing the passes (the CPU's wall clock; the GPU's timestamp queries when the
    /// backend was opened to profile).
    fn profile_on(&mut self);

    /// Seconds per step of each pass, when profiling.
    fn profile(&self) -> Option<Vec<(String, f64)>>;

    /// The GPU memory the run holds, bytes (None on the CPU).
    fn gpu_memory_bytes(&self) -> Option<u64>;
}

/// The solver core of one dimension: what the application asks of `sloshsph2d` or
/// `sloshsph3d` (`sloshsph::cores` picks one by the case's tank shape).
pub trait SolverCore: Sync {
    /// 2 or 3.
    fn dim(&self) -> usize;

    /// Starts the case on a backend, from its initial particles or a checkpoint.
    fn open(
        &self,
        case: &Case,
        choice: &BackendChoice,
        restore: Option<Restore<'_>>,
    ) -> Result<Box<dyn Solver>, String>;

    /// The particles the case sets up, without starting an engine.
    fn layout(&self, case: &Case) -> Layout;

    /// Whether a checkpoint's state fits the case: its length, the kinds by id, finite values.
    fn check_state(&self, case: &Case, state: &StateBytes) -> Result<(), String>;

    /// Bytes per particle of the step state of a scheme (the checkpoint's records).
    fn state_bytes_per_particle(&self, kind: SchemeKind) -> usize;

    /// The GPU memory a run of the case holds, bytes.
    fn gpu_memory_bytes(&self, case: &Case) -> u64;

    /// Opens a GPU adapter (by name, or the best one) with the limits the case needs: one line
    /// saying whether they hold.
    fn check_gpu(&self, case: &Case, adapter: Option<&str>) -> Result<String, String>;

    /// Mean neighbours per particle (self included) on the case's initial lattice.
    fn mean_neighbours(&self, case: &Case) -> f64;

    /// The passes of the case's scheme in step order with what each must move (the profile's
    /// rows).
    fn pass_costs(&self, case: &Case) -> Vec<PassCost>;

    /// One line per adapter wgpu sees.
    fn adapters(&self) -> Vec<String>;
}
