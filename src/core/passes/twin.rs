//! What a CPU twin runs on besides its bindings (the struct the build script generates from its
//! shader, `tables::NAME::Bindings`): the parameters, the step's uniform, the neighbour lists
//! and the probes.

use crate::shared::neighbours::NeighbourLists;
use crate::shared::params::{SimParams, StepUniform};
use sloshsph_facade::StepProbes;

/// What a twin runs on besides its bindings: the parameters and the step's uniform.
pub struct TwinArgs<'a> {
    pub params: &'a SimParams,
    pub step: StepUniform,
    /// The neighbour lists of the CPU's fast path (None: every pass walks the grid, as the
    /// shaders do). `density` records them, the later passes of the step replay them.
    pub lists: Option<&'a mut NeighbourLists>,
    /// Where the probe passes put the step's measurements.
    pub probes: &'a mut StepProbes,
    /// Whether this step's probes are read (`ProbeSteps`): when not, a pass may leave out work
    /// whose only reader is a probe (the wall particles' loads of `delta_force`).
    pub probes_read: bool,
}
