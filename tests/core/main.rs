//! The solver core's tests (`sloshsph2d` and `sloshsph3d`), in one test binary: physics against
//! analytic values, the neighbour grid, determinism, δ-SPH, the 3-D build, the shaders' generated
//! tables and twin bindings (the generator and what it makes), the composed shaders against
//! naga, and the GPU passes against their CPU twins on a software adapter.

#[path = "../common/mod.rs"]
#[macro_use]
mod common;

mod bindings;
mod delta_sph;
mod determinism;
mod dim3;
mod generator;
mod gpu_twin;
mod gpu_twin_3d;
mod neighbour_grid;
mod physics;
mod shader_layout;
