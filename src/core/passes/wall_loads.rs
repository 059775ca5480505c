//! Twin of `wall_loads.wgsl`: the δ-SPH wall probes.
//!
//! - For each watched wall particle, the pressure extrapolated from the fluid (with the body
//!   force, as the wall boundary condition does) to the point of the wall face in front of it:
//!   the wall-pressure profile, whose integral is one wall load.
//! - For each wall group (left, right, floor, roof, baffles), the total force the fluid exerts
//!   on its particles, (Fx, Fy): m Σ_w a_w with a_w the wall's pair sum of `delta_force`, equal
//!   and opposite to the wall's force on the fluid: the momentum-consistent wall load. Summed in
//!   the shader's order (REDUCE strided partial sums, then their sum in order).

use super::twin::TwinArgs;
use super::{Domain, PassDef, entry};
use crate::fields::REDUCE;
use crate::shaders::tables::{self, wall_loads::Bindings};
use crate::shared::adami::extrapolated_pressure;
use crate::shared::dim::{DIM, Vector, z_of};
use crate::shared::faults::Fault;
use crate::shared::neighbours::GridFeed;
use crate::shared::params::{KIND_FLUID, SimParams};
use crate::shared::wendland::Wendland;
use rayon::prelude::*;
use sloshsph_case::TankShape;
use sloshsph_facade::wall_loads::{self, Component};

pub const PASS: PassDef = PassDef::of(
    &tables::WALL_LOADS,
    &[
        entry("probe_faces", Domain::Watched),
        entry("probe_force_partials", Domain::Reduce),
        entry("probe_force_total", Domain::Single),
    ],
    twin_of!(wall_loads, twin),
);

/// The wall groups of this dimension, in the order of `StepProbes::wall_force` (the facade's
/// layout: `sloshsph_facade::wall_loads`). In 3-D a box adds its front (z = 0) and back
/// (z = depth_z) faces, and a cylinder's side walls are its shell.
pub const GROUPS: &[&str] = wall_loads::groups(DIM);
/// The sums of each group: Fx, Fy in 2-D; in 3-D Fx, Fy, Fz and the moment sums Σ y Fx,
/// Σ x Fy, Σ y Fz, Σ z Fy.
pub const COMPONENTS: usize = wall_loads::components(DIM);
/// Force (and moment) components summed per step.
pub const SUMS: usize = wall_loads::sums(DIM);

/// Where the moment sums of a group start (3-D): Σ y Fx, Σ x Fy, Σ y Fz, Σ z Fy.
const MOMENTS: [usize; 4] =
    [Component::YFx.offset(), Component::XFy.offset(), Component::YFz.offset(), Component::ZFy.offset()];

fn twin(b: Bindings, a: &mut TwinArgs) -> Result<(), Fault> {
    let p = a.params;
    let (pos, kind, rho) = (b.pos, b.kind, b.rho);
    let grid = GridFeed::<Wendland>::with_kernel(p, b.cell_start, pos);
    let body = a.step.body();
    a.probes.wall_pressure = b
        .face_pts
        .par_iter()
        .map(|&x| transmitted_pressure(p, extrapolated_pressure(p, &mut { grid }, kind, rho, x, body)))
        .collect();
    a.probes.wall_force = wall_forces(p, pos, kind, b.acc);
    Ok(())
}

/// The pressure the momentum equation transmits to the wall, ρ0² p/ρ² with ρ = ρ0 + p/c₀², and
/// none above the water (twin of `transmitted_pressure`): the fluid's particles keep their
/// lattice spacing while their carried density rises with depth, so the equation of state reads
/// about 2 g (H − y)/c₀² more than the pair forces transmit (docs/delta-sph.md, "Wall loads").
#[inline(always)]
pub fn transmitted_pressure(p: &SimParams, pe: f32) -> f32 {
    let q = pe.max(0.0);
    let s = p.rho0 / (p.rho0 + q * p.inv_c0_sq);
    (q * s) * s
}

/// The wall group of a wall particle (twin of `wall_group`): in 3-D the floor and roof first
/// (their plates reach under and over the side walls), in 2-D the side walls first.
#[inline(always)]
pub fn wall_group(p: &SimParams, x: Vector) -> usize {
    if DIM == 3 {
        if x.y < 0.0 {
            return 2;
        } else if x.y > p.tank_height {
            return 3;
        } else if p.tank_shape == TankShape::Cylinder as u32 {
            let r = 0.5 * p.tank_width;
            let (ex, ez) = (x.x - r, z_of(x) - r);
            return if ex * ex + ez * ez > r * r { 7 } else { 4 };
        }
    }
    if x.x < 0.0 {
        0
    } else if x.x > p.tank_width {
        1
    } else if DIM == 3 {
        if z_of(x) < 0.0 {
            5
        } else if z_of(x) > p.tank_depth_z {
            6
        } else {
            4
        }
    } else if x.y < 0.0 {
        2
    } else if x.y > p.tank_height {
        3
    } else {
        4
    }
}

/// Adds one wall particle's acceleration a at x to its group's sums (twin of `add_load`).
#[inline(always)]
fn add_load(p: &SimParams, s: &mut [f32; SUMS], x: Vector, a: Vector) {
    let g = COMPONENTS * wall_group(p, x);
    s[g] += a.x;
    s[g + 1] += a.y;
    if DIM == 3 {
        let rx = x.x - 0.5 * p.tank_width;
        let rz = z_of(x) - 0.5 * p.tank_depth_z;
        s[g + 2] += z_of(a);
        s[g + MOMENTS[0]] += x.y * a.x;
        s[g + MOMENTS[1]] += rx * a.y;
        s[g + MOMENTS[2]] += x.y * z_of(a);
        s[g + MOMENTS[3]] += rz * a.y;
    }
}

/// The REDUCE strided partial sums of the wall accelerations per group component (twin of
/// `probe_force_partials`).
pub fn wall_force_partials(p: &SimParams, pos: &[Vector], kind: &[u32], acc: &[Vector]) -> Vec<[f32; SUMS]> {
    (0..REDUCE)
        .into_par_iter()
        .map(|t| {
            let mut s = [0.0f32; SUMS];
            for i in (t..pos.len()).step_by(REDUCE) {
                if kind[i] != KIND_FLUID {
                    add_load(p, &mut s, pos[i], acc[i]);
                }
            }
            s
        })
        .collect()
}

/// m times the partial sums added in order (twin of `probe_force_total`).
pub fn wall_forces(p: &SimParams, pos: &[Vector], kind: &[u32], acc: &[Vector]) -> Vec<f32> {
    let partials = wall_force_partials(p, pos, kind, acc);
    (0..SUMS)
        .map(|k| {
            let mut s = 0.0f32;
            for t in &partials {
                s += t[k];
            }
            p.mass * s
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The wall groups and sums of the dimension's WGSL module, and the cylinder's shape code of
    /// the parameters' module, are the facade's and the case's.
    #[test]
    fn the_shader_constants_match_the_facade_layout() {
        let module = |name: &str| tables::SHARED.iter().find(|(n, _)| *n == name).expect("a shared module").1;
        let dim = module(crate::shared::dim::WGSL_MODULE);
        assert!(dim.contains(&format!("const WALL_GROUPS: u32 = {}u;", GROUPS.len())), "{dim}");
        assert!(dim.contains(&format!("const WALL_COMPONENTS: u32 = {COMPONENTS}u;")), "{dim}");
        let shape = format!("const SHAPE_CYLINDER: u32 = {}u;", TankShape::Cylinder as u32);
        assert!(module("params").contains(&shape), "{shape}");
    }
}
