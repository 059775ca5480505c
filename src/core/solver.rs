//! A case set up on a backend and stepped in batches: this dimension's `Solver` and
//! `SolverCore` of the facade (`sloshsph_facade`), through which the application runs it.

use crate::engine::backend::{Backend, ParticleSnapshot};
use crate::engine::cpu::CpuEngine;
use crate::engine::gpu::{self, GpuEngine};
use crate::engine::{ProbeInputs, Start};
use crate::fields::StepState;
use crate::schemes::Scheme;
use crate::setup::Setup;
use crate::shaders::names;
use crate::shared::dim::{DIM, Vector, components, vector3};
use crate::shared::neighbours::{GridFeed, Neighbours};
use crate::shared::params::{Drive, KIND_FLUID, KIND_WALL, ProbeLayout, SimParams};
use sloshsph_case::excitation::{Forcing, gravity};
use sloshsph_case::{Case, Resolved, SchemeKind};
use sloshsph_facade::{
    BATCH_STEPS, BackendChoice, DEFAULT_WORKGROUP, Layout, PassCost, ProbeSteps, Restore, Snapshot, Solver, SolverCore,
    StateBytes, StepError, StepProbes,
};

/// A case on an engine.
pub struct Simulation {
    pub case: Case,
    pub resolved: Resolved,
    pub params: SimParams,
    pub layout: Layout,
    pub backend: Box<dyn Backend>,
    /// Why `auto` chose what it chose (None for an explicit choice).
    pub backend_note: Option<String>,
    /// Steps computed so far; the last computed step is `step − 1`.
    pub step: u64,
    /// The shaking along x, the vertical (`excitation_y`) and the second horizontal
    /// (`excitation_z`) components.
    pub forcing: [Forcing; 3],
    /// The steps whose probes are read (every step unless the run says otherwise).
    pub probe_steps: ProbeSteps,
}

impl Simulation {
    /// On the CPU backend (never fails for a valid case of this dimension).
    pub fn cpu(case: &Case) -> Self {
        Self::new(case, &BackendChoice::Cpu).expect("the CPU backend always starts")
    }

    pub fn new(case: &Case, choice: &BackendChoice) -> Result<Self, String> {
        Self::start(case, choice, None)
    }

    /// As `new`; with `restore`, from a step state after that many steps (a checkpoint).
    pub fn start(case: &Case, choice: &BackendChoice, restore: Option<(&StepState, u64)>) -> Result<Self, String> {
        same_dimension(case)?;
        let r = Resolved::of(case);
        let forcing = [
            Forcing::from_case(case).map_err(|e| e.to_string())?,
            Forcing::of_axis(case.excitation_y.as_ref(), case).map_err(|e| e.to_string())?,
            Forcing::of_axis(case.excitation_z.as_ref(), case).map_err(|e| e.to_string())?,
        ];
        let setup = Setup::of(case, &r);
        let scheme = crate::schemes::of_kind(case.scheme.kind);
        let inputs = probe_inputs((case, &r), &setup);
        let params = case_params((case, &r), &scheme, &setup);
        let (state, steps) = match restore {
            Some((s, _)) if s.particles() != setup.pos.len() => {
                return Err(format!("the checkpoint holds {} particles, the case {}", s.particles(), setup.pos.len()));
            }
            Some((s, k)) => (s.clone(), k),
            None => ((scheme.initial_state)(&setup.initial_particles()), 0),
        };
        let start = Start { scheme, params, state: &state, inputs: &inputs, steps };
        let (backend, backend_note) = open_engine(&start, choice)?;
        let layout = layout_of(&setup, &params);
        Ok(Simulation {
            case: case.clone(),
            resolved: r,
            params,
            layout,
            backend,
            backend_note,
            step: steps,
            forcing,
            probe_steps: ProbeSteps::ALL,
        })
    }

    /// Time of step k.
    pub fn time_of(&self, k: u64) -> f64 {
        self.resolved.time_of(k)
    }

