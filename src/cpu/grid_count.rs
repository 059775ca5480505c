//! Twin of `shaders/grid_count.wgsl`: the cell of each particle and the cell histogram.

use super::neighbours::cell_coords;
use crate::params::SimParams;

/// A particle outside the neighbour grid (left the tank, or a non-finite position).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OutsideGrid {
    pub index: usize,
    pub x: f32,
    pub y: f32,
}

/// Writes `cell[i]` for every particle and counts particles per cell (`count` is zeroed first).
pub fn grid_count(p: &SimParams, pos: &[[f32; 2]], cell: &mut [u32], count: &mut [u32]) -> Result<(), OutsideGrid> {
    count.fill(0);
    for (i, (c, q)) in cell.iter_mut().zip(pos).enumerate() {
        let (cx, cy) = cell_coords(p, q[0], q[1]).ok_or(OutsideGrid { index: i, x: q[0], y: q[1] })?;
        let k = cy * p.grid_nx + cx;
        *c = k;
        count[k as usize] += 1;
    }
    Ok(())
}
