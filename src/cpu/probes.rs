//! Twin of `shaders/probes.wgsl`: the raw per-step measurements (DESIGN.md §2).
//!
//! - For each watched inner-layer wall particle: the pressure of the nearest fluid particle
//!   within the support radius (ties: the lower id), smoothed in space by eq (23),
//!   p'ⱼ = pⱼ − ε Σₖ mₖ/ρₖ (pⱼ − pₖ) Wⱼₖ (over all neighbours k, fluid and wall); 0 when dry.
//!   The ±N-step time window is applied afterwards (`crate::probes`).
//! - The highest fluid particle in each surface column (columns of `column_width` across the
//!   tank, the first and last being the strips next to the walls).
//! - The kinetic energy ½ m Σ |vₙ|² of the fluid, with vₙ the predicted velocity.

use super::neighbours::{cell_coords, for_each_in_block};
use crate::params::{KIND_FLUID, SimParams};

/// What the probes pass needs besides the particle state.
#[derive(Clone, Debug, PartialEq)]
pub struct ProbeLayout {
    /// Watched wall particles, by id (left wall, right wall, roof).
    pub watched: Vec<u32>,
    pub epsilon: f32,
    pub inv_column_width: f32,
    pub n_columns: u32,
}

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
    epsilon: f32,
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
    pj - epsilon * (p.mass * sum)
}

#[allow(clippy::too_many_arguments)]
pub fn probes(
    p: &SimParams,
    layout: &ProbeLayout,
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
    out.wall_pressure.resize(layout.watched.len(), 0.0);
    for (w, out_p) in layout.watched.iter().zip(out.wall_pressure.iter_mut()) {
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
            Some((_, _, j)) => smoothed_pressure(p, layout.epsilon, cell_start, pos, rho, stress, j),
            None => 0.0,
        };
    }
    out.column_top.clear();
    out.column_top.resize(layout.n_columns as usize, f32::NEG_INFINITY);
    let mut ke = 0.0f64;
    for i in 0..pos.len() {
        if kind[i] != KIND_FLUID {
            continue;
        }
        let [x, y] = pos[i];
        let c = ((x * layout.inv_column_width).floor().max(0.0) as u32).min(layout.n_columns - 1) as usize;
        if y > out.column_top[c] {
            out.column_top[c] = y;
        }
        let [vx, vy] = vpred[i];
        ke += (vx * vx + vy * vy) as f64;
    }
    out.kinetic_energy = 0.5 * p.mass as f64 * ke;
}
