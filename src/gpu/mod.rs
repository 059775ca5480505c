//! The GPU backend: the whole step as WGSL compute passes over particle state that lives in
//! storage buffers; many steps per submission, probes read back once per batch.
//!
//! Per step (one command encoder for the whole batch): leap-frog of the previous step, clear the
//! cell counters, grid count → scan → scatter → cell sort → reorder (state set A → B) → density →
//! surface/EOS/strain → force → probes. The two state sets swap roles every step.

pub mod context;
pub mod pipelines;
pub mod scan;

use crate::backend::{Backend, BatchFailure, BoundaryState, ParticleSnapshot};
use crate::cpu::probes::REDUCE;
use crate::cpu::{Fault, StepProbes};
use crate::params::{SimParams, StepUniform};
use context::GpuContext;
use pipelines::{Pass, bind, particle_pass, scan_pass};
use scan::GpuScan;
use wgpu::util::DeviceExt;

/// Fault words per step slot (twin of FAULTS in prelude.wgsl).
const FAULTS: u64 = 3;

/// The most storage buffers one pass binds (reorder and probes).
pub const MAX_STORAGE_BUFFERS: u32 = 12;
/// Uniform offsets must be multiples of this (the WebGPU minimum alignment).
const STEP_STRIDE: u64 = 256;
/// Default workgroup size of the particle passes: 256 was the fastest of 32, 64, 128 and 256 on
/// lavapipe (docs/performance.md); not yet measured on a hardware GPU.
pub const DEFAULT_WORKGROUP: u32 = 256;

/// The passes timed by `--profile`, in step order.
pub const PASS_NAMES: [&str; 10] = [
    "leapfrog",
    "grid_count",
    "grid_scan",
    "grid_scatter",
    "cell_sort",
    "reorder",
    "density",
    "surface_eos_strain",
    "force",
    "probes",
];

struct StateSet {
    pos: wgpu::Buffer,
    vel: wgpu::Buffer,
    vpred: wgpu::Buffer,
    kind: wgpu::Buffer,
    id: wgpu::Buffer,
}

/// Bind groups of the passes that read the state set `k` (index by set).
struct SetBindings {
    grid_count: wgpu::BindGroup,
    cell_sort: wgpu::BindGroup,
    /// reorder from this set into the other
    reorder: wgpu::BindGroup,
    density: wgpu::BindGroup,
    surface: wgpu::BindGroup,
    force: wgpu::BindGroup,
    probes: wgpu::BindGroup,
    leapfrog: wgpu::BindGroup,
}

struct Passes {
    grid_count: Pass,
    grid_scatter: Pass,
    cell_sort: Pass,
    reorder: Pass,
    density: Pass,
    surface: Pass,
    force: Pass,
    probes: Pass,
    leapfrog: Pass,
    scan: Pass,
}

/// Every per-step array of the GPU, read back for comparison with the CPU twin's `CpuState`.
#[derive(Clone, Debug, PartialEq)]
pub struct PassArrays {
    pub pos: Vec<[f32; 2]>,
    pub vel: Vec<[f32; 2]>,
    pub vpred: Vec<[f32; 2]>,
    pub kind: Vec<u32>,
    pub id: Vec<u32>,
    pub cell: Vec<u32>,
    pub cell_count: Vec<u32>,
    pub cell_start: Vec<u32>,
    pub sorted: Vec<u32>,
    pub index_of_id: Vec<u32>,
    pub rho_sum: Vec<f32>,
    pub rho: Vec<f32>,
    pub stress: Vec<[f32; 4]>,
    pub acc: Vec<[f32; 2]>,
    /// The kinetic-energy partial sums of the last step's probes.
    pub energy_partials: Vec<f32>,
}

/// Buffers kept only so that `pass_arrays` can read them.
struct WorkBuffers {
    cell: wgpu::Buffer,
    start: wgpu::Buffer,
    sorted: wgpu::Buffer,
    index_of_id: wgpu::Buffer,
    rho_sum: wgpu::Buffer,
    acc: wgpu::Buffer,
}

