//! Twin of `shaders/grid_count.wgsl`: the cell of each particle and the cell histogram.

use super::neighbours::cell_coords;
use crate::params::SimParams;

/// A particle outside the neighbour grid (left the tank, or a non-finite position): the largest
/// id among them, as the shader's atomicMax reports it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OutsideGrid {
    pub id: usize,
    pub x: f32,
    pub y: f32,
}

/// Writes `cell[i]` for every particle and counts particles per cell (`count` is zeroed first).
/// A particle outside the grid is counted in cell 0, so that later passes stay in bounds, and
/// reported.
pub fn grid_count(
    p: &SimParams,
    pos: &[[f32; 2]],
    id: &[u32],
    cell: &mut [u32],
    count: &mut [u32],
) -> Result<(), OutsideGrid> {
    count.fill(0);
    let mut outside: Option<OutsideGrid> = None;
    for (i, (c, q)) in cell.iter_mut().zip(pos).enumerate() {
        let k = match cell_coords(p, q[0], q[1]) {
            Some((cx, cy)) => cy * p.grid_nx + cx,
            None => {
                if outside.is_none_or(|o| (id[i] as usize) > o.id) {
                    outside = Some(OutsideGrid { id: id[i] as usize, x: q[0], y: q[1] });
                }
                0
            }
        };
        *c = k;
        count[k as usize] += 1;
    }
    outside.map_or(Ok(()), Err)
}
