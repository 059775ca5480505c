//! Twin of `wall_loads.wgsl`: the δ-SPH wall probes.
//!
//! - For each watched wall particle, the pressure extrapolated from the fluid (with the body
//!   force, as the wall boundary condition does) to the point of the wall face in front of it:
//!   the wall-pressure profile, whose integral is one wall load.
//! - For each wall group (left, right, floor, roof, baffles), the total force the fluid exerts
//!   on its particles, (Fx, Fy): m Σ_w a_w with a_w the wall's pair sum of `delta_force`, equal
//!   and opposite to the wall's force on the fluid: the momentum-consistent wall load. Summed in
//!   the shader's order (REDUCE strided partial sums, then their sum in order).

use super::flow::REDUCE;
use super::neighbours::GridFeed;
use super::wall_pressure::extrapolated_pressure;
use super::{Domain, GpuForm, PassDef, TwinArgs, entry, read, write};
use crate::dim::{Vector, vector};
use crate::faults::Fault;
use crate::kernel::Wendland;
use crate::params::{KIND_FLUID, SimParams};
use rayon::prelude::*;

pub const PASS: PassDef = PassDef {
    name: "wall_loads",
    wgsl: include_str!("wall_loads.wgsl"),
    defines: "",
    bindings: &[
        read("cell_start"),
        read("pos"),
        read("kind"),
        read("rho"),
        read("acc"),
        read("face_pts"),
        write("wall_p"),
        write("wall_force"),
    ],
    entries: &[
        entry("probe_faces", Domain::Watched),
        entry("probe_force_partials", Domain::Reduce),
        entry("probe_force_total", Domain::Single),
    ],
    form: GpuForm::Particle,
    twin,
};

/// The wall groups, in the order of `StepProbes::wall_force` (x then y of each).
pub const GROUPS: [&str; 5] = ["left", "right", "floor", "roof", "baffles"];
/// Force components summed per step.
pub const SUMS: usize = 2 * GROUPS.len();

fn twin(a: &mut TwinArgs) -> Result<(), Fault> {
    let r = &*a.arrays;
    let p = a.params;
    let (pos, kind, rho): (&[Vector], &[u32], &[f32]) = (r.get("pos"), r.get("kind"), r.get("rho"));
    let grid = GridFeed::<Wendland>::with_kernel(p, r.get("cell_start"), pos);
    let body = vector(a.step.body_x, a.step.body_y);
    let faces: &[Vector] = r.get("face_pts");
    a.probes.wall_pressure =
        faces.par_iter().map(|&x| extrapolated_pressure(p, &mut { grid }, kind, rho, x, body)).collect();
    a.probes.wall_force = wall_forces(p, pos, kind, r.get("acc"));
    Ok(())
}

/// The wall group of a wall particle (twin of `wall_group`).
#[inline(always)]
pub fn wall_group(p: &SimParams, x: Vector) -> usize {
    if x.x < 0.0 {
        0
    } else if x.x > p.tank_width {
        1
    } else if x.y < 0.0 {
        2
    } else if x.y > p.tank_height {
        3
    } else {
        4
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
                    let g = 2 * wall_group(p, pos[i]);
                    s[g] += acc[i].x;
                    s[g + 1] += acc[i].y;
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
