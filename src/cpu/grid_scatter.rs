//! Twin of `shaders/grid_scatter.wgsl`: each particle's slot in its cell,
//! `start[cell] + cursor[cell]++` with the per-cell cursors zeroed first.
//!
//! On the GPU the cursor is an atomic counter, so the order within a cell is arbitrary;
//! `cell_sort` makes it deterministic. Here the slots fill in index order.

/// `sorted[start[cell[i]] + k] = i`; `cursor` is scratch of one entry per cell.
pub fn grid_scatter(cell: &[u32], start: &[u32], cursor: &mut [u32], sorted: &mut [u32]) {
    cursor.fill(0);
    for (i, &c) in cell.iter().enumerate() {
        let slot = &mut cursor[c as usize];
        sorted[(start[c as usize] + *slot) as usize] = i as u32;
        *slot += 1;
    }
}
