// Twin of src/core/passes/surface_eos_strain.rs: Shepard sum and free-surface reset (eq 20), equation
// of state (eq 18, power by multiplication, optional clamp), strain rate (eq 5) and stress
// (eq 3), packed as (sxx, syy, sxy, p).
// The paper's scheme is 2-D (its stress layout: shaders/shared/dim2.wgsl): built in 2-D only.
#dimensions 2
#import params
#import kernel
#import neighbours
#import faults

@group(0) @binding(2) var<storage, read> cell_start: array<u32>;
@group(0) @binding(3) var<storage, read> pos: array<Vector>;
@group(0) @binding(4) var<storage, read> vpred: array<Vector>;
@group(0) @binding(5) var<storage, read> rho_sum: array<f32>;
@group(0) @binding(6) var<storage, read_write> rho: array<f32>;
@group(0) @binding(7) var<storage, read_write> stress: array<Stress>;
@group(0) @binding(8) var<storage, read> id: array<u32>;
@group(0) @binding(9) var<storage, read_write> faults: array<atomic<u32>>;

fn pow_int(r: f32, gamma: u32) -> f32 {
    var q = r;
    for (var k = 1u; k < gamma; k++) {
        q *= r;
    }
    return q;
}

fn eos(rho_i: f32) -> f32 {
    let pr = P.eos_b * (pow_int(rho_i * P.inv_rho0, P.gamma) - 1.0);
    if (P.clamp_negative != 0u) {
        return max(pr, 0.0);
    }
    return pr;
}

@compute @workgroup_size(WORKGROUP)
fn surface_eos_strain(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (i >= P.n_particles) {
        return;
    }
    let xi = pos[i];
    let vi = vpred[i];
    var shepard = 0.0;
    var dxx = 0.0;
    var dxy = 0.0;
    var dyx = 0.0;
    var dyy = 0.0;
    var walk = walk_from(xi);
    while (walk_next(&walk)) {
        let j = walk.j;
        let d = xi - pos[j];
        let r2 = norm2(d);
        if (r2 < P.support2) {
            let r = sqrt(r2);
            let vol = P.mass / rho_sum[j];
            shepard += vol * kernel_w(r);
            let g = kernel_grad_w_over_r(r);
            let gx = g * d.x;
            let gy = g * d.y;
            let vj = vpred[j];
            let dvx = vj.x - vi.x;
            let dvy = vj.y - vi.y;
            dxx += vol * dvx * gx;
            dxy += vol * dvy * gx;
            dyx += vol * dvx * gy;
            dyy += vol * dvy * gy;
        }
    }
    var r_i = rho_sum[i];
    if (shepard < P.fs_beta) {
        r_i = P.rho0;
    }
    let pr = eos(r_i);
    let div = dxx + dyy;
    let third = div * P.two_thirds;
    let vxx = 2.0 * dxx - third;
    let vyy = 2.0 * dyy - third;
    let vxy = dxy + dyx;
    // Blow-up detection (twin: faults (src/core/shared/faults.rs)::density_out_of_band).
    let ratio = r_i * P.inv_rho0;
    if (not_finite(ratio) || ratio < P.density_min || ratio > P.density_max) {
        atomicMax(&faults[S.slot * FAULTS + FAULT_DENSITY], id[i] + 1u);
    }
    rho[i] = r_i;
    stress[i] = Stress(P.viscosity * vxx - pr, P.viscosity * vyy - pr, P.viscosity * vxy, pr);
}
