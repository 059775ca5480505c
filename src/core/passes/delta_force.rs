//! Twin of `delta_force.wgsl`: the δ-SPH momentum and continuity equations in one neighbour
//! loop (docs/delta-sph.md). For a fluid particle i, over all neighbours j (x_ij = xᵢ − xⱼ,
//! ∇ᵢWᵢⱼ = g x_ij with the Wendland kernel):
//!
//!   aᵢ   = −Σⱼ m (pᵢ/ρᵢ² + pⱼ/ρⱼ² + Πᵢⱼ) ∇ᵢWᵢⱼ + f
//!   dρᵢ/dt = Σⱼ m vᵢⱼ·∇ᵢWᵢⱼ + δ h c₀ Σ_fluid j 2 (ρⱼ − ρᵢ − ρᴴⱼᵢ) (xⱼᵢ·∇ᵢWᵢⱼ / r²) m/ρⱼ
//!
//! (less the settling damping c vᵢ while the case settles); where a pair has a wall on either
//! side, the fluid's pressure enters as max(p, 0) (walls push, never pull: a free-surface
//! particle's small negative pressure would draw it into the wall) and Π is scaled by
//! `scheme.wall_viscosity` (0 by default: free-slip walls; 1: as between fluid particles); with Monaghan's Π = −α h c₀ (vᵢⱼ·xᵢⱼ) / ((r² + 0.01 h²) ρ̄ᵢⱼ) for approaching pairs, the
//! walls at rest (v = 0) with their extrapolated pressure and density (`wall_pressure`), and the
//! density diffusion of Fourtakas et al. (2019), which leaves the hydrostatic density difference
//! ρᴴⱼᵢ = (ρ0/c₀²) f·(xⱼ − xᵢ) of the body force f alone, so that a still tank stays still.
//!
//! For a wall particle w the same pair terms over its fluid neighbours give the force the fluid
//! exerts on it, divided by the particle mass: equal and opposite to what the wall does to the
//! fluid, pair by pair (the wall load probe of `wall_loads`). It is the only reader of the
//! walls' accelerations, so on a step whose probes nobody reads the CPU writes 0 for them and
//! leaves out the walks of those that would walk alone or head a lane block (a wall lane in a
//! block headed by fluid walks with it; its sums are dropped). The fluid's bits do not depend on
//! it.

use super::twin::TwinArgs;
use super::{Domain, PassDef, entry};
use crate::shaders::tables::{self, delta_force::Bindings};
use crate::shared::dim::{Vector, dot};
use crate::shared::faults::{self, Fault};
use crate::shared::neighbours::{GridFeed, Neighbours, for_each_particle2};
use crate::shared::params::{KIND_FLUID, SimParams};
use crate::shared::wendland::Wendland;

mod lanes;

pub const PASS: PassDef =
    PassDef::of(&tables::DELTA_FORCE, &[entry("delta_force", Domain::Particles)], twin_of!(delta_force, twin));

#[derive(Clone, Copy)]
struct Inputs<'a> {
    p: &'a SimParams,
    pos: &'a [Vector],
    vpred: &'a [Vector],
    kind: &'a [u32],
    rho: &'a [f32],
    p_rho2: &'a [f32],
    vol: &'a [f32],
    body: Vector,
    damping: f32,
    /// Whether the wall particles' loads are computed (a probe reads them this step).
    wall_loads: bool,
}

fn twin(b: Bindings, a: &mut TwinArgs) -> Result<(), Fault> {
    let (acc, drho) = (b.acc, b.drho);
    let x = Inputs {
        p: a.params,
        pos: b.pos,
        vpred: b.vpred,
        kind: b.kind,
        rho: b.rho,
        p_rho2: b.p_rho2,
        vol: b.vol,
        body: a.step.body(),
        damping: a.step.damping,
        wall_loads: a.probes_read,
    };
    let grid = GridFeed::<Wendland>::with_kernel(x.p, b.cell_start, x.pos);
    if a.lists.is_some() {
        // The CPU's fast path (listed mode): the same bits, several particles at a time.
        lanes::run(&x, grid, acc, drho);
    } else {
        for_each_particle2(acc, drho, grid, |i, near| particle(&x, near, i));
    }
    faults::acceleration_fault(b.id, x.kind, acc).map_or(Ok(()), Err)
}