    /// The drive of the step at time t: the body force, and the damping during the settling.
    pub fn drive(&self, t: f64) -> Drive {
        let [x, y, z] = &self.forcing;
        // Gravity and the vertical shaking are summed in f64 (exactly −g without it).
        let by = -gravity(&self.case, t) + y.a_x(t);
        let body = vector3(x.a_x(t) as f32, by as f32, z.a_x(t) as f32);
        let settling = t < self.case.time.settling;
        let damping = if settling { self.case.time.settling_damping as f32 } else { 0.0 };
        Drive { body, damping, skip_probes: false }
    }
}

impl Solver for Simulation {
    fn describe(&self) -> String {
        self.backend.describe()
    }

    fn is_cpu(&self) -> bool {
        self.backend.as_any().is_some_and(|b| b.is::<CpuEngine>())
    }

    fn note(&self) -> Option<String> {
        self.backend_note.clone()
    }

    fn layout(&self) -> &Layout {
        &self.layout
    }

    fn step(&self) -> u64 {
        self.step
    }

    fn body_x(&self, step: u64) -> f64 {
        self.forcing[0].a_x(self.time_of(step))
    }

    /// Computes the next `n` steps (each advanced from the one before), appending their probes.
    fn compute_batch(&mut self, n: usize, out: &mut Vec<StepProbes>) -> Result<(), StepError> {
        let drive = |k: u64| {
            let step = self.step + k;
            Drive { skip_probes: !self.probe_steps.wants(step), ..self.drive(self.time_of(step)) }
        };
        let drives: Vec<Drive> = (0..n as u64).map(drive).collect();
        match self.backend.compute_steps(&drives, out) {
            Ok(()) => {
                self.step += n as u64;
                Ok(())
            }
            Err(f) => {
                self.step += f.index as u64;
                Err(StepError {
                    step: self.step,
                    t: self.time_of(self.step),
                    fault: f.fault,
                    acoustic_cfl: self.resolved.acoustic_cfl,
                    detail: f.detail,
                })
            }
        }
    }

    fn set_probe_steps(&mut self, steps: ProbeSteps) {
        self.probe_steps = steps;
    }

    fn snapshot(&mut self) -> Result<Snapshot, String> {
        self.backend.snapshot().map(plain_snapshot)
    }

    fn state(&mut self) -> Result<StateBytes, String> {
        self.backend.advance_pending()?;
        let s = self.backend.step_state()?;
        Ok(StateBytes { particles: s.particles() as u64, bytes: s.encode() })
    }

    fn profile_on(&mut self) {
        self.backend.profile_on();
    }

    fn profile(&self) -> Option<Vec<(String, f64)>> {
        self.backend.profile()
    }

    fn gpu_memory_bytes(&self) -> Option<u64> {
        if self.is_cpu() {
            return None;
        }
        let scheme = crate::schemes::of_kind(self.case.scheme.kind);
        Some(gpu::memory_bytes(&scheme, &gpu::sizes(&self.params, self.layout.particles(), BATCH_STEPS)))
    }
}

/// A snapshot with its vectors as (x, y, z).
fn plain_snapshot(s: ParticleSnapshot) -> Snapshot {
    let xyz = |v: &Vector| {
        let c = components(*v);
        [c[0], c[1], if DIM == 3 { c[DIM - 1] } else { 0.0 }]
    };
    Snapshot {
        dim: DIM,
        pos: s.pos.iter().map(xyz).collect(),
        vel: s.vel.iter().map(xyz).collect(),
        rho: s.rho,
        p: s.p,
        kind: s.kind,
    }
}

/// A case of another dimension is refused (the application picks the core by `tank.shape`).
fn same_dimension(case: &Case) -> Result<(), String> {
    if case.tank.shape.dim() != DIM {
        return Err(format!(
            "the tank is {}-D ({}) and this core is {DIM}-D (the application picks the core by tank.shape)",
            case.tank.shape.dim(),
            case.tank.shape.name(),
        ));
    }
    if !crate::schemes::ALL.iter().any(|s| s.name == case.scheme.kind.name()) {
        return Err(format!("the {DIM}-D core has no scheme \"{}\"", case.scheme.kind.name()));
    }
    Ok(())
}

