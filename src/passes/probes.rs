//! Twin of `probes.wgsl`: the raw per-step measurements of the paper (docs/design.md).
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

use super::neighbours::{GridFeed, Neighbours};
use super::{Domain, GpuForm, PassDef, TwinArgs, entry, read, write};
use crate::dim::{Stress, Vector};
use crate::faults::Fault;
use crate::params::{KIND_FLUID, SimParams};

pub const PASS: PassDef = PassDef {
    name: "probes",
    wgsl: include_str!("probes.wgsl"),
    defines: "",
    bindings: &[
        read("cell_start"),
        read("pos"),
        read("vpred"),
        read("kind"),
        read("id"),
        read("rho"),
        read("stress"),
        read("watched"),
        read("index_of_id"),
        write("wall_p"),
        write("columns"),
        write("energy"),
    ],
    entries: &[
        entry("probe_walls", Domain::Watched),
        entry("probe_columns", Domain::Particles),
        entry("probe_energy_partials", Domain::Reduce),
        entry("probe_energy_total", Domain::Single),
    ],
    form: GpuForm::Particle,
    twin,
};

fn twin(a: &mut TwinArgs) -> Result<(), Fault> {
    let r = &*a.arrays;
    let grid = GridFeed::new(a.params, r.get("cell_start"), r.get("pos"));
    let x = Inputs {
        vpred: r.get("vpred"),
        kind: r.get("kind"),
        id: r.get("id"),
        rho: r.get("rho"),
        stress: r.get("stress"),
    };
    wall_pressures(a.params, grid, r.get("watched"), r.get("index_of_id"), &x, &mut a.probes.wall_pressure);
    column_tops(a.params, grid.pos, x.kind, &mut a.probes.column_top);
    a.probes.kinetic_energy = kinetic_energy(a.params, x.vpred, x.kind) as f64;
    Ok(())
}

/// The per-particle inputs of the probes.
struct Inputs<'a> {
    vpred: &'a [Vector],
    kind: &'a [u32],
    id: &'a [u32],
    rho: &'a [f32],
    stress: &'a [Stress],
}

/// Partial sums of the fixed-order kinetic-energy reduction (`probe_energy_partials`).
pub const REDUCE: usize = 256;

/// One step's raw probe values.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct StepProbes {
    /// Smoothed nearest-fluid pressure per watched wall particle, Pa (0: dry).
    pub wall_pressure: Vec<f32>,
    /// Highest fluid particle centre per column (−∞: empty column).
    pub column_top: Vec<f32>,
    /// Fluid kinetic energy per unit width, J/m.
    pub kinetic_energy: f64,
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

/// The highest fluid particle of each surface column (−∞: empty).
fn column_tops(p: &SimParams, pos: &[Vector], kind: &[u32], out: &mut Vec<f32>) {
    out.clear();
    out.resize(p.n_columns as usize, f32::NEG_INFINITY);
    for (x, &k) in pos.iter().zip(kind) {
        if k != KIND_FLUID {
            continue;
        }
        let c = ((x.x * p.inv_column_width).floor().max(0.0) as u32).min(p.n_columns - 1) as usize;
        if x.y > out[c] {
            out[c] = x.y;
        }
    }
}

/// The REDUCE strided partial sums of |v|² over the fluid (twin of `probe_energy_partials`).
pub fn kinetic_energy_partials(vpred: &[Vector], kind: &[u32]) -> [f32; REDUCE] {
    let mut partial = [0.0f32; REDUCE];
    for (t, s) in partial.iter_mut().enumerate() {
        // x and y apart, as the shader does (see probes.wgsl).
        let (mut sx, mut sy) = (0.0f32, 0.0f32);
        let mut i = t;
        while i < vpred.len() {
            if kind[i] == KIND_FLUID {
                let (vx, vy) = (vpred[i].x, vpred[i].y);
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
pub fn kinetic_energy(p: &SimParams, vpred: &[Vector], kind: &[u32]) -> f32 {
    let mut s = 0.0f32;
    for x in kinetic_energy_partials(vpred, kind) {
        s += x;
    }
    0.5 * p.mass * s
}
