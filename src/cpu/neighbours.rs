//! The neighbour walk shared by every pass: the 3×3 block of grid cells around a point, row by
//! row (bottom to top); within a row the three cells are contiguous in cell order, so each row is
//! one range of the cell-ordered particle arrays. The WGSL passes walk in the same order.

use crate::params::SimParams;

/// Cell coordinates of a point, or None when it lies outside the grid.
#[inline(always)]
pub fn cell_coords(p: &SimParams, x: f32, y: f32) -> Option<(u32, u32)> {
    let cx = ((x - p.grid_origin_x) * p.inv_cell).floor();
    let cy = ((y - p.grid_origin_y) * p.inv_cell).floor();
    // NaN fails both comparisons and so counts as outside.
    if cx >= 0.0 && cy >= 0.0 && cx < p.grid_nx as f32 && cy < p.grid_ny as f32 {
        Some((cx as u32, cy as u32))
    } else {
        None
    }
}

/// Calls `f(j)` for every particle j in the 3×3 cells around (cx, cy), in walk order.
#[inline(always)]
pub fn for_each_in_block(p: &SimParams, cell_start: &[u32], cx: u32, cy: u32, mut f: impl FnMut(usize)) {
    let x0 = cx.saturating_sub(1);
    let x1 = (cx + 1).min(p.grid_nx - 1);
    let y0 = cy.saturating_sub(1);
    let y1 = (cy + 1).min(p.grid_ny - 1);
    for row in y0..=y1 {
        let first = (row * p.grid_nx + x0) as usize;
        let last = (row * p.grid_nx + x1) as usize;
        for j in cell_start[first]..cell_start[last + 1] {
            f(j as usize);
        }
    }
}
