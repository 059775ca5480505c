//! The multi-level exclusive scan (twin: `passes::grid_scan`), for any length the adapter allows.

use super::pipelines::Pass;
use wgpu::util::DeviceExt;

pub const BLOCK: u32 = 256;

struct Level {
    n: u32,
    bind_scan: wgpu::BindGroup,
    /// Adds the scanned totals of the level above (None for the top level).
    bind_add: Option<wgpu::BindGroup>,
}

/// Scans `n` u32 from `input` into `output` (exclusive).
pub struct GpuScan {
    levels: Vec<Level>,
    _buffers: Vec<wgpu::Buffer>,
}

fn storage(device: &wgpu::Device, n: u32, label: &str) -> wgpu::Buffer {
    device.create_buffer(&wgpu::BufferDescriptor {
        label: Some(label),
        size: (n.max(1) as u64) * 4,
        usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    })
}

impl GpuScan {
    pub fn new(device: &wgpu::Device, pass: &Pass, n: u32, input: &wgpu::Buffer, output: &wgpu::Buffer) -> Self {
        // Level k scans ins[k] into outs[k] and writes block totals to sums[k]; the totals are
        // the input of level k + 1, whose output is added back into outs[k].
        let mut ns = vec![n];
        while *ns.last().unwrap() > BLOCK {
            let last = *ns.last().unwrap();
            ns.push(last.div_ceil(BLOCK));
        }
        let mut buffers = Vec::new();
        let mut sums = Vec::new();
        let mut outs: Vec<Option<usize>> = vec![None];
        for (k, &nk) in ns.iter().enumerate() {
            sums.push(buffers.len());
            buffers.push(storage(device, nk.div_ceil(BLOCK), "scan sums"));
            if k + 1 < ns.len() {
                outs.push(Some(buffers.len()));
                buffers.push(storage(device, ns[k + 1], "scan out"));
            }
        }
        let uniforms: Vec<wgpu::Buffer> = ns
            .iter()
            .map(|&nk| {
                device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                    label: Some("scan params"),
                    contents: bytemuck::cast_slice(&[nk, 0u32, 0, 0]),
                    usage: wgpu::BufferUsages::UNIFORM,
                })
            })
            .collect();
        let mut levels = Vec::new();
        for k in 0..ns.len() {
            let inp = if k == 0 { input.clone() } else { buffers[sums[k - 1]].clone() };
            let out = match outs[k] {
                None => output.clone(),
                Some(i) => buffers[i].clone(),
            };
            // The binding numbers grid_scan.wgsl declares for each resource.
            use crate::shaders::tables::grid_scan::{BLOCK_SUMS, SCAN_IN, SCAN_OUT, SP};
            let bg = |a: &wgpu::Buffer, b: &wgpu::Buffer, c: &wgpu::Buffer| {
                device.create_bind_group(&wgpu::BindGroupDescriptor {
                    label: Some("scan"),
                    layout: &pass.layout,
                    entries: &[
                        wgpu::BindGroupEntry { binding: SP, resource: uniforms[k].as_entire_binding() },
                        wgpu::BindGroupEntry { binding: SCAN_IN, resource: a.as_entire_binding() },
                        wgpu::BindGroupEntry { binding: SCAN_OUT, resource: b.as_entire_binding() },
                        wgpu::BindGroupEntry { binding: BLOCK_SUMS, resource: c.as_entire_binding() },
                    ],
                })
            };
            let bind_scan = bg(&inp, &out, &buffers[sums[k]]);
            let bind_add = (k + 1 < ns.len()).then(|| {
                let above = &buffers[outs[k + 1].expect("an output per inner level")];
                bg(&inp, &out, above)
            });
            levels.push(Level { n: ns[k], bind_scan, bind_add });
        }
        GpuScan { levels, _buffers: buffers }
    }

    /// Records the scan: block scans bottom-up, offsets top-down.
    pub fn record(&self, pass: &Pass, cpass: &mut wgpu::ComputePass<'_>) {
        cpass.set_pipeline(pass.pipeline("scan_blocks"));
        for l in &self.levels {
            cpass.set_bind_group(0, &l.bind_scan, &[]);
            cpass.dispatch_workgroups(l.n.div_ceil(BLOCK), 1, 1);
        }
        cpass.set_pipeline(pass.pipeline("add_offsets"));
        for l in self.levels.iter().rev() {
            if let Some(b) = &l.bind_add {
                cpass.set_bind_group(0, b, &[]);
                cpass.dispatch_workgroups(l.n.div_ceil(BLOCK), 1, 1);
            }
        }
    }
}
