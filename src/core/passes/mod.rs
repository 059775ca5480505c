//! The passes: each is one unit — a shader of `shaders/` (its WGSL, which alone declares its
//! bindings: `crate::shaders`), the domain each entry point is dispatched over, and its CPU twin,
//! the Rust function in `src/core/passes/<shader name>.rs` with the same loop order and
//! arithmetic order. There is no list of passes besides the schemes' recordings: the registry is
//! what they record (`crate::schemes::registry`).
//!
//! The GPU engine binds each binding to the field of its name (`fields`, declared per scheme;
//! a gather's `srcK`/`dstK` and the scan's `scan_in`/`scan_out` to the fields the op or the pass
//! names); the CPU twin reaches the same fields through `TwinArgs::arrays`, which refuses a name
//! the shader does not bind and a write to a binding it only reads. How to add a pass:
//! docs/passes.md.

pub mod cell_sort;
pub mod delta_force;
pub mod density;
pub mod density_step;
pub mod flow;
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
pub mod nearest_pressure;
pub mod surface_eos_strain;
pub mod twin;
pub mod wall_loads;
pub mod wall_pressure;

use crate::shaders::{Binding, Shader};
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

/// The CPU twin of a pass: runs it on the CPU engine's fields. A fault stops the step (the GPU
/// records it in the `faults` words and the engine reads them after the batch).
pub type Twin = fn(&mut TwinArgs) -> Result<(), crate::shared::faults::Fault>;

/// A pass, declared once.
pub struct PassDef {
    /// The pass's name (profiles, messages): its shader's, or a variant of it (the gathers).
    pub name: &'static str,
    pub shader: &'static Shader,
    /// WGSL placed before the imports (the element type of a generic pass such as `gather`).
    pub defines: &'static str,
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
        PassDef { name: shader.name, shader, defines: "", entries, form: GpuForm::Particle, twin }
    }

    /// The storage bindings of its shader, by binding number.
    pub fn bindings(&self) -> impl Iterator<Item = &'static Binding> {
        self.shader.storage()
    }

    /// The full WGSL of the pass for a workgroup size.
    pub fn compose(&self, workgroup: u32) -> Result<String, String> {
        crate::shaders::compose(self.shader, self.defines, workgroup)
    }

    /// The field a binding of this pass is bound to, given the fields of a gather's slots
    /// (empty for other ops), unless it is the scan's scratch: the binding's own name; a gather
    /// slot's field for `srcK`/`dstK`; for the scan the fields its form names.
    pub fn field_of(&self, binding: &'static str, slots: &[&'static str]) -> Option<&'static str> {
        match (self.form, binding) {
            (GpuForm::Scan { input, .. }, "scan_in") => Some(input),
            (GpuForm::Scan { output, .. }, "scan_out") => Some(output),
            (GpuForm::Scan { .. }, _) => None,
            (GpuForm::Particle, b) => match gather_slot(b) {
                Some(k) if !slots.is_empty() => slots.get(k).copied(),
                _ => Some(b),
            },
        }
    }
}

/// The binding names of gather slot k: (`src`, `dst`), (`src1`, `dst1`), …
pub fn slot_names(k: usize) -> (&'static str, &'static str) {
    const SRC: [&str; 3] = ["src", "src1", "src2"];
    const DST: [&str; 3] = ["dst", "dst1", "dst2"];
    (SRC[k], DST[k])
}

/// The slot of a gather binding: `src`/`dst` → 0, `src1`/`dst1` → 1, …
pub fn gather_slot(binding: &str) -> Option<usize> {
    let rest = binding.strip_prefix("src").or_else(|| binding.strip_prefix("dst"))?;
    if rest.is_empty() { Some(0) } else { rest.parse().ok() }
}
