//! Twin of `wall_pressure.wgsl` (δ-SPH): the pressure of every particle. Fluid: the linear
//! equation of state p = c₀² (ρ − ρ0). Wall: the pressure extrapolated from the fluid including
//! the body force of the tank frame (Adami, Hu & Adams 2012; `adami.wgsl`),
//!
//!   p_w = [Σ_f p_f W_wf + f · Σ_f ρ_f (x_w − x_f) W_wf] / Σ_f W_wf,
//!
//! and the density of that pressure, ρ_w = ρ0 + p_w / c₀², which the momentum and continuity
//! equations use for the wall's side of a pair. Roof and baffles are walls like any other. Then,
//! for every particle, p/ρ² and the volume m/ρ: `delta_force` reads them per pair instead of
//! dividing per pair.

use super::twin::TwinArgs;
use super::{Domain, PassDef, entry};
use crate::shaders::tables::{self, wall_pressure::Bindings};
use crate::shared::adami::extrapolated_pressure;
use crate::shared::dim::Vector;
use crate::shared::faults::{self, Fault};
use crate::shared::neighbours::{GridFeed, Neighbours, for_each_particle};
use crate::shared::params::{KIND_FLUID, SimParams};
use crate::shared::wendland::Wendland;
use rayon::prelude::*;

pub const PASS: PassDef =
    PassDef::of(&tables::WALL_PRESSURE, &[entry("wall_pressure", Domain::Particles)], twin_of!(wall_pressure, twin));

mod lanes;

/// What the pressure of a particle reads.
#[derive(Clone, Copy)]
struct Inputs<'a> {
    p: &'a SimParams,
    pos: &'a [Vector],
    kind: &'a [u32],
    rho: &'a [f32],
    body: Vector,
}

/// The pressure of particle i: the fluid's equation of state, a wall's extrapolation.
#[inline(always)]
fn pressure(x: &Inputs, near: &mut impl Neighbours, i: usize) -> f32 {
    let p = x.p;
    if x.kind[i] == KIND_FLUID {
        fluid_pressure(p, x.rho[i])
    } else {
        extrapolated_pressure(p, near, x.kind, x.rho, x.pos[i], x.body).max(0.0)
    }
}

/// The linear equation of state.
#[inline(always)]
fn fluid_pressure(p: &SimParams, rho: f32) -> f32 {
    p.c0_sq * (rho - p.rho0)
}

fn twin(b: Bindings, a: &mut TwinArgs) -> Result<(), Fault> {
    let (press, rho, p_rho2, vol) = (b.press, b.rho, b.p_rho2, b.vol);
    let (pos, kind) = (b.pos, b.kind);
    let body = a.step.body();
    let p = a.params;
    let grid = GridFeed::<Wendland>::with_kernel(p, b.cell_start, pos);
    let x = Inputs { p, pos, kind, rho, body };
    if a.lists.is_some() {
        // The CPU's fast path (listed mode): the same bits, several wall particles at a time.
        lanes::run(&x, grid, press);
    } else {
        for_each_particle(press, grid, |i, near| pressure(&x, near, i));
    }
    // Then, per particle as the shader ends: the wall's density, p/ρ² and m/ρ.
    let outs = rho.par_iter_mut().zip(p_rho2.par_iter_mut()).zip(vol.par_iter_mut());
    outs.zip(press.par_iter().zip(kind)).for_each(|(((r, q), v), (&pr, &k))| {
        if k != KIND_FLUID {
            *r = p.rho0 + pr * p.inv_c0_sq;
        }
        *q = pr / (*r * *r);
        *v = p.mass / *r;
    });
    faults::density_fault(p, b.id, rho).map_or(Ok(()), Err)
}
