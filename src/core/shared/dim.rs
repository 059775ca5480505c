//! The dimension seam: everything that differs between a 2-D and a 3-D build lives here (and in
//! its WGSL twins `shaders/shared/dim2.wgsl` and `dim3.wgsl`, one of which is placed before every
//! shader). The passes, their twins and the recordings are written against these names only.
//!
//! `crates/sloshsph2d` compiles the core with the `dim2` feature, `crates/sloshsph3d` the same
//! source with `dim3` (as rapier2d and rapier3d share one source). In both, y is up: a 3-D tank's
//! horizontal plane is x–z, so every 2-D formula along x and y holds unchanged in the x–y plane.
//!
//! - 2-D: `Vector` is `glam::Vec2` (`vec2<f32>`), mass ρ0·dx² per unit width, σ of the kernels
//!   per h², the 3×3 cell walk (one plane: `grid_nz` = 1).
//! - 3-D: `Vector` is `glam::Vec3` (`vec3<f32>`; stored as `Packed`, three f32, since an
//!   array<vec3<f32>> would pad each element to 16 bytes: 12 B per vector in both engines), mass
//!   ρ0·dx³, σ per h³, the walk over planes in z (3×3×3 cells of 2h, or 5×5×5 cells of h where the
//!   scheme's `walk_reach` says so). The stress layout (σxx, σyy, σxy, p) is the paper's 2-D
//!   scheme's, which the 3-D build does not offer (`schemes::of_kind`).

#[cfg(all(feature = "dim2", feature = "dim3"))]
compile_error!("the core is built for one dimension: enable `dim2` or `dim3`, not both");
#[cfg(not(any(feature = "dim2", feature = "dim3")))]
compile_error!("the core is built for one dimension: enable `dim2` (crates/sloshsph2d) or `dim3` (crates/sloshsph3d)");

/// Number of space dimensions.
#[cfg(feature = "dim2")]
pub const DIM: usize = 2;
#[cfg(feature = "dim3")]
pub const DIM: usize = 3;

/// A position, velocity or acceleration.
#[cfg(feature = "dim2")]
pub type Vector = glam::Vec2;
#[cfg(feature = "dim3")]
pub type Vector = glam::Vec3;

/// The stress of a particle packed as (σxx, σyy, σxy, p) (`vec4<f32>` in WGSL; 2-D scheme only).
pub type Stress = glam::Vec4;

/// The shared shader module of the dimension's WGSL spelling of the same choices
/// (`shaders/shared/dim2.wgsl` or `dim3.wgsl`), placed before every shader.
#[cfg(feature = "dim2")]
pub const WGSL_MODULE: &str = "dim2";
#[cfg(feature = "dim3")]
pub const WGSL_MODULE: &str = "dim3";

/// |d|², summed x, y (then z): the shaders' `norm2`, same order.
#[inline(always)]
pub fn norm2(d: Vector) -> f32 {
    #[cfg(feature = "dim2")]
    return d.x * d.x + d.y * d.y;
    #[cfg(feature = "dim3")]
    return (d.x * d.x + d.y * d.y) + d.z * d.z;
}

/// a·b, summed x, y (then z): the shaders' `dotv`, same order.
#[inline(always)]
pub fn dot(a: Vector, b: Vector) -> f32 {
    #[cfg(feature = "dim2")]
    return a.x * b.x + a.y * b.y;
    #[cfg(feature = "dim3")]
    return (a.x * b.x + a.y * b.y) + a.z * b.z;
}

/// s + a·b, added term by term (the shaders' `add_dot`; lavapipe would fuse a dot product).
#[inline(always)]
pub fn add_dot(s: f32, a: Vector, b: Vector) -> f32 {
    #[cfg(feature = "dim2")]
    return (s + a.x * b.x) + a.y * b.y;
    #[cfg(feature = "dim3")]
    return ((s + a.x * b.x) + a.y * b.y) + a.z * b.z;
}

/// A vector in the x–y plane (z = 0 in 3-D).
#[inline(always)]
pub const fn vector(x: f32, y: f32) -> Vector {
    vector3(x, y, 0.0)
}

/// A vector from three components (z is dropped in 2-D).
#[inline(always)]
pub const fn vector3(x: f32, y: f32, z: f32) -> Vector {
    #[cfg(feature = "dim2")]
    {
        let _ = z;
        Vector::new(x, y)
    }
    #[cfg(feature = "dim3")]
    Vector::new(x, y, z)
}

/// The z component (0 in 2-D).
#[inline(always)]
pub fn z_of(v: Vector) -> f32 {
    #[cfg(feature = "dim2")]
    {
        let _ = v;
        0.0
    }
    #[cfg(feature = "dim3")]
    v.z
}

/// The components of a vector, x, y (, z).
pub fn components(v: Vector) -> [f32; DIM] {
    #[cfg(feature = "dim2")]
    return [v.x, v.y];
    #[cfg(feature = "dim3")]
    return [v.x, v.y, v.z];
}

/// Particle mass on a lattice of spacing `dx`: ρ0·dx² per unit width in 2-D, ρ0·dx³ in 3-D.
pub fn particle_mass(rho0: f64, dx: f64) -> f64 {
    #[cfg(feature = "dim2")]
    return rho0 * dx * dx;
    #[cfg(feature = "dim3")]
    return rho0 * dx * dx * dx;
}

/// The cubic spline's normalisation: σ = 10 / (7 π h²) in 2-D, 1 / (π h³) in 3-D.
pub fn cubic_spline_sigma(h: f64) -> f64 {
    #[cfg(feature = "dim2")]
    return 10.0 / (7.0 * std::f64::consts::PI * h * h);
    #[cfg(feature = "dim3")]
    return 1.0 / (std::f64::consts::PI * h * h * h);
}

/// The Wendland C2 kernel's normalisation: σ = 7 / (4 π h²) in 2-D, 21 / (16 π h³) in 3-D.
pub fn wendland_sigma(h: f64) -> f64 {
    #[cfg(feature = "dim2")]
    return 7.0 / (4.0 * std::f64::consts::PI * h * h);
    #[cfg(feature = "dim3")]
    return 21.0 / (16.0 * std::f64::consts::PI * h * h * h);
}
