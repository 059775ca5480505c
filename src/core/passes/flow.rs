//! Twin of `flow.wgsl`: the per-step flow measurements both schemes record.
//!
//! - The highest fluid particle in each surface column (columns of `column_width` across the
//!   tank, the first and last being the strips next to the walls).
//! - The kinetic energy ½ m Σ |vₙ|² of the fluid, with vₙ the predicted velocity, summed in the
//!   order of the shader: REDUCE strided partial sums, then their sum in order.

use super::twin::TwinArgs;
use super::{Domain, PassDef, entry};
use crate::fields::REDUCE;
use crate::shaders::tables::{self, flow::Bindings};
use crate::shared::dim::{Vector, z_of};
use crate::shared::faults::Fault;
use crate::shared::params::{KIND_FLUID, SimParams};

pub const PASS: PassDef = PassDef::of(
    &tables::FLOW,
    &[
        entry("probe_columns", Domain::Particles),
        entry("probe_energy_partials", Domain::Reduce),
        entry("probe_energy_total", Domain::Single),
    ],
    twin_of!(flow, twin),
);

fn twin(b: Bindings, a: &mut TwinArgs) -> Result<(), Fault> {
    column_tops(a.params, b.pos, b.kind, &mut a.probes.column_top);
    a.probes.kinetic_energy = kinetic_energy(a.params, b.vpred, b.kind) as f64;
    Ok(())
}

/// The highest fluid particle of each surface column (−∞: empty).
fn column_tops(p: &SimParams, pos: &[Vector], kind: &[u32], out: &mut Vec<f32>) {
    use rayon::prelude::*;
    let n = p.n_columns as usize;
    // Maxima per chunk, then of the chunks: a max is exact, so the order does not matter.
    let tops = pos
        .par_chunks(4096)
        .zip(kind.par_chunks(4096))
        .map(|(xs, ks)| {
            let mut top = vec![f32::NEG_INFINITY; n];
            for (x, &k) in xs.iter().zip(ks) {
                if k != KIND_FLUID {
                    continue;
                }
                let c = ((x.x * p.inv_column_width).floor().max(0.0) as u32).min(p.n_columns - 1) as usize;
                if x.y > top[c] {
                    top[c] = x.y;
                }
            }
            top
        })
        .reduce(|| vec![f32::NEG_INFINITY; n], |a, b| a.iter().zip(&b).map(|(x, y)| x.max(*y)).collect());
    *out = tops;
}

/// The REDUCE strided partial sums of |v|² over the fluid (twin of `probe_energy_partials`).
pub fn kinetic_energy_partials(vpred: &[Vector], kind: &[u32]) -> [f32; REDUCE] {
    use rayon::prelude::*;
    let mut partial = [0.0f32; REDUCE];
    // Each partial sum is its own strided loop: computed in parallel, each in its own order.
    partial.par_iter_mut().enumerate().for_each(|(t, s)| {
        // x and y apart, as the shader does (see flow.wgsl).
        let (mut sx, mut sy, mut sz) = (0.0f32, 0.0f32, 0.0f32);
        let mut i = t;
        while i < vpred.len() {
            if kind[i] == KIND_FLUID {
                let (vx, vy, vz) = (vpred[i].x, vpred[i].y, z_of(vpred[i]));
                sx += vx * vx;
                sy += vy * vy;
                sz += vz * vz;
            }
            i += REDUCE;
        }
        *s = (sx + sy) + sz;
    });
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
