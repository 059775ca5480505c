//! The step as a recording: a scheme lists its passes once, in order, and both engines run that
//! list — the CPU engine by calling each pass's twin, the GPU engine by encoding the dispatches
//! (many steps per submission). Profiling names, the per-dispatch twin test and the timestamp
//! queries all come from the same list.
//!
//! A step has three phases, kept apart because a run can stop between them: `advance` (the
//! integration of the previous step, skipped before the first step), `compute` (the neighbour
//! grid, the gathers into cell order, then the physics at the new positions) and `probe`
//! (measurements of the computed step). The grid is the same for every scheme: `GRID`.

use crate::fields::{Elem, FieldDecl, Life, Place, index_of};
use crate::passes::{PassDef, cell_sort, grid_count, grid_scan, grid_scatter};
use crate::shaders::names;
use crate::shaders::{Binding, WgslElem};

/// One operation of a step.
#[derive(Clone, Copy, Debug)]
pub enum Op {
    /// Zero a field (counters the next pass accumulates into with atomics).
    Clear(&'static str),
    /// Run every entry point of a pass, each binding bound to the field of its name.
    Dispatch(&'static PassDef),
    /// Run a gather pass for carried fields of one type: bindings `src`/`dst` are the first
    /// field and its other buffer, `src1`/`dst1` the second, …; each other buffer then becomes
    /// its field.
    Gather { pass: &'static PassDef, fields: &'static [&'static str] },
}

/// The counting sort into the neighbour grid, every scheme's first ops of a step: the cell
/// histogram, its exclusive scan, the scatter into cells and the sort of each cell by id.
pub const GRID: &[Op] = &[
    Op::Clear(names::CELL_COUNT),
    Op::Clear(names::CURSOR),
    Op::Dispatch(&grid_count::PASS),
    Op::Dispatch(&grid_scan::PASS),
    Op::Dispatch(&grid_scatter::PASS),
    Op::Dispatch(&cell_sort::PASS),
];

impl Op {
    /// The name profiling and test messages use.
    pub fn label(&self) -> String {
        match self {
            Op::Clear(f) => format!("clear({f})"),
            Op::Dispatch(p) => p.name.to_string(),
            Op::Gather { pass, fields } => format!("{}({})", pass.name, fields.join(",")),
        }
    }

    pub fn pass(&self) -> Option<&'static PassDef> {
        match *self {
            Op::Clear(_) => None,
            Op::Dispatch(p) | Op::Gather { pass: p, .. } => Some(p),
        }
    }

    /// The fields of a gather's slots (empty for other ops).
    pub fn slots(&self) -> &'static [&'static str] {
        if let Op::Gather { fields, .. } = *self { fields } else { &[] }
    }

    /// Where a binding of this op lives (`PassDef::place`; a clear's field for a clear).
    pub fn place(&self, b: &Binding) -> Place {
        match *self {
            Op::Gather { pass, .. } | Op::Dispatch(pass) => pass.place(b, self.slots()),
            Op::Clear(f) => Place::Field(f),
        }
    }

    /// The field a binding of this op is bound to (a gather's `srcK` and `dstK` are its field K;
    /// None for the scan's scratch).
    pub fn field_of(&self, b: &Binding) -> Option<&'static str> {
        match self.place(b) {
            Place::Field(f) | Place::Spare(f) => Some(f),
            Place::Scratch => None,
        }
    }

    /// The fields this op binds, with whether it writes each.
    pub fn bound_fields(&self) -> Vec<(&'static str, bool)> {
        match *self {
            Op::Clear(f) => vec![(f, true)],
            _ => {
                let p = self.pass().expect("a pass");
                p.bindings().filter_map(|b| self.field_of(b).map(|f| (f, b.writes()))).collect()
            }
        }
    }

    /// The fields this op writes.
    pub fn writes(&self) -> Vec<&'static str> {
        self.bound_fields().into_iter().filter(|(_, w)| *w).map(|(f, _)| f).collect()
    }
}

/// A scheme's step.
#[derive(Clone, Copy, Debug)]
pub struct Recording {
    pub advance: &'static [Op],
    /// After `GRID`: the gathers of the carried fields into cell order.
    pub gathers: &'static [Op],
    /// After the gathers: the physics of the step.
    pub physics: &'static [Op],
    pub probe: &'static [Op],
}

