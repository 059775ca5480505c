//! Schemes: each is a list of fields and a recording of its step over the shared passes
//! (`passes`). A new scheme is a new recording, never a branch inside a pass. The schemes of this
//! build (`ALL`) and their recordings are the registry of passes: `registry`.

/// A scheme's field list: its own fields (its carried state first, in the order a checkpoint
/// holds them), then `COMMON_FIELDS`, those every scheme has.
macro_rules! scheme_fields {
    ($($own:expr),* $(,)?) => {{
        const OWN: &[crate::fields::FieldDecl] = &[$($own),*];
        const N: usize = OWN.len() + crate::schemes::COMMON_FIELDS.len();
        const ALL: [crate::fields::FieldDecl; N] = crate::schemes::join(OWN, crate::schemes::COMMON_FIELDS);
        &ALL
    }};
}

pub mod costs;
pub mod delta_sph;
#[cfg(feature = "dim2")]
pub mod ono2007;
pub mod recording;

use crate::fields::{
    Array,
    Elem::{F32, U32, Vector as VectorField},
    Extent::{
        BatchColumns, BatchFaults, BatchGauges, BatchWatched, Cells, CellsPlusOne, EnergySums, Gauges, Particles,
    },
    FieldDecl,
    Life::{BatchOut, Carried, Input, Step},
    StepState,
};
use crate::passes::PassDef;
use crate::shaders::names;
use crate::shared::dim::Vector;
use crate::shared::kernel::KernelKind;
use recording::Recording;
use sloshsph_case::SchemeKind;

/// The fields every scheme has, after its own (`scheme_fields!`): the particle id (carried, not
/// checkpointed: a checkpoint is by id) and the grid sort's arrays, the acceleration, the
/// probes' input (the gauge lines) and batch outputs, and the fault words.
pub const COMMON_FIELDS: &[FieldDecl] = &[
    FieldDecl::new(names::ID, U32, Particles, Carried { checkpoint: false }, false),
    FieldDecl::new(names::CELL, U32, Particles, Step, false),
    FieldDecl::new(names::CELL_COUNT, U32, CellsPlusOne, Step, false),
    FieldDecl::new(names::CURSOR, U32, Cells, Step, false),
    FieldDecl::new(names::CELL_START, U32, CellsPlusOne, Step, false),
    FieldDecl::new(names::SORTED, U32, Particles, Step, false),
    FieldDecl::new(names::INDEX_OF_ID, U32, Particles, Step, false),
    FieldDecl::new(names::ACC, VectorField, Particles, Step, false),
    FieldDecl::new(names::GAUGE_PTS, VectorField, Gauges, Input, false),
    FieldDecl::new(names::WALL_P, F32, BatchWatched, BatchOut { cleared: false }, false),
    FieldDecl::new(names::COLUMNS, U32, BatchColumns, BatchOut { cleared: true }, false),
    FieldDecl::new(names::ENERGY, F32, EnergySums, BatchOut { cleared: false }, false),
    FieldDecl::new(names::ETA, F32, BatchGauges, BatchOut { cleared: false }, false),
    FieldDecl::new(names::FAULTS, U32, BatchFaults, BatchOut { cleared: true }, false),
];

/// `a` then `b`, as an array of N = a.len() + b.len() fields (for `scheme_fields!`).
pub const fn join<const N: usize>(a: &[FieldDecl], b: &[FieldDecl]) -> [FieldDecl; N] {
    assert!(a.len() + b.len() == N, "N is the length of both lists");
    let mut out = [FieldDecl::new("", U32, Particles, Step, false); N];
    let mut i = 0;
    while i < N {
        out[i] = if i < a.len() { a[i] } else { b[i - a.len()] };
        i += 1;
    }
    out
}

/// A scheme as the engines run it.
#[derive(Clone, Copy, Debug)]
pub struct Scheme {
    pub name: &'static str,
    pub kernel: KernelKind,
    /// Cells the neighbour walk reaches on each side for a case's h/dx (the grid's cells are 2h
    /// over this).
    pub walk_reach: fn(h_over_dx: f64) -> u32,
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
            names::POS => Array::Vector(self.pos.clone()),
            names::VEL | names::VPRED => Array::Vector(self.vel.clone()),
            names::KIND => Array::U32(self.kind.clone()),
            names::RHO => Array::F32(self.rho.clone()),
            other => panic!("no initial value for the checkpointed field {other:?}"),
        };
        StepState { fields: decls.iter().filter(|d| d.checkpointed()).map(|d| (d.name, of(d.name))).collect() }
    }
}

/// The scheme of a case's `scheme.kind`: in 3-D always δ-SPH, the only scheme the 3-D build has
/// (a 3-D case that names the paper's scheme is refused by its validation and by
/// `Solver::start`, so the 3-D build is never asked for it).
pub fn of_kind(kind: SchemeKind) -> Scheme {
    match kind {
        #[cfg(feature = "dim2")]
        SchemeKind::Ono2007 => ono2007::SCHEME,
        _ => delta_sph::SCHEME,
    }
}

/// The schemes this build runs: both in 2-D; in 3-D δ-SPH (the paper's stress layout is 2-D,
/// and a 3-D case refuses it).
#[cfg(feature = "dim2")]
pub const ALL: &[Scheme] = &[ono2007::SCHEME, delta_sph::SCHEME];
#[cfg(feature = "dim3")]
pub const ALL: &[Scheme] = &[delta_sph::SCHEME];

/// Every pass the schemes of this build record, each once: the registry (the naga checks and
/// the device limits walk it).
pub fn registry() -> Vec<&'static PassDef> {
    let mut v: Vec<&'static PassDef> = Vec::new();
    for p in ALL.iter().flat_map(|s| s.recording.passes()) {
        if !v.iter().any(|q| q.name == p.name) {
            v.push(p);
        }
    }
    v
}
