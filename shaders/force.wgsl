// Twin of src/core/passes/force.rs: the momentum equation (9) with Monaghan's artificial viscosity
// (eqs 10–16) entering like a pressure, and the step's body force. Walls get zero.
// The paper's scheme is 2-D (its stress layout: shaders/shared/dim2.wgsl): built in 2-D only.
#dimensions 2
#import params
#import kernel
#import neighbours
#import faults

@group(0) @binding(2) var<storage, read> cell_start: array<u32>;
@group(0) @binding(3) var<storage, read> pos: array<Vector>;
@group(0) @binding(4) var<storage, read> vpred: array<Vector>;
@group(0) @binding(5) var<storage, read> kind: array<u32>;
@group(0) @binding(6) var<storage, read> rho: array<f32>;
@group(0) @binding(7) var<storage, read> stress: array<Stress>;
@group(0) @binding(8) var<storage, read_write> acc: array<Vector>;
@group(0) @binding(9) var<storage, read> id: array<u32>;
@group(0) @binding(10) var<storage, read_write> faults: array<atomic<u32>>;

fn artificial_viscosity(vdotx: f32, r2: f32, rho_i: f32, rho_j: f32) -> f32 {
    if (vdotx < 0.0) {
        let phi = P.h * vdotx / (r2 + P.phi2);
        return (P.beta_pi * phi * phi - P.alpha_pi * P.c_pi * phi) / (0.5 * (rho_i + rho_j));
    }
    return 0.0;
}

@compute @workgroup_size(WORKGROUP)
fn force(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (i >= P.n_particles) {
        return;
    }
    if (kind[i] == KIND_WALL) {
        acc[i] = Vector(0.0, 0.0);
        return;
    }
    let xi = pos[i];
    let vi = vpred[i];
    let rho_i = rho[i];
    let si = stress[i];
    var ax = 0.0;
    var ay = 0.0;
    var walk = walk_from(xi);
    while (walk_next(&walk)) {
        let j = walk.j;
        let d = xi - pos[j];
        let r2 = norm2(d);
        if (r2 < P.support2) {
            let g = kernel_grad_w_over_r(sqrt(r2));
            let gx = g * d.x;
            let gy = g * d.y;
            let rho_j = rho[j];
            let sj = stress[j];
            let inv = 1.0 / (rho_i * rho_j);
            let txx = (si.x + sj.x) * inv;
            let tyy = (si.y + sj.y) * inv;
            let txy = (si.z + sj.z) * inv;
            let vj = vpred[j];
            let vdotx = (vi.x - vj.x) * d.x + (vi.y - vj.y) * d.y;
            let pi = artificial_viscosity(vdotx, r2, rho_i, rho_j);
            ax += P.mass * ((txx - pi) * gx + txy * gy);
            ay += P.mass * (txy * gx + (tyy - pi) * gy);
        }
    }
    let a = Vector(ax + S.body_x, ay + S.body_y);
    // Blow-up detection (twin: faults (src/core/shared/faults.rs)::acceleration_fault).
    if (not_finite(a.x) || not_finite(a.y)) {
        atomicMax(&faults[S.slot * FAULTS + FAULT_NONFINITE], id[i] + 1u);
    }
    acc[i] = a;
}
