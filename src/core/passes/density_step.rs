//! Twin of `density_step.wgsl` (δ-SPH, advance phase beside `leapfrog`): the carried density of
//! the fluid, ρ_{n+1} = ρ_n + dt (dρ/dt)_n. With `scheme.negative_pressure = "clamp"` (the
//! default) the density is kept at least ρ0, so the pressure c₀² (ρ − ρ0) is never a tension: a
//! spreading jet or a separating free surface expands without pulling (docs/delta-sph.md). Wall
//! densities are not integrated: `wall_pressure` sets them every step.

use super::twin::TwinArgs;
use super::{Domain, PassDef, entry};
use crate::shaders::tables::{self, density_step::Bindings};
use crate::shared::faults::Fault;
use crate::shared::params::KIND_FLUID;
use rayon::prelude::*;

pub const PASS: PassDef =
    PassDef::of(&tables::DENSITY_STEP, &[entry("density_step", Domain::Particles)], twin_of!(density_step, twin));

fn twin(b: Bindings, a: &mut TwinArgs) -> Result<(), Fault> {
    let (rho, kind, drho) = (b.rho, b.kind, b.drho);
    let (dt, clamp, rho0) = (a.params.dt, a.params.clamp_negative != 0, a.params.rho0);
    rho.par_iter_mut().zip(kind).zip(drho).for_each(|((r, &k), &rate)| {
        if k == KIND_FLUID {
            let next = *r + dt * rate;
            *r = if clamp { next.max(rho0) } else { next };
        }
    });
    Ok(())
}
