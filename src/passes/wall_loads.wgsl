// Twin of src/passes/wall_loads.rs (δ-SPH probes):
// - probe_faces: one thread per watched wall particle: the pressure extrapolated from the fluid
//   to the point of the wall face in front of it (`#import adami`);
// - probe_force_partials, probe_force_total: the force the fluid exerts on the wall particles of
//   each wall group (left, right, floor, roof, baffles; x and y), in a fixed order: REDUCE
//   strided partial sums, then their sum in order, times m.
#import params
#import adami

@group(0) @binding(2) var<storage, read> cell_start: array<u32>;
@group(0) @binding(3) var<storage, read> pos: array<Vector>;
@group(0) @binding(4) var<storage, read> kind: array<u32>;
@group(0) @binding(5) var<storage, read> rho: array<f32>;
@group(0) @binding(6) var<storage, read> acc: array<Vector>;
@group(0) @binding(7) var<storage, read> face_pts: array<Vector>;
@group(0) @binding(8) var<storage, read_write> wall_p: array<f32>;
@group(0) @binding(9) var<storage, read_write> wall_force: array<f32>;

const REDUCE: u32 = 256u;
const SUMS: u32 = 10u;

@compute @workgroup_size(WORKGROUP)
fn probe_faces(@builtin(global_invocation_id) gid: vec3<u32>) {
    let w = gid.x;
    if (w >= P.n_watched) {
        return;
    }
    wall_p[S.slot * P.n_watched + w] = extrapolated_pressure(face_pts[w]);
}

// The wall group of a wall particle: beyond the left face, the right face, below the floor,
// above the roof, or else inside the tank (a baffle).
fn wall_group(x: Vector) -> u32 {
    if (x.x < 0.0) {
        return 0u;
    }
    if (x.x > P.tank_width) {
        return 1u;
    }
    if (x.y < 0.0) {
        return 2u;
    }
    if (x.y > P.tank_height) {
        return 3u;
    }
    return 4u;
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
            let g = 2u * wall_group(pos[i]);
            let a = acc[i];
            s[g] += a.x;
            s[g + 1u] += a.y;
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
