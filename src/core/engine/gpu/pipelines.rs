//! A registered pass compiled for a device: its shader module (composed by `passes::compose`),
//! bind-group layout and one pipeline per entry point; and its bind groups.
//!
//! A particle pass binds `Params` at 0, the per-step uniform at 1 (dynamic offset) and its
//! storage bindings at the numbers its shader declares.

use crate::passes::{GpuForm, PassDef};
use std::borrow::Cow;

fn buffer_entry(binding: u32, ty: wgpu::BufferBindingType, dynamic: bool) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::COMPUTE,
        ty: wgpu::BindingType::Buffer { ty, has_dynamic_offset: dynamic, min_binding_size: None },
        count: None,
    }
}

fn storage_entry(binding: u32, read_only: bool) -> wgpu::BindGroupLayoutEntry {
    buffer_entry(binding, wgpu::BufferBindingType::Storage { read_only }, false)
}

/// A compiled pass: its layout and one pipeline per entry point (in the registry's order).
pub struct Pass {
    pub def: &'static PassDef,
    pub layout: wgpu::BindGroupLayout,
    pub pipelines: Vec<wgpu::ComputePipeline>,
}

impl Pass {
    /// Compiles a pass for the given workgroup size.
    pub fn new(device: &wgpu::Device, def: &'static PassDef, workgroup: u32) -> Self {
        let (wgsl, entries) = match def.form {
            GpuForm::Particle => {
                let mut e = vec![
                    buffer_entry(0, wgpu::BufferBindingType::Uniform, false),
                    buffer_entry(1, wgpu::BufferBindingType::Uniform, true),
                ];
                e.extend(def.bindings().map(|b| storage_entry(b.binding, !b.writes())));
                let wgsl = def.compose(workgroup).expect("the registry's WGSL composes (tested)");
                (wgsl, e)
            }
            // The scan's own uniform, input, output and block sums.
            GpuForm::Scan { .. } => {
                let mut e = vec![buffer_entry(0, wgpu::BufferBindingType::Uniform, false)];
                e.extend(def.bindings().map(|b| storage_entry(b.binding, !b.writes())));
                (def.shader.wgsl.to_string(), e)
            }
        };
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some(def.name),
            source: wgpu::ShaderSource::Wgsl(Cow::Owned(wgsl)),
        });
        let layout = device
            .create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor { label: Some(def.name), entries: &entries });
        let pl = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some(def.name),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let pipelines = def
            .entries
            .iter()
            .map(|e| {
                device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                    label: Some(e.name),
                    layout: Some(&pl),
                    module: &module,
                    entry_point: Some(e.name),
                    compilation_options: wgpu::PipelineCompilationOptions {
                        constants: def.overrides,
                        ..Default::default()
                    },
                    cache: None,
                })
            })
            .collect();
        Pass { def, layout, pipelines }
    }

    /// The pipeline of an entry point by name.
    pub fn pipeline(&self, entry: &str) -> &wgpu::ComputePipeline {
        let k = self.def.entries.iter().position(|e| e.name == entry).expect("a registered entry point");
        &self.pipelines[k]
    }

    /// A bind group: params, the step uniform (one `Step` wide, at a dynamic offset) and the
    /// storage buffers at their binding numbers.
    pub fn bind(
        &self,
        device: &wgpu::Device,
        params: &wgpu::Buffer,
        steps: &wgpu::Buffer,
        storage: &[(u32, &wgpu::Buffer)],
    ) -> wgpu::BindGroup {
        let mut entries = vec![
            wgpu::BindGroupEntry { binding: 0, resource: params.as_entire_binding() },
            wgpu::BindGroupEntry {
                binding: 1,
                resource: wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                    buffer: steps,
                    offset: 0,
                    size: wgpu::BufferSize::new(std::mem::size_of::<crate::shared::params::StepUniform>() as u64),
                }),
            },
        ];
        for &(binding, b) in storage {
            entries.push(wgpu::BindGroupEntry { binding, resource: b.as_entire_binding() });
        }
        device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some(self.def.name),
            layout: &self.layout,
            entries: &entries,
        })
    }
}
