// Twin of src/core/passes/density.rs: density summation, eq (19), over fluid and wall, self included.
// The paper's scheme is 2-D (its stress layout: shaders/shared/dim2.wgsl): built in 2-D only.
#dimensions 2
#import params
#import kernel
#import neighbours

@group(0) @binding(2) var<storage, read> cell_start: array<u32>;
@group(0) @binding(3) var<storage, read> pos: array<Vector>;
@group(0) @binding(4) var<storage, read_write> rho_sum: array<f32>;

@compute @workgroup_size(WORKGROUP)
fn density(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (i >= P.n_particles) {
        return;
    }
    let xi = pos[i];
    var sum = 0.0;
    var walk = walk_from(xi);
    while (walk_next(&walk)) {
        let d = xi - pos[walk.j];
        let r2 = norm2(d);
        if (r2 < P.support2) {
            sum += kernel_w(sqrt(r2));
        }
    }
    rho_sum[i] = P.mass * sum;
}