pub struct GpuSolver {
    ctx: GpuContext,
    work: WorkBuffers,
    pub params: SimParams,
    workgroup: u32,
    passes: Passes,
    sets: [StateSet; 2],
    bindings: [SetBindings; 2],
    scatter_bind: wgpu::BindGroup,
    scan: GpuScan,
    steps_uniform: wgpu::Buffer,
    count: wgpu::Buffer,
    cursor: wgpu::Buffer,
    rho: wgpu::Buffer,
    stress: wgpu::Buffer,
    wall_p: wgpu::Buffer,
    columns: wgpu::Buffer,
    energy: wgpu::Buffer,
    error: wgpu::Buffer,
    staging: wgpu::Buffer,
    /// The set that holds the current state.
    cur: usize,
    /// Steps computed so far.
    computed: u64,
    /// The last computed step is not advanced yet.
    pending: bool,
    batch_cap: usize,
    n_cells: u32,
    timestamps: Option<(wgpu::QuerySet, wgpu::Buffer, wgpu::Buffer)>,
    profile_sum: Vec<f64>,
    profile_batches: u32,
}

fn storage(device: &wgpu::Device, bytes: u64, label: &str) -> wgpu::Buffer {
    device.create_buffer(&wgpu::BufferDescriptor {
        label: Some(label),
        size: bytes.max(16),
        usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    })
}

fn storage_init(device: &wgpu::Device, contents: &[u8], label: &str) -> wgpu::Buffer {
    let mut padded = contents.to_vec();
    padded.resize(contents.len().max(16), 0);
    device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some(label),
        contents: &padded,
        usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC | wgpu::BufferUsages::COPY_DST,
    })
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

/// The bytes of GPU memory a run of `n` particles, `cells` grid cells and the given probes
/// and batch holds (all buffers).
pub fn memory_bytes(n: u64, cells: u64, watched: u64, columns: u64, batch: u64) -> u64 {
    let per_particle = 2 * (8 + 8 + 8 + 4 + 4) + 4 + 4 + 4 + 4 + 4 + 16 + 8;
    let per_cell = 4 * 4 + 4; // count, cursor, start, scan levels (bounded by one more)
    let probes = batch * (watched + columns + 2) * 4 * 2 + batch * STEP_STRIDE;
    n * per_particle + cells * per_cell + probes
}

