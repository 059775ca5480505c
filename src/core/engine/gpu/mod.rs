//! The GPU engine: a scheme's recording as WGSL compute passes over field buffers that live on
//! the device; many steps per submission (one command encoder for a batch), probes read back
//! once per batch.

pub mod buffers;
pub mod context;
pub mod pipelines;
pub mod program;
pub mod readback;
pub mod scan;

use super::Start;
use super::backend::{Backend, BatchFailure, ParticleSnapshot, snapshot_fields};
use crate::fields::REDUCE;
use crate::fields::{Array, Life, Sizes, StepState, index_of};
use crate::passes::{GpuForm, PassDef};
use crate::schemes::Scheme;
use crate::schemes::recording::Op;
use crate::shaders::names;
use crate::shared::faults::Fault;
use crate::shared::params::{Drive, SimParams, StepUniform};
use buffers::FieldBuffers;
use context::GpuContext;
use pipelines::Pass;
use program::{Domains, Prepared, Program, Step};
use readback::{Timestamps, read_back};
use scan::GpuScan;
use sloshsph_facade::StepProbes;
use wgpu::util::DeviceExt;

/// Reads a field's bytes by name (after an op of `GpuEngine::step_observed`).
pub type FieldReader<'a> = &'a dyn Fn(&str) -> Vec<u8>;

/// Fault words per step slot (`faults::WORDS`).
pub const FAULTS: u64 = crate::shared::faults::WORDS;
/// Uniform offsets must be multiples of this (the WebGPU minimum alignment).
const STEP_STRIDE: u64 = 256;
/// Default workgroup size of the particle passes: 256 was the fastest of 32, 64, 128 and 256 on
/// lavapipe (docs/performance.md); not yet measured on a hardware GPU.
pub const DEFAULT_WORKGROUP: u32 = 256;

/// The sizes of a run's fields on the GPU.
pub fn sizes(params: &SimParams, n: usize, batch: usize) -> Sizes {
    Sizes::of(params, n, batch)
}

/// The probe outputs a batch reads back — the scheme's batch outputs, in declared order — with
/// their bytes for a batch of `s.batch` steps.
fn probe_outputs(scheme: &Scheme, s: &Sizes) -> Vec<(&'static str, u64)> {
    scheme
        .fields
        .iter()
        .filter(|d| matches!(d.life, Life::BatchOut { .. }))
        .map(|d| (d.name, s.len(d.extent) * d.elem.bytes()))
        .collect()
}

/// The staging buffer's size: a batch's probes, or the largest field.
fn staging_bytes(scheme: &Scheme, s: &Sizes) -> u64 {
    let largest = scheme.fields.iter().map(|d| s.len(d.extent) * d.elem.bytes()).max().unwrap_or(0);
    let probes: u64 = probe_outputs(scheme, s).iter().map(|(_, b)| b + 16).sum();
    (probes + 64).max(largest + 16).max(64)
}

/// The bytes of GPU memory a run holds: field buffers (both copies of carried ones), the scan's
/// level buffers, the step uniforms and the staging buffer.
pub fn memory_bytes(scheme: &Scheme, s: &Sizes) -> u64 {
    let scan_levels = 2 * 4 * (s.cells + 1).div_ceil(scan::BLOCK as u64) + 64;
    buffers::field_bytes(scheme.fields, s) + scan_levels + s.batch * STEP_STRIDE + staging_bytes(scheme, s)
}

