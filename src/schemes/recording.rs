//! The step as a recording: a scheme lists its passes once, in order, and both engines run that
//! list — the CPU engine by calling each pass's twin, the GPU engine by encoding the dispatches
//! (many steps per submission). Profiling names, the per-dispatch twin test and the timestamp
//! queries all come from the same list.
//!
//! A step has three phases, kept apart because a run can stop between them: `advance` (the
//! integration of the previous step, skipped before the first step), `compute` (grid, gather,
//! physics at the new positions) and `probe` (measurements of the computed step).

use crate::fields::{FieldDecl, index_of};
use crate::passes::{Access, PassDef};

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

    /// The field a binding of this op is bound to (a gather's `srcK` and `dstK` are its field K).
    pub fn field_of(&self, binding: &'static str) -> &'static str {
        match (*self, gather_slot(binding)) {
            (Op::Gather { fields, .. }, Some(k)) => fields[k],
            _ => binding,
        }
    }

    /// The fields this op writes.
    pub fn writes(&self) -> Vec<&'static str> {
        match *self {
            Op::Clear(f) => vec![f],
            _ => {
                let p = self.pass().expect("a pass");
                p.bindings.iter().filter(|b| b.access == Access::Write).map(|b| self.field_of(b.name)).collect()
            }
        }
    }
}

/// The field slot of a gather binding: `src`/`dst` → 0, `src1`/`dst1` → 1, …
pub fn gather_slot(binding: &str) -> Option<usize> {
    let rest = binding.strip_prefix("src").or_else(|| binding.strip_prefix("dst"))?;
    if rest.is_empty() { Some(0) } else { rest.parse().ok() }
}

/// A scheme's step.
#[derive(Clone, Copy, Debug)]
pub struct Recording {
    pub advance: &'static [Op],
    pub compute: &'static [Op],
    pub probe: &'static [Op],
}

impl Recording {
    /// Every op of a step in order: advance, compute, probe.
    pub fn ops(&self) -> impl Iterator<Item = &'static Op> {
        self.advance.iter().chain(self.compute).chain(self.probe)
    }

    /// The passes in step order, each once (the profile's rows).
    pub fn pass_names(&self) -> Vec<&'static str> {
        let mut names = Vec::new();
        for op in self.ops() {
            if let Some(p) = op.pass()
                && !names.contains(&p.name)
            {
                names.push(p.name);
            }
        }
        names
    }

    /// Checks the recording against its fields: every binding names a declared field, and every
    /// carried field is gathered exactly once per step (so both buffers of every field swap
    /// together and two sets of GPU bind groups serve every step).
    pub fn check(&self, fields: &[FieldDecl]) -> Result<(), String> {
        for op in self.ops() {
            let names: Vec<&str> = match op {
                Op::Clear(f) => vec![f],
                _ => op.pass().expect("a pass").bindings.iter().map(|b| op.field_of(b.name)).collect(),
            };
            for n in names {
                if !fields.iter().any(|d| d.name == n) {
                    return Err(format!("{}: binds {n:?}, which the scheme does not declare", op.label()));
                }
            }
            if let Op::Gather { fields: gathered, .. } = op
                && let Some(f) = gathered.iter().find(|f| !fields[index_of(fields, f)].carried())
            {
                return Err(format!("{}: {f} is not a carried field", op.label()));
            }
        }
        for d in fields.iter().filter(|d| d.carried()) {
            let n = self
                .compute
                .iter()
                .map(|op| {
                    if let Op::Gather { fields, .. } = op { fields.iter().filter(|f| **f == d.name).count() } else { 0 }
                })
                .sum::<usize>();
            if n != 1 {
                return Err(format!("the carried field {} is gathered {n} times a step (must be once)", d.name));
            }
        }
        if self.advance.iter().chain(self.probe).any(|op| matches!(op, Op::Gather { .. })) {
            return Err("gathers belong to the compute phase".into());
        }
        Ok(())
    }
}
