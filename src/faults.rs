//! Why a step stops a run, and the twin of the fault checks of `passes/faults.wgsl` (used in
//! `grid_count`, `surface_eos_strain` and `force`): blow-up detection without a per-step
//! read-back on the GPU. Each check reports the largest id
//! among the particles concerned (the GPU's atomicMax), so both backends name the same particle.

use crate::dim::Vector;
use crate::params::{KIND_WALL, SimParams};
use rayon::prelude::*;

/// Fault words per step slot of the GPU's batch buffers (twin of FAULTS in faults.wgsl).
pub const WORDS: u64 = 3;

/// Why a step stopped the run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Fault {
    /// Left the neighbour grid (the tank and its margin), or a non-finite position.
    OutsideGrid { id: usize, x: f32, y: f32 },
    /// ρ/ρ0 after the free-surface reset outside `scheme.density_band` (or not finite).
    Density { id: usize, ratio: f32 },
    /// A non-finite acceleration.
    NonFinite { id: usize },
    /// The GPU device reported an error or was lost (the batch's detail says which).
    Device,
}

impl Fault {
    pub fn id(&self) -> usize {
        match *self {
            Fault::OutsideGrid { id, .. } | Fault::Density { id, .. } | Fault::NonFinite { id } => id,
            Fault::Device => 0,
        }
    }
}

/// Infinite or NaN, by the exponent bits (as the shader tests it).
#[inline(always)]
pub fn not_finite(x: f32) -> bool {
    (x.to_bits() & 0x7f80_0000) == 0x7f80_0000
}

/// Whether ρ/ρ0 lies outside the band (the shader's test, NaN included).
#[inline(always)]
pub fn density_out_of_band(p: &SimParams, rho: f32) -> bool {
    let ratio = rho * p.inv_rho0;
    not_finite(ratio) || ratio < p.density_min || ratio > p.density_max
}

/// The largest id with a density out of band, and its ratio.
pub fn density_fault(p: &SimParams, id: &[u32], rho: &[f32]) -> Option<Fault> {
    (0..rho.len())
        .into_par_iter()
        .filter(|&k| density_out_of_band(p, rho[k]))
        .max_by_key(|&k| id[k])
        .map(|k| Fault::Density { id: id[k] as usize, ratio: rho[k] * p.inv_rho0 })
}

/// The largest id of a fluid particle with a non-finite acceleration.
pub fn acceleration_fault(id: &[u32], kind: &[u32], acc: &[Vector]) -> Option<Fault> {
    (0..acc.len())
        .into_par_iter()
        .filter(|&k| kind[k] != KIND_WALL && (not_finite(acc[k].x) || not_finite(acc[k].y)))
        .max_by_key(|&k| id[k])
        .map(|k| Fault::NonFinite { id: id[k] as usize })
}
