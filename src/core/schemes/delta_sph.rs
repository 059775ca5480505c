//! The δ-SPH scheme (docs/delta-sph.md): weakly-compressible SPH with the Wendland C2 kernel,
//! the density carried by the continuity equation with the density diffusion of Fourtakas et
//! al. (2019), walls whose pressure is extrapolated from the fluid with the body force (Adami,
//! Hu & Adams 2012), the symmetric pressure gradient with Monaghan's artificial viscosity in one
//! fused neighbour loop, and the kick–drift leap-frog of the paper's scheme with the density
//! stepped beside it. Its probes measure the wall loads consistently with these dynamics.

use super::{InitialParticles, Scheme};
use crate::fields::{
    Elem::{F32, Vector},
    Extent::{Particles, WallForces, Watched},
    FieldDecl,
    Life::{self, BatchOut, Input, Step},
    StepState,
};
use crate::passes::{
    delta_force, density_step, flow, gather, gather_id, gather3, gauges, leapfrog, wall_loads, wall_pressure,
};
use crate::schemes::recording::{Op, Recording};
use crate::shaders::names;
use crate::shared::kernel::KernelKind;

const STATE: Life = Life::Carried { checkpoint: true };

/// The fields of the scheme: carried position, half-step velocity v_{n−½}, predicted velocity
/// vₙ, density and kind (the id too, not checkpointed: a checkpoint is by id); the pressure and
/// the pair loop's per-particle terms; the wall faces the probes interpolate at and the forces
/// on the wall groups; and every scheme's grid and probe fields (`scheme_fields!`).
pub const FIELDS: &[FieldDecl] = scheme_fields![
    FieldDecl::new(names::POS, Vector, Particles, STATE, true),
    FieldDecl::new(names::VEL, Vector, Particles, STATE, false),
    FieldDecl::new(names::VPRED, Vector, Particles, STATE, true),
    FieldDecl::new(names::RHO, F32, Particles, STATE, true),
    FieldDecl::new(names::KIND, crate::fields::Elem::U32, Particles, STATE, true),
    FieldDecl::new(names::PRESS, F32, Particles, Step, true),
    FieldDecl::new(names::DRHO, F32, Particles, Step, false),
    FieldDecl::new(names::P_RHO2, F32, Particles, Step, false),
    FieldDecl::new(names::VOL, F32, Particles, Step, false),
    FieldDecl::new(names::FACE_PTS, Vector, Watched, Input, false),
    FieldDecl::new(names::WALL_FORCE, F32, WallForces, BatchOut { cleared: false }, false),
];

/// One step: leap-frog and the density step of the previous step; the grid and the gathers;
/// the wall pressure, the fused force and continuity loop; the probes.
pub const RECORDING: Recording = Recording {
    advance: &[Op::Dispatch(&leapfrog::PASS), Op::Dispatch(&density_step::PASS)],
    gathers: &[
        Op::Gather { pass: &gather3::GATHER_VECTOR3, fields: &[names::POS, names::VEL, names::VPRED] },
        Op::Gather { pass: &gather::GATHER_F32, fields: &[names::RHO] },
        Op::Gather { pass: &gather::GATHER_U32, fields: &[names::KIND] },
        Op::Gather { pass: &gather_id::GATHER_ID, fields: &[names::ID] },
    ],
    physics: &[Op::Dispatch(&wall_pressure::PASS), Op::Dispatch(&delta_force::PASS)],
    probe: &[Op::Dispatch(&wall_loads::PASS), Op::Dispatch(&flow::PASS), Op::Dispatch(&gauges::GAUGES_WENDLAND)],
};

/// Before the first step v_{−½} = v₀, and the fluid's density is the hydrostatic one the case
/// set up (so that a still tank starts in equilibrium, without a start-up transient).
fn initial_state(init: &InitialParticles) -> StepState {
    init.state(FIELDS)
}

/// The walk's reach for h/dx: in 3-D with h ≥ 2 dx, cells of h (5 × 5 × 5 of them hold 3.7
/// times the support's volume, where 3 × 3 × 3 cells of 2h hold 6.4 times: 42 % fewer
/// candidates, and a cell of h still holds the 8 particles of a lane block); otherwise cells of
/// 2h (in 3-D at 1.5 dx a cell of h holds 3.4 particles and the lane blocks break up: twice as
/// slow). Measured in docs/performance.md, "3-D: cells of h".
fn walk_reach(h_over_dx: f64) -> u32 {
    if crate::shared::dim::DIM == 3 && h_over_dx >= 2.0 - 1e-9 { 2 } else { 1 }
}

pub const SCHEME: Scheme = Scheme {
    name: "delta-sph",
    kernel: KernelKind::Wendland,
    walk_reach,
    fields: FIELDS,
    recording: RECORDING,
    initial_state,
};
