//! Twin of `force.wgsl`: the momentum equation (9) for fluid particles,
//!
//!   aᵢ = Σⱼ mⱼ [ (σᵢ + σⱼ)/(ρᵢρⱼ) − Πᵢⱼ δ ] · ∇ᵢWᵢⱼ + f,
//!
//! with Monaghan's artificial viscosity Π of eqs (10)–(16) entering like a pressure, so that it
//! dissipates (docs/design.md), and the body force f = (a_x(t), −g) of the tank frame (given per
//! step by the host, so that shaders never evaluate a forcing function). Wall particles do not
//! move: their acceleration is zero.

use super::twin::TwinArgs;
use super::{Domain, PassDef, entry};
use crate::shaders::tables::{self, force::Bindings};
use crate::shared::dim::{Stress, Vector, vector};
use crate::shared::faults::{self, Fault};
use crate::shared::neighbours::{GridFeed, ListFeed, NeighbourLists, Neighbours, for_each_particle};
use crate::shared::params::{KIND_WALL, SimParams};

pub const PASS: PassDef = PassDef::of(&tables::FORCE, &[entry("force", Domain::Particles)], twin_of!(force, twin));

/// The inputs of the pass.
#[derive(Clone, Copy)]
struct Inputs<'a> {
    p: &'a SimParams,
    pos: &'a [Vector],
    vpred: &'a [Vector],
    kind: &'a [u32],
    rho: &'a [f32],
    stress: &'a [Stress],
    body: Vector,
}

fn twin(b: Bindings, a: &mut TwinArgs) -> Result<(), Fault> {
    let acc = b.acc;
    let x = Inputs {
        p: a.params,
        pos: b.pos,
        vpred: b.vpred,
        kind: b.kind,
        rho: b.rho,
        stress: b.stress,
        body: vector(a.step.body_x, a.step.body_y),
    };
    match NeighbourLists::if_fresh(a.lists.as_deref_mut()).map(|l| &*l) {
        None => for_each_particle(acc, GridFeed::new(x.p, b.cell_start, x.pos), |i, n| particle(&x, n, i)),
        Some(lists) => for_each_particle(acc, ListFeed { lists, pos: x.pos }, |i, n| particle(&x, n, i)),
    }
    faults::acceleration_fault(b.id, x.kind, acc).map_or(Ok(()), Err)
}

#[inline(always)]
fn particle(x: &Inputs, near: &mut impl Neighbours, i: usize) -> Vector {
    if x.kind[i] == KIND_WALL {
        return Vector::ZERO;
    }
    let xi = x.pos[i];
    let vi = x.vpred[i];
    let (rho_i, si) = (x.rho[i], x.stress[i]);
    let (mut ax, mut ay) = (0.0f32, 0.0f32);
    near.visit(i, xi, |q| {
        let vj = x.vpred[q.j];
        let vdotx = (vi.x - vj.x) * q.d.x + (vi.y - vj.y) * q.d.y;
        let f = pair_acceleration(x.p, q.g, q.d, q.r2, vdotx, rho_i, x.rho[q.j], si, x.stress[q.j]);
        ax += f.x;
        ay += f.y;
    });
    vector(ax + x.body.x, ay + x.body.y)
}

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

/// One pair's term of eq (9): mⱼ [(σᵢ + σⱼ)/(ρᵢρⱼ) − Πᵢⱼ δ] · ∇ᵢWᵢⱼ, with ∇ᵢWᵢⱼ = g x_ij.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub fn pair_acceleration(
    p: &SimParams,
    g: f32,
    d: Vector,
    r2: f32,
    vdotx: f32,
    rho_i: f32,
    rho_j: f32,
    si: Stress,
    sj: Stress,
) -> Vector {
    let gx = g * d.x;
    let gy = g * d.y;
    let inv = 1.0 / (rho_i * rho_j);
    let txx = (si.x + sj.x) * inv;
    let tyy = (si.y + sj.y) * inv;
    let txy = (si.z + sj.z) * inv;
    let pi = artificial_viscosity(p, vdotx, r2, rho_i, rho_j);
    vector(p.mass * ((txx - pi) * gx + txy * gy), p.mass * (txy * gx + (tyy - pi) * gy))
}
