//! The CPU engine: runs a scheme's recording by calling each pass's twin on arrays declared by
//! the scheme's fields, parallel over particles with rayon. Every value a particle gets depends
//! only on its neighbours in a fixed order, so the result does not depend on the thread count.

use super::Start;
use super::backend::{Backend, BatchFailure, ParticleSnapshot, snapshot_fields};
use crate::fields::{Array, Arrays, ElemType, Sizes, StepState};
use crate::passes::Binds;
use crate::passes::twin::TwinArgs;
use crate::schemes::Scheme;
use crate::schemes::recording::Op;
use crate::shaders::names;
use crate::shared::dim::Vector;
use crate::shared::faults::Fault;
use crate::shared::neighbours::NeighbourLists;
use crate::shared::params::{Drive, SimParams, StepUniform};
use sloshsph_facade::StepProbes;

/// How the neighbour passes get their neighbours on the CPU.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CpuMode {
    /// Every pass walks the grid, as the shaders do.
    Twin,
    /// `density` records neighbour lists that the later passes of the step replay, and
    /// `delta_force` walks several particles at once in SIMD lanes; same bits, faster (the
    /// default).
    Listed,
}

/// Seconds per pass name and the steps timed (`--profile`).
#[derive(Clone, Debug, Default)]
pub struct Timers {
    pub seconds: Vec<(&'static str, f64)>,
    pub steps: u64,
}

impl Timers {
    fn add(&mut self, name: &'static str, s: f64) {
        match self.seconds.iter_mut().find(|(n, _)| *n == name) {
            Some((_, t)) => *t += s,
            None => self.seconds.push((name, s)),
        }
    }
}

/// The CPU engine: a scheme's arrays, its parameters and the watched wall particles.
#[derive(Clone, Debug)]
pub struct CpuEngine {
    pub scheme: Scheme,
    pub params: SimParams,
    pub arrays: Arrays,
    pub mode: CpuMode,
    lists: NeighbourLists,
    pub timers: Option<Timers>,
    /// True until the first leap-frog step (which kicks by dt/2).
    pub first_step: bool,
    /// The last computed step is not advanced yet.
    pending: bool,
    pub threads: usize,
}

impl CpuEngine {
    /// From the start's step state (the initial particles or a checkpoint).
    pub fn new(start: &Start) -> Self {
        let Start { scheme, params, state, inputs, steps } = *start;
        scheme.recording.check(scheme.fields).expect("a scheme's recording is consistent (tested)");
        let n = state.particles();
        let mut arrays = Arrays::new(scheme.fields, &Sizes::of(&params, n, 1));
        for (name, a) in &state.fields {
            *arrays.array_mut(name) = a.clone();
        }
        arrays.put(names::ID, (0..n as u32).collect::<Vec<u32>>());
        arrays.put(names::INDEX_OF_ID, (0..n as u32).collect::<Vec<u32>>());
        for (name, a) in inputs.arrays(&scheme) {
            *arrays.array_mut(name) = a;
        }
        CpuEngine {
            scheme,
            params,
            arrays,
            mode: CpuMode::Listed,
            lists: NeighbourLists::default(),
            timers: None,
            first_step: steps == 0,
            pending: false,
            threads: rayon::current_num_threads(),
        }
    }

    /// The paper's scheme on bare particles (id order), no probes: for tests and diagnostics.
    #[cfg(feature = "dim2")]
    pub fn from_particles(params: SimParams, pos: Vec<Vector>, vel: Vec<Vector>, kind: Vec<u32>) -> Self {
        let scheme = crate::schemes::ono2007::SCHEME;
        let rho = vec![params.rho0; pos.len()];
        let state = (scheme.initial_state)(&crate::schemes::InitialParticles { pos, vel, kind, rho });
        Self::new(&Start { scheme, params, state: &state, inputs: &Default::default(), steps: 0 })
    }

    /// Advances the pending step, then computes the next one at the new positions (no probes).
    pub fn compute(&mut self, drive: Drive) -> Result<(), Fault> {
        self.advance_with(&mut |_, _| {});
        self.lists.fresh = false;
        let mut unused = StepProbes::default();
        let rec = self.scheme.recording;
        self.run(rec.compute(), drive, &mut unused, &mut |_, _| {})?;
        self.pending = true;
        Ok(())
    }

    /// Advances the computed step (the leap-frog).
    pub fn advance(&mut self) {
        self.advance_with(&mut |_, _| {});
    }

