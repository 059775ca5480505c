//! The fast formulation of the three neighbour passes used by the CPU backend.
//!
//! `density_listed` walks the grid once and keeps, for each particle, its neighbours j (those with
//! r² < (2h)², in walk order) with Wᵢⱼ and (dW/dr)/r; `surface_eos_strain_listed` and
//! `force_listed` then loop over those lists instead of walking the 3×3 cells again. The values
//! and the order of every sum are those of the twins (`density`, `surface_eos_strain`, `force`,
//! and so of the shaders): W and (dW/dr)/r are the same function of the same r, m/ρⱼ the same
//! division of the same numbers. `tests/listed.rs` asserts bit-identity with the twins.
//!
//! The lists live in blocks of `BLOCK` particles, each block's storage reused from step to step,
//! so a step allocates nothing once the lists have reached their working size.

use super::force::pair_acceleration;
use super::neighbours::{cell_coords, for_each_in_block};
use super::surface_eos_strain::reset_and_stress;
use crate::params::{KIND_WALL, SimParams};
use rayon::prelude::*;

/// Particles per block of neighbour lists (one rayon task each).
pub const BLOCK: usize = 256;

#[derive(Clone, Debug, Default)]
struct Block {
    /// offsets[k]..offsets[k+1]: the neighbours of particle k of the block
    offsets: Vec<u32>,
    j: Vec<u32>,
    w: Vec<f32>,
    g: Vec<f32>,
}

/// Neighbour lists of every particle, in blocks.
#[derive(Clone, Debug, Default)]
pub struct NeighbourLists {
    blocks: Vec<Block>,
}

impl NeighbourLists {
    fn ensure(&mut self, n: usize) {
        let nb = n.div_ceil(BLOCK);
        if self.blocks.len() != nb {
            self.blocks.resize_with(nb, Block::default);
        }
    }

    /// Total neighbour entries (for the mean neighbour count).
    pub fn entries(&self) -> usize {
        self.blocks.iter().map(|b| b.j.len()).sum()
    }
}

/// Density summation (eq 19) that also records the neighbour lists.
pub fn density_listed(
    p: &SimParams,
    cell_start: &[u32],
    pos: &[[f32; 2]],
    lists: &mut NeighbourLists,
    rho_sum: &mut [f32],
) {
    let k = p.kernel();
    lists.ensure(pos.len());
    lists.blocks.par_iter_mut().zip(rho_sum.par_chunks_mut(BLOCK)).enumerate().for_each(|(b, (blk, out))| {
        blk.offsets.clear();
        blk.j.clear();
        blk.w.clear();
        blk.g.clear();
        blk.offsets.push(0);
        for (kk, o) in out.iter_mut().enumerate() {
            let i = b * BLOCK + kk;
            let [xi, yi] = pos[i];
            let (cx, cy) = cell_coords(p, xi, yi).expect("binned by grid_count");
            let mut sum = 0.0f32;
            for_each_in_block(p, cell_start, cx, cy, |j| {
                let dx = xi - pos[j][0];
                let dy = yi - pos[j][1];
                let r2 = dx * dx + dy * dy;
                if r2 < p.support2 {
                    let r = r2.sqrt();
                    let w = k.w(r);
                    sum += w;
                    blk.j.push(j as u32);
                    blk.w.push(w);
                    blk.g.push(k.grad_w_over_r(r));
                }
            });
            *o = p.mass * sum;
            blk.offsets.push(blk.j.len() as u32);
        }
    });
}

/// `vol[j] = m / ρⱼ` with the summed densities (the division the twin does per pair).
pub fn volumes(p: &SimParams, rho_sum: &[f32], vol: &mut [f32]) {
    vol.par_iter_mut().zip(rho_sum.par_iter()).for_each(|(v, &r)| *v = p.mass / r);
}

/// `surface_eos_strain` over the lists.
#[allow(clippy::too_many_arguments)]
pub fn surface_eos_strain_listed(
    p: &SimParams,
    lists: &NeighbourLists,
    pos: &[[f32; 2]],
    vpred: &[[f32; 2]],
    rho_sum: &[f32],
    vol: &[f32],
    rho: &mut [f32],
    stress: &mut [[f32; 4]],
) {
    lists.blocks.par_iter().zip(rho.par_chunks_mut(BLOCK).zip(stress.par_chunks_mut(BLOCK))).enumerate().for_each(
        |(b, (blk, (rho_out, s_out)))| {
            for kk in 0..rho_out.len() {
                let i = b * BLOCK + kk;
                let [xi, yi] = pos[i];
                let [vxi, vyi] = vpred[i];
                let mut shepard = 0.0f32;
                let (mut dxx, mut dxy, mut dyx, mut dyy) = (0.0f32, 0.0f32, 0.0f32, 0.0f32);
                for e in blk.offsets[kk] as usize..blk.offsets[kk + 1] as usize {
                    let j = blk.j[e] as usize;
                    let dx = xi - pos[j][0];
                    let dy = yi - pos[j][1];
                    let v = vol[j];
                    shepard += v * blk.w[e];
                    let g = blk.g[e];
                    let gx = g * dx;
                    let gy = g * dy;
                    let dvx = vpred[j][0] - vxi;
                    let dvy = vpred[j][1] - vyi;
                    dxx += v * dvx * gx;
                    dxy += v * dvy * gx;
                    dyx += v * dvx * gy;
                    dyy += v * dvy * gy;
                }
                (rho_out[kk], s_out[kk]) = reset_and_stress(p, shepard, rho_sum[i], [dxx, dxy, dyx, dyy]);
            }
        },
    );
}

/// `force` over the lists.
#[allow(clippy::too_many_arguments)]
pub fn force_listed(
    p: &SimParams,
    lists: &NeighbourLists,
    pos: &[[f32; 2]],
    vpred: &[[f32; 2]],
    kind: &[u32],
    rho: &[f32],
    stress: &[[f32; 4]],
    body: [f32; 2],
    acc: &mut [[f32; 2]],
) {
    lists.blocks.par_iter().zip(acc.par_chunks_mut(BLOCK)).enumerate().for_each(|(b, (blk, out))| {
        for (kk, o) in out.iter_mut().enumerate() {
            let i = b * BLOCK + kk;
            if kind[i] == KIND_WALL {
                *o = [0.0, 0.0];
                continue;
            }
            let [xi, yi] = pos[i];
            let [vxi, vyi] = vpred[i];
            let rho_i = rho[i];
            let si = stress[i];
            let (mut ax, mut ay) = (0.0f32, 0.0f32);
            for e in blk.offsets[kk] as usize..blk.offsets[kk + 1] as usize {
                let j = blk.j[e] as usize;
                let dx = xi - pos[j][0];
                let dy = yi - pos[j][1];
                let r2 = dx * dx + dy * dy;
                let vdotx = (vxi - vpred[j][0]) * dx + (vyi - vpred[j][1]) * dy;
                let [fx, fy] = pair_acceleration(p, blk.g[e], dx, dy, r2, vdotx, rho_i, rho[j], si, stress[j]);
                ax += fx;
                ay += fy;
            }
            *o = [ax + body[0], ay + body[1]];
        }
    });
}
