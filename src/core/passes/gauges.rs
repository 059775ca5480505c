//! Twin of `gauges.wgsl`: wave gauges that read the free surface on a vertical line, as
//! DualSPHysics' gauges do, for both schemes (each with its own kernel). Up the line from
//! `gauge_bottom` in steps of `gauge_step`, the first height where the fluid fraction
//!
//!   φ(x) = Σ_fluid (m/ρⱼ) W(x − xⱼ) / (1 − Σ_wall (m/ρⱼ) W(x − xⱼ))
//!
//! falls below ½, interpolated linearly between the two samples around it (`gauge_bottom` when
//! the bottom sample is dry, `gauge_top` when no sample is). The denominator is the part of
//! the support the walls do not take, so that a gauge half a spacing from a wall reads ½ at the
//! surface, as one in the open does; docs/delta-sph.md.

use super::twin::TwinArgs;
use super::{Domain, GpuForm, PassDef, Twin, entry};
use crate::shaders::tables::{self, gauges::Bindings};
use crate::shared::dim::{Vector, vector3, z_of};
use crate::shared::faults::Fault;
use crate::shared::kernel::{CubicSpline, Kernel};
use crate::shared::neighbours::{GridFeed, Neighbours};
use crate::shared::params::{KIND_FLUID, SimParams};
use crate::shared::wendland::Wendland;
use rayon::prelude::*;

/// The gauges with the cubic spline (the paper's scheme).
pub const GAUGES_CUBIC: PassDef = gauges("gauges_cubic", &[("WENDLAND", 0.0)], twin_of!(gauges, twin::<CubicSpline>));
/// The gauges with the Wendland kernel (δ-SPH).
pub const GAUGES_WENDLAND: PassDef =
    gauges("gauges_wendland", &[("WENDLAND", 1.0)], twin_of!(gauges, twin::<Wendland>));

const ENTRIES: &[super::Entry] = &[entry("probe_gauges", Domain::Gauges)];

/// A pass of the gauges' shader with its kernel: `overrides` sets the shader's WENDLAND.
const fn gauges(name: &'static str, overrides: &'static [(&'static str, f64)], twin: Twin) -> PassDef {
    PassDef { name, shader: &tables::GAUGES, generic: None, overrides, entries: ENTRIES, form: GpuForm::Particle, twin }
}

fn twin<K: Kernel>(b: Bindings, a: &mut TwinArgs) -> Result<(), Fault> {
    let grid = GridFeed::<K>::with_kernel(a.params, b.cell_start, b.pos);
    let (kind, rho) = (b.kind, b.rho);
    a.probes.gauges = b.gauge_pts.par_iter().map(|&g| surface_at(a.params, grid, kind, rho, g)).collect();
    Ok(())
}

/// φ at a point (twin of `fluid_fraction`).
fn fluid_fraction<K: Kernel>(p: &SimParams, mut grid: GridFeed<K>, kind: &[u32], rho: &[f32], x: Vector) -> f32 {
    let (mut f, mut s) = (0.0f32, 0.0f32);
    grid.visit(usize::MAX, x, |q| {
        let v = p.mass / rho[q.j] * q.w;
        if kind[q.j] == KIND_FLUID {
            f += v;
        } else {
            s += v;
        }
    });
    f / (1.0 - s).max(0.25)
}

/// The surface height on the vertical line through g (its x and z; twin of `probe_gauges`).
fn surface_at<K: Kernel>(p: &SimParams, grid: GridFeed<K>, kind: &[u32], rho: &[f32], g: Vector) -> f32 {
    let at = |y: f32| vector3(g.x, y, z_of(g));
    let n = ((p.gauge_top - p.gauge_bottom) / p.gauge_step) as u32;
    let mut prev = fluid_fraction(p, grid, kind, rho, at(p.gauge_bottom));
    if prev < 0.5 {
        return p.gauge_bottom;
    }
    for k in 1..=n {
        let y = p.gauge_bottom + k as f32 * p.gauge_step;
        let phi = fluid_fraction(p, grid, kind, rho, at(y));
        if phi < 0.5 {
            return (y - p.gauge_step) + p.gauge_step * ((prev - 0.5) / (prev - phi));
        }
        prev = phi;
    }
    p.gauge_bottom + n as f32 * p.gauge_step
}
