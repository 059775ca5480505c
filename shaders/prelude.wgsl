// Shared by every particle pass: the parameter struct (twin of `SimParams` in src/params.rs,
// checked by a naga layout test), the per-step uniform, the cubic spline kernel (twin of
// src/kernel.rs) and the cell lookup and neighbour walk (twin of src/cpu/neighbours.rs).
// The arithmetic order of every expression matches its Rust twin.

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
}

// One per step of a batch, bound at a dynamic offset (twin of `StepUniform`).
struct Step {
    body_x: f32,
    body_y: f32,
    first_step: u32,
    slot: u32,
}

@group(0) @binding(0) var<uniform> P: Params;
@group(0) @binding(1) var<uniform> S: Step;

// Faults per step slot, each atomicMax(id + 1) of the particles concerned (0: none).
const FAULT_OUTSIDE: u32 = 0u;
const FAULT_DENSITY: u32 = 1u;
const FAULT_NONFINITE: u32 = 2u;
const FAULTS: u32 = 3u;

// Infinite or NaN, by the exponent bits (no reliance on NaN comparisons).
fn not_finite(x: f32) -> bool {
    return (bitcast<u32>(x) & 0x7f800000u) == 0x7f800000u;
}

const KIND_FLUID: u32 = 0u;
const KIND_WALL: u32 = 1u;

fn kernel_w(r: f32) -> f32 {
    let q = r * P.inv_h;
    if (q < 1.0) {
        return P.sigma * (1.0 - q * q * (1.5 - 0.75 * q));
    } else if (q < 2.0) {
        let t = 2.0 - q;
        return P.sigma * (0.25 * t * t * t);
    }
    return 0.0;
}

fn kernel_grad_w_over_r(r: f32) -> f32 {
    let q = r * P.inv_h;
    if (q < 1.0) {
        return P.grad_sigma * (2.25 * q - 3.0);
    } else if (q < 2.0) {
        let t = 2.0 - q;
        return -P.grad_sigma * (0.75 * t * t / q);
    }
    return 0.0;
}

// Cell coordinates of a point; (-1, -1) when outside the grid (NaN is outside).
fn cell_coords(p: vec2<f32>) -> vec2<i32> {
    let cx = floor((p.x - P.grid_origin_x) * P.inv_cell);
    let cy = floor((p.y - P.grid_origin_y) * P.inv_cell);
    if (cx >= 0.0 && cy >= 0.0 && cx < f32(P.grid_nx) && cy < f32(P.grid_ny)) {
        return vec2<i32>(i32(cx), i32(cy));
    }
    return vec2<i32>(-1, -1);
}

// The 3×3 block around a cell, as (x0, x1, y0, y1) clipped to the grid. A walk visits rows
// y0..=y1 and, within a row, particles cell_start[row*nx + x0] .. cell_start[row*nx + x1 + 1].
fn block(c: vec2<i32>) -> vec4<u32> {
    let x0 = u32(max(c.x - 1, 0));
    let x1 = u32(min(c.x + 1, i32(P.grid_nx) - 1));
    let y0 = u32(max(c.y - 1, 0));
    let y1 = u32(min(c.y + 1, i32(P.grid_ny) - 1));
    return vec4<u32>(x0, x1, y0, y1);
}
