//! Particle fields and work arrays, declared once per scheme (`schemes::Scheme::fields`).
//!
//! From one list of `FieldDecl`s follow: the CPU engine's arrays (`Arrays`), the GPU engine's
//! buffers (one per field, two for a carried field: the gather writes the other one), the gather
//! into cell order (every carried field, once a step), the step state a checkpoint holds
//! (`StepState`: the carried fields marked `checkpoint`, by id), the snapshot fields, and the GPU
//! memory estimate. Adding a carried field is one line in the scheme's list.

use crate::shared::dim::{Stress, Vector};
use bytemuck::Pod;

/// The element type of a field.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Elem {
    U32,
    F32,
    Vector,
    Stress,
}

impl Elem {
    /// The WGSL type of the element in a storage array.
    pub const fn wgsl(self) -> &'static str {
        match self {
            Elem::U32 => "u32",
            Elem::F32 => "f32",
            Elem::Vector => "Packed",
            Elem::Stress => "Stress",
        }
    }

    pub const fn bytes(self) -> u64 {
        match self {
            Elem::U32 | Elem::F32 => 4,
            Elem::Vector => std::mem::size_of::<Vector>() as u64,
            Elem::Stress => std::mem::size_of::<Stress>() as u64,
        }
    }
}

/// How many elements a field has.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Extent {
    Particles,
    Cells,
    /// One per cell and one more (the scan's total).
    CellsPlusOne,
    /// One per watched wall particle.
    Watched,
    /// GPU probe outputs, one slot per step of a batch: per watched particle, per surface column,
    /// the fault words, and the REDUCE partial sums plus one energy per step.
    BatchWatched,
    BatchColumns,
    BatchFaults,
    EnergySums,
    /// One per wave gauge, and per gauge per step of a batch.
    Gauges,
    BatchGauges,
    /// The wall-force reduction: REDUCE partial sums of every wall group's force components,
    /// then the totals of each step of a batch (`passes::wall_loads`).
    WallForces,
}

/// What a field is for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Life {
    /// State carried from step to step, gathered into cell order every step; `checkpoint`: part
    /// of the step state a checkpoint holds.
    Carried { checkpoint: bool },
    /// Recomputed every step from the carried state.
    Step,
    /// Set once at start (the watched ids).
    Input,
    /// A GPU probe output of a batch (the CPU engine returns `StepProbes` instead); `cleared`:
    /// zeroed at the start of every batch (atomicMax targets).
    BatchOut { cleared: bool },
}

/// One field: its name (the binding name of every pass that uses it), type, extent and life.
#[derive(Clone, Copy, Debug)]
pub struct FieldDecl {
    pub name: &'static str,
    pub elem: Elem,
    pub extent: Extent,
    pub life: Life,
    /// Part of a particle snapshot (the state at a computed step, by id).
    pub snapshot: bool,
}

impl FieldDecl {
    pub const fn new(name: &'static str, elem: Elem, extent: Extent, life: Life, snapshot: bool) -> Self {
        FieldDecl { name, elem, extent, life, snapshot }
    }

    pub fn carried(&self) -> bool {
        matches!(self.life, Life::Carried { .. })
    }

    pub fn checkpointed(&self) -> bool {
        self.life == Life::Carried { checkpoint: true }
    }

    /// Held by the CPU engine (GPU probe outputs are not).
    pub fn on_cpu(&self) -> bool {
        !matches!(self.life, Life::BatchOut { .. })
    }
}

/// Partial sums of the fixed-order reductions (the kinetic energy of `flow`, the wall forces of
/// `wall_loads`): REDUCE strided sums, then their sum in order.
pub const REDUCE: usize = 256;

/// The sizes the extents resolve to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Sizes {
    pub particles: u64,
    pub cells: u64,
    pub watched: u64,
    pub columns: u64,
    pub batch: u64,
    pub reduce: u64,
    pub faults: u64,
    pub gauges: u64,
}

impl Sizes {
    /// The sizes of a run with these parameters, `n` particles and batches of `batch` steps.
    pub fn of(params: &crate::shared::params::SimParams, n: usize, batch: usize) -> Self {
        Sizes {
            particles: n as u64,
            cells: params.grid().n_cells() as u64,
            watched: params.n_watched as u64,
            columns: params.n_columns as u64,
            batch: batch as u64,
            reduce: REDUCE as u64,
            faults: crate::shared::faults::WORDS,
            gauges: params.n_gauges as u64,
        }
    }

    pub fn len(&self, e: Extent) -> u64 {
        match e {
            Extent::Particles => self.particles,
            Extent::Cells => self.cells,
            Extent::CellsPlusOne => self.cells + 1,
            Extent::Watched => self.watched,
            Extent::BatchWatched => self.watched * self.batch,
            Extent::BatchColumns => self.columns * self.batch,
            Extent::BatchFaults => self.faults * self.batch,
            Extent::EnergySums => self.reduce + self.batch,
            Extent::Gauges => self.gauges,
            Extent::BatchGauges => self.gauges * self.batch,
            Extent::WallForces => {
                sloshsph_facade::wall_loads::sums(crate::shared::dim::DIM) as u64 * (self.reduce + self.batch)
            }
        }
    }
}

