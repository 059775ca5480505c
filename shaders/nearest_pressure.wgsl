// Twin of src/core/passes/nearest_pressure.rs: the paper's wall probe into slot S.slot of the batch buffer.
// probe_walls: one thread per watched wall particle: the eq (23)-smoothed pressure of the
// nearest fluid particle within the support (ties: lower id), 0 when dry.
// The paper's scheme is 2-D (its stress layout: shaders/shared/dim2.wgsl): built in 2-D only.
#dimensions 2
#import params
#import kernel
#import neighbours

@group(0) @binding(2) var<storage, read> cell_start: array<u32>;
@group(0) @binding(3) var<storage, read> pos: array<Vector>;
@group(0) @binding(4) var<storage, read> kind: array<u32>;
@group(0) @binding(5) var<storage, read> id: array<u32>;
@group(0) @binding(6) var<storage, read> rho: array<f32>;
@group(0) @binding(7) var<storage, read> stress: array<Stress>;
@group(0) @binding(8) var<storage, read> watched: array<u32>;
@group(0) @binding(9) var<storage, read> index_of_id: array<u32>;
@group(0) @binding(10) var<storage, read_write> wall_p: array<f32>;

fn smoothed_pressure(j: u32) -> f32 {
    let xj = pos[j];
    let pj = stress[j].w;
    var sum = 0.0;
    var walk = walk_from(xj);
    while (walk_next(&walk)) {
        let m = walk.j;
        let d = xj - pos[m];
        let r2 = norm2(d);
        if (r2 < P.support2) {
            sum += (pj - stress[m].w) * kernel_w(sqrt(r2)) / rho[m];
        }
    }
    return pj - P.epsilon * (P.mass * sum);
}

@compute @workgroup_size(WORKGROUP)
fn probe_walls(@builtin(global_invocation_id) gid: vec3<u32>) {
    let w = gid.x;
    if (w >= P.n_watched) {
        return;
    }
    let i = index_of_id[watched[w]];
    let xi = pos[i];
    var found = false;
    var best = 0.0;
    var best_id = 0u;
    var best_j = 0u;
    var walk = walk_from(xi);
    while (walk_next(&walk)) {
        let j = walk.j;
        if (kind[j] != KIND_FLUID) {
            continue;
        }
        let d = xi - pos[j];
        let r2 = norm2(d);
        if (r2 < P.support2) {
            if (!found || r2 < best || (r2 == best && id[j] < best_id)) {
                found = true;
                best = r2;
                best_id = id[j];
                best_j = j;
            }
        }
    }
    var p = 0.0;
    if (found) {
        p = smoothed_pressure(best_j);
    }
    wall_p[S.slot * P.n_watched + w] = p;
}
