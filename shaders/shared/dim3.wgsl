// The dimension's WGSL for the 3-D build, placed before every shader (twin: src/core/shared/dim.rs).
const DIM: u32 = 3u;
// The wall groups of a 3-D tank and the sums of each (the facade's wall-load layout,
// `sloshsph_facade::wall_loads`): Fx, Fy, Fz and the four moment sums.
const WALL_GROUPS: u32 = 8u;
const WALL_COMPONENTS: u32 = 7u;
alias Vector = vec3<f32>;
// A vector as a storage array holds it: three f32 (an array<vec3<f32>> would pad to 16 bytes).
struct Packed {
    x: f32,
    y: f32,
    z: f32,
}
fn unpack(p: Packed) -> Vector {
    return Vector(p.x, p.y, p.z);
}
fn pack(v: Vector) -> Packed {
    return Packed(v.x, v.y, v.z);
}
alias Stress = vec4<f32>;
// |d|², summed x, y, then z (twin: dim::norm2).
fn norm2(d: Vector) -> f32 {
    return (d.x * d.x + d.y * d.y) + d.z * d.z;
}
// a·b, summed x, y, then z (twin: dim::dot).
fn dotv(a: Vector, b: Vector) -> f32 {
    return (a.x * b.x + a.y * b.y) + a.z * b.z;
}
// s + a·b, added term by term (twin: dim::add_dot).
fn add_dot(s: f32, a: Vector, b: Vector) -> f32 {
    return ((s + a.x * b.x) + a.y * b.y) + a.z * b.z;
}
fn vector3(x: f32, y: f32, z: f32) -> Vector {
    return Vector(x, y, z);
}
fn vector_z(v: Vector) -> f32 {
    return v.z;
}
