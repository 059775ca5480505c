//! Twin of `grid_scan.wgsl`: exclusive prefix sum of the cell histogram (multi-level on the GPU,
//! `engine::gpu::scan`). Integer arithmetic: exact in any order.

use super::{Domain, GpuForm, PassDef, TwinArgs, entry, read, write};
use crate::faults::Fault;

pub const PASS: PassDef = PassDef {
    name: "grid_scan",
    wgsl: include_str!("grid_scan.wgsl"),
    defines: "",
    bindings: &[read("cell_count"), write("cell_start")],
    entries: &[entry("scan_blocks", Domain::Cells), entry("add_offsets", Domain::Cells)],
    form: GpuForm::Scan,
    twin,
};

fn twin(a: &mut TwinArgs) -> Result<(), Fault> {
    let mut start = a.arrays.take::<u32>("cell_start");
    grid_scan(a.arrays.get("cell_count"), &mut start);
    a.arrays.put("cell_start", start);
    Ok(())
}

/// `start[k] = Σ_{c<k} count[c]` for every k (the histogram has one more entry than there are
/// cells, always 0, so the last start is the total).
pub fn grid_scan(count: &[u32], start: &mut [u32]) {
    debug_assert_eq!(start.len(), count.len());
    let mut sum = 0u32;
    for (s, &c) in start.iter_mut().zip(count) {
        *s = sum;
        sum += c;
    }
}