pub struct GpuEngine {
    ctx: GpuContext,
    pub params: SimParams,
    scheme: Scheme,
    passes: Vec<Pass>,
    fields: FieldBuffers,
    steps_uniform: wgpu::Buffer,
    scan: Option<GpuScan>,
    /// The step prepared for carried fields in buffer 0 and in buffer 1.
    programs: [Program; 2],
    staging: wgpu::Buffer,
    sizes: Sizes,
    /// The buffer the carried fields sit in now.
    parity: usize,
    /// Steps computed so far.
    computed: u64,
    /// The last computed step is not advanced yet.
    pending: bool,
    timestamps: Option<Timestamps>,
    profile_sum: Vec<(&'static str, f64)>,
    profile_batches: u32,
}

impl GpuEngine {
    /// Uploads the start's step state and prepares the scheme's recording for batches of up to
    /// `batch_cap` steps.
    pub fn new(ctx: GpuContext, start: &Start, batch_cap: usize, workgroup: u32) -> Self {
        let Start { scheme, params, state, inputs, steps } = *start;
        scheme.recording.check(scheme.fields).expect("a scheme's recording is consistent (tested)");
        let d = &ctx.device;
        let n = state.particles();
        let sizes = sizes(&params, n, batch_cap);
        let ids: Vec<u32> = (0..n as u32).collect();
        let mut init: Vec<(&str, &[u8])> = state.fields.iter().map(|(k, a)| (*k, a.bytes())).collect();
        init.extend([(names::ID, bytemuck::cast_slice(&ids)), (names::INDEX_OF_ID, bytemuck::cast_slice(&ids))]);
        let inputs = inputs.arrays(&scheme);
        init.extend(inputs.iter().map(|(k, a)| (*k, a.bytes())));
        let fields = FieldBuffers::new(d, scheme.fields, &sizes, &init);
        let params_buf = d.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("params"),
            contents: bytemuck::bytes_of(&params),
            usage: wgpu::BufferUsages::UNIFORM,
        });
        let steps_uniform = d.create_buffer(&wgpu::BufferDescriptor {
            label: Some("steps"),
            size: STEP_STRIDE * batch_cap as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let passes = compile(d, &scheme, workgroup);
        let scan = scan_for(d, &passes, &fields, sizes.cells as u32 + 1);
        let domains = Domains {
            particles: n as u32,
            cells: sizes.cells as u32,
            watched: params.n_watched,
            gauges: params.n_gauges,
            reduce: REDUCE as u32,
            workgroup,
        };
        let cx = program::Context {
            device: d,
            passes: &passes,
            fields: &fields,
            params: &params_buf,
            steps: &steps_uniform,
            domains,
        };
        let programs = [Program::new(&cx, &scheme, 0), Program::new(&cx, &scheme, 1)];
        let staging = d.create_buffer(&wgpu::BufferDescriptor {
            label: Some("staging"),
            size: staging_bytes(&scheme, &sizes),
            usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let timed = scheme.recording.ops().filter(|op| op.pass().is_some()).count() as u32;
        let timestamps = ctx.timestamps.then(|| Timestamps::new(d, timed));
        GpuEngine {
            ctx,
            params,
            scheme,
            passes,
            fields,
            steps_uniform,
            scan,
            programs,
            staging,
            sizes,
            parity: 0,
            computed: steps,
            pending: false,
            timestamps,
            profile_sum: Vec::new(),
            profile_batches: 0,
        }
    }

    /// The device (tests use it to destroy the device and check that nothing panics).
    pub fn device(&self) -> &wgpu::Device {
        &self.ctx.device
    }

    pub fn adapter_name(&self) -> String {
        format!("{} ({:?}, {:?})", self.ctx.info.name, self.ctx.info.backend, self.ctx.info.device_type)
    }

    /// Encodes the steps of a phase. Untimed, consecutive dispatches share one compute pass
    /// (wgpu orders them by their buffer use, and fewer passes cost less on every driver);
    /// `timed`: each op gets its own pass with timestamps, from query pair `timed` on.
    fn encode(&self, enc: &mut wgpu::CommandEncoder, steps: &[Step], offset: u32, timed: Option<&mut u32>) {
        if self.timestamps.is_some() && timed.is_some() {
            return self.encode_timed(enc, steps, offset, timed);
        }
        let mut open: Option<wgpu::ComputePass<'static>> = None;
        for s in steps {
            if let Prepared::Clear(buf) = &s.prepared {
                drop(open.take());
                enc.clear_buffer(buf, 0, None);
                continue;
            }
            let c = open.get_or_insert_with(|| enc.begin_compute_pass(&Default::default()).forget_lifetime());
            self.record_op(c, &s.prepared, offset);
        }
    }

    /// One op in its own compute pass, with its begin and end timestamps.
    fn encode_timed(&self, enc: &mut wgpu::CommandEncoder, steps: &[Step], offset: u32, timed: Option<&mut u32>) {
        let (Some(t), Some(k)) = (&self.timestamps, timed) else { return };
        for s in steps {
            let pass = match &s.prepared {
                Prepared::Clear(buf) => {
                    enc.clear_buffer(buf, 0, None);
                    continue;
                }
                Prepared::Dispatch { pass, .. } | Prepared::Scan { pass } => &self.passes[*pass],
            };
            *k += 1;
            let tw = wgpu::ComputePassTimestampWrites {
                query_set: &t.set,
                beginning_of_pass_write_index: Some(2 * (*k - 1)),
                end_of_pass_write_index: Some(2 * (*k - 1) + 1),
            };
            let mut c = enc.begin_compute_pass(&wgpu::ComputePassDescriptor {
                label: Some(pass.def.name),
                timestamp_writes: Some(tw),
            });
            self.record_op(&mut c, &s.prepared, offset);
        }
    }

    /// The dispatches of one prepared op into a compute pass.
    fn record_op(&self, c: &mut wgpu::ComputePass<'_>, op: &Prepared, offset: u32) {
        match op {
            Prepared::Dispatch { pass, bind, groups } => {
                c.set_bind_group(0, bind, &[offset]);
                for (pipeline, &g) in self.passes[*pass].pipelines.iter().zip(groups) {
                    c.set_pipeline(pipeline);
                    c.dispatch_workgroups(g, 1, 1);
                }
            }
            Prepared::Scan { pass } => {
                self.scan.as_ref().expect("a scan pass has its levels").record(&self.passes[*pass], c)
            }
            Prepared::Clear(_) => unreachable!("clears are encoder commands"),
        }
    }

    /// Encodes step `i` of a batch (its advance phase when `advance`).
    fn encode_step(&self, enc: &mut wgpu::CommandEncoder, i: usize, advance: bool, timed: bool) {
        let prog = &self.programs[(self.parity + i) % 2];
        let offset = (i as u64 * STEP_STRIDE) as u32;
        let mut k = 0u32;
        let mut q = timed.then_some(&mut k);
        if advance {
            self.encode(enc, &prog.advance, offset, q.as_deref_mut());
        } else if let Some(k) = q.as_deref_mut() {
            *k += prog.advance.iter().filter(|s| !matches!(s.prepared, Prepared::Clear(_))).count() as u32;
        }
        self.encode(enc, &prog.compute, offset, q.as_deref_mut());
        self.encode(enc, &prog.probe, offset, q);
    }

    fn write_uniforms(&self, drives: &[Drive]) {
        let mut uniform = vec![0u8; STEP_STRIDE as usize * drives.len()];
        let size = std::mem::size_of::<StepUniform>();
        for (i, &d) in drives.iter().enumerate() {
            let global = self.computed + i as u64;
            let s = StepUniform::new(d, global == 1, i as u32);
            uniform[i * STEP_STRIDE as usize..][..size].copy_from_slice(bytemuck::bytes_of(&s));
        }
        self.ctx.queue.write_buffer(&self.steps_uniform, 0, &uniform);
    }

    /// Clears the probe outputs a batch accumulates into with atomics.
    fn clear_batch_outputs(&self, enc: &mut wgpu::CommandEncoder) {
        for d in self.scheme.fields {
            if d.life == (crate::fields::Life::BatchOut { cleared: true }) {
                enc.clear_buffer(self.fields.get(d.name, 0), 0, None);
            }
        }
    }

    fn compute_batch(&mut self, drives: &[Drive], out: &mut Vec<StepProbes>) -> Result<(), BatchFailure> {
        let nb = drives.len();
        self.write_uniforms(drives);
        let mut enc = self.ctx.device.create_command_encoder(&Default::default());
        self.clear_batch_outputs(&mut enc);
        for i in 0..nb {
            self.encode_step(&mut enc, i, i > 0 || self.pending, i + 1 == nb);
        }
        let s = Sizes { batch: nb as u64, ..self.sizes };
        let outputs = probe_outputs(&self.scheme, &s);
        let parts: Vec<_> = outputs.iter().map(|&(name, bytes)| (self.fields.get(name, 0), bytes)).collect();
        let d = read_back(&self.ctx, &self.staging, enc, &parts, self.timestamps.as_ref())
            .map_err(|detail| BatchFailure { index: 0, fault: Fault::Device, detail: Some(detail) })?;
        self.read_profile();
        self.computed += s.batch;
        self.parity = (self.parity + nb) % 2;
        self.pending = true;
        let named: Vec<(&str, &[u8])> = outputs.iter().zip(&d).map(|((n, _), b)| (*n, b.as_slice())).collect();
        decode_probes(&named, &s, out)
    }

    fn read_profile(&mut self) {
        let Some(secs) = self.timestamps.as_ref().and_then(|t| t.seconds(&self.ctx)) else { return };
        let timed = self.scheme.recording.ops().filter_map(|op| op.pass());
        for (def, s) in timed.zip(secs) {
            match self.profile_sum.iter_mut().find(|(n, _)| *n == def.name) {
                Some((_, t)) => *t += s,
                None => self.profile_sum.push((def.name, s)),
            }
        }
        self.profile_batches += 1;
    }

    /// Reads fields back (current buffers), in groups that fit the staging buffer.
    pub fn read_fields(&self, names: &[&str], parity_of: impl Fn(&str) -> usize) -> Result<Vec<Vec<u8>>, String> {
        let mut out = Vec::new();
        let mut group: Vec<(&wgpu::Buffer, u64)> = Vec::new();
        let mut size = 0;
        for n in names {
            let bytes = self.fields.len_bytes(n);
            let b = bytes.div_ceil(8) * 8;
            if size + b > self.staging.size() && !group.is_empty() {
                let enc = self.ctx.device.create_command_encoder(&Default::default());
                out.extend(read_back(&self.ctx, &self.staging, enc, &group, None)?);
                group.clear();
                size = 0;
            }
            group.push((self.fields.get(n, parity_of(n)), bytes));
            size += b;
        }
        let enc = self.ctx.device.create_command_encoder(&Default::default());
        out.extend(read_back(&self.ctx, &self.staging, enc, &group, None)?);
        Ok(out)
    }

    /// Fields in id order, as arrays.
    fn fields_by_id(&self, fields: &[&'static str]) -> Result<Vec<(&'static str, Array)>, String> {
        let mut all: Vec<&str> = fields.to_vec();
        all.push(names::ID);
        let data = self.read_fields(&all, |_| self.parity)?;
        let id: Vec<u32> = bytemuck::pod_collect_to_vec(&data[fields.len()]);
        Ok(fields
            .iter()
            .zip(&data)
            .map(|(n, b)| {
                let elem = self.scheme.fields[index_of(self.scheme.fields, n)].elem;
                (*n, Array::from_bytes(elem, b).expect("whole elements").by_id(&id))
            })
            .collect())
    }

    /// One step (slot 0 of the batch buffers) submitted op by op, with `seen(op, read)` after
    /// each, where `read(name)` reads a field as it is then (the per-dispatch twin test).
    pub fn step_observed(&mut self, drive: Drive, seen: &mut dyn FnMut(&Op, FieldReader)) -> Result<(), String> {
        self.write_uniforms(&[drive]);
        let mut enc = self.ctx.device.create_command_encoder(&Default::default());
        self.clear_batch_outputs(&mut enc);
        self.ctx.queue.submit([enc.finish()]);
        let prog = &self.programs[self.parity];
        let phases: [&[Step]; 3] = [if self.pending { &prog.advance } else { &[] }, &prog.compute, &prog.probe];
        for s in phases.into_iter().flatten() {
            let mut enc = self.ctx.device.create_command_encoder(&Default::default());
            self.encode(&mut enc, std::slice::from_ref(s), 0, None);
            self.ctx.queue.submit([enc.finish()]);
            let read = |name: &str| {
                let par = s.parity_after[index_of(self.scheme.fields, name)];
                self.read_fields(&[name], |_| par).expect("the device answers").remove(0)
            };
            seen(s.op, &read);
        }
        self.computed += 1;
        self.parity = 1 - self.parity;
        self.pending = true;
        Ok(())
    }
}

/// Compiles every pass the scheme's recording uses, each once.
fn compile(device: &wgpu::Device, scheme: &Scheme, workgroup: u32) -> Vec<Pass> {
    let mut defs: Vec<&'static PassDef> = Vec::new();
    for op in scheme.recording.ops() {
        if let Some(p) = op.pass()
            && !defs.iter().any(|d| d.name == p.name)
        {
            defs.push(p);
        }
    }
    defs.into_iter().map(|d| Pass::new(device, d, workgroup)).collect()
}

/// The scan's level buffers and bind groups, for the scan pass if the recording has one.
fn scan_for(device: &wgpu::Device, passes: &[Pass], fields: &FieldBuffers, n: u32) -> Option<GpuScan> {
    let (pass, input, output) = passes.iter().find_map(|p| match p.def.form {
        GpuForm::Scan { input, output } => Some((p, input, output)),
        GpuForm::Particle => None,
    })?;
    Some(GpuScan::new(device, pass, n, fields.get(input, 0), fields.get(output, 0)))
}

/// The probes of each step of a batch, stopping at the first step with a fault (checked in the
/// order the CPU engine meets them: grid, density band, accelerations).
fn decode_probes(d: &[(&str, &[u8])], s: &Sizes, out: &mut Vec<StepProbes>) -> Result<(), BatchFailure> {
    let (nw, nc, ng) = (s.watched as usize, s.columns as usize, s.gauges as usize);
    let ns = crate::passes::wall_loads::SUMS;
    let get = |name: &str| d.iter().find(|(n, _)| *n == name).map_or(&[][..], |(_, b)| *b);
    let wall: Vec<f32> = bytemuck::pod_collect_to_vec(get(names::WALL_P));
    let cols: Vec<u32> = bytemuck::pod_collect_to_vec(get(names::COLUMNS));
    let energy: Vec<f32> = bytemuck::pod_collect_to_vec(get(names::ENERGY));
    let eta: Vec<f32> = bytemuck::pod_collect_to_vec(get(names::ETA));
    let forces: Vec<f32> = bytemuck::pod_collect_to_vec(get(names::WALL_FORCE));
    let faults: Vec<u32> = bytemuck::pod_collect_to_vec(get(names::FAULTS));
    let slot = |v: &[f32], k: usize, i: usize| if v.is_empty() { Vec::new() } else { v[i * k..(i + 1) * k].to_vec() };
    for i in 0..s.batch as usize {
        let e = &faults[i * FAULTS as usize..(i + 1) * FAULTS as usize];
        let fault = if e[0] != 0 {
            Some(Fault::OutsideGrid { id: (e[0] - 1) as usize, x: f32::NAN, y: f32::NAN })
        } else if e[1] != 0 {
            Some(Fault::Density { id: (e[1] - 1) as usize, ratio: f32::NAN })
        } else if e[2] != 0 {
            Some(Fault::NonFinite { id: (e[2] - 1) as usize })
        } else {
            None
        };
        if let Some(fault) = fault {
            return Err(BatchFailure { index: i, fault, detail: None });
        }
        out.push(StepProbes {
            wall_pressure: wall[i * nw..(i + 1) * nw].to_vec(),
            column_top: cols[i * nc..(i + 1) * nc].iter().map(|&c| decode_order(c)).collect(),
            kinetic_energy: energy[REDUCE + i] as f64,
            gauges: slot(&eta, ng, i),
            wall_force: if forces.is_empty() { Vec::new() } else { slot(&forces[REDUCE * ns..], ns, i) },
        });
    }
    Ok(())
}

/// Order-preserving u32 code of an f32 (twin of `order_code` in probes.wgsl) and its inverse;
/// code 0 is an empty column.
pub fn decode_order(c: u32) -> f32 {
    if c == 0 {
        f32::NEG_INFINITY
    } else if c & 0x8000_0000 != 0 {
        f32::from_bits(c & 0x7fff_ffff)
    } else {
        f32::from_bits(!c)
    }
}

impl Backend for GpuEngine {
    fn describe(&self) -> String {
        format!("gpu: {}", self.adapter_name())
    }

    fn compute_steps(&mut self, drives: &[Drive], out: &mut Vec<StepProbes>) -> Result<(), BatchFailure> {
        for chunk in drives.chunks(self.sizes.batch as usize) {
            self.compute_batch(chunk, out)?;
        }
        Ok(())
    }

    fn snapshot(&mut self) -> Result<ParticleSnapshot, String> {
        Ok(ParticleSnapshot::from_fields(&self.fields_by_id(&snapshot_fields(self.scheme.fields))?))
    }

    fn advance_pending(&mut self) -> Result<(), String> {
        if !self.pending {
            return Ok(());
        }
        let s = StepUniform::new(Drive::default(), self.computed == 1, 0);
        self.ctx.queue.write_buffer(&self.steps_uniform, 0, bytemuck::bytes_of(&s));
        let mut enc = self.ctx.device.create_command_encoder(&Default::default());
        self.encode(&mut enc, &self.programs[self.parity].advance, 0, None);
        self.ctx.queue.submit([enc.finish()]);
        let polled = self.ctx.device.poll(wgpu::PollType::wait_indefinitely());
        if let Some(f) = self.ctx.fault() {
            return Err(f);
        }
        polled.map_err(|e| format!("waiting for the device failed: {e}"))?;
        self.pending = false;
        Ok(())
    }

    fn step_state(&mut self) -> Result<StepState, String> {
        let names: Vec<&'static str> = self.scheme.fields.iter().filter(|d| d.checkpointed()).map(|d| d.name).collect();
        Ok(StepState { fields: self.fields_by_id(&names)? })
    }

    fn profile(&self) -> Option<Vec<(String, f64)>> {
        (self.profile_batches > 0)
            .then(|| self.profile_sum.iter().map(|(n, s)| (n.to_string(), s / self.profile_batches as f64)).collect())
    }
}
