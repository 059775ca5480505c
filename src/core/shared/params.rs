//! Twin of `shaders/shared/params.wgsl`: the parameters shared by every pass, as one
//! `#[repr(C)]` plain-old-data struct, the per-step uniform and the particle kinds.
//!
//! The GPU passes read the same bytes as a uniform buffer, so every field is a 4-byte scalar and
//! the struct is padded to a multiple of 16 bytes (`tests/core/layout.rs` compares the
//! offsets with naga's).

use crate::shared::dim::DIM;
use crate::shared::kernel::{CubicSpline, KernelConstants, KernelKind};
use crate::shared::wendland::Wendland;
use bytemuck::{Pod, Zeroable};
use sloshsph_case::{Case, NegativePressure, Resolved};

/// The particle kinds (the shaders' `KIND_FLUID` and `KIND_WALL`; the facade's values).
pub const KIND_FLUID: u32 = sloshsph_facade::KIND_FLUID;
pub const KIND_WALL: u32 = sloshsph_facade::KIND_WALL;

#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct SimParams {
    pub n_particles: u32,
    pub grid_nx: u32,
    pub grid_ny: u32,
    /// 1 when negative pressures are clamped to zero.
    pub clamp_negative: u32,

    pub grid_origin_x: f32,
    pub grid_origin_y: f32,
    /// 1 / cell size
    pub inv_cell: f32,
    /// particle mass m = ρ0 dx² (per unit width)
    pub mass: f32,

    pub h: f32,
    pub inv_h: f32,
    pub sigma: f32,
    pub grad_sigma: f32,

    pub support2: f32,
    pub rho0: f32,
    pub inv_rho0: f32,
    pub eos_b: f32,

    pub gamma: u32,
    pub fs_beta: f32,
    pub viscosity: f32,
    pub alpha_pi: f32,

    pub beta_pi: f32,
    /// c of eq (17), used only by Π
    pub c_pi: f32,
    /// φ² of eq (11)
    pub phi2: f32,
    pub dt: f32,

    pub gravity: f32,
    /// Probes: watched wall particles, surface columns, 1 / column width, ε of eq (23).
    pub n_watched: u32,
    pub n_columns: u32,
    pub inv_column_width: f32,

    pub epsilon: f32,
    /// 2/3 of eq (5), passed rather than written as a literal so both sides use the same bits.
    pub two_thirds: f32,
    /// The band of ρ/ρ0 outside which a run stops (blow-up detection).
    pub density_min: f32,
    pub density_max: f32,

    /// The scheme's kernel (`KernelKind` as u32); σ and σ/h² above are its constants.
    pub kernel: u32,
    /// δ-SPH: c₀² of the linear equation of state p = c₀² (ρ − ρ0), and 1/c₀².
    pub c0_sq: f32,
    pub inv_c0_sq: f32,
    /// δ-SPH: δ h c₀ of the density diffusion.
    pub delta_hc0: f32,

    /// δ-SPH: α h c₀ of the artificial viscosity, and its 0.01 h² regulariser.
    pub av_hc0: f32,
    pub eta2: f32,
    /// Wave gauges: how many, and the heights their vertical lines are sampled at
    /// (from `gauge_bottom` in steps of `gauge_step`, up to `gauge_top`).
    pub n_gauges: u32,
    pub gauge_step: f32,

    pub gauge_bottom: f32,
    pub gauge_top: f32,
    /// The tank's inner faces x = 0, x = tank_width, y = 0, y = tank_height (wall groups).
    pub tank_width: f32,
    pub tank_height: f32,

    /// 3-D: the grid's z cells and origin (1 and 0 in 2-D), the tank's extent along z (box) and
    /// its shape (`TankShape` as u32); a cylinder's axis is at (x, z) = (radius, radius).
    pub grid_nz: u32,
    pub grid_origin_z: f32,
    pub tank_depth_z: f32,
    pub tank_shape: u32,

    /// δ-SPH: the factor of the artificial viscosity of fluid–wall pairs (`scheme.wall_viscosity`).
    pub av_wall: f32,
    /// How many cells the neighbour walk reaches on each side of a particle's cell: the cells
    /// are the support radius over this (1: 3 × 3 cells of 2h; 2: 5 × 5 cells of h).
    pub walk_reach: u32,
    pub pad1: u32,
    pub pad2: u32,
}

