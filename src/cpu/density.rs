//! Twin of `shaders/density.wgsl`: density summation, eq (19), over fluid and wall particles,
//! self included. Particles are in cell order (after `reorder`).

use super::neighbours::{cell_coords, for_each_in_block};
use crate::params::SimParams;
use rayon::prelude::*;

/// ρᵢ = m Σⱼ Wᵢⱼ (all particles have the same mass m).
pub fn density(p: &SimParams, cell_start: &[u32], pos: &[[f32; 2]], rho_sum: &mut [f32]) {
    let k = p.kernel();
    rho_sum.par_iter_mut().enumerate().for_each(|(i, out)| {
        let [xi, yi] = pos[i];
        let (cx, cy) = cell_coords(p, xi, yi).expect("binned by grid_count");
        let mut sum = 0.0f32;
        for_each_in_block(p, cell_start, cx, cy, |j| {
            let dx = xi - pos[j][0];
            let dy = yi - pos[j][1];
            let r2 = dx * dx + dy * dy;
            if r2 < p.support2 {
                sum += k.w(r2.sqrt());
            }
        });
        *out = p.mass * sum;
    });
}
