//! Twin of `shaders/grid_scan.wgsl`: exclusive prefix sum of the cell histogram.

/// `start[c] = Σ_{k<c} count[k]`, and `start[n] = total`; `start` has one more entry than `count`.
pub fn grid_scan(count: &[u32], start: &mut [u32]) {
    debug_assert_eq!(start.len(), count.len() + 1);
    let mut sum = 0u32;
    for (s, &c) in start.iter_mut().zip(count) {
        *s = sum;
        sum += c;
    }
    start[count.len()] = sum;
}