    /// Runs ops in order, calling `seen(op, arrays)` after each.
    fn run(
        &mut self,
        ops: impl IntoIterator<Item = &'static Op>,
        drive: Drive,
        probes: &mut StepProbes,
        seen: &mut dyn FnMut(&Op, &Arrays),
    ) -> Result<(), Fault> {
        let step = StepUniform::new(drive, self.first_step, 0);
        for op in ops {
            let t0 = self.timers.is_some().then(std::time::Instant::now);
            match *op {
                Op::Clear(f) => clear(self.arrays.array_mut(f)),
                Op::Dispatch(pass) | Op::Gather { pass, .. } => {
                    let mut args = TwinArgs {
                        params: &self.params,
                        step,
                        lists: (self.mode == CpuMode::Listed).then_some(&mut self.lists),
                        probes,
                        probes_read: !drive.skip_probes,
                    };
                    (pass.twin)(&mut self.arrays, &Binds { pass, slots: op.slots() }, &mut args)?;
                    // A gather wrote each slot's other array: it becomes the field's own.
                    for f in op.slots() {
                        self.arrays.swap_spare(f);
                    }
                }
            }
            if let (Some(t), Some(timers), Some(pass)) = (t0, self.timers.as_mut(), op.pass()) {
                timers.add(pass.name, t.elapsed().as_secs_f64());
            }
            seen(op, &self.arrays);
        }
        Ok(())
    }

    /// One step: advance the previous one if pending, compute, probe. `seen` is called after
    /// every op (the per-dispatch twin test); on a fault the step stays unfinished.
    pub fn step_observed(
        &mut self,
        drive: Drive,
        probes: &mut StepProbes,
        seen: &mut dyn FnMut(&Op, &Arrays),
    ) -> Result<(), Fault> {
        let rec = self.scheme.recording;
        self.advance_with(seen);
        self.lists.fresh = false;
        self.run(rec.compute(), drive, probes, seen)?;
        self.pending = true;
        if !drive.skip_probes {
            self.run(rec.probe, drive, probes, seen)?;
        }
        if let Some(t) = self.timers.as_mut() {
            t.steps += 1;
        }
        Ok(())
    }

    fn advance_with(&mut self, seen: &mut dyn FnMut(&Op, &Arrays)) {
        if self.pending {
            let mut unused = StepProbes::default();
            self.run(self.scheme.recording.advance, Drive::default(), &mut unused, seen)
                .expect("the advance phase cannot fault");
            self.first_step = false;
            self.pending = false;
        }
    }

    /// Total neighbour entries of the last step's lists (the fast path's mean neighbour count).
    pub fn neighbour_entries(&self) -> usize {
        self.lists.entries()
    }

    /// A field in id order.
    pub fn by_id(&self, name: &str) -> Array {
        self.arrays.array(name).by_id(self.arrays.get::<u32>(names::ID))
    }

    /// A field in cell order (as computed).
    pub fn field<T: ElemType>(&self, name: &str) -> &[T] {
        self.arrays.get(name)
    }
}

fn clear(a: &mut Array) {
    match a {
        Array::U32(v) => v.fill(0),
        Array::F32(v) => v.fill(0.0),
        Array::Vector(v) => v.fill(Vector::ZERO),
        Array::Stress(v) => v.fill(crate::shared::dim::Stress::ZERO),
    }
}

impl Backend for CpuEngine {
    fn describe(&self) -> String {
        format!("cpu ({} threads)", self.threads)
    }

    fn compute_steps(&mut self, drives: &[Drive], out: &mut Vec<StepProbes>) -> Result<(), BatchFailure> {
        for (index, &drive) in drives.iter().enumerate() {
            let mut p = StepProbes::default();
            self.step_observed(drive, &mut p, &mut |_, _| {}).map_err(|fault| BatchFailure {
                index,
                fault,
                detail: None,
            })?;
            out.push(p);
        }
        Ok(())
    }

    fn advance_pending(&mut self) -> Result<(), String> {
        self.advance_with(&mut |_, _| {});
        Ok(())
    }

    fn step_state(&mut self) -> Result<StepState, String> {
        let fields = self.scheme.fields.iter().filter(|d| d.checkpointed()).map(|d| (d.name, self.by_id(d.name)));
        Ok(StepState { fields: fields.collect() })
    }

    fn profile(&self) -> Option<Vec<(String, f64)>> {
        let t = self.timers.as_ref()?;
        let steps = t.steps.max(1) as f64;
        Some(t.seconds.iter().map(|(n, s)| (n.to_string(), s / steps)).collect())
    }

    fn profile_on(&mut self) {
        self.timers.get_or_insert_with(Timers::default);
    }

    fn as_any(&self) -> Option<&dyn std::any::Any> {
        Some(self)
    }

    fn snapshot(&mut self) -> Result<ParticleSnapshot, String> {
        let fields: Vec<_> = snapshot_fields(self.scheme.fields).into_iter().map(|n| (n, self.by_id(n))).collect();
        Ok(ParticleSnapshot::from_fields(&fields))
    }
}
