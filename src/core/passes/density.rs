//! Twin of `density.wgsl`: density summation, eq (19), over fluid and wall particles, self
//! included. Particles are in cell order (after the gathers).

use super::twin::TwinArgs;
use super::{Domain, PassDef, entry};
use crate::shaders::tables::{self, density::Bindings};
use crate::shared::dim::Vector;
use crate::shared::faults::Fault;
use crate::shared::neighbours::{BLOCK, GridFeed, ListRecorder, Neighbours, for_each_particle};
use crate::shared::params::SimParams;
use rayon::prelude::*;

pub const PASS: PassDef =
    PassDef::of(&tables::DENSITY, &[entry("density", Domain::Particles)], twin_of!(density, twin));

fn twin(b: Bindings, a: &mut TwinArgs) -> Result<(), Fault> {
    let (rho_sum, pos) = (b.rho_sum, b.pos);
    let grid = GridFeed::new(a.params, b.cell_start, pos);
    match a.lists.as_deref_mut() {
        None => for_each_particle(rho_sum, grid, |i, near| density_at(a.params, near, i, pos[i])),
        Some(lists) => {
            // The fast path: the same walk, recording the neighbour lists the later passes replay.
            let blocks = lists.reset(rho_sum.len());
            blocks.par_iter_mut().zip(rho_sum.par_chunks_mut(BLOCK)).enumerate().for_each(|(b, (blk, out))| {
                blk.clear();
                let mut rec = ListRecorder { grid, block: blk };
                for (k, o) in out.iter_mut().enumerate() {
                    let i = b * BLOCK + k;
                    *o = density_at(a.params, &mut rec, i, pos[i]);
                }
            });
            lists.fresh = true;
        }
    }
    Ok(())
}

/// ρᵢ = m Σⱼ Wᵢⱼ (all particles have the same mass m).
#[inline(always)]
pub fn density_at(p: &SimParams, near: &mut impl Neighbours, i: usize, xi: Vector) -> f32 {
    let mut sum = 0.0f32;
    near.visit(i, xi, |q| sum += q.w);
    p.mass * sum
}
