// `#import params`: the parameter struct (twin of `SimParams` in src/core/shared/params.rs, checked by a
// naga layout test), the per-step uniform and the particle kinds. Every particle pass imports
// it; it binds 0 and 1 of group 0.

struct Params {
    n_particles: u32,
    grid_nx: u32,
    grid_ny: u32,
    clamp_negative: u32,
    grid_origin_x: f32,
    grid_origin_y: f32,
    inv_cell: f32,
    mass: f32,
    h: f32,
    inv_h: f32,
    sigma: f32,
    grad_sigma: f32,
    support2: f32,
    rho0: f32,
    inv_rho0: f32,
    eos_b: f32,
    gamma: u32,
    fs_beta: f32,
    viscosity: f32,
    alpha_pi: f32,
    beta_pi: f32,
    c_pi: f32,
    phi2: f32,
    dt: f32,
    gravity: f32,
    n_watched: u32,
    n_columns: u32,
    inv_column_width: f32,
    epsilon: f32,
    two_thirds: f32,
    density_min: f32,
    density_max: f32,
    kernel: u32,
    c0_sq: f32,
    inv_c0_sq: f32,
    delta_hc0: f32,
    av_hc0: f32,
    eta2: f32,
    n_gauges: u32,
    gauge_step: f32,
    gauge_bottom: f32,
    gauge_top: f32,
    tank_width: f32,
    tank_height: f32,
    grid_nz: u32,
    grid_origin_z: f32,
    tank_depth_z: f32,
    tank_shape: u32,
    av_wall: f32,
    walk_reach: u32,
    pad1: u32,
    pad2: u32,
}

// One per step of a batch, bound at a dynamic offset (twin of `StepUniform`).
struct Step {
    body_x: f32,
    body_y: f32,
    first_step: u32,
    slot: u32,
    damping: f32,
    body_z: f32,
    pad1: u32,
    pad2: u32,
}

@group(0) @binding(0) var<uniform> P: Params;
@group(0) @binding(1) var<uniform> S: Step;

const KIND_FLUID: u32 = 0u;
const KIND_WALL: u32 = 1u;
// `P.tank_shape` of an upright cylinder (`TankShape::Cylinder as u32`).
const SHAPE_CYLINDER: u32 = 2u;

// The body force of the step (twin: `StepUniform::body` in src/core/shared/params.rs).
fn step_body() -> Vector {
    return vector3(S.body_x, S.body_y, S.body_z);
}
