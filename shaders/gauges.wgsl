// Twin of src/core/passes/gauges.rs: one thread per wave gauge. Up the gauge's vertical line (through
// its x and z), the
// first height where the fluid fraction φ falls below ½, interpolated linearly between samples:
//
//     φ(x) = Σ_fluid (m/ρⱼ) W / (1 − Σ_wall (m/ρⱼ) W)
//
// (the fluid's share of the part of the support not taken by walls, so that a gauge next to a
// wall reads the surface as well as one in the middle). The kernel is the scheme's: WENDLAND, a
// pipeline-overridable constant each pass of this shader sets (`GAUGES_CUBIC`, `GAUGES_WENDLAND`).
#import params
#import kernel
#import wendland
#import neighbours

@group(0) @binding(2) var<storage, read> cell_start: array<u32>;
@group(0) @binding(3) var<storage, read> pos: array<Packed>;
@group(0) @binding(4) var<storage, read> kind: array<u32>;
@group(0) @binding(5) var<storage, read> rho: array<f32>;
@group(0) @binding(6) var<storage, read> gauge_pts: array<Packed>;
@group(0) @binding(7) var<storage, read_write> eta: array<f32>;

override WENDLAND: bool;

fn gauge_w(r: f32) -> f32 {
    if (WENDLAND) {
        return wendland_w(r);
    }
    return kernel_w(r);
}

fn fluid_fraction(x: Vector) -> f32 {
    var f = 0.0;
    var s = 0.0;
    var walk = walk_from(x);
    while (walk_next(&walk)) {
        let j = walk.j;
        let d = x - unpack(pos[j]);
        let r2 = norm2(d);
        if (r2 < P.support2) {
            let v = P.mass / rho[j] * gauge_w(sqrt(r2));
            if (kind[j] == KIND_FLUID) {
                f += v;
            } else {
                s += v;
            }
        }
    }
    return f / max(1.0 - s, 0.25);
}

@compute @workgroup_size(WORKGROUP)
fn probe_gauges(@builtin(global_invocation_id) gid: vec3<u32>) {
    let g = gid.x;
    if (g >= P.n_gauges) {
        return;
    }
    let gp = unpack(gauge_pts[g]);
    let n = u32((P.gauge_top - P.gauge_bottom) / P.gauge_step);
    var level = P.gauge_bottom;
    var prev = fluid_fraction(vector3(gp.x, P.gauge_bottom, vector_z(gp)));
    if (prev >= 0.5) {
        level = P.gauge_bottom + f32(n) * P.gauge_step;
        for (var k = 1u; k <= n; k++) {
            let y = P.gauge_bottom + f32(k) * P.gauge_step;
            let phi = fluid_fraction(vector3(gp.x, y, vector_z(gp)));
            if (phi < 0.5) {
                level = (y - P.gauge_step) + P.gauge_step * ((prev - 0.5) / (prev - phi));
                break;
            }
            prev = phi;
        }
    }
    eta[S.slot * P.n_gauges + g] = level;
}
