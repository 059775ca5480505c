//! Twin of `cell_sort.wgsl`: sort each cell's particles by particle id, so that the neighbour
//! order, and with it every floating-point sum, is deterministic.

use super::twin::TwinArgs;
use super::{Domain, PassDef, entry};
use crate::shaders::tables::{self, cell_sort::Bindings};
use crate::shared::faults::Fault;

pub const PASS: PassDef =
    PassDef::of(&tables::CELL_SORT, &[entry("cell_sort", Domain::Cells)], twin_of!(cell_sort, twin));

fn twin(b: Bindings, _: &mut TwinArgs) -> Result<(), Fault> {
    cell_sort(b.cell_start, b.id, b.sorted);
    Ok(())
}

/// Insertion sort of every segment `sorted[start[c]..start[c+1]]` by `id[sorted[k]]`. Cells
/// hold a handful of particles and change little from step to step, so this is near linear.
pub fn cell_sort(start: &[u32], id: &[u32], sorted: &mut [u32]) {
    for c in 0..start.len() - 1 {
        let (a, b) = (start[c] as usize, start[c + 1] as usize);
        for k in a + 1..b {
            let v = sorted[k];
            let key = id[v as usize];
            let mut m = k;
            while m > a && id[sorted[m - 1] as usize] > key {
                sorted[m] = sorted[m - 1];
                m -= 1;
            }
            sorted[m] = v;
        }
    }
}
