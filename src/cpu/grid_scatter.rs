//! Twin of `shaders/grid_scatter.wgsl`: each particle's index into its cell's slot range.
//!
//! On the GPU the slot within a cell comes from an atomic counter, so its order is arbitrary;
//! `cell_sort` makes it deterministic. Here the slots fill in index order.

/// `sorted[start[cell[i]] + k] = i`; `cursor` is scratch of one entry per cell.
pub fn grid_scatter(cell: &[u32], start: &[u32], cursor: &mut [u32], sorted: &mut [u32]) {
    cursor.copy_from_slice(&start[..cursor.len()]);
    for (i, &c) in cell.iter().enumerate() {
        let slot = &mut cursor[c as usize];
        sorted[*slot as usize] = i as u32;
        *slot += 1;
    }
}
