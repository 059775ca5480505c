//! Twin of `grid_count.wgsl`: the cell of each particle and the cell histogram.

use super::twin::TwinArgs;
use super::{Domain, PassDef, entry};
use crate::shaders::tables::{self, grid_count::Bindings};
use crate::shared::cells::{cell_coords, cell_index};
use crate::shared::dim::Vector;
use crate::shared::faults::Fault;
use crate::shared::params::SimParams;

pub const PASS: PassDef =
    PassDef::of(&tables::GRID_COUNT, &[entry("grid_count", Domain::Particles)], twin_of!(grid_count, twin));

fn twin(b: Bindings, a: &mut TwinArgs) -> Result<(), Fault> {
    grid_count(a.params, b.pos, b.id, b.cell, b.cell_count)
}

/// Writes `cell[i]` for every particle and adds it to `count` (zeroed before, by the step's
/// `clear`). A particle outside the grid (it left the tank, or its position is not finite) is
/// counted in cell 0, so that later passes stay in bounds, and reported: the largest id among
/// them, as the shader's atomicMax reports it.
pub fn grid_count(p: &SimParams, pos: &[Vector], id: &[u32], cell: &mut [u32], count: &mut [u32]) -> Result<(), Fault> {
    use rayon::prelude::*;
    // The cells in parallel (u32::MAX marks outside), then the counts in order.
    cell.par_iter_mut().zip(pos).for_each(|(c, q)| *c = cell_coords(p, *q).map_or(u32::MAX, |k| cell_index(p, k)));
    let mut outside: Option<Fault> = None;
    for (i, c) in cell.iter_mut().enumerate() {
        if *c == u32::MAX {
            let q = pos[i];
            if outside.is_none_or(|o| (id[i] as usize) > o.id()) {
                outside = Some(Fault::OutsideGrid { id: id[i] as usize, x: q.x, y: q.y });
            }
            *c = 0;
        }
        count[*c as usize] += 1;
    }
    outside.map_or(Ok(()), Err)
}
