//! Schemes: each is a list of fields and a recording of its step over the shared passes
//! (`passes`). A new scheme is a new recording, never a branch inside a pass.

pub mod ono2007;
pub mod recording;

use crate::dim::Vector;
use crate::fields::{FieldDecl, StepState};
use recording::Recording;

/// A scheme as the engines run it.
#[derive(Clone, Copy, Debug)]
pub struct Scheme {
    pub name: &'static str,
    pub fields: &'static [FieldDecl],
    pub recording: Recording,
    /// The step state of particles at rest before the first step, from positions, velocities
    /// and kinds by id: every checkpointed field of `fields`.
    pub initial_state: fn(Vec<Vector>, Vec<Vector>, Vec<u32>) -> StepState,
}
