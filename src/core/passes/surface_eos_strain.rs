//! Twin of `surface_eos_strain.wgsl`: one neighbour loop that gives
//! - the Shepard sum Σ mⱼ/ρⱼ Wᵢⱼ of eq (20) and the free-surface density reset,
//! - the pressure from the equation of state, eq (18), with the optional clamp of negative values,
//! - the strain-rate tensor V of eq (5) from the predicted velocities,
//! - the stress σ = −p δ + μ V of eq (3).
//!
//! It reads the summed densities of `density` for every neighbour (never the reset ones of this
//! pass) and writes ρ after the reset and the stress packed as (σxx, σyy, σxy, p).

use super::twin::TwinArgs;
use super::{Domain, PassDef, entry};
use crate::shaders::tables::{self, surface_eos_strain::Bindings};
use crate::shared::dim::{Stress, Vector};
use crate::shared::faults::{self, Fault};
use crate::shared::neighbours::{GridFeed, ListFeed, NeighbourLists, Neighbours, for_each_particle2};
use crate::shared::params::SimParams;
use rayon::prelude::*;

pub const PASS: PassDef = PassDef::of(
    &tables::SURFACE_EOS_STRAIN,
    &[entry("surface_eos_strain", Domain::Particles)],
    twin_of!(surface_eos_strain, twin),
);

fn twin(b: Bindings, a: &mut TwinArgs) -> Result<(), Fault> {
    let p = a.params;
    let (rho, stress) = (b.rho, b.stress);
    let (pos, vpred, rho_sum) = (b.pos, b.vpred, b.rho_sum);
    match NeighbourLists::if_fresh(a.lists.as_deref_mut()) {
        None => {
            let vol = |j: usize| p.mass / rho_sum[j];
            let grid = GridFeed::new(p, b.cell_start, pos);
            for_each_particle2(rho, stress, grid, |i, near| particle(p, near, i, pos, vpred, rho_sum[i], vol));
        }
        Some(lists) => {
            let mut v = std::mem::take(&mut lists.vol);
            v.resize(rho_sum.len(), 0.0);
            v.par_iter_mut().zip(rho_sum.par_iter()).for_each(|(v, &r)| *v = p.mass / r);
            let feed = ListFeed { lists, pos };
            for_each_particle2(rho, stress, feed, |i, near| particle(p, near, i, pos, vpred, rho_sum[i], |j| v[j]));
            lists.vol = v;
        }
    }
    faults::density_fault(p, b.id, rho).map_or(Ok(()), Err)
}

/// One particle: the Shepard sum and velocity-gradient sums over its neighbours (`vol(j)` is
/// mⱼ/ρⱼ of the summed density), then the end of the pass.
#[inline(always)]
fn particle(
    p: &SimParams,
    near: &mut impl Neighbours,
    i: usize,
    pos: &[Vector],
    vpred: &[Vector],
    rho_sum_i: f32,
    vol: impl Fn(usize) -> f32,
) -> (f32, Stress) {
    let vi = vpred[i];
    let mut shepard = 0.0f32;
    // d_ab ≈ ∂v_b/∂x_a
    let (mut dxx, mut dxy, mut dyx, mut dyy) = (0.0f32, 0.0f32, 0.0f32, 0.0f32);
    near.visit(i, pos[i], |q| {
        let v = vol(q.j);
        shepard += v * q.w;
        let gx = q.g * q.d.x;
        let gy = q.g * q.d.y;
        let dvx = vpred[q.j].x - vi.x;
        let dvy = vpred[q.j].y - vi.y;
        dxx += v * dvx * gx;
        dxy += v * dvy * gx;
        dyx += v * dvx * gy;
        dyy += v * dvy * gy;
    });
    reset_and_stress(p, shepard, rho_sum_i, [dxx, dxy, dyx, dyy])
}

/// (ρ/ρ0)^γ by repeated multiplication, as the shader does (no `pow`).
#[inline(always)]
pub fn pow_int(r: f32, gamma: u32) -> f32 {
    let mut q = r;
    for _ in 1..gamma {
        q *= r;
    }
    q
}

/// Equation of state (18) with the optional clamp of negative pressures.
#[inline(always)]
pub fn eos(p: &SimParams, rho: f32) -> f32 {
    let pr = p.eos_b * (pow_int(rho * p.inv_rho0, p.gamma) - 1.0);
    if p.clamp_negative != 0 { pr.max(0.0) } else { pr }
}

/// The end of the pass for one particle: the eq (20) reset, eq (18) and σ = −p δ + μ V from the
/// velocity-gradient sums d = (∂vx/∂x, ∂vy/∂x, ∂vx/∂y, ∂vy/∂y). Returns (ρ, (σxx, σyy, σxy, p)).
#[inline(always)]
pub fn reset_and_stress(p: &SimParams, shepard: f32, rho_sum_i: f32, d: [f32; 4]) -> (f32, Stress) {
    let [dxx, dxy, dyx, dyy] = d;
    let r = if shepard < p.fs_beta { p.rho0 } else { rho_sum_i };
    let pr = eos(p, r);
    let div = dxx + dyy;
    let third = div * p.two_thirds;
    let vxx = 2.0 * dxx - third;
    let vyy = 2.0 * dyy - third;
    let vxy = dxy + dyx;
    (r, Stress::new(p.viscosity * vxx - pr, p.viscosity * vyy - pr, p.viscosity * vxy, pr))
}
