//! What a CPU twin runs on: the CPU engine's fields seen through the bindings of the pass's
//! shader. A twin names what it reads and writes by the shader's binding names; a name the
//! shader does not bind, or a write to a binding it only reads, is a registration error that
//! stops the step with a panic naming the pass (every test that runs a step finds it), so the
//! twin's names are checked against the one declaration of the bindings, the WGSL.

use super::{PassDef, slot_names};
use crate::fields::{Arrays, ElemType};
use crate::shared::neighbours::NeighbourLists;
use crate::shared::params::{SimParams, StepUniform};
use sloshsph_facade::StepProbes;

/// The CPU engine's fields as one op of a recording binds them: the op's pass, and for a
/// gather the fields of its slots.
pub struct BoundArrays<'a> {
    arrays: &'a mut Arrays,
    pass: &'static PassDef,
    slots: &'static [&'static str],
}

impl<'a> BoundArrays<'a> {
    pub fn new(arrays: &'a mut Arrays, pass: &'static PassDef, slots: &'static [&'static str]) -> Self {
        BoundArrays { arrays, pass, slots }
    }

    /// The field bound to `binding`, checking that the shader declares it (and, with `write`,
    /// that it may write it).
    fn field(&self, binding: &str, write: bool) -> &'static str {
        let decl = self.pass.shader.storage().find(|b| b.name == binding).unwrap_or_else(|| {
            panic!(
                "pass {}: its twin uses `{binding}`, which shaders/{}.wgsl does not bind",
                self.pass.name, self.pass.shader.name
            )
        });
        if write && !decl.writes() {
            panic!(
                "pass {}: its twin writes `{binding}`, which shaders/{}.wgsl binds read-only",
                self.pass.name, self.pass.shader.name
            );
        }
        self.pass
            .field_of(decl.name, self.slots)
            .unwrap_or_else(|| panic!("pass {}: `{binding}` is scratch", self.pass.name))
    }

    /// A binding's field, read.
    pub fn get<T: ElemType>(&self, binding: &str) -> &[T] {
        self.arrays.get(self.field(binding, false))
    }

    /// Moves a written binding's field out (so that the twin can write it while reading others);
    /// `put` returns it.
    pub fn take<T: ElemType>(&mut self, binding: &str) -> Vec<T> {
        let f = self.field(binding, true);
        self.arrays.take(f)
    }

    pub fn put<T: ElemType>(&mut self, binding: &str, v: Vec<T>) {
        let f = self.field(binding, true);
        self.arrays.put(f, v);
    }

    /// The gather slots of the op: `src`/`dst`, `src1`/`dst1`, … (empty for a dispatch).
    pub fn slots(&self) -> usize {
        self.slots.len()
    }

    /// Gathers slot k: `f(src, dst)` with the field's current array and its spare, after which
    /// the spare (now written) becomes the field and the old array its spare, as the GPU's two
    /// buffers of a carried field swap.
    pub fn gather_slot<T: ElemType>(&mut self, k: usize, f: impl FnOnce(&[u32], &[T], &mut [T])) {
        let (src, dst) = slot_names(k);
        let field = self.field(src, false);
        assert_eq!(field, self.field(dst, true), "pass {}: slot {k} binds two fields", self.pass.name);
        let old = self.arrays.take::<T>(field);
        let mut new = self.arrays.take_spare::<T>(field);
        f(self.get("sorted"), &old, &mut new);
        self.arrays.put(field, new);
        self.arrays.put_spare(field, old);
    }
}

/// What a twin runs on: the op's fields, the parameters and the step's uniform.
pub struct TwinArgs<'a> {
    pub params: &'a SimParams,
    pub step: StepUniform,
    pub arrays: BoundArrays<'a>,
    /// The neighbour lists of the CPU's fast path (None: every pass walks the grid, as the
    /// shaders do). `density` records them, the later passes of the step replay them.
    pub lists: Option<&'a mut NeighbourLists>,
    /// Where the probe passes put the step's measurements.
    pub probes: &'a mut StepProbes,
    /// Whether this step's probes are read (`ProbeSteps`): when not, a pass may leave out work
    /// whose only reader is a probe (the wall particles' loads of `delta_force`).
    pub probes_read: bool,
}