/// One CPU array of any element type.
#[derive(Clone, Debug, PartialEq)]
pub enum Array {
    U32(Vec<u32>),
    F32(Vec<f32>),
    Vector(Vec<Vector>),
    Stress(Vec<Stress>),
}

impl Array {
    pub fn zeroed(elem: Elem, n: usize) -> Self {
        match elem {
            Elem::U32 => Array::U32(vec![0; n]),
            Elem::F32 => Array::F32(vec![0.0; n]),
            Elem::Vector => Array::Vector(vec![Vector::ZERO; n]),
            Elem::Stress => Array::Stress(vec![Stress::ZERO; n]),
        }
    }

    pub fn bytes(&self) -> &[u8] {
        match self {
            Array::U32(v) => bytemuck::cast_slice(v),
            Array::F32(v) => bytemuck::cast_slice(v),
            Array::Vector(v) => bytemuck::cast_slice(v),
            Array::Stress(v) => bytemuck::cast_slice(v),
        }
    }

    /// From little-endian bytes (a read-back or a checkpoint); None if the length does not fit.
    pub fn from_bytes(elem: Elem, b: &[u8]) -> Option<Self> {
        if !(b.len() as u64).is_multiple_of(elem.bytes()) {
            return None;
        }
        Some(match elem {
            Elem::U32 => Array::U32(bytemuck::pod_collect_to_vec(b)),
            Elem::F32 => Array::F32(bytemuck::pod_collect_to_vec(b)),
            Elem::Vector => Array::Vector(bytemuck::pod_collect_to_vec(b)),
            Elem::Stress => Array::Stress(bytemuck::pod_collect_to_vec(b)),
        })
    }

    pub fn len(&self) -> usize {
        match self {
            Array::U32(v) => v.len(),
            Array::F32(v) => v.len(),
            Array::Vector(v) => v.len(),
            Array::Stress(v) => v.len(),
        }
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// `out[id[k]] = self[k]`: from cell order to id order.
    pub fn by_id(&self, id: &[u32]) -> Array {
        fn scatter<T: Copy + Default>(v: &[T], id: &[u32]) -> Vec<T> {
            let mut out = vec![T::default(); v.len()];
            for (k, &i) in id.iter().enumerate() {
                out[i as usize] = v[k];
            }
            out
        }
        match self {
            Array::U32(v) => Array::U32(scatter(v, id)),
            Array::F32(v) => Array::F32(scatter(v, id)),
            Array::Vector(v) => Array::Vector(scatter(v, id)),
            Array::Stress(v) => Array::Stress(scatter(v, id)),
        }
    }
}

/// A Rust element type of a field.
pub trait ElemType: Pod + Default + Send + Sync {
    const ELEM: Elem;
    fn of(a: &Array) -> Option<&Vec<Self>>;
    fn of_mut(a: &mut Array) -> Option<&mut Vec<Self>>;
    fn wrap(v: Vec<Self>) -> Array;
}

macro_rules! elem_type {
    ($t:ty, $variant:ident) => {
        impl ElemType for $t {
            const ELEM: Elem = Elem::$variant;
            fn of(a: &Array) -> Option<&Vec<Self>> {
                if let Array::$variant(v) = a { Some(v) } else { None }
            }
            fn of_mut(a: &mut Array) -> Option<&mut Vec<Self>> {
                if let Array::$variant(v) = a { Some(v) } else { None }
            }
            fn wrap(v: Vec<Self>) -> Array {
                Array::$variant(v)
            }
        }
    };
}
elem_type!(u32, U32);
elem_type!(f32, F32);
elem_type!(Vector, Vector);
elem_type!(Stress, Stress);

/// The index of a declared field; an unknown name is a registration error (a pass binding a
/// resource its scheme does not declare), refused by `Recording::check` before an engine runs the recording.
pub fn index_of(decls: &[FieldDecl], name: &str) -> usize {
    decls.iter().position(|d| d.name == name).unwrap_or_else(|| panic!("no field named {name:?} is declared"))
}

/// The CPU engine's arrays, one per declared field it holds, and the spare of each carried field
/// (the gather's destination, as on the GPU).
#[derive(Clone, Debug)]
pub struct Arrays {
    pub decls: &'static [FieldDecl],
    data: Vec<Array>,
    spare: Vec<Array>,
}

impl Arrays {
    pub fn new(decls: &'static [FieldDecl], sizes: &Sizes) -> Self {
        let mk = |d: &FieldDecl| Array::zeroed(d.elem, if d.on_cpu() { sizes.len(d.extent) as usize } else { 0 });
        let spare = decls.iter().map(|d| if d.carried() { mk(d) } else { Array::zeroed(d.elem, 0) }).collect();
        Arrays { decls, data: decls.iter().map(mk).collect(), spare }
    }

