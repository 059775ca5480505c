//! A scheme's recording prepared for the GPU: each op resolved to its pipelines, bind group and
//! workgroup counts. Carried fields alternate between their two buffers from step to step, so
//! the step is prepared twice, once for each buffer the carried fields start in.

use super::buffers::FieldBuffers;
use super::pipelines::Pass;
use crate::fields::{Place, index_of};
use crate::passes::Domain;
use crate::schemes::Scheme;
use crate::schemes::recording::Op;

/// The element counts the dispatch domains resolve to.
#[derive(Clone, Copy, Debug)]
pub struct Domains {
    pub particles: u32,
    pub cells: u32,
    pub watched: u32,
    pub gauges: u32,
    pub reduce: u32,
    pub workgroup: u32,
}

impl Domains {
    pub fn groups(&self, d: Domain) -> u32 {
        let n = match d {
            Domain::Particles => self.particles,
            Domain::Cells => self.cells,
            Domain::Watched => self.watched,
            Domain::Gauges => self.gauges,
            Domain::Reduce => self.reduce,
            Domain::Single => return 1,
        };
        n.div_ceil(self.workgroup).max(1)
    }
}

/// One op, ready to encode.
pub enum Prepared {
    Clear(wgpu::Buffer),
    Dispatch {
        pass: usize,
        bind: wgpu::BindGroup,
        groups: Vec<u32>,
    },
    /// The multi-level scan (its bind groups live in `GpuScan`).
    Scan {
        pass: usize,
    },
}

/// A prepared op with its recording op and the buffer each field sits in after it.
pub struct Step {
    pub op: &'static Op,
    pub prepared: Prepared,
    pub parity_after: Vec<usize>,
}

/// The three phases of a step, prepared for one starting parity.
pub struct Program {
    pub advance: Vec<Step>,
    pub compute: Vec<Step>,
    pub probe: Vec<Step>,
}

/// What preparing needs: the device, the compiled passes, the field buffers and the uniforms.
pub struct Context<'a> {
    pub device: &'a wgpu::Device,
    pub passes: &'a [Pass],
    pub fields: &'a FieldBuffers,
    pub params: &'a wgpu::Buffer,
    pub steps: &'a wgpu::Buffer,
    pub domains: Domains,
}

impl Program {
    /// The step of `scheme` with every carried field starting in buffer `parity`.
    pub fn new(cx: &Context, scheme: &Scheme, parity: usize) -> Self {
        let mut par = vec![parity; scheme.fields.len()];
        let rec = scheme.recording;
        let mut phase = |ops: &mut dyn Iterator<Item = &'static Op>| ops.map(|op| prepare(cx, op, &mut par)).collect();
        let advance = phase(&mut rec.advance.iter());
        let compute = phase(&mut rec.compute());
        let probe = phase(&mut rec.probe.iter());
        Program { advance, compute, probe }
    }
}

/// Index of a pass among the compiled ones.
pub fn pass_index(passes: &[Pass], def: &crate::passes::PassDef) -> usize {
    passes.iter().position(|p| p.def.name == def.name).expect("every pass of the recording is compiled")
}

fn prepare(cx: &Context, op: &'static Op, par: &mut [usize]) -> Step {
    let decls = cx.fields.decls;
    let at = |name: &str, par: &[usize]| cx.fields.get(name, par[index_of(decls, name)]);
    let prepared = match *op {
        Op::Clear(f) => Prepared::Clear(at(f, par).clone()),
        Op::Dispatch(def) | Op::Gather { pass: def, .. } => {
            let pass = pass_index(cx.passes, def);
            match def.form {
                crate::passes::GpuForm::Scan { .. } => Prepared::Scan { pass },
                crate::passes::GpuForm::Particle => {
                    let storage: Vec<(u32, &wgpu::Buffer)> = def
                        .bindings()
                        .map(|b| {
                            let buffer = match op.place(b) {
                                Place::Field(f) => at(f, par),
                                Place::Spare(f) => cx.fields.other(f, par[index_of(decls, f)]),
                                Place::Scratch => unreachable!("a particle pass binds fields only"),
                            };
                            (b.binding, buffer)
                        })
                        .collect();
                    let bind = cx.passes[pass].bind(cx.device, cx.params, cx.steps, &storage);
                    let groups = def.entries.iter().map(|e| cx.domains.groups(e.domain)).collect();
                    Prepared::Dispatch { pass, bind, groups }
                }
            }
        }
    };
    if let Op::Gather { fields, .. } = *op {
        for f in fields {
            let k = index_of(decls, f);
            par[k] = 1 - par[k];
        }
    }
    Step { op, prepared, parity_after: par.to_vec() }
}
