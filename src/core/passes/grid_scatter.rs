//! Twin of `grid_scatter.wgsl`: each particle's slot in its cell, `start[cell] + cursor[cell]++`
//! with the per-cell cursors zeroed before (the step's `clear`).
//!
//! On the GPU the cursor is an atomic counter, so the order within a cell is arbitrary;
//! `cell_sort` makes it deterministic. Here the slots fill in index order.

use super::twin::TwinArgs;
use super::{Domain, PassDef, entry};
use crate::shaders::tables::{self, grid_scatter::Bindings};
use crate::shared::faults::Fault;

pub const PASS: PassDef =
    PassDef::of(&tables::GRID_SCATTER, &[entry("grid_scatter", Domain::Particles)], twin_of!(grid_scatter, twin));

fn twin(b: Bindings, _: &mut TwinArgs) -> Result<(), Fault> {
    grid_scatter(b.cell, b.cell_start, b.cursor, b.sorted);
    Ok(())
}

/// `sorted[start[cell[i]] + k] = i`; `cursor` counts the slots taken per cell.
pub fn grid_scatter(cell: &[u32], start: &[u32], cursor: &mut [u32], sorted: &mut [u32]) {
    for (i, &c) in cell.iter().enumerate() {
        let slot = &mut cursor[c as usize];
        sorted[(start[c as usize] + *slot) as usize] = i as u32;
        *slot += 1;
    }
}
