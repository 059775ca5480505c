//! The passes: each is one unit — a shader of `shaders/` (its WGSL, which alone declares its
//! bindings: `crate::shaders`), the domain each entry point is dispatched over, and its CPU twin,
//! the Rust function in `src/core/passes/<shader name>.rs` with the same loop order and
//! arithmetic order. There is no list of passes besides the schemes' recordings: the registry is
//! what they record (`crate::schemes::registry`). The paper's scheme's passes (density,
//! surface_eos_strain, force, nearest_pressure) are 2-D, and so are their shaders
//! (`#dimensions 2`): the 3-D build has neither.
//!
//! Both engines bind each binding to the field of its name (`fields`, declared per scheme; a
//! gather's `srcK`/`dstK` to the field of its slot K and that field's other buffer, the scan's
//! `scan_in`/`scan_out` to the fields the pass names: `PassDef::place`). The CPU twin takes the
//! fields as the struct the build script generates from its shader (`tables::NAME::Bindings`),
//! so that what the twin reads and writes is checked against the shader by the compiler. How to
//! add a pass: docs/passes.md.

/// `twin_of!(shader, f)`: the `Twin` that binds an op's fields as `shaders/<shader>.wgsl` declares
/// them (`tables::<shader>::Bindings`) and calls `f(bindings, args)`.
macro_rules! twin_of {
    ($shader:ident, $f:expr) => {
        |arrays, at, args| {
            use crate::shaders::tables::$shader::{Bindings, SHADER};
            assert_eq!(at.pass.shader.name, SHADER.name, "pass {}: its twin binds another shader", at.pass.name);
            $f(Bindings::bind(arrays, &|b| at.pass.place(b, at.slots)), args)
        }
    };
}

pub mod cell_sort;
pub mod delta_force;
#[cfg(feature = "dim2")]
pub mod density;
pub mod density_step;
pub mod flow;
#[cfg(feature = "dim2")]
pub mod force;
pub mod gather;
pub mod gather3;
pub mod gather_id;
pub mod gauges;
pub mod grid_count;
pub mod grid_scan;
pub mod grid_scatter;
#[cfg(target_arch = "x86_64")]
pub(crate) mod lanes;
pub mod leapfrog;
#[cfg(feature = "dim2")]
pub mod nearest_pressure;
#[cfg(feature = "dim2")]
pub mod surface_eos_strain;
pub mod twin;
pub mod wall_loads;
pub mod wall_pressure;

use crate::fields::{Arrays, Elem, Place};
use crate::shaders::{Binding, Role, Shader};
use twin::TwinArgs;

/// The domain an entry point is dispatched over: one invocation per element.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Domain {
    Particles,
    Cells,
    /// The watched wall particles (at least one workgroup).
    Watched,
    /// The wave gauges (at least one workgroup).
    Gauges,
    /// The REDUCE strided partial sums of a reduction.
    Reduce,
    /// A single invocation (`@workgroup_size(1)`).
    Single,
}

/// One entry point of a pass.
#[derive(Clone, Copy, Debug)]
pub struct Entry {
    pub name: &'static str,
    pub domain: Domain,
}

pub const fn entry(name: &'static str, domain: Domain) -> Entry {
    Entry { name, domain }
}

/// How the GPU engine runs a pass.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum GpuForm {
    /// `Params` at binding 0, the step uniform at 1 (dynamic offset), storage from 2 on, each
    /// bound to the field of its name.
    Particle,
    /// The multi-level scan (`engine::gpu::scan`): its own uniform and scratch; `scan_in` is
    /// the field `input`, `scan_out` the field `output`.
    Scan { input: &'static str, output: &'static str },
}

/// The CPU twin of a pass: runs it on the CPU engine's fields as one op of a recording binds
/// them. A fault stops the step (the GPU records it in the `faults` words and the engine reads
/// them after the batch). Written with `twin_of!`, which binds the fields as the shader declares
/// them.
pub type Twin = fn(&mut Arrays, &Binds, &mut TwinArgs) -> Result<(), crate::shared::faults::Fault>;

/// A pass as one op of a recording binds it: the pass, and the fields of a gather's slots
/// (empty for a dispatch).
pub struct Binds {
    pub pass: &'static PassDef,
    pub slots: &'static [&'static str],
}

/// A pass, declared once.
pub struct PassDef {
    /// The pass's name (profiles, messages): its shader's, or a variant of it (the gathers).
    pub name: &'static str,
    pub shader: &'static Shader,
    /// The field type the shader's generic `Elem` stands for (the gathers), placed before the
    /// imports as `alias Elem = …;`.
    pub generic: Option<Elem>,
    /// The values of the shader's pipeline-overridable constants (`override NAME: T;`).
    pub overrides: &'static [(&'static str, f64)],
    pub entries: &'static [Entry],
    pub form: GpuForm,
    pub twin: Twin,
}

impl std::fmt::Debug for PassDef {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name)
    }
}

impl PassDef {
    /// A pass of one shader, named after it.
    pub const fn of(shader: &'static Shader, entries: &'static [Entry], twin: Twin) -> Self {
        PassDef { name: shader.name, shader, generic: None, overrides: &[], entries, form: GpuForm::Particle, twin }
    }

    /// The storage bindings of its shader, by binding number.
    pub fn bindings(&self) -> impl Iterator<Item = &'static Binding> {
        self.shader.storage()
    }

    /// The full WGSL of the pass for a workgroup size.
    pub fn compose(&self, workgroup: u32) -> Result<String, String> {
        let defines = self.generic.map_or_else(String::new, |e| format!("alias Elem = {};\n", e.wgsl()));
        crate::shaders::compose(self.shader, &defines, workgroup)
    }

    /// Where a binding of this pass lives, given the fields of a gather's slots (empty for other
    /// ops): the field of its name; a gather slot's field for `srcK` and its other buffer for
    /// `dstK`; for the scan the fields its form names, and scratch for the rest.
    pub fn place(&self, b: &Binding, slots: &[&'static str]) -> Place {
        let slot = |k: u32| slots.get(k as usize).copied();
        match (self.form, b.role) {
            (GpuForm::Scan { input, .. }, Role::ScanIn) => Place::Field(input),
            (GpuForm::Scan { output, .. }, Role::ScanOut) => Place::Field(output),
            (GpuForm::Scan { .. }, _) => Place::Scratch,
            (GpuForm::Particle, Role::Src(k)) => slot(k).map_or(Place::Field(b.name), Place::Field),
            (GpuForm::Particle, Role::Dst(k)) => slot(k).map_or(Place::Field(b.name), Place::Spare),
            (GpuForm::Particle, _) => Place::Field(b.name),
        }
    }
}
