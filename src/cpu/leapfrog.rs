//! Twin of `shaders/leapfrog.wgsl`: kick–drift leap-frog, eqs (21)–(22).
//!
//!   v_{n+½} = v_{n−½} + dt aₙ      (the first step: v_½ = v₀ + ½ dt a₀)
//!   x_{n+1} = xₙ + dt v_{n+½}
//!
//! and the velocity predicted for the viscous terms of the next step, v_{n+1} ≈ v_{n+½} + ½ dt aₙ.
//! Wall particles stay where they are.

use crate::params::{KIND_WALL, SimParams};
use rayon::prelude::*;

pub fn leapfrog(
    p: &SimParams,
    first_step: bool,
    kind: &[u32],
    acc: &[[f32; 2]],
    pos: &mut [[f32; 2]],
    vel: &mut [[f32; 2]],
    vpred: &mut [[f32; 2]],
) {
    let kick = if first_step { 0.5 * p.dt } else { p.dt };
    let half = 0.5 * p.dt;
    pos.par_iter_mut().zip(vel.par_iter_mut()).zip(vpred.par_iter_mut()).enumerate().for_each(|(i, ((x, v), vp))| {
        if kind[i] == KIND_WALL {
            return;
        }
        let a = acc[i];
        let vx = v[0] + kick * a[0];
        let vy = v[1] + kick * a[1];
        *v = [vx, vy];
        *x = [x[0] + p.dt * vx, x[1] + p.dt * vy];
        *vp = [vx + half * a[0], vy + half * a[1]];
    });
}