impl Recording {
    /// The ops of the compute phase: the grid, the gathers, the physics.
    pub fn compute(&self) -> impl Iterator<Item = &'static Op> {
        GRID.iter().chain(self.gathers).chain(self.physics)
    }

    /// Every op of a step in order: advance, compute, probe.
    pub fn ops(&self) -> impl Iterator<Item = &'static Op> {
        self.advance.iter().chain(self.compute()).chain(self.probe)
    }

    /// The passes in step order, each once (the profile's rows).
    pub fn passes(&self) -> Vec<&'static PassDef> {
        let mut v: Vec<&'static PassDef> = Vec::new();
        for p in self.ops().filter_map(|op| op.pass()) {
            if !v.iter().any(|q| q.name == p.name) {
                v.push(p);
            }
        }
        v
    }

    /// Checks the recording against its fields: every binding names a declared field of its
    /// element type and layout and writes no input (`binding_errors`), every pass sets its
    /// shader's overrides, and every carried field is gathered exactly once per step (so both
    /// buffers of every field swap together and two sets of GPU bind groups serve every step).
    pub fn check(&self, fields: &[FieldDecl]) -> Result<(), String> {
        for op in self.ops() {
            for (n, _) in op.bound_fields() {
                if !fields.iter().any(|d| d.name == n) {
                    return Err(format!("{}: binds {n:?}, which the scheme does not declare", op.label()));
                }
            }
            if let Some(e) = binding_errors(op, fields).into_iter().next() {
                return Err(e);
            }
            if let Op::Gather { fields: gathered, .. } = op
                && let Some(f) = gathered.iter().find(|f| !fields[index_of(fields, f)].carried())
            {
                return Err(format!("{}: {f} is not a carried field", op.label()));
            }
        }
        for d in fields.iter().filter(|d| d.carried()) {
            let n: usize = self
                .gathers
                .iter()
                .map(|op| {
                    if let Op::Gather { fields, .. } = op { fields.iter().filter(|f| **f == d.name).count() } else { 0 }
                })
                .sum();
            if n != 1 {
                return Err(format!("the carried field {} is gathered {n} times a step (must be once)", d.name));
            }
        }
        let misplaced = |ops: &[Op], gathers: bool| ops.iter().any(|op| matches!(op, Op::Gather { .. }) != gathers);
        if misplaced(self.gathers, true) || [self.advance, self.physics, self.probe].iter().any(|p| misplaced(p, false))
        {
            return Err("gathers belong to the gather list of the compute phase, and only gathers".into());
        }
        Ok(())
    }
}

/// What an op binds that its fields do not allow: an array of another element type or element
/// size than the field's (a generic `Elem` is the pass's `generic`), a write to a field set once
/// at the start; and overrides its pass and its shader disagree on.
pub fn binding_errors(op: &Op, fields: &[FieldDecl]) -> Vec<String> {
    let Some(pass) = op.pass() else { return Vec::new() };
    let shader = pass.shader;
    let mut out = Vec::new();
    for b in pass.bindings() {
        let Some(d) = op.field_of(b).and_then(|f| fields.iter().find(|d| d.name == f)) else { continue };
        let elem = match b.elem {
            WgslElem::U32 | WgslElem::AtomicU32 => Some(Elem::U32),
            WgslElem::F32 => Some(Elem::F32),
            WgslElem::Vector => Some(Elem::Vector),
            WgslElem::Stress => Some(Elem::Stress),
            WgslElem::Generic => pass.generic,
            WgslElem::Struct => None,
        };
        let at = format!("{}: `{}` of shaders/{}.wgsl", op.label(), b.name, shader.name);
        if elem != Some(d.elem) {
            out.push(format!("{at} is an array of {elem:?}, the field {} is {:?}", d.name, d.elem));
        } else if b.elem != WgslElem::Generic && u64::from(b.stride) != d.elem.bytes() {
            out.push(format!("{at} has {}-byte elements, the field {}'s are {}", b.stride, d.name, d.elem.bytes()));
        }
        if b.writes() && d.life == Life::Input {
            out.push(format!("{at} writes {}, an input set once at the start", d.name));
        }
    }
    let set: Vec<&str> = pass.overrides.iter().map(|(n, _)| *n).collect();
    if !shader.overrides.iter().all(|n| set.contains(n)) || !set.iter().all(|n| shader.overrides.contains(n)) {
        out.push(format!(
            "{}: sets the overrides {set:?}, shaders/{}.wgsl declares {:?}",
            op.label(),
            shader.name,
            shader.overrides
        ));
    }
    out
}
