//! Shader modules (the prelude concatenated with each pass), bind-group layouts and pipelines.
//!
//! Every particle pass binds `Params` at 0, the per-step uniform at 1 (dynamic offset) and its
//! storage buffers from 2 on, in the order its WGSL file declares them.

use std::borrow::Cow;

pub const PRELUDE: &str = include_str!("../../shaders/prelude.wgsl");

/// One pass: its WGSL file, entry point and storage bindings (true: read-only).
pub struct PassSpec {
    pub name: &'static str,
    pub source: &'static str,
    pub storage: &'static [bool],
}

const R: bool = true;
const W: bool = false;

pub const GRID_COUNT: PassSpec =
    PassSpec { name: "grid_count", source: include_str!("../../shaders/grid_count.wgsl"), storage: &[R, R, W, W, W] };
pub const GRID_SCATTER: PassSpec =
    PassSpec { name: "grid_scatter", source: include_str!("../../shaders/grid_scatter.wgsl"), storage: &[R, R, W, W] };
pub const CELL_SORT: PassSpec =
    PassSpec { name: "cell_sort", source: include_str!("../../shaders/cell_sort.wgsl"), storage: &[R, R, W] };
pub const REORDER: PassSpec = PassSpec {
    name: "reorder",
    source: include_str!("../../shaders/reorder.wgsl"),
    storage: &[R, R, R, R, R, R, W, W, W, W, W, W],
};
pub const DENSITY: PassSpec =
    PassSpec { name: "density", source: include_str!("../../shaders/density.wgsl"), storage: &[R, R, W] };
pub const SURFACE_EOS_STRAIN: PassSpec = PassSpec {
    name: "surface_eos_strain",
    source: include_str!("../../shaders/surface_eos_strain.wgsl"),
    storage: &[R, R, R, R, W, W, R, W],
};
pub const FORCE: PassSpec =
    PassSpec { name: "force", source: include_str!("../../shaders/force.wgsl"), storage: &[R, R, R, R, R, R, W, R, W] };
pub const LEAPFROG: PassSpec =
    PassSpec { name: "leapfrog", source: include_str!("../../shaders/leapfrog.wgsl"), storage: &[R, R, W, W, W] };
pub const PROBES: PassSpec = PassSpec {
    name: "probes",
    source: include_str!("../../shaders/probes.wgsl"),
    storage: &[R, R, R, R, R, R, R, R, R, W, W, W],
};
pub const SCAN_SOURCE: &str = include_str!("../../shaders/grid_scan.wgsl");

/// The full WGSL of a particle pass: the workgroup size, the prelude, the pass.
pub fn compose(spec: &PassSpec, workgroup: u32) -> String {
    format!("const WORKGROUP: u32 = {workgroup}u;\n{PRELUDE}\n{}", spec.source)
}

fn buffer_entry(binding: u32, ty: wgpu::BufferBindingType, dynamic: bool) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::COMPUTE,
        ty: wgpu::BindingType::Buffer { ty, has_dynamic_offset: dynamic, min_binding_size: None },
        count: None,
    }
}

/// A compiled pass: its layout and one pipeline per entry point.
pub struct Pass {
    pub layout: wgpu::BindGroupLayout,
    pub pipelines: Vec<(String, wgpu::ComputePipeline)>,
}

impl Pass {
    pub fn pipeline(&self, entry: &str) -> &wgpu::ComputePipeline {
        &self.pipelines.iter().find(|(e, _)| e == entry).expect("entry point compiled").1
    }
}

fn make_pass(
    device: &wgpu::Device,
    label: &str,
    wgsl: String,
    entries: Vec<wgpu::BindGroupLayoutEntry>,
    entry_points: &[&str],
) -> Pass {
    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some(label),
        source: wgpu::ShaderSource::Wgsl(Cow::Owned(wgsl)),
    });
    let layout =
        device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor { label: Some(label), entries: &entries });
    let pl = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: Some(label),
        bind_group_layouts: &[Some(&layout)],
        immediate_size: 0,
    });
    let pipelines = entry_points
        .iter()
        .map(|e| {
            let p = device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                label: Some(e),
                layout: Some(&pl),
                module: &module,
                entry_point: Some(e),
                compilation_options: Default::default(),
                cache: None,
            });
            (e.to_string(), p)
        })
        .collect();
    Pass { layout, pipelines }
}

/// A particle pass: params, step (dynamic) and its storage buffers.
pub fn particle_pass(device: &wgpu::Device, spec: &PassSpec, workgroup: u32, entry_points: &[&str]) -> Pass {
    let mut entries = vec![
        buffer_entry(0, wgpu::BufferBindingType::Uniform, false),
        buffer_entry(1, wgpu::BufferBindingType::Uniform, true),
    ];
    for (k, &ro) in spec.storage.iter().enumerate() {
        entries.push(buffer_entry(2 + k as u32, wgpu::BufferBindingType::Storage { read_only: ro }, false));
    }
    make_pass(device, spec.name, compose(spec, workgroup), entries, entry_points)
}

/// The scan pass: its own uniform and three storage buffers.
pub fn scan_pass(device: &wgpu::Device) -> Pass {
    let entries = vec![
        buffer_entry(0, wgpu::BufferBindingType::Uniform, false),
        buffer_entry(1, wgpu::BufferBindingType::Storage { read_only: true }, false),
        buffer_entry(2, wgpu::BufferBindingType::Storage { read_only: false }, false),
        buffer_entry(3, wgpu::BufferBindingType::Storage { read_only: false }, false),
    ];
    make_pass(device, "grid_scan", SCAN_SOURCE.to_string(), entries, &["scan_blocks", "add_offsets"])
}

/// A bind group of a particle pass: params, the step uniform (one Step wide) and the storage buffers.
pub fn bind(
    device: &wgpu::Device,
    pass: &Pass,
    params: &wgpu::Buffer,
    steps: &wgpu::Buffer,
    storage: &[&wgpu::Buffer],
) -> wgpu::BindGroup {
    let mut entries = vec![
        wgpu::BindGroupEntry { binding: 0, resource: params.as_entire_binding() },
        wgpu::BindGroupEntry {
            binding: 1,
            resource: wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                buffer: steps,
                offset: 0,
                size: wgpu::BufferSize::new(std::mem::size_of::<crate::params::StepUniform>() as u64),
            }),
        },
    ];
    for (k, b) in storage.iter().enumerate() {
        entries.push(wgpu::BindGroupEntry { binding: 2 + k as u32, resource: b.as_entire_binding() });
    }
    device.create_bind_group(&wgpu::BindGroupDescriptor { label: None, layout: &pass.layout, entries: &entries })
}
