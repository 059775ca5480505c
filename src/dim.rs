//! The dimension seam: everything that differs between a 2-D and a 3-D build lives here (and in
//! its WGSL twin, `WGSL` below, which every shader gets first). The passes, their twins and the
//! recordings are written against these names only.
//!
//! Today the build is 2-D. A 3-D build will switch this module (a cargo feature, as wgsparkl
//! compiles one source for `dim2`/`dim3`): `Vector` becomes `glam::Vec3`, the cell walk gains a
//! z loop (`passes::neighbours`), the kernel normalisations and the stress layout change, and the
//! particle mass becomes ρ0·dx³ (docs/design.md, "Dimension").

/// Number of space dimensions.
pub const DIM: usize = 2;

/// A position, velocity or acceleration (8 bytes in 2-D, `vec2<f32>` in WGSL).
pub type Vector = glam::Vec2;

/// The stress of a particle packed as (σxx, σyy, σxy, p) (`vec4<f32>` in WGSL).
pub type Stress = glam::Vec4;

/// The WGSL spelling of the same choices, prepended to every shader.
pub const WGSL: &str = "alias Vector = vec2<f32>;
alias Stress = vec4<f32>;
// |d|², summed x then y (twin: dim::norm2).
fn norm2(d: Vector) -> f32 {
    return d.x * d.x + d.y * d.y;
}
";

/// |d|², summed x then y (the shaders' `norm2`, same order).
#[inline(always)]
pub fn norm2(d: Vector) -> f32 {
    d.x * d.x + d.y * d.y
}

/// A vector from its components (the body force, tests).
#[inline(always)]
pub const fn vector(x: f32, y: f32) -> Vector {
    Vector::new(x, y)
}

/// Particle mass on a lattice of spacing `dx`: ρ0·dx² per unit width in 2-D.
pub fn particle_mass(rho0: f64, dx: f64) -> f64 {
    rho0 * dx * dx
}

/// The cubic spline's normalisation σ = 10 / (7 π h²) in 2-D.
pub fn cubic_spline_sigma(h: f64) -> f64 {
    10.0 / (7.0 * std::f64::consts::PI * h * h)
}

/// The Wendland C2 kernel's normalisation σ = 7 / (4 π h²) in 2-D.
pub fn wendland_sigma(h: f64) -> f64 {
    7.0 / (4.0 * std::f64::consts::PI * h * h)
}
