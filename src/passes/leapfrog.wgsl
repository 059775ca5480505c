// Twin of src/passes/leapfrog.rs: kick–drift leap-frog (eqs 21–22) and the velocity predicted for
// the next step's viscous terms. Walls stay.
#import params

@group(0) @binding(2) var<storage, read> kind: array<u32>;
@group(0) @binding(3) var<storage, read> acc: array<Vector>;
@group(0) @binding(4) var<storage, read_write> pos: array<Vector>;
@group(0) @binding(5) var<storage, read_write> vel: array<Vector>;
@group(0) @binding(6) var<storage, read_write> vpred: array<Vector>;

@compute @workgroup_size(WORKGROUP)
fn leapfrog(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (i >= P.n_particles) {
        return;
    }
    if (kind[i] == KIND_WALL) {
        return;
    }
    var kick = P.dt;
    if (S.first_step != 0u) {
        kick = 0.5 * P.dt;
    }
    let half = 0.5 * P.dt;
    let a = acc[i];
    let v = vel[i];
    let vx = v.x + kick * a.x;
    let vy = v.y + kick * a.y;
    vel[i] = Vector(vx, vy);
    let x = pos[i];
    pos[i] = Vector(x.x + P.dt * vx, x.y + P.dt * vy);
    vpred[i] = Vector(vx + half * a.x, vy + half * a.y);
}