/// The constants of a kernel for smoothing length h, as the shaders see them.
pub fn kernel_constants(kind: KernelKind, h: f32) -> KernelConstants {
    match kind {
        KernelKind::CubicSpline => CubicSpline::new(h).0,
        KernelKind::Wendland => Wendland::new(h).0,
    }
}

/// The per-step uniform of the GPU passes (twin of `Step` in passes/params.wgsl): the body
/// force, the first-step flag of the leap-frog, the step's slot in the batch buffers, and the
/// settling damping rate (δ-SPH: a = … − damping · v during `time.settling`, 1/s).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct StepUniform {
    pub body_x: f32,
    pub body_y: f32,
    pub first_step: u32,
    pub slot: u32,
    pub damping: f32,
    pub body_z: f32,
    pub pad1: u32,
    pub pad2: u32,
}

/// What the host gives each step: the body force of the tank frame, the settling damping, and
/// whether nobody reads the step's probes (the CPU then skips them; `ProbeSteps`).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Drive {
    pub body: crate::shared::dim::Vector,
    pub damping: f32,
    pub skip_probes: bool,
}

impl From<crate::shared::dim::Vector> for Drive {
    fn from(body: crate::shared::dim::Vector) -> Self {
        Drive { body, damping: 0.0, skip_probes: false }
    }
}

impl StepUniform {
    /// The body force of the step (the shaders' `step_body()`).
    pub fn body(&self) -> crate::shared::dim::Vector {
        crate::shared::dim::vector3(self.body_x, self.body_y, self.body_z)
    }

    pub fn new(d: Drive, first_step: bool, slot: u32) -> Self {
        StepUniform {
            body_x: d.body.x,
            body_y: d.body.y,
            body_z: crate::shared::dim::z_of(d.body),
            first_step: first_step as u32,
            slot,
            damping: d.damping,
            ..Zeroable::zeroed()
        }
    }
}

/// The uniform grid the counting sort bins particles into (fixed for a run). Cells are numbered
/// x fastest, then y, then z (one plane in 2-D: `nz` = 1).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GridGeometry {
    pub origin: [f32; DIM],
    pub cell: f32,
    pub nx: u32,
    pub ny: u32,
    pub nz: u32,
    /// Cells a support radius: the walk visits `reach` cells on each side of a particle's cell.
    pub reach: u32,
}

impl GridGeometry {
    /// A grid over [lo, hi] whose walk of one cell on each side covers `support` (cells of at
    /// least the support radius).
    pub fn covering(lo: [f64; DIM], hi: [f64; DIM], support: f64) -> Self {
        Self::reaching(lo, hi, support, 1)
    }

    /// A grid over [lo, hi] with cells of at least support / `reach`, walked `reach` cells on each
    /// side: a finer grid visits fewer particles outside the support (in 2-D the 5 × 5 cells of
    /// reach 2 span 5h where 3 × 3 span 6h; in 3-D 125 h³ against 216 h³).
    pub fn reaching(lo: [f64; DIM], hi: [f64; DIM], support: f64, reach: u32) -> Self {
        // A hair above support / reach so that f32 rounding of cell indices can never hide a
        // neighbour `reach` + 1 cells away.
        let cell = support / reach as f64 * (1.0 + 1e-4);
        let n = |k: usize| ((hi[k] - lo[k]) / cell).ceil().max(1.0) as u32;
        GridGeometry {
            origin: lo.map(|v| v as f32),
            cell: cell as f32,
            nx: n(0),
            ny: n(1),
            nz: if DIM == 3 { n(DIM - 1) } else { 1 },
            reach,
        }
    }

    pub fn n_cells(&self) -> usize {
        self.nx as usize * self.ny as usize * self.nz as usize
    }

    /// The origin's z (0 in 2-D).
    pub fn origin_z(&self) -> f32 {
        if DIM == 3 { self.origin[DIM - 1] } else { 0.0 }
    }
}

/// What the probes pass measures: how many wall particles it watches and the surface columns.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ProbeLayout {
    pub watched: u32,
    pub columns: u32,
    /// Width of a surface column, m.
    pub column_width: f64,
    /// Wave gauges sampled per step.
    pub gauges: u32,
    pub gauge_bottom: f64,
    pub gauge_top: f64,
    pub gauge_step: f64,
}