/// What the probes of a case read: the watched wall particles, the face points in front of
/// them, the wave gauges.
pub fn probe_inputs((case, r): (&Case, &Resolved), setup: &Setup) -> ProbeInputs {
    ProbeInputs {
        watched: setup.probes.all(),
        face_pts: setup.face_points(case),
        gauge_pts: r.gauge_points.iter().map(|&[x, z]| vector3(x as f32, 0.0, z as f32)).collect(),
    }
}

/// The parameters every pass reads, with the probe layout of the case.
pub fn case_params((case, r): (&Case, &Resolved), scheme: &Scheme, setup: &Setup) -> SimParams {
    let dx = case.particles.spacing;
    let probes = ProbeLayout {
        watched: setup.probes.all().len() as u32,
        columns: r.columns.n as u32,
        column_width: r.columns.width,
        gauges: r.gauge_points.len() as u32,
        gauge_bottom: 0.5 * dx,
        gauge_top: case.tank.height,
        gauge_step: 0.5 * dx,
    };
    let grid = crate::setup::grid(case, r, (scheme.walk_reach)(case.h_over_dx()));
    SimParams::new((case, r), scheme.kernel, &grid, setup.pos.len(), probes)
}

/// The facade's layout of a set-up case.
fn layout_of(setup: &Setup, params: &SimParams) -> Layout {
    let y_of = |id: &u32| components(setup.pos[*id as usize])[1] as f64;
    let g = params.grid();
    Layout {
        dim: DIM,
        n_fluid: setup.n_fluid,
        n_wall: setup.n_wall,
        n_left: setup.probes.left.len(),
        n_right: setup.probes.right.len(),
        n_roof: setup.probes.roof.len(),
        wall_y: setup.probes.left.iter().chain(&setup.probes.right).map(y_of).collect(),
        grid_cells: [g.nx, g.ny, g.nz],
        grid_cell: g.cell as f64,
        particle_mass: params.mass as f64,
    }
}

fn gpu_engine(
    start: &Start,
    adapter: &Option<String>,
    hardware_only: bool,
    profile: bool,
    workgroup: u32,
) -> Result<Box<dyn Backend>, String> {
    let ctx = gpu::context::open(adapter.as_deref(), hardware_only, max_binding(&start.params), profile)?;
    Ok(Box::new(GpuEngine::new(ctx, start, BATCH_STEPS, workgroup)))
}

/// The largest buffer a run binds: a 16-byte field per particle, or the probe slots of a batch.
fn max_binding(p: &SimParams) -> u64 {
    let probes = BATCH_STEPS as u64 * (p.n_watched as u64 + p.n_columns as u64);
    16 * (p.n_particles as u64).max(probes)
}

/// The engine `choice` asks for, and for `auto` why it chose what it chose.
fn open_engine(start: &Start, choice: &BackendChoice) -> Result<(Box<dyn Backend>, Option<String>), String> {
    let cpu = || Box::new(CpuEngine::new(start)) as Box<dyn Backend>;
    Ok(match choice {
        BackendChoice::Cpu => (cpu(), None),
        BackendChoice::Gpu { adapter, profile, workgroup } => {
            (gpu_engine(start, adapter, false, *profile, *workgroup)?, None)
        }
        BackendChoice::Auto { adapter } => match gpu_engine(start, adapter, true, false, DEFAULT_WORKGROUP) {
            Ok(b) => (b, Some("auto: a hardware GPU is present".to_string())),
            Err(e) => (cpu(), Some(format!("auto: {e}; using the CPU backend"))),
        },
    })
}

/// This build's solver core, for the application.
pub struct Core;

/// The core of this dimension (`sloshsph2d::CORE` or `sloshsph3d::CORE`).
pub static CORE: Core = Core;

impl Core {
    fn set_up(&self, case: &Case) -> (Resolved, Setup, SimParams) {
        let r = Resolved::of(case);
        let setup = Setup::of(case, &r);
        let params = case_params((case, &r), &crate::schemes::of_kind(case.scheme.kind), &setup);
        (r, setup, params)
    }
}

impl SolverCore for Core {
    fn dim(&self) -> usize {
        DIM
    }

