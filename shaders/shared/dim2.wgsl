// The dimension's WGSL for the 2-D build, placed before every shader (twin: src/core/shared/dim.rs).
const DIM: u32 = 2u;
// The wall groups of a 2-D tank and the force sums of each (the facade's wall-load layout,
// `sloshsph_facade::wall_loads`): left, right, floor, roof, baffles; Fx, Fy.
const WALL_GROUPS: u32 = 5u;
const WALL_COMPONENTS: u32 = 2u;
alias Vector = vec2<f32>;
// A vector as a storage array holds it (unpack/pack: the identity in 2-D).
alias Packed = vec2<f32>;
fn unpack(p: Packed) -> Vector {
    return p;
}
fn pack(v: Vector) -> Packed {
    return v;
}
alias Stress = vec4<f32>;
// |d|², summed x then y (twin: dim::norm2).
fn norm2(d: Vector) -> f32 {
    return d.x * d.x + d.y * d.y;
}
// a·b, summed x then y (twin: dim::dot).
fn dotv(a: Vector, b: Vector) -> f32 {
    return a.x * b.x + a.y * b.y;
}
// s + a·b, added term by term (twin: dim::add_dot).
fn add_dot(s: f32, a: Vector, b: Vector) -> f32 {
    return (s + a.x * b.x) + a.y * b.y;
}
fn vector3(x: f32, y: f32, z: f32) -> Vector {
    return Vector(x, y);
}
fn vector_z(v: Vector) -> f32 {
    return 0.0;
}
