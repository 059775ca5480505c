//! Twin of `nearest_pressure.wgsl`: the paper's wall probe (docs/design.md), into the raw
//! per-step measurements every probe pass writes (`sloshsph_facade::StepProbes`).
//!
//! For each watched inner-layer wall particle: the pressure of the nearest fluid particle
//! within the support radius (ties: the lower id), smoothed in space by eq (23),
//! p'ⱼ = pⱼ − ε Σₖ mₖ/ρₖ (pⱼ − pₖ) Wⱼₖ (over all neighbours k, fluid and wall); 0 when dry.
//! The ±N-step time window is applied afterwards, by the application.

use super::twin::TwinArgs;
use super::{Domain, PassDef, entry};
use crate::shaders::tables::{self, nearest_pressure::Bindings};
use crate::shared::dim::Stress;
use crate::shared::faults::Fault;
use crate::shared::neighbours::{GridFeed, Neighbours};
use crate::shared::params::{KIND_FLUID, SimParams};

pub const PASS: PassDef =
    PassDef::of(&tables::NEAREST_PRESSURE, &[entry("probe_walls", Domain::Watched)], twin_of!(nearest_pressure, twin));

fn twin(b: Bindings, a: &mut TwinArgs) -> Result<(), Fault> {
    let grid = GridFeed::new(a.params, b.cell_start, b.pos);
    let x = Inputs { kind: b.kind, id: b.id, rho: b.rho, stress: b.stress };
    wall_pressures(a.params, grid, b.watched, b.index_of_id, &x, &mut a.probes.wall_pressure);
    Ok(())
}

/// The per-particle inputs of the probes.
struct Inputs<'a> {
    kind: &'a [u32],
    id: &'a [u32],
    rho: &'a [f32],
    stress: &'a [Stress],
}

/// The eq (23) smoothed pressure of particle j.
fn smoothed_pressure(p: &SimParams, mut grid: GridFeed, rho: &[f32], stress: &[Stress], j: usize) -> f32 {
    let pj = stress[j].w;
    let mut sum = 0.0f32;
    grid.visit(j, grid.pos[j], |q| sum += (pj - stress[q.j].w) * q.w / rho[q.j]);
    pj - p.epsilon * (p.mass * sum)
}

/// For each watched wall particle, the smoothed pressure of its nearest fluid particle (ties:
/// the lower id; 0 when none is within the support).
fn wall_pressures(
    p: &SimParams,
    mut grid: GridFeed,
    watched: &[u32],
    index_of_id: &[u32],
    x: &Inputs,
    out: &mut Vec<f32>,
) {
    out.resize(watched.len(), 0.0);
    for (w, out_p) in watched.iter().zip(out.iter_mut()) {
        let i = index_of_id[*w as usize] as usize;
        let mut best: Option<(f32, u32, usize)> = None;
        grid.visit(i, grid.pos[i], |q| {
            if x.kind[q.j] != KIND_FLUID {
                return;
            }
            let better = match best {
                None => true,
                Some((b, bid, _)) => q.r2 < b || (q.r2 == b && x.id[q.j] < bid),
            };
            if better {
                best = Some((q.r2, x.id[q.j], q.j));
            }
        });
        *out_p = match best {
            Some((_, _, j)) => smoothed_pressure(p, grid, x.rho, x.stress, j),
            None => 0.0,
        };
    }
}
