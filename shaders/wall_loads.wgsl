// Twin of src/core/passes/wall_loads.rs (δ-SPH probes):
// - probe_faces: one thread per watched wall particle: the pressure extrapolated from the fluid
//   to the point of the wall face in front of it (`#import adami`), as the momentum equation
//   transmits it (`transmitted_pressure`);
// - probe_force_partials, probe_force_total: the force the fluid exerts on the wall particles of
//   each wall group (`WALL_GROUPS` groups of `WALL_COMPONENTS` sums: in 2-D Fx, Fy; in 3-D Fx, Fy, Fz and
//   the four moment sums Σ y Fx, Σ x Fy, Σ y Fz, Σ z Fy about the base centre, x and z from the
//   tank's axis; each product summed on its own, since lavapipe would fuse y Fx − x Fy into one
//   fma), in a fixed order: REDUCE strided partial sums, then their sum in
//   order, times m. WALL_GROUPS and WALL_COMPONENTS come with the dimension's module.
#import params
#import adami

@group(0) @binding(2) var<storage, read> cell_start: array<u32>;
@group(0) @binding(3) var<storage, read> pos: array<Packed>;
@group(0) @binding(4) var<storage, read> kind: array<u32>;
@group(0) @binding(5) var<storage, read> rho: array<f32>;
@group(0) @binding(6) var<storage, read> acc: array<Packed>;
@group(0) @binding(7) var<storage, read> face_pts: array<Packed>;
@group(0) @binding(8) var<storage, read_write> wall_p: array<f32>;
@group(0) @binding(9) var<storage, read_write> wall_force: array<f32>;

const REDUCE: u32 = 256u;
const SUMS: u32 = WALL_GROUPS * WALL_COMPONENTS;

@compute @workgroup_size(WORKGROUP)
fn probe_faces(@builtin(global_invocation_id) gid: vec3<u32>) {
    let w = gid.x;
    if (w >= P.n_watched) {
        return;
    }
    wall_p[S.slot * P.n_watched + w] = transmitted_pressure(extrapolated_pressure(unpack(face_pts[w])));
}

// The pressure the momentum equation transmits to the wall, ρ0² p/ρ² with ρ = ρ0 + p/c₀², and
// none above the water (twin: `transmitted_pressure`). The fluid's particles keep their lattice
// spacing while their carried density rises with depth, so the equation of state reads about
// 2 g (H − y)/c₀² more than the pair forces transmit (docs/delta-sph.md, "Wall loads").
fn transmitted_pressure(pe: f32) -> f32 {
    let q = max(pe, 0.0);
    let s = P.rho0 / (P.rho0 + q * P.inv_c0_sq);
    return (q * s) * s;
}

// The wall group of a wall particle. 2-D: beyond the left face, the right face, below the
// floor, above the roof, or else inside the tank (a baffle). 3-D: the floor and roof plates reach
// under and over the side walls, so below the floor, above the roof, then beyond the left,
// right, front or back face of a box (the shell of a cylinder), or else a baffle.
fn wall_group(x: Vector) -> u32 {
    if (DIM == 3u) {
        if (x.y < 0.0) {
            return 2u;
        }
        if (x.y > P.tank_height) {
            return 3u;
        }
        if (P.tank_shape == SHAPE_CYLINDER) {
            let r = 0.5 * P.tank_width;
            let ex = x.x - r;
            let ez = vector_z(x) - r;
            if (ex * ex + ez * ez > r * r) {
                return 7u;
            }
            return 4u;
        }
    }
    if (x.x < 0.0) {
        return 0u;
    }
    if (x.x > P.tank_width) {
        return 1u;
    }
    if (DIM == 3u) {
        if (vector_z(x) < 0.0) {
            return 5u;
        }
        if (vector_z(x) > P.tank_depth_z) {
            return 6u;
        }
        return 4u;
    }
    if (x.y < 0.0) {
        return 2u;
    }
    if (x.y > P.tank_height) {
        return 3u;
    }
    return 4u;
}

// Adds one wall particle's acceleration a at x to its group's sums (twin: `add_load`).
fn add_load(s: ptr<function, array<f32, SUMS>>, x: Vector, a: Vector) {
    let g = WALL_COMPONENTS * wall_group(x);
    (*s)[g] += a.x;
    (*s)[g + 1u] += a.y;
    if (DIM == 3u) {
        let rx = x.x - 0.5 * P.tank_width;
        let rz = vector_z(x) - 0.5 * P.tank_depth_z;
        (*s)[g + 2u] += vector_z(a);
        (*s)[g + 3u] += x.y * a.x;
        (*s)[g + 4u] += rx * a.y;
        (*s)[g + 5u] += x.y * vector_z(a);
        (*s)[g + 6u] += rz * a.y;
    }
}

@compute @workgroup_size(WORKGROUP)
fn probe_force_partials(@builtin(global_invocation_id) gid: vec3<u32>) {
    let t = gid.x;
    if (t >= REDUCE) {
        return;
    }
    var s: array<f32, SUMS>;
    for (var k = 0u; k < SUMS; k++) {
        s[k] = 0.0;
    }
    for (var i = t; i < P.n_particles; i += REDUCE) {
        if (kind[i] != KIND_FLUID) {
            add_load(&s, unpack(pos[i]), unpack(acc[i]));
        }
    }
    for (var k = 0u; k < SUMS; k++) {
        wall_force[t * SUMS + k] = s[k];
    }
}

@compute @workgroup_size(1)
fn probe_force_total() {
    for (var k = 0u; k < SUMS; k++) {
        var s = 0.0;
        for (var t = 0u; t < REDUCE; t++) {
            s += wall_force[t * SUMS + k];
        }
        wall_force[REDUCE * SUMS + S.slot * SUMS + k] = P.mass * s;
    }
}
