//! The paper's scheme (Ono, Iwamoto & Scawthorn 2007; docs/scheme.md): summation density, the
//! free-surface reset, Monaghan's equation of state, the Newtonian stress with artificial
//! viscosity, leap-frog.

use super::{InitialParticles, Scheme};
use crate::fields::{
    Elem::{F32, Stress, U32, Vector},
    Extent::Particles,
    FieldDecl,
    Life::{self, Step},
    StepState,
};
use crate::passes::{
    density, flow, force, gather, gather_id, gather3, gauges, leapfrog, nearest_pressure, surface_eos_strain,
};
use crate::schemes::recording::{Op, Recording};
use crate::shared::kernel::KernelKind;

const STATE: Life = Life::Carried { checkpoint: true };

/// The fields of the scheme: carried position, half-step velocity v_{n−½}, predicted velocity
/// vₙ (viscous terms) and kind (the id too, not checkpointed: a checkpoint is by id); the summed
/// and reset densities and the stress; and every scheme's grid and probe fields
/// (`scheme_fields!`).
pub const FIELDS: &[FieldDecl] = scheme_fields![
    FieldDecl::new("pos", Vector, Particles, STATE, true),
    FieldDecl::new("vel", Vector, Particles, STATE, false),
    FieldDecl::new("vpred", Vector, Particles, STATE, true),
    FieldDecl::new("kind", U32, Particles, STATE, true),
    FieldDecl::new("rho_sum", F32, Particles, Step, false),
    FieldDecl::new("rho", F32, Particles, Step, true),
    FieldDecl::new("stress", Stress, Particles, Step, true),
];

/// One step: leap-frog of the previous step; the grid, and the gather of the carried fields into
/// cell order; density, reset + EOS + strain, force; probes.
pub const RECORDING: Recording = Recording {
    advance: &[Op::Dispatch(&leapfrog::PASS)],
    gathers: &[
        Op::Gather { pass: &gather3::GATHER_VECTOR3, fields: &["pos", "vel", "vpred"] },
        Op::Gather { pass: &gather::GATHER_U32, fields: &["kind"] },
        Op::Gather { pass: &gather_id::GATHER_ID, fields: &["id"] },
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
