//! Twin of `shaders/surface_eos_strain.wgsl`: one neighbour loop that gives
//! - the Shepard sum Σ mⱼ/ρⱼ Wᵢⱼ of eq (20) and the free-surface density reset,
//! - the pressure from the equation of state, eq (18), with the optional clamp of negative values,
//! - the strain-rate tensor V of eq (5) from the predicted velocities,
//! - the stress σ = −p δ + μ V of eq (3).
//!
//! It reads the summed densities of `density` for every neighbour (never the reset ones of this
//! pass) and writes ρ after the reset and the stress packed as (σxx, σyy, σxy, p).

use super::neighbours::{cell_coords, for_each_in_block};
use crate::params::SimParams;
use rayon::prelude::*;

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

pub fn surface_eos_strain(
    p: &SimParams,
    cell_start: &[u32],
    pos: &[[f32; 2]],
    vpred: &[[f32; 2]],
    rho_sum: &[f32],
    rho: &mut [f32],
    stress: &mut [[f32; 4]],
) {
    let k = p.kernel();
    rho.par_iter_mut().zip(stress.par_iter_mut()).enumerate().for_each(|(i, (rho_out, s_out))| {
        let [xi, yi] = pos[i];
        let [vxi, vyi] = vpred[i];
        let (cx, cy) = cell_coords(p, xi, yi).expect("binned by grid_count");
        let mut shepard = 0.0f32;
        // d_ab ≈ ∂v_b/∂x_a
        let (mut dxx, mut dxy, mut dyx, mut dyy) = (0.0f32, 0.0f32, 0.0f32, 0.0f32);
        for_each_in_block(p, cell_start, cx, cy, |j| {
            let dx = xi - pos[j][0];
            let dy = yi - pos[j][1];
            let r2 = dx * dx + dy * dy;
            if r2 < p.support2 {
                let r = r2.sqrt();
                let vol = p.mass / rho_sum[j];
                shepard += vol * k.w(r);
                let g = k.grad_w_over_r(r);
                let gx = g * dx;
                let gy = g * dy;
                let dvx = vpred[j][0] - vxi;
                let dvy = vpred[j][1] - vyi;
                dxx += vol * dvx * gx;
                dxy += vol * dvy * gx;
                dyx += vol * dvx * gy;
                dyy += vol * dvy * gy;
            }
        });
        (*rho_out, *s_out) = reset_and_stress(p, shepard, rho_sum[i], [dxx, dxy, dyx, dyy]);
    });
}

/// The end of the pass for one particle: the eq (20) reset, eq (18) and σ = −p δ + μ V from the
/// velocity-gradient sums d = (∂vx/∂x, ∂vy/∂x, ∂vx/∂y, ∂vy/∂y). Returns (ρ, (σxx, σyy, σxy, p)).
#[inline(always)]
pub fn reset_and_stress(p: &SimParams, shepard: f32, rho_sum_i: f32, d: [f32; 4]) -> (f32, [f32; 4]) {
    let [dxx, dxy, dyx, dyy] = d;
    let r = if shepard < p.fs_beta { p.rho0 } else { rho_sum_i };
    let pr = eos(p, r);
    let div = dxx + dyy;
    let third = div * p.two_thirds;
    let vxx = 2.0 * dxx - third;
    let vyy = 2.0 * dyy - third;
    let vxy = dxy + dyx;
    (r, [p.viscosity * vxx - pr, p.viscosity * vyy - pr, p.viscosity * vxy, pr])
}