impl GpuSolver {
    /// Uploads the particles (id order) and builds every pipeline and bind group.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        ctx: GpuContext,
        params: SimParams,
        pos: &[[f32; 2]],
        vel: &[[f32; 2]],
        kind: &[u32],
        watched: &[u32],
        batch_cap: usize,
        workgroup: u32,
    ) -> Self {
        Self::with_state(ctx, params, pos, vel, vel, kind, watched, batch_cap, workgroup, 0)
    }

    /// As `new`, from a state at a step boundary after `steps` steps (a checkpoint).
    #[allow(clippy::too_many_arguments)]
    pub fn with_state(
        ctx: GpuContext,
        params: SimParams,
        pos: &[[f32; 2]],
        vel: &[[f32; 2]],
        vpred: &[[f32; 2]],
        kind: &[u32],
        watched: &[u32],
        batch_cap: usize,
        workgroup: u32,
        steps: u64,
    ) -> Self {
        let d = &ctx.device;
        let n = pos.len() as u64;
        let n_cells = params.grid_nx * params.grid_ny;
        let ids: Vec<u32> = (0..n as u32).collect();
        let set = |k: usize| StateSet {
            pos: storage_init(d, bytemuck::cast_slice(pos), &format!("pos{k}")),
            vel: storage_init(d, bytemuck::cast_slice(vel), &format!("vel{k}")),
            vpred: storage_init(d, bytemuck::cast_slice(vpred), &format!("vpred{k}")),
            kind: storage_init(d, bytemuck::cast_slice(kind), &format!("kind{k}")),
            id: storage_init(d, bytemuck::cast_slice(&ids), &format!("id{k}")),
        };
        let sets = [set(0), set(1)];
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
        let cell = storage(d, 4 * n, "cell");
        let count = storage(d, 4 * (n_cells as u64 + 1), "count");
        let cursor = storage(d, 4 * n_cells as u64, "cursor");
        let start = storage(d, 4 * (n_cells as u64 + 1), "cell_start");
        let sorted = storage(d, 4 * n, "sorted");
        let index_of_id = storage_init(d, bytemuck::cast_slice(&ids), "index_of_id");
        let rho_sum = storage(d, 4 * n, "rho_sum");
        let rho = storage(d, 4 * n, "rho");
        let stress = storage(d, 16 * n, "stress");
        let acc = storage(d, 8 * n, "acc");
        let watched_buf = storage_init(d, bytemuck::cast_slice(watched), "watched");
        let nw = params.n_watched as u64;
        let nc = params.n_columns as u64;
        let b = batch_cap as u64;
        let wall_p = storage(d, 4 * nw * b, "wall_p");
        let columns = storage(d, 4 * nc * b, "columns");
        // REDUCE partial sums (scratch), then one total per step of the batch.
        let energy = storage(d, 4 * (REDUCE as u64 + b), "energy");
        // FAULTS words per step: outside the grid, density out of band, non-finite acceleration.
        let error = storage(d, 4 * FAULTS * b, "error");
        let staging = d.create_buffer(&wgpu::BufferDescriptor {
            label: Some("staging"),
            // Big enough for the probes of a batch and for the largest single array.
            size: (4 * (nw + nc + 1 + FAULTS) * b + 4 * REDUCE as u64 + 32)
                .max(16 * n + 16)
                .max(4 * (n_cells as u64 + 1) + 16)
                .max(64),
            usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });

        let passes = Passes {
            grid_count: particle_pass(d, &pipelines::GRID_COUNT, workgroup, &["grid_count"]),
            grid_scatter: particle_pass(d, &pipelines::GRID_SCATTER, workgroup, &["grid_scatter"]),
            cell_sort: particle_pass(d, &pipelines::CELL_SORT, workgroup, &["cell_sort"]),
            reorder: particle_pass(d, &pipelines::REORDER, workgroup, &["reorder"]),
            density: particle_pass(d, &pipelines::DENSITY, workgroup, &["density"]),
            surface: particle_pass(d, &pipelines::SURFACE_EOS_STRAIN, workgroup, &["surface_eos_strain"]),
            force: particle_pass(d, &pipelines::FORCE, workgroup, &["force"]),
            probes: particle_pass(
                d,
                &pipelines::PROBES,
                workgroup,
                &["probe_walls", "probe_columns", "probe_energy_partials", "probe_energy_total"],
            ),
            leapfrog: particle_pass(d, &pipelines::LEAPFROG, workgroup, &["leapfrog"]),
            scan: scan_pass(d),
        };
        let pb = &params_buf;
        let su = &steps_uniform;
        let bindings_for = |k: usize| {
            let s = &sets[k];
            let o = &sets[1 - k];
            SetBindings {
                grid_count: bind(d, &passes.grid_count, pb, su, &[&s.pos, &s.id, &cell, &count, &error]),
                cell_sort: bind(d, &passes.cell_sort, pb, su, &[&start, &s.id, &sorted]),
                reorder: bind(
                    d,
                    &passes.reorder,
                    pb,
                    su,
                    &[
                        &sorted,
                        &s.pos,
                        &s.vel,
                        &s.vpred,
                        &s.kind,
                        &s.id,
                        &o.pos,
                        &o.vel,
                        &o.vpred,
                        &o.kind,
                        &o.id,
                        &index_of_id,
                    ],
                ),
                density: bind(d, &passes.density, pb, su, &[&start, &s.pos, &rho_sum]),
                surface: bind(
                    d,
                    &passes.surface,
                    pb,
                    su,
                    &[&start, &s.pos, &s.vpred, &rho_sum, &rho, &stress, &s.id, &error],
                ),
                force: bind(
                    d,
                    &passes.force,
                    pb,
                    su,
                    &[&start, &s.pos, &s.vpred, &s.kind, &rho, &stress, &acc, &s.id, &error],
                ),
                probes: bind(
                    d,
                    &passes.probes,
                    pb,
                    su,
                    &[
                        &start,
                        &s.pos,
                        &s.vpred,
                        &s.kind,
                        &s.id,
                        &rho,
                        &stress,
                        &watched_buf,
                        &index_of_id,
                        &wall_p,
                        &columns,
                        &energy,
                    ],
                ),
                leapfrog: bind(d, &passes.leapfrog, pb, su, &[&s.kind, &acc, &s.pos, &s.vel, &s.vpred]),
            }
        };
        let bindings = [bindings_for(0), bindings_for(1)];
        let scatter_bind = bind(d, &passes.grid_scatter, pb, su, &[&cell, &start, &cursor, &sorted]);
        let scan = GpuScan::new(d, &passes.scan, n_cells + 1, &count, &start);
        let timestamps = ctx.timestamps.then(|| {
            let k = 2 * PASS_NAMES.len() as u32;
            let qs = d.create_query_set(&wgpu::QuerySetDescriptor {
                label: Some("profile"),
                ty: wgpu::QueryType::Timestamp,
                count: k,
            });
            let resolve = d.create_buffer(&wgpu::BufferDescriptor {
                label: Some("profile resolve"),
                size: 8 * k as u64,
                usage: wgpu::BufferUsages::QUERY_RESOLVE | wgpu::BufferUsages::COPY_SRC,
                mapped_at_creation: false,
            });
            let read = d.create_buffer(&wgpu::BufferDescriptor {
                label: Some("profile read"),
                size: 8 * k as u64,
                usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            });
            (qs, resolve, read)
        });
        GpuSolver {
            ctx,
            work: WorkBuffers { cell, start, sorted, index_of_id, rho_sum, acc },
            params,
            workgroup,
            passes,
            sets,
            bindings,
            scatter_bind,
            scan,
            steps_uniform,
            count,
            cursor,
            rho,
            stress,
            wall_p,
            columns,
            energy,
            error,
            staging,
            cur: 0,
            computed: steps,
            pending: false,
            batch_cap,
            n_cells,
            timestamps,
            profile_sum: vec![0.0; PASS_NAMES.len()],
            profile_batches: 0,
        }
    }

    /// The device (tests use it to destroy the device and check that nothing panics).
    pub fn device(&self) -> &wgpu::Device {
        &self.ctx.device
    }

    pub fn batch_capacity(&self) -> usize {
        self.batch_cap
    }

    pub fn adapter_name(&self) -> String {
        format!("{} ({:?}, {:?})", self.ctx.info.name, self.ctx.info.backend, self.ctx.info.device_type)
    }

    fn groups(&self, n: u32) -> u32 {
        n.div_ceil(self.workgroup)
    }

    /// Begins a compute pass, timed as pass `k` of PASS_NAMES when profiling this step.
    fn pass<'e>(&'e self, enc: &'e mut wgpu::CommandEncoder, k: usize, timed: bool) -> wgpu::ComputePass<'e> {
        let tw = match (&self.timestamps, timed) {
            (Some((qs, _, _)), true) => Some(wgpu::ComputePassTimestampWrites {
                query_set: qs,
                beginning_of_pass_write_index: Some(2 * k as u32),
                end_of_pass_write_index: Some(2 * k as u32 + 1),
            }),
            _ => None,
        };
        enc.begin_compute_pass(&wgpu::ComputePassDescriptor { label: Some(PASS_NAMES[k]), timestamp_writes: tw })
    }

    fn record_leapfrog(&self, enc: &mut wgpu::CommandEncoder, offset: u32, timed: bool) {
        let n = self.params.n_particles;
        let mut c = self.pass(enc, 0, timed);
        c.set_pipeline(self.passes.leapfrog.pipeline("leapfrog"));
        c.set_bind_group(0, &self.bindings[self.cur].leapfrog, &[offset]);
        c.dispatch_workgroups(self.groups(n), 1, 1);
    }

    fn record_compute(&mut self, enc: &mut wgpu::CommandEncoder, offset: u32, timed: bool) {
        let n = self.params.n_particles;
        let cur = self.cur;
        enc.clear_buffer(&self.count, 0, None);
        enc.clear_buffer(&self.cursor, 0, None);
        let b = &self.bindings[cur];
        let p = &self.passes;
        {
            let mut c = self.pass(enc, 1, timed);
            c.set_pipeline(p.grid_count.pipeline("grid_count"));
            c.set_bind_group(0, &b.grid_count, &[offset]);
            c.dispatch_workgroups(self.groups(n), 1, 1);
        }
        {
            let mut c = self.pass(enc, 2, timed);
            self.scan.record(&p.scan, &mut c);
        }
        {
            let mut c = self.pass(enc, 3, timed);
            c.set_pipeline(p.grid_scatter.pipeline("grid_scatter"));
            c.set_bind_group(0, &self.scatter_bind, &[offset]);
            c.dispatch_workgroups(self.groups(n), 1, 1);
        }
        {
            let mut c = self.pass(enc, 4, timed);
            c.set_pipeline(p.cell_sort.pipeline("cell_sort"));
            c.set_bind_group(0, &b.cell_sort, &[offset]);
            c.dispatch_workgroups(self.groups(self.n_cells), 1, 1);
        }
        {
            let mut c = self.pass(enc, 5, timed);
            c.set_pipeline(p.reorder.pipeline("reorder"));
            c.set_bind_group(0, &b.reorder, &[offset]);
            c.dispatch_workgroups(self.groups(n), 1, 1);
        }
        // The state now lives in the other set.
        let b = &self.bindings[1 - cur];
        {
            let mut c = self.pass(enc, 6, timed);
            c.set_pipeline(p.density.pipeline("density"));
            c.set_bind_group(0, &b.density, &[offset]);
            c.dispatch_workgroups(self.groups(n), 1, 1);
        }
        {
            let mut c = self.pass(enc, 7, timed);
            c.set_pipeline(p.surface.pipeline("surface_eos_strain"));
            c.set_bind_group(0, &b.surface, &[offset]);
            c.dispatch_workgroups(self.groups(n), 1, 1);
        }
        {
            let mut c = self.pass(enc, 8, timed);
            c.set_pipeline(p.force.pipeline("force"));
            c.set_bind_group(0, &b.force, &[offset]);
            c.dispatch_workgroups(self.groups(n), 1, 1);
        }
        {
            let mut c = self.pass(enc, 9, timed);
            c.set_bind_group(0, &b.probes, &[offset]);
            c.set_pipeline(p.probes.pipeline("probe_walls"));
            c.dispatch_workgroups(self.groups(self.params.n_watched).max(1), 1, 1);
            c.set_pipeline(p.probes.pipeline("probe_columns"));
            c.dispatch_workgroups(self.groups(n), 1, 1);
            c.set_pipeline(p.probes.pipeline("probe_energy_partials"));
            c.dispatch_workgroups(self.groups(REDUCE as u32), 1, 1);
            c.set_pipeline(p.probes.pipeline("probe_energy_total"));
            c.dispatch_workgroups(1, 1, 1);
        }
        self.cur = 1 - cur;
    }

    /// Copies `bytes` of each source into the staging buffer and reads them back.
    /// Maps `buffer`, waits and checks the device: an error or a lost device is an Err.
    fn map_and_wait(&self, buffer: &wgpu::Buffer) -> Result<(), String> {
        let status = std::sync::Arc::new(std::sync::Mutex::new(None::<Result<(), String>>));
        let s2 = status.clone();
        buffer.slice(..).map_async(wgpu::MapMode::Read, move |r| {
            if let Ok(mut g) = s2.lock() {
                *g = Some(r.map_err(|e| e.to_string()));
            }
        });
        let polled = self.ctx.device.poll(wgpu::PollType::wait_indefinitely());
        if let Some(f) = self.ctx.fault() {
            return Err(f);
        }
        polled.map_err(|e| format!("waiting for the device failed: {e}"))?;
        match status.lock().ok().and_then(|g| g.clone()) {
            Some(Ok(())) => Ok(()),
            Some(Err(e)) => Err(format!("reading results back failed: {e}")),
            None => Err("the device did not finish the read-back".into()),
        }
    }

    fn read_back(&self, mut enc: wgpu::CommandEncoder, parts: &[(&wgpu::Buffer, u64)]) -> Result<Vec<Vec<u8>>, String> {
        let mut off = 0;
        let mut spans = vec![];
        for (buf, bytes) in parts {
            enc.copy_buffer_to_buffer(buf, 0, &self.staging, off, *bytes);
            spans.push((off, *bytes));
            off += bytes.div_ceil(8) * 8;
        }
        if let Some((qs, resolve, read)) = &self.timestamps {
            let k = 2 * PASS_NAMES.len() as u32;
            enc.resolve_query_set(qs, 0..k, resolve, 0);
            enc.copy_buffer_to_buffer(resolve, 0, read, 0, 8 * k as u64);
        }
        self.ctx.queue.submit([enc.finish()]);
        self.map_and_wait(&self.staging)?;
        let slice = self.staging.slice(..);
        let data = slice.get_mapped_range().map_err(|e| e.to_string())?;
        let out = spans.iter().map(|&(o, b)| data[o as usize..(o + b) as usize].to_vec()).collect();
        drop(data);
        self.staging.unmap();
        Ok(out)
    }

    fn read_profile(&mut self) {
        let Some((_, _, read)) = &self.timestamps else { return };
        if self.map_and_wait(read).is_err() {
            return;
        }
        let slice = read.slice(..);
        let Ok(view) = slice.get_mapped_range() else { return };
        let ticks: Vec<u64> = bytemuck::pod_collect_to_vec(&view);
        drop(view);
        read.unmap();
        let period = self.ctx.queue.get_timestamp_period() as f64 * 1e-9;
        for k in 0..PASS_NAMES.len() {
            self.profile_sum[k] += ticks[2 * k + 1].saturating_sub(ticks[2 * k]) as f64 * period;
        }
        self.profile_batches += 1;
    }
}

