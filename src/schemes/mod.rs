//! Schemes: each is a list of fields and a recording of its step over the shared passes
//! (`passes`). A new scheme is a new recording, never a branch inside a pass.

pub mod delta_sph;
pub mod ono2007;
pub mod recording;

use crate::case::SchemeKind;
use crate::dim::Vector;
use crate::fields::{Array, FieldDecl, StepState};
use crate::kernel::KernelKind;
use recording::Recording;

/// A scheme as the engines run it.
#[derive(Clone, Copy, Debug)]
pub struct Scheme {
    pub name: &'static str,
    pub kernel: KernelKind,
    pub fields: &'static [FieldDecl],
    pub recording: Recording,
    /// The step state before the first step, by id: every checkpointed field of `fields`.
    pub initial_state: fn(&InitialParticles) -> StepState,
}

/// The particles of a case before the first step, by id.
#[derive(Clone, Debug, PartialEq)]
pub struct InitialParticles {
    pub pos: Vec<Vector>,
    pub vel: Vec<Vector>,
    pub kind: Vec<u32>,
    /// The density of the still fluid: hydrostatic for a scheme that carries it.
    pub rho: Vec<f32>,
}

impl InitialParticles {
    /// The step state of `decls` before the first step: every checkpointed field from these
    /// particles by name. v_{−½} and the predicted velocity both start as the velocity.
    pub fn state(&self, decls: &[FieldDecl]) -> StepState {
        let of = |name: &'static str| match name {
            "pos" => Array::Vector(self.pos.clone()),
            "vel" | "vpred" => Array::Vector(self.vel.clone()),
            "kind" => Array::U32(self.kind.clone()),
            "rho" => Array::F32(self.rho.clone()),
            other => panic!("no initial value for the checkpointed field {other:?}"),
        };
        StepState { fields: decls.iter().filter(|d| d.checkpointed()).map(|d| (d.name, of(d.name))).collect() }
    }
}

/// The scheme of a case's `scheme.kind`.
pub fn of_kind(kind: SchemeKind) -> Scheme {
    match kind {
        SchemeKind::Ono2007 => ono2007::SCHEME,
        SchemeKind::DeltaSph => delta_sph::SCHEME,
    }
}
