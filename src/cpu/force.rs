//! Twin of `shaders/force.wgsl`: the momentum equation (9) for fluid particles,
//!
//!   aᵢ = Σⱼ mⱼ [ (σᵢ + σⱼ)/(ρᵢρⱼ) − Πᵢⱼ δ ] · ∇ᵢWᵢⱼ + f,
//!
//! with Monaghan's artificial viscosity Π of eqs (10)–(16) entering like a pressure, so that it
//! dissipates (DESIGN.md §1), and the body force f = (a_x(t), −g) of the tank frame (given per
//! step by the host, so that shaders never evaluate a forcing function). Wall
//! particles do not move: their acceleration is zero.

use super::neighbours::{cell_coords, for_each_in_block};
use crate::params::{KIND_WALL, SimParams};
use rayon::prelude::*;

/// Πᵢⱼ of eq (10) for a pair with relative velocity·separation `vdotx` and squared distance r2.
#[inline(always)]
pub fn artificial_viscosity(p: &SimParams, vdotx: f32, r2: f32, rho_i: f32, rho_j: f32) -> f32 {
    if vdotx < 0.0 {
        let phi = p.h * vdotx / (r2 + p.phi2);
        (p.beta_pi * phi * phi - p.alpha_pi * p.c_pi * phi) / (0.5 * (rho_i + rho_j))
    } else {
        0.0
    }
}

/// One pair's term of eq (9): mⱼ [(σᵢ + σⱼ)/(ρᵢρⱼ) − Πᵢⱼ δ] · ∇ᵢWᵢⱼ, with ∇ᵢWᵢⱼ = g (dx, dy).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub fn pair_acceleration(
    p: &SimParams,
    g: f32,
    dx: f32,
    dy: f32,
    r2: f32,
    vdotx: f32,
    rho_i: f32,
    rho_j: f32,
    si: [f32; 4],
    sj: [f32; 4],
) -> [f32; 2] {
    let gx = g * dx;
    let gy = g * dy;
    let inv = 1.0 / (rho_i * rho_j);
    let txx = (si[0] + sj[0]) * inv;
    let tyy = (si[1] + sj[1]) * inv;
    let txy = (si[2] + sj[2]) * inv;
    let pi = artificial_viscosity(p, vdotx, r2, rho_i, rho_j);
    [p.mass * ((txx - pi) * gx + txy * gy), p.mass * (txy * gx + (tyy - pi) * gy)]
}

#[allow(clippy::too_many_arguments)]
pub fn force(
    p: &SimParams,
    cell_start: &[u32],
    pos: &[[f32; 2]],
    vpred: &[[f32; 2]],
    kind: &[u32],
    rho: &[f32],
    stress: &[[f32; 4]],
    body: [f32; 2],
    acc: &mut [[f32; 2]],
) {
    let k = p.kernel();
    acc.par_iter_mut().enumerate().for_each(|(i, out)| {
        if kind[i] == KIND_WALL {
            *out = [0.0, 0.0];
            return;
        }
        let [xi, yi] = pos[i];
        let [vxi, vyi] = vpred[i];
        let rho_i = rho[i];
        let si = stress[i];
        let (cx, cy) = cell_coords(p, xi, yi).expect("binned by grid_count");
        let (mut ax, mut ay) = (0.0f32, 0.0f32);
        for_each_in_block(p, cell_start, cx, cy, |j| {
            let dx = xi - pos[j][0];
            let dy = yi - pos[j][1];
            let r2 = dx * dx + dy * dy;
            if r2 < p.support2 {
                let g = k.grad_w_over_r(r2.sqrt());
                let vdotx = (vxi - vpred[j][0]) * dx + (vyi - vpred[j][1]) * dy;
                let [fx, fy] = pair_acceleration(p, g, dx, dy, r2, vdotx, rho_i, rho[j], si, stress[j]);
                ax += fx;
                ay += fy;
            }
        });
        *out = [ax + body[0], ay + body[1]];
    });
}