impl Backend for GpuSolver {
    fn describe(&self) -> String {
        format!("gpu: {}", self.adapter_name())
    }

    fn compute_steps(&mut self, bodies: &[[f32; 2]], out: &mut Vec<StepProbes>) -> Result<(), BatchFailure> {
        for chunk in bodies.chunks(self.batch_cap) {
            self.compute_batch(chunk, out)?;
        }
        Ok(())
    }

    fn snapshot(&mut self) -> Result<ParticleSnapshot, String> {
        let n = self.params.n_particles as u64;
        let enc = self.ctx.device.create_command_encoder(&Default::default());
        let s = &self.sets[self.cur];
        let parts = [
            (&s.pos, 8 * n),
            (&s.vpred, 8 * n),
            (&self.rho, 4 * n),
            (&self.stress, 16 * n),
            (&s.kind, 4 * n),
            (&s.id, 4 * n),
        ];
        let d = self.read_back(enc, &parts)?;
        let pos: Vec<[f32; 2]> = bytemuck::pod_collect_to_vec(&d[0]);
        let vel: Vec<[f32; 2]> = bytemuck::pod_collect_to_vec(&d[1]);
        let rho: Vec<f32> = bytemuck::pod_collect_to_vec(&d[2]);
        let stress: Vec<[f32; 4]> = bytemuck::pod_collect_to_vec(&d[3]);
        let kind: Vec<u32> = bytemuck::pod_collect_to_vec(&d[4]);
        let id: Vec<u32> = bytemuck::pod_collect_to_vec(&d[5]);
        let mut snap = ParticleSnapshot {
            pos: vec![[0.0; 2]; n as usize],
            vel: vec![[0.0; 2]; n as usize],
            rho: vec![0.0; n as usize],
            p: vec![0.0; n as usize],
            kind: vec![0; n as usize],
        };
        for k in 0..n as usize {
            let i = id[k] as usize;
            snap.pos[i] = pos[k];
            snap.vel[i] = vel[k];
            snap.rho[i] = rho[k];
            snap.p[i] = stress[k][3];
            snap.kind[i] = kind[k];
        }
        Ok(snap)
    }

