//! What a run asks of an engine: batches of steps, per-step probes, snapshots, the step state.
//! The CPU engine and the GPU engine both implement it.

use crate::fields::{Array, FieldDecl, StepState};
use crate::shaders::names;
use crate::shared::dim::Vector;
use crate::shared::faults::Fault;
use crate::shared::params::Drive;
use sloshsph_facade::StepProbes;

/// Particle state by id at the last computed step: positions, velocities (vₙ), densities,
/// pressures, kinds.
#[derive(Clone, Debug, PartialEq)]
pub struct ParticleSnapshot {
    pub pos: Vec<Vector>,
    pub vel: Vec<Vector>,
    pub rho: Vec<f32>,
    pub p: Vec<f32>,
    pub kind: Vec<u32>,
}

impl ParticleSnapshot {
    /// From the snapshot fields of a scheme, by id (`pos`, `vpred` as the velocity, `rho`, the
    /// pressure: its other f32 field, `press`, or the p of the paper's packed `stress`; `kind`).
    pub fn from_fields(fields: &[(&'static str, Array)]) -> Self {
        let find = |n: &str| fields.iter().find(|(k, _)| *k == n).map(|(_, a)| a);
        let need = |n: &str| find(n).unwrap_or_else(|| panic!("snapshot field {n}"));
        let (Array::Vector(pos), Array::Vector(vel), Array::F32(rho), Array::U32(kind)) =
            (need(names::POS), need(names::VPRED), need(names::RHO), need(names::KIND))
        else {
            panic!("snapshot fields of unexpected types")
        };
        let p = fields
            .iter()
            .find_map(|(n, a)| match a {
                Array::F32(p) if *n != names::RHO => Some(p.clone()),
                Array::Stress(s) => Some(s.iter().map(|s| s.w).collect()),
                _ => None,
            })
            .unwrap_or_else(|| panic!("a snapshot needs a pressure field"));
        ParticleSnapshot { pos: pos.clone(), vel: vel.clone(), rho: rho.clone(), p, kind: kind.clone() }
    }
}

/// The names of the snapshot fields of a scheme.
pub fn snapshot_fields(decls: &[FieldDecl]) -> Vec<&'static str> {
    decls.iter().filter(|d| d.snapshot).map(|d| d.name).collect()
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

    /// For each step's drive (body force, damping): advance the previous step (if one was computed), then compute the
    /// step and its probes, appended to `out`. The last step is left computed, not advanced, so
    /// that `snapshot` reads its state. On failure `out` holds the steps before it.
    fn compute_steps(&mut self, drives: &[Drive], out: &mut Vec<StepProbes>) -> Result<(), BatchFailure>;

    /// The state of the last computed step, by id (Err: the device failed).
    fn snapshot(&mut self) -> Result<ParticleSnapshot, String>;

    /// Advances the last computed step if it is not yet: the state then sits at a step boundary.
    fn advance_pending(&mut self) -> Result<(), String>;

    /// The step state at a step boundary (call `advance_pending` first), by id.
    fn step_state(&mut self) -> Result<StepState, String>;

    /// Per-pass seconds per step, when the backend was asked to profile.
    fn profile(&self) -> Option<Vec<(String, f64)>> {
        None
    }

    /// Starts timing the passes (the GPU engine is asked at its start, for timestamp queries).
    fn profile_on(&mut self) {}

    /// The engine itself, for diagnostics that only one engine offers.
    fn as_any(&self) -> Option<&dyn std::any::Any> {
        None
    }
}
