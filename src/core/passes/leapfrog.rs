//! Twin of `leapfrog.wgsl`: kick–drift leap-frog, eqs (21)–(22).
//!
//!   v_{n+½} = v_{n−½} + dt aₙ      (the first step: v_½ = v₀ + ½ dt a₀)
//!   x_{n+1} = xₙ + dt v_{n+½}
//!
//! and the velocity predicted for the viscous terms of the next step, v_{n+1} ≈ v_{n+½} + ½ dt aₙ.
//! Wall particles stay where they are.

use super::twin::TwinArgs;
use super::{Domain, PassDef, entry};
use crate::shaders::tables::{self, leapfrog::Bindings};
use crate::shared::dim::Vector;
use crate::shared::faults::Fault;
use crate::shared::params::{KIND_WALL, SimParams};
use rayon::prelude::*;

pub const PASS: PassDef =
    PassDef::of(&tables::LEAPFROG, &[entry("leapfrog", Domain::Particles)], twin_of!(leapfrog, twin));

fn twin(b: Bindings, a: &mut TwinArgs) -> Result<(), Fault> {
    let first = a.step.first_step != 0;
    leapfrog(a.params, first, b.kind, b.acc, b.pos, b.vel, b.vpred);
    Ok(())
}

pub fn leapfrog(
    p: &SimParams,
    first_step: bool,
    kind: &[u32],
    acc: &[Vector],
    pos: &mut [Vector],
    vel: &mut [Vector],
    vpred: &mut [Vector],
) {
    let kick = if first_step { 0.5 * p.dt } else { p.dt };
    let half = 0.5 * p.dt;
    pos.par_iter_mut().zip(vel.par_iter_mut()).zip(vpred.par_iter_mut()).enumerate().for_each(|(i, ((x, v), vp))| {
        if kind[i] == KIND_WALL {
            return;
        }
        let a = acc[i];
        let vn = *v + kick * a;
        *v = vn;
        *x += p.dt * vn;
        *vp = vn + half * a;
    });
}