    fn advance_pending(&mut self) -> Result<(), String> {
        if !self.pending {
            return Ok(());
        }
        let s = StepUniform { body_x: 0.0, body_y: 0.0, first_step: (self.computed == 1) as u32, slot: 0 };
        self.ctx.queue.write_buffer(&self.steps_uniform, 0, bytemuck::bytes_of(&s));
        let mut enc = self.ctx.device.create_command_encoder(&Default::default());
        self.record_leapfrog(&mut enc, 0, false);
        self.ctx.queue.submit([enc.finish()]);
        let polled = self.ctx.device.poll(wgpu::PollType::wait_indefinitely());
        if let Some(f) = self.ctx.fault() {
            return Err(f);
        }
        polled.map_err(|e| format!("waiting for the device failed: {e}"))?;
        self.pending = false;
        Ok(())
    }

    fn boundary_state(&mut self) -> Result<BoundaryState, String> {
        let n = self.params.n_particles as u64;
        let enc = self.ctx.device.create_command_encoder(&Default::default());
        let s = &self.sets[self.cur];
        let parts = [(&s.pos, 8 * n), (&s.vel, 8 * n), (&s.vpred, 8 * n), (&s.kind, 4 * n), (&s.id, 4 * n)];
        let d = self.read_back(enc, &parts)?;
        let pos: Vec<[f32; 2]> = bytemuck::pod_collect_to_vec(&d[0]);
        let vel: Vec<[f32; 2]> = bytemuck::pod_collect_to_vec(&d[1]);
        let vpred: Vec<[f32; 2]> = bytemuck::pod_collect_to_vec(&d[2]);
        let kind: Vec<u32> = bytemuck::pod_collect_to_vec(&d[3]);
        let id: Vec<u32> = bytemuck::pod_collect_to_vec(&d[4]);
        let mut out = BoundaryState {
            pos: vec![[0.0; 2]; n as usize],
            vel: vec![[0.0; 2]; n as usize],
            vpred: vec![[0.0; 2]; n as usize],
            kind: vec![0; n as usize],
        };
        for k in 0..n as usize {
            let i = id[k] as usize;
            out.pos[i] = pos[k];
            out.vel[i] = vel[k];
            out.vpred[i] = vpred[k];
            out.kind[i] = kind[k];
        }
        Ok(out)
    }