    pub fn array(&self, name: &str) -> &Array {
        &self.data[index_of(self.decls, name)]
    }

    pub fn array_mut(&mut self, name: &str) -> &mut Array {
        &mut self.data[index_of(self.decls, name)]
    }

    pub fn get<T: ElemType>(&self, name: &str) -> &[T] {
        T::of(self.array(name)).unwrap_or_else(|| panic!("field {name:?} has another element type"))
    }

    pub fn get_mut<T: ElemType>(&mut self, name: &str) -> &mut Vec<T> {
        T::of_mut(self.array_mut(name)).unwrap_or_else(|| panic!("field {name:?} has another element type"))
    }

    /// Moves a field out (so that a twin can write it while reading others); `put` returns it.
    pub fn take<T: ElemType>(&mut self, name: &str) -> Vec<T> {
        std::mem::take(self.get_mut(name))
    }

    pub fn put<T: ElemType>(&mut self, name: &str, v: Vec<T>) {
        *self.get_mut(name) = v;
    }

    /// The arrays of `places`, each borrowed once (None for a scratch place).
    pub fn disjoint<const N: usize>(&mut self, places: [Place; N]) -> [Option<&mut Array>; N] {
        let key = |p: Place| match p {
            Place::Field(f) => Some((false, index_of(self.decls, f))),
            Place::Spare(f) => Some((true, index_of(self.decls, f))),
            Place::Scratch => None,
        };
        let keys = places.map(key);
        let mut out: [Option<&mut Array>; N] = std::array::from_fn(|_| None);
        let current = self.data.iter_mut().enumerate().map(|(k, a)| ((false, k), a));
        for (at, a) in current.chain(self.spare.iter_mut().enumerate().map(|(k, a)| ((true, k), a))) {
            let mut hits = keys.iter().enumerate().filter(|(_, k)| **k == Some(at)).map(|(j, _)| j);
            if let Some(j) = hits.next() {
                assert!(hits.next().is_none(), "{:?} is bound twice by one op", places[j]);
                out[j] = Some(a);
            }
        }
        out
    }

    /// Makes a carried field's spare (just written by its gather) current, and the old array
    /// its spare, as the GPU's two buffers of a carried field swap.
    pub fn swap_spare(&mut self, name: &str) {
        let k = index_of(self.decls, name);
        std::mem::swap(&mut self.data[k], &mut self.spare[k]);
    }
}

/// Where a binding of an op lives on the CPU: a field's array, the other array of a carried
/// field (a gather's destination), or nowhere (the scan's scratch, which only the GPU has).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Place {
    Field(&'static str),
    Spare(&'static str),
    Scratch,
}

/// The step state by id: every carried field marked `checkpoint`, in declared order (what a
/// checkpoint holds and a run restarts from).
#[derive(Clone, Debug, PartialEq)]
pub struct StepState {
    pub fields: Vec<(&'static str, Array)>,
}

impl StepState {
    pub fn get<T: ElemType>(&self, name: &str) -> &[T] {
        let (_, a) = self.fields.iter().find(|(n, _)| *n == name).unwrap_or_else(|| panic!("no state field {name:?}"));
        T::of(a).expect("element type")
    }

    pub fn get_mut<T: ElemType>(&mut self, name: &str) -> &mut Vec<T> {
        let (_, a) =
            self.fields.iter_mut().find(|(n, _)| *n == name).unwrap_or_else(|| panic!("no state field {name:?}"));
        T::of_mut(a).expect("element type")
    }

    pub fn particles(&self) -> usize {
        self.fields.first().map_or(0, |(_, a)| a.len())
    }

    /// Bytes per particle of the state of `decls` (28 for the paper's scheme in 2-D).
    pub fn record_bytes(decls: &[FieldDecl]) -> u64 {
        decls.iter().filter(|d| d.checkpointed()).map(|d| d.elem.bytes()).sum()
    }

    /// The fields one after another, each a little-endian array by id.
    pub fn encode(&self) -> Vec<u8> {
        self.fields.iter().flat_map(|(_, a)| a.bytes().iter().copied()).collect()
    }

    /// The inverse of `encode` for the fields of `decls`; Err if the length does not fit.
    pub fn decode(decls: &'static [FieldDecl], bytes: &[u8]) -> Result<StepState, String> {
        let rec = Self::record_bytes(decls);
        if rec == 0 || !(bytes.len() as u64).is_multiple_of(rec) {
            return Err(format!(
                "{} bytes of particle state are not a whole number of {rec}-byte records",
                bytes.len()
            ));
        }
        let n = bytes.len() as u64 / rec;
        let mut at = 0usize;
        let mut fields = Vec::new();
        for d in decls.iter().filter(|d| d.checkpointed()) {
            let len = (n * d.elem.bytes()) as usize;
            let a = Array::from_bytes(d.elem, &bytes[at..at + len]).expect("whole elements");
            fields.push((d.name, a));
            at += len;
        }
        Ok(StepState { fields })
    }
}