impl ProbeLayout {
    /// No probes (tests and diagnostics): one surface column of width 1 m, no gauges.
    pub const NONE: ProbeLayout = ProbeLayout {
        watched: 0,
        columns: 1,
        column_width: 1.0,
        gauges: 0,
        gauge_bottom: 0.0,
        gauge_top: 0.0,
        gauge_step: 1.0,
    };
}

impl SimParams {
    /// The parameters of a case with its scheme's kernel, its grid (`GridGeometry::walk_reach`
    /// cells a support), `n_particles` and its probes.
    pub fn new(
        (case, r): (&Case, &Resolved),
        kind: KernelKind,
        grid: &GridGeometry,
        n_particles: usize,
        probes: ProbeLayout,
    ) -> Self {
        let dx = case.particles.spacing;
        let rho0 = case.fluid.density;
        let kernel = kernel_constants(kind, r.h as f32);
        let h = r.h;
        let c0 = r.acoustic_speed;
        let c_pi = r.artificial_sound_speed;
        SimParams {
            n_particles: n_particles as u32,
            grid_nx: grid.nx,
            grid_ny: grid.ny,
            clamp_negative: (case.scheme.negative_pressure == NegativePressure::Clamp) as u32,
            grid_origin_x: grid.origin[0],
            grid_origin_y: grid.origin[1],
            inv_cell: 1.0 / grid.cell,
            mass: crate::shared::dim::particle_mass(rho0, dx) as f32,
            h: kernel.h,
            inv_h: kernel.inv_h,
            sigma: kernel.sigma,
            grad_sigma: kernel.grad_sigma,
            support2: kernel.support2,
            rho0: rho0 as f32,
            inv_rho0: (1.0 / rho0) as f32,
            eos_b: case.scheme.b as f32,
            gamma: case.scheme.gamma,
            fs_beta: case.scheme.free_surface_beta as f32,
            viscosity: case.fluid.viscosity as f32,
            alpha_pi: case.scheme.alpha_pi() as f32,
            beta_pi: case.scheme.beta_pi as f32,
            c_pi: c_pi as f32,
            phi2: ((case.scheme.phi_factor * h) * (case.scheme.phi_factor * h)) as f32,
            dt: r.dt as f32,
            gravity: case.gravity as f32,
            n_watched: probes.watched,
            n_columns: probes.columns,
            inv_column_width: (1.0 / probes.column_width) as f32,
            epsilon: case.output.pressure_smoothing as f32,
            two_thirds: 2.0f32 / 3.0f32,
            density_min: case.scheme.density_band[0] as f32,
            density_max: case.scheme.density_band[1] as f32,
            kernel: kind as u32,
            c0_sq: (c0 * c0) as f32,
            inv_c0_sq: (1.0 / (c0 * c0)) as f32,
            delta_hc0: (case.scheme.delta * h * c0) as f32,
            av_hc0: (case.scheme.alpha_pi() * h * c0) as f32,
            eta2: (0.01 * h * h) as f32,
            n_gauges: probes.gauges,
            gauge_step: probes.gauge_step as f32,
            gauge_bottom: probes.gauge_bottom as f32,
            gauge_top: probes.gauge_top as f32,
            tank_width: case.tank.width as f32,
            tank_height: case.tank.height as f32,
            grid_nz: grid.nz,
            grid_origin_z: grid.origin_z(),
            tank_depth_z: case.tank.depth_z() as f32,
            tank_shape: case.tank.shape as u32,
            av_wall: case.scheme.wall_viscosity as f32,
            walk_reach: grid.reach,
            pad1: 0,
            pad2: 0,
        }
    }

    /// The constants of the scheme's kernel.
    pub fn kernel_constants(&self) -> KernelConstants {
        KernelConstants {
            h: self.h,
            inv_h: self.inv_h,
            sigma: self.sigma,
            grad_sigma: self.grad_sigma,
            support2: self.support2,
        }
    }

    pub fn grid(&self) -> GridGeometry {
        let mut origin = [self.grid_origin_x; DIM];
        origin[1] = self.grid_origin_y;
        if DIM == 3 {
            origin[DIM - 1] = self.grid_origin_z;
        }
        GridGeometry {
            origin,
            cell: 1.0 / self.inv_cell,
            nx: self.grid_nx,
            ny: self.grid_ny,
            nz: self.grid_nz,
            reach: self.walk_reach,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn params_are_16_byte_aligned() {
        assert_eq!(std::mem::size_of::<SimParams>() % 16, 0);
    }
}