    fn open(
        &self,
        case: &Case,
        choice: &BackendChoice,
        restore: Option<Restore<'_>>,
    ) -> Result<Box<dyn Solver>, String> {
        let state = match restore {
            Some(r) => Some((decode_state(case, r.state)?, r.step)),
            None => None,
        };
        Ok(Box::new(Simulation::start(case, choice, state.as_ref().map(|(s, k)| (s, *k)))?))
    }

    fn layout(&self, case: &Case) -> Layout {
        let (_, setup, params) = self.set_up(case);
        layout_of(&setup, &params)
    }

    fn check_state(&self, case: &Case, state: &StateBytes) -> Result<(), String> {
        same_dimension(case)?;
        let s = decode_state(case, state)?;
        let (_, setup, _) = self.set_up(case);
        let n = s.particles();
        if n != setup.pos.len() {
            return Err(format!("holds {n} particles, its case sets up {}", setup.pos.len()));
        }
        let kind: &[u32] = s.get(names::KIND);
        if let Some(i) = (0..n).find(|&i| kind[i] != setup.kind[i] || !matches!(kind[i], KIND_FLUID | KIND_WALL)) {
            return Err(format!("particle {i} has kind {}, its case gives {}", kind[i], setup.kind[i]));
        }
        let finite = |f: &str| s.get::<Vector>(f).iter().all(|p| p.is_finite());
        if !(finite(names::POS) && finite(names::VEL) && finite(names::VPRED)) {
            return Err("non-finite particle state".into());
        }
        Ok(())
    }

    fn state_bytes_per_particle(&self, kind: SchemeKind) -> usize {
        StepState::record_bytes(crate::schemes::of_kind(kind).fields) as usize
    }

    fn gpu_memory_bytes(&self, case: &Case) -> u64 {
        let (_, setup, params) = self.set_up(case);
        let scheme = crate::schemes::of_kind(case.scheme.kind);
        gpu::memory_bytes(&scheme, &gpu::sizes(&params, setup.pos.len(), BATCH_STEPS))
    }

    fn check_gpu(&self, case: &Case, adapter: Option<&str>) -> Result<String, String> {
        let (_, _, params) = self.set_up(case);
        let ctx = gpu::context::open(adapter, false, max_binding(&params), false)?;
        Ok(format!("{} ({:?}): the limits the passes need hold", ctx.info.name, ctx.info.backend))
    }

    fn mean_neighbours(&self, case: &Case) -> f64 {
        let mut sim = Simulation::cpu(case);
        let n = sim.layout.particles();
        let mut probes = Vec::new();
        sim.compute_batch(1, &mut probes).expect("the initial lattice is inside the grid");
        let cpu = sim.backend.as_any().and_then(|b| b.downcast_ref::<CpuEngine>()).expect("the CPU engine");
        let pos = cpu.field::<Vector>(names::POS);
        let mut grid = GridFeed::new(&sim.params, cpu.field(names::CELL_START), pos);
        let mut pairs = 0usize;
        for (i, &x) in pos.iter().enumerate() {
            grid.visit(i, x, |_| pairs += 1);
        }
        pairs as f64 / n as f64
    }

    fn pass_costs(&self, case: &Case) -> Vec<PassCost> {
        let (_, setup, params) = self.set_up(case);
        let scheme = crate::schemes::of_kind(case.scheme.kind);
        let sizes = gpu::sizes(&params, setup.pos.len(), 1);
        crate::schemes::costs::of(&scheme, &sizes)
    }

    fn adapters(&self) -> Vec<String> {
        gpu::context::describe_adapters()
    }
}

/// The step state of a checkpoint for the case's scheme (Err: it has another length).
fn decode_state(case: &Case, state: &StateBytes) -> Result<StepState, String> {
    let scheme = crate::schemes::of_kind(case.scheme.kind);
    let record = StepState::record_bytes(scheme.fields);
    if state.particles.checked_mul(record) != Some(state.bytes.len() as u64) {
        return Err(format!(
            "{} bytes of particle state, {} particles of scheme {} need {}",
            state.bytes.len(),
            state.particles,
            scheme.name,
            state.particles.saturating_mul(record)
        ));
    }
    StepState::decode(scheme.fields, &state.bytes)
}
