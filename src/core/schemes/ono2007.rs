//! The paper's scheme (Ono, Iwamoto & Scawthorn 2007; docs/scheme.md): summation density, the
//! free-surface reset, Monaghan's equation of state, the Newtonian stress with artificial
//! viscosity, leap-frog.

use super::{InitialParticles, Scheme};
use crate::fields::{
    Elem::{F32, Stress, U32, Vector},
    Extent::{Particles, Watched},
    FieldDecl,
    Life::{self, Input, Step},
    StepState,
};
use crate::passes::{
    density, flow, force, gather, gather_id, gather3, gauges, leapfrog, nearest_pressure, surface_eos_strain,
};
use crate::schemes::recording::{Op, Recording};
use crate::shaders::names;
use crate::shared::kernel::KernelKind;

const STATE: Life = Life::Carried { checkpoint: true };

/// The fields of the scheme: carried position, half-step velocity v_{n−½}, predicted velocity
/// vₙ (viscous terms) and kind (the id too, not checkpointed: a checkpoint is by id); the summed
/// and reset densities and the stress; the watched wall particles of its wall probe; and every
/// scheme's grid and probe fields (`scheme_fields!`).
pub const FIELDS: &[FieldDecl] = scheme_fields![
    FieldDecl::new(names::POS, Vector, Particles, STATE, true),
    FieldDecl::new(names::VEL, Vector, Particles, STATE, false),
    FieldDecl::new(names::VPRED, Vector, Particles, STATE, true),
    FieldDecl::new(names::KIND, U32, Particles, STATE, true),
    FieldDecl::new(names::RHO_SUM, F32, Particles, Step, false),
    FieldDecl::new(names::RHO, F32, Particles, Step, true),
    FieldDecl::new(names::STRESS, Stress, Particles, Step, true),
    FieldDecl::new(names::WATCHED, U32, Watched, Input, false),
];

/// One step: leap-frog of the previous step; the grid, and the gather of the carried fields into
/// cell order; density, reset + EOS + strain, force; probes.
pub const RECORDING: Recording = Recording {
    advance: &[Op::Dispatch(&leapfrog::PASS)],
    gathers: &[
        Op::Gather { pass: &gather3::GATHER_VECTOR3, fields: &[names::POS, names::VEL, names::VPRED] },
        Op::Gather { pass: &gather::GATHER_U32, fields: &[names::KIND] },
        Op::Gather { pass: &gather_id::GATHER_ID, fields: &[names::ID] },
    ],
    physics: &[Op::Dispatch(&density::PASS), Op::Dispatch(&surface_eos_strain::PASS), Op::Dispatch(&force::PASS)],
    probe: &[Op::Dispatch(&nearest_pressure::PASS), Op::Dispatch(&flow::PASS), Op::Dispatch(&gauges::GAUGES_CUBIC)],
};

/// Before the first step v_{−½} = v₀ and the predicted velocity is the velocity. (The
/// summation density needs no initial density.)
fn initial_state(init: &InitialParticles) -> StepState {
    init.state(FIELDS)
}

pub const SCHEME: Scheme = Scheme {
    name: "ono2007",
    kernel: KernelKind::CubicSpline,
    // The paper's reproduction keeps its 3 × 3 walk over cells of 2h (and so its bits).
    walk_reach: |_| 1,
    fields: FIELDS,
    recording: RECORDING,
    initial_state,
};