    fn profile(&self) -> Option<Vec<(String, f64)>> {
        (self.profile_batches > 0).then(|| {
            PASS_NAMES
                .iter()
                .zip(&self.profile_sum)
                .map(|(n, s)| (n.to_string(), s / self.profile_batches as f64))
                .collect()
        })
    }
}

impl GpuSolver {
    /// Reads back every per-step array (for the twin tests; not used in runs).
    pub fn pass_arrays(&mut self) -> PassArrays {
        let n = self.params.n_particles as u64;
        let nc = self.n_cells as u64;
        let s = &self.sets[self.cur];
        let w = &self.work;
        let parts = [
            (&s.pos, 8 * n),
            (&s.vel, 8 * n),
            (&s.vpred, 8 * n),
            (&s.kind, 4 * n),
            (&s.id, 4 * n),
            (&w.cell, 4 * n),
            (&self.count, 4 * nc),
            (&w.start, 4 * (nc + 1)),
            (&w.sorted, 4 * n),
            (&w.index_of_id, 4 * n),
            (&w.rho_sum, 4 * n),
            (&self.rho, 4 * n),
            (&self.stress, 16 * n),
            (&w.acc, 8 * n),
            (&self.energy, 4 * REDUCE as u64),
        ];
        let mut d = Vec::new();
        // The staging buffer holds 16 n bytes; read in groups that fit.
        let mut group = Vec::new();
        let mut size = 0;
        for p in parts {
            let b = p.1.div_ceil(8) * 8;
            if size + b > self.staging.size() {
                let enc = self.ctx.device.create_command_encoder(&Default::default());
                d.extend(self.read_back(enc, &group).expect("the device answers"));
                group.clear();
                size = 0;
            }
            group.push(p);
            size += b;
        }
        let enc = self.ctx.device.create_command_encoder(&Default::default());
        d.extend(self.read_back(enc, &group).expect("the device answers"));
        let v2 = |b: &Vec<u8>| bytemuck::pod_collect_to_vec::<u8, [f32; 2]>(b);
        let u = |b: &Vec<u8>| bytemuck::pod_collect_to_vec::<u8, u32>(b);
        let f = |b: &Vec<u8>| bytemuck::pod_collect_to_vec::<u8, f32>(b);
        PassArrays {
            pos: v2(&d[0]),
            vel: v2(&d[1]),
            vpred: v2(&d[2]),
            kind: u(&d[3]),
            id: u(&d[4]),
            cell: u(&d[5]),
            cell_count: u(&d[6]),
            cell_start: u(&d[7]),
            sorted: u(&d[8]),
            index_of_id: u(&d[9]),
            rho_sum: f(&d[10]),
            rho: f(&d[11]),
            stress: bytemuck::pod_collect_to_vec::<u8, [f32; 4]>(&d[12]),
            acc: v2(&d[13]),
            energy_partials: f(&d[14]),
        }
    }

