// Twin of src/cpu/density.rs: density summation, eq (19), over fluid and wall, self included.

@group(0) @binding(2) var<storage, read> cell_start: array<u32>;
@group(0) @binding(3) var<storage, read> pos: array<vec2<f32>>;
@group(0) @binding(4) var<storage, read_write> rho_sum: array<f32>;

@compute @workgroup_size(WORKGROUP)
fn density(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (i >= P.n_particles) {
        return;
    }
    let xi = pos[i];
    let b = block(cell_coords(xi));
    var sum = 0.0;
    for (var row = b.z; row <= b.w; row++) {
        let first = row * P.grid_nx + b.x;
        let last = row * P.grid_nx + b.y;
        for (var j = cell_start[first]; j < cell_start[last + 1u]; j++) {
            let d = xi - pos[j];
            let r2 = d.x * d.x + d.y * d.y;
            if (r2 < P.support2) {
                sum += kernel_w(sqrt(r2));
            }
        }
    }
    rho_sum[i] = P.mass * sum;
}
