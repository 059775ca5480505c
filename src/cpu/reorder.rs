//! Twin of `shaders/reorder.wgsl`: gather the particle state into cell order, so that each
//! neighbour row is a contiguous range of every array.

use rayon::prelude::*;

/// `dst[k] = src[sorted[k]]` for one state array.
pub fn reorder<T: Copy + Send + Sync>(sorted: &[u32], src: &[T], dst: &mut [T]) {
    dst.par_iter_mut().zip(sorted.par_iter()).for_each(|(d, &s)| *d = src[s as usize]);
}
