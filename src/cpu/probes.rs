//! Twin of `shaders/probes.wgsl`: the raw per-step measurements (DESIGN.md §2).
//!
//! - For each watched inner-layer wall particle: the pressure of the nearest fluid particle
//!   within the support radius (ties: the lower id), smoothed in space by eq (23),
//!   p'ⱼ = pⱼ − ε Σₖ mₖ/ρₖ (pⱼ − pₖ) Wⱼₖ (over all neighbours k, fluid and wall); 0 when dry.
//!   The ±N-step time window is applied afterwards (`crate::probes`).
//! - The highest fluid particle in each surface column (columns of `column_width` across the
//!   tank, the first and last being the strips next to the walls).
//! - The kinetic energy ½ m Σ |vₙ|² of the fluid, with vₙ the predicted velocity, summed in the
//!   order of the shader: REDUCE strided partial sums, then their sum in order.
//!
//! Column and energy use `SimParams` (n_columns, inv_column_width, epsilon); the watched ids are
//! a buffer of their own.

use super::neighbours::{cell_coords, for_each_in_block};
use crate::params::{KIND_FLUID, SimParams};

/// Partial sums of the fixed-order kinetic-energy reduction (`probe_energy_partials`).
pub const REDUCE: usize = 256;

/// One step's raw probe values.
#[derive(Clone, Debug, PartialEq)]
pub struct StepProbes {
    /// Smoothed nearest-fluid pressure per watched wall particle, Pa (0: dry).
    pub wall_pressure: Vec<f32>,
    /// Highest fluid particle centre per column (−∞: empty column).
    pub column_top: Vec<f32>,
    /// Fluid kinetic energy per unit width, J/m.
    pub kinetic_energy: f64,
}

/// The eq (23) smoothed pressure of particle j.
fn smoothed_pressure(
    p: &SimParams,
    cell_start: &[u32],
    pos: &[[f32; 2]],
    rho: &[f32],
    stress: &[[f32; 4]],
    j: usize,
) -> f32 {
    let k = p.kernel();
    let [xj, yj] = pos[j];
    let pj = stress[j][3];
    let (cx, cy) = cell_coords(p, xj, yj).expect("binned by grid_count");
    let mut sum = 0.0f32;
    for_each_in_block(p, cell_start, cx, cy, |m| {
        let dx = xj - pos[m][0];
        let dy = yj - pos[m][1];
        let r2 = dx * dx + dy * dy;
        if r2 < p.support2 {
            sum += (pj - stress[m][3]) * k.w(r2.sqrt()) / rho[m];
        }
    });
    pj - p.epsilon * (p.mass * sum)
}

#[allow(clippy::too_many_arguments)]
pub fn probes(
    p: &SimParams,
    watched: &[u32],
    cell_start: &[u32],
    index_of_id: &[u32],
    pos: &[[f32; 2]],
    vpred: &[[f32; 2]],
    kind: &[u32],
    id: &[u32],
    rho: &[f32],
    stress: &[[f32; 4]],
    out: &mut StepProbes,
) {
    out.wall_pressure.resize(watched.len(), 0.0);
    for (w, out_p) in watched.iter().zip(out.wall_pressure.iter_mut()) {
        let i = index_of_id[*w as usize] as usize;
        let [xi, yi] = pos[i];
        let (cx, cy) = cell_coords(p, xi, yi).expect("binned by grid_count");
        let mut best: Option<(f32, u32, usize)> = None;
        for_each_in_block(p, cell_start, cx, cy, |j| {
            if kind[j] != KIND_FLUID {
                return;
            }
            let dx = xi - pos[j][0];
            let dy = yi - pos[j][1];
            let r2 = dx * dx + dy * dy;
            if r2 < p.support2 {
                let better = match best {
                    None => true,
                    Some((b, bid, _)) => r2 < b || (r2 == b && id[j] < bid),
                };
                if better {
                    best = Some((r2, id[j], j));
                }
            }
        });
        *out_p = match best {
            Some((_, _, j)) => smoothed_pressure(p, cell_start, pos, rho, stress, j),
            None => 0.0,
        };
    }
    out.column_top.clear();
    out.column_top.resize(p.n_columns as usize, f32::NEG_INFINITY);
    for i in 0..pos.len() {
        if kind[i] != KIND_FLUID {
            continue;
        }
        let [x, y] = pos[i];
        let c = ((x * p.inv_column_width).floor().max(0.0) as u32).min(p.n_columns - 1) as usize;
        if y > out.column_top[c] {
            out.column_top[c] = y;
        }
    }
    out.kinetic_energy = kinetic_energy(p, vpred, kind) as f64;
}

/// The REDUCE strided partial sums of |v|² over the fluid (twin of `probe_energy_partials`).
pub fn kinetic_energy_partials(vpred: &[[f32; 2]], kind: &[u32]) -> [f32; REDUCE] {
    let mut partial = [0.0f32; REDUCE];
    for (t, s) in partial.iter_mut().enumerate() {
        // x and y apart, as the shader does (see probes.wgsl).
        let (mut sx, mut sy) = (0.0f32, 0.0f32);
        let mut i = t;
        while i < vpred.len() {
            if kind[i] == KIND_FLUID {
                let [vx, vy] = vpred[i];
                sx += vx * vx;
                sy += vy * vy;
            }
            i += REDUCE;
        }
        *s = sx + sy;
    }
    partial
}

/// ½ m Σ |v|² over the fluid in the shader's order (twin of `probe_energy_total`).
pub fn kinetic_energy(p: &SimParams, vpred: &[[f32; 2]], kind: &[u32]) -> f32 {
    let mut s = 0.0f32;
    for x in kinetic_energy_partials(vpred, kind) {
        s += x;
    }
    0.5 * p.mass * s
}
