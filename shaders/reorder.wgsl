// Twin of src/cpu/reorder.rs (and the index_of_id update of CpuSolver::compute): gather the
// particle state into cell order, from one buffer set into the other.

@group(0) @binding(2) var<storage, read> sorted: array<u32>;
@group(0) @binding(3) var<storage, read> pos_in: array<vec2<f32>>;
@group(0) @binding(4) var<storage, read> vel_in: array<vec2<f32>>;
@group(0) @binding(5) var<storage, read> vpred_in: array<vec2<f32>>;
@group(0) @binding(6) var<storage, read> kind_in: array<u32>;
@group(0) @binding(7) var<storage, read> id_in: array<u32>;
@group(0) @binding(8) var<storage, read_write> pos_out: array<vec2<f32>>;
@group(0) @binding(9) var<storage, read_write> vel_out: array<vec2<f32>>;
@group(0) @binding(10) var<storage, read_write> vpred_out: array<vec2<f32>>;
@group(0) @binding(11) var<storage, read_write> kind_out: array<u32>;
@group(0) @binding(12) var<storage, read_write> id_out: array<u32>;
@group(0) @binding(13) var<storage, read_write> index_of_id: array<u32>;

@compute @workgroup_size(WORKGROUP)
fn reorder(@builtin(global_invocation_id) gid: vec3<u32>) {
    let k = gid.x;
    if (k >= P.n_particles) {
        return;
    }
    let s = sorted[k];
    pos_out[k] = pos_in[s];
    vel_out[k] = vel_in[s];
    vpred_out[k] = vpred_in[s];
    kind_out[k] = kind_in[s];
    let id = id_in[s];
    id_out[k] = id;
    index_of_id[id] = k;
}
