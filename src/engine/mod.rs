//! The two engines that run a scheme's recording — `cpu` (the twins, parallel over particles)
//! and `gpu` (the WGSL passes through wgpu) — and what a run asks of either (`backend`).

pub mod backend;
pub mod cpu;
pub mod gpu;