    fn compute_batch(&mut self, bodies: &[[f32; 2]], out: &mut Vec<StepProbes>) -> Result<(), BatchFailure> {
        let nb = bodies.len();
        let mut uniform = vec![0u8; STEP_STRIDE as usize * nb];
        for (i, b) in bodies.iter().enumerate() {
            let global = self.computed + i as u64;
            let s = StepUniform { body_x: b[0], body_y: b[1], first_step: (global == 1) as u32, slot: i as u32 };
            uniform[i * STEP_STRIDE as usize..][..16].copy_from_slice(bytemuck::bytes_of(&s));
        }
        self.ctx.queue.write_buffer(&self.steps_uniform, 0, &uniform);
        let mut enc = self.ctx.device.create_command_encoder(&Default::default());
        enc.clear_buffer(&self.columns, 0, None);
        enc.clear_buffer(&self.error, 0, None);
        for i in 0..nb {
            let offset = (i as u64 * STEP_STRIDE) as u32;
            let timed = i + 1 == nb;
            if i > 0 || self.pending {
                self.record_leapfrog(&mut enc, offset, timed);
            }
            self.record_compute(&mut enc, offset, timed);
        }
        let nw = self.params.n_watched as u64;
        let nc = self.params.n_columns as u64;
        let b = nb as u64;
        let parts = [
            (&self.wall_p, 4 * nw * b),
            (&self.columns, 4 * nc * b),
            (&self.energy, 4 * (REDUCE as u64 + b)),
            (&self.error, 4 * FAULTS * b),
        ];
        let d = self.read_back(enc, &parts).map_err(|detail| BatchFailure {
            index: 0,
            fault: Fault::Device,
            detail: Some(detail),
        })?;
        self.read_profile();
        self.computed += b;
        self.pending = true;
        let wall: Vec<f32> = bytemuck::pod_collect_to_vec(&d[0]);
        let cols: Vec<u32> = bytemuck::pod_collect_to_vec(&d[1]);
        let energy: Vec<f32> = bytemuck::pod_collect_to_vec(&d[2]);
        let error: Vec<u32> = bytemuck::pod_collect_to_vec(&d[3]);
        for i in 0..nb {
            // In the order the CPU checks them: grid, density band, accelerations.
            let e = &error[i * FAULTS as usize..(i + 1) * FAULTS as usize];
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
                wall_pressure: wall[i * nw as usize..(i + 1) * nw as usize].to_vec(),
                column_top: cols[i * nc as usize..(i + 1) * nc as usize].iter().map(|&c| decode_order(c)).collect(),
                kinetic_energy: energy[REDUCE + i] as f64,
            });
        }
        Ok(())
    }
}