/// Monaghan's Π of an approaching pair (twin of `viscosity_pi`).
#[inline(always)]
fn viscosity_pi(p: &SimParams, vdotx: f32, r2: f32, rho_i: f32, rho_j: f32) -> f32 {
    if vdotx < 0.0 { -p.av_hc0 * vdotx / ((r2 + p.eta2) * (0.5 * (rho_i + rho_j))) } else { 0.0 }
}

/// What particle i or j brings to a pair: its position, velocity, density, whether it is fluid,
/// p/ρ² and max(p/ρ², 0) (the wall pairs' push).
#[derive(Clone, Copy)]
struct Side {
    x: Vector,
    v: Vector,
    rho: f32,
    fluid: bool,
    p: f32,
    push: f32,
}

impl Side {
    #[inline(always)]
    fn of(x: &Inputs, i: usize) -> Self {
        let p = x.p_rho2[i];
        Side { x: x.pos[i], v: x.vpred[i], rho: x.rho[i], fluid: x.kind[i] == KIND_FLUID, p, push: p.max(0.0) }
    }
}

/// A pair's momentum and continuity terms: c x_ij (subtracted from aᵢ) and m g vᵢⱼ·x_ij
/// (added to dρᵢ/dt of fluid i), as the shader computes them; the
/// lanes (`delta_force/lanes.rs`) do the same operations in the same order.
#[inline(always)]
fn pair_terms(x: &Inputs, i: &Side, j: &Side, d: Vector, r2: f32, g: f32) -> (Vector, f32) {
    let p = x.p;
    let vdotx = dot(i.v - j.v, d);
    let pi = viscosity_pi(p, vdotx, r2, i.rho, j.rho);
    let (pp, pi) = if i.fluid && j.fluid { (i.p + j.p, pi) } else { (i.push + j.push, p.av_wall * pi) };
    let c = p.mass * (pp + pi) * g;
    (c * d, p.mass * g * vdotx)
}

/// A fluid pair's density diffusion (subtracted from dρᵢ/dt).
#[inline(always)]
fn diffusion(x: &Inputs, i: &Side, j: &Side, vol_j: f32, d: Vector, g: f32) -> f32 {
    let p = x.p;
    let rho_h = -(p.rho0 * p.inv_c0_sq) * dot(x.body, d);
    p.delta_hc0 * (2.0 * (j.rho - i.rho - rho_h)) * g * vol_j
}

/// The end of a particle's sum: fluid gets the body force less the settling damping; a wall
/// particle's dρ/dt is 0, and its load 0 on a step that does not compute the wall loads.
#[inline(always)]
fn finish(x: &Inputs, i: &Side, a: Vector, dr: f32) -> (Vector, f32) {
    match (i.fluid, x.wall_loads) {
        (true, _) => ((a + x.body) - x.damping * i.v, dr),
        (false, true) => (a, 0.0),
        (false, false) => (Vector::ZERO, 0.0),
    }
}

/// The scalar twin: one particle's walk, pair by pair in the shader's order.
#[inline(always)]
fn particle(x: &Inputs, near: &mut impl Neighbours, i: usize) -> (Vector, f32) {
    let me = Side::of(x, i);
    if !me.fluid && !x.wall_loads {
        return (Vector::ZERO, 0.0);
    }
    let (mut a, mut dr) = (Vector::ZERO, 0.0f32);
    near.visit(i, me.x, |q| {
        if !me.fluid && x.kind[q.j] != KIND_FLUID {
            return;
        }
        let other = Side::of(x, q.j);
        let (force, continuity) = pair_terms(x, &me, &other, q.d, q.r2, q.g);
        a -= force;
        if me.fluid {
            dr += continuity;
            if other.fluid {
                dr -= diffusion(x, &me, &other, x.vol[q.j], q.d, q.g);
            }
        }
    });
    finish(x, &me, a, dr)
}
