//! The two engines that run a scheme's recording — `cpu` (the twins, parallel over particles)
//! and `gpu` (the WGSL passes through wgpu) — and what a run asks of either (`backend`).

pub mod backend;
pub mod cpu;
pub mod gpu;

use crate::fields::StepState;
use crate::params::SimParams;
use crate::schemes::Scheme;

/// What either engine starts from: the scheme, its parameters, the step state by id after
/// `steps` steps (0: the initial particles) and the watched wall particles.
#[derive(Clone, Copy)]
pub struct Start<'a> {
    pub scheme: Scheme,
    pub params: SimParams,
    pub state: &'a StepState,
    pub watched: &'a [u32],
    pub steps: u64,
}
