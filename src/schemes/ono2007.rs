//! The paper's scheme (Ono, Iwamoto & Scawthorn 2007; docs/scheme.md): summation density, the
//! free-surface reset, Monaghan's equation of state, the Newtonian stress with artificial
//! viscosity, leap-frog.

use super::Scheme;
use crate::dim::Vector as Vec2;
use crate::fields::{Array, StepState};
use crate::fields::{
    Elem::{F32, Stress, U32, Vector},
    Extent::{BatchColumns, BatchFaults, BatchWatched, Cells, CellsPlusOne, EnergySums, Particles, Watched},
    FieldDecl,
    Life::{self, BatchOut, Input, Step},
};
use crate::passes::{
    cell_sort, density, force, gather, grid_count, grid_scan, grid_scatter, leapfrog, probes, surface_eos_strain,
};
use crate::schemes::recording::{Op, Recording};

const fn field(
    name: &'static str,
    elem: crate::fields::Elem,
    extent: crate::fields::Extent,
    life: Life,
    snapshot: bool,
) -> FieldDecl {
    FieldDecl { name, elem, extent, life, snapshot }
}

const STATE: Life = Life::Carried { checkpoint: true };

/// The fields of the scheme. Carried: position, half-step velocity v_{n−½}, predicted velocity
/// vₙ (viscous terms), kind, and the particle id (carried, not checkpointed: a checkpoint is by id).
pub const FIELDS: &[FieldDecl] = &[
    field("pos", Vector, Particles, STATE, true),
    field("vel", Vector, Particles, STATE, false),
    field("vpred", Vector, Particles, STATE, true),
    field("kind", U32, Particles, STATE, true),
    field("id", U32, Particles, Life::Carried { checkpoint: false }, false),
    field("cell", U32, Particles, Step, false),
    field("cell_count", U32, CellsPlusOne, Step, false),
    field("cursor", U32, Cells, Step, false),
    field("cell_start", U32, CellsPlusOne, Step, false),
    field("sorted", U32, Particles, Step, false),
    field("index_of_id", U32, Particles, Step, false),
    field("rho_sum", F32, Particles, Step, false),
    field("rho", F32, Particles, Step, true),
    field("stress", Stress, Particles, Step, true),
    field("acc", Vector, Particles, Step, false),
    field("watched", U32, Watched, Input, false),
    field("wall_p", F32, BatchWatched, BatchOut { cleared: false }, false),
    field("columns", U32, BatchColumns, BatchOut { cleared: true }, false),
    field("energy", F32, EnergySums, BatchOut { cleared: false }, false),
    field("faults", U32, BatchFaults, BatchOut { cleared: true }, false),
];

/// One step: leap-frog of the previous step; the counting sort into cells and the gather of the
/// carried fields into cell order; density, reset + EOS + strain, force; probes.
pub const RECORDING: Recording = Recording {
    advance: &[Op::Dispatch(&leapfrog::PASS)],
    compute: &[
        Op::Clear("cell_count"),
        Op::Clear("cursor"),
        Op::Dispatch(&grid_count::PASS),
        Op::Dispatch(&grid_scan::PASS),
        Op::Dispatch(&grid_scatter::PASS),
        Op::Dispatch(&cell_sort::PASS),
        Op::Gather { pass: &gather::GATHER_VECTOR3, fields: &["pos", "vel", "vpred"] },
        Op::Gather { pass: &gather::GATHER_U32, fields: &["kind"] },
        Op::Gather { pass: &gather::GATHER_ID, fields: &["id"] },
        Op::Dispatch(&density::PASS),
        Op::Dispatch(&surface_eos_strain::PASS),
        Op::Dispatch(&force::PASS),
    ],
    probe: &[Op::Dispatch(&probes::PASS)],
};

/// Before the first step v_{−½} = v₀: the predicted velocity starts as the velocity.
fn initial_state(pos: Vec<Vec2>, vel: Vec<Vec2>, kind: Vec<u32>) -> StepState {
    let fields = vec![
        ("pos", Array::Vector(pos)),
        ("vel", Array::Vector(vel.clone())),
        ("vpred", Array::Vector(vel)),
        ("kind", Array::U32(kind)),
    ];
    StepState { fields }
}

pub const SCHEME: Scheme = Scheme { name: "ono2007", fields: FIELDS, recording: RECORDING, initial_state };
