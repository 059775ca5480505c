//! Twin of `grid_scan.wgsl`: exclusive prefix sum of the cell histogram (multi-level on the GPU,
//! `engine::gpu::scan`). Integer arithmetic: exact in any order.

use super::twin::TwinArgs;
use super::{Domain, GpuForm, PassDef, entry};
use crate::shaders::names::{CELL_COUNT, CELL_START};
use crate::shaders::tables::{self, grid_scan::Bindings};
use crate::shared::faults::Fault;

/// The scan of the cell histogram `cell_count` into the cell starts `cell_start`.
pub const PASS: PassDef = PassDef {
    form: GpuForm::Scan { input: CELL_COUNT, output: CELL_START },
    ..PassDef::of(
        &tables::GRID_SCAN,
        &[entry("scan_blocks", Domain::Cells), entry("add_offsets", Domain::Cells)],
        twin_of!(grid_scan, twin),
    )
};

fn twin(b: Bindings, _: &mut TwinArgs) -> Result<(), Fault> {
    grid_scan(b.scan_in, b.scan_out);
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
