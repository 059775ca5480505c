//! The two engines that run a scheme's recording — `cpu` (the twins, parallel over particles)
//! and `gpu` (the WGSL passes through wgpu) — and what a run asks of either (`backend`).

pub mod backend;
pub mod cpu;
pub mod gpu;

use crate::fields::{Array, StepState};
use crate::schemes::Scheme;
use crate::shaders::names;
use crate::shared::dim::Vector;
use crate::shared::params::SimParams;

/// What either engine starts from: the scheme, its parameters, the step state by id after
/// `steps` steps (0: the initial particles) and what the probes read.
#[derive(Clone, Copy)]
pub struct Start<'a> {
    pub scheme: Scheme,
    pub params: SimParams,
    pub state: &'a StepState,
    pub inputs: &'a ProbeInputs,
    pub steps: u64,
}

/// The probes' inputs, set once at start: the watched wall particles (ids), the point on the
/// wall face in front of each (where δ-SPH interpolates the wall pressure), and the horizontal
/// position of each wave gauge. A scheme receives those it declares as fields.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ProbeInputs {
    pub watched: Vec<u32>,
    pub face_pts: Vec<Vector>,
    /// (x, ·, z) of each gauge's vertical line (y is ignored).
    pub gauge_pts: Vec<Vector>,
}

impl ProbeInputs {
    /// The inputs as named arrays, each kept only if the scheme declares a field of that name.
    pub fn arrays(&self, scheme: &Scheme) -> Vec<(&'static str, Array)> {
        let all = [
            #[cfg(feature = "dim2")]
            (names::WATCHED, Array::U32(self.watched.clone())),
            (names::FACE_PTS, Array::Vector(self.face_pts.clone())),
            (names::GAUGE_PTS, Array::Vector(self.gauge_pts.clone())),
        ];
        all.into_iter().filter(|(n, _)| scheme.fields.iter().any(|d| d.name == *n)).collect()
    }
}
