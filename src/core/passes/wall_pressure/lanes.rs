//! The CPU's fast path of `wall_pressure`: 8 particles of one row of grid cells that hold a wall
//! particle extrapolate together, one particle per AVX2 lane (`passes/lanes.rs`). Each wall lane
//! sums, in walk order, the fluid neighbours its own walk has, with `extrapolated_pressure`'s
//! operations in its order (the kernel as `Wendland::w`); a neighbour a lane does not have leaves
//! its sums as they are (a blend), so every particle gets the twin's bits (tests/core/twin.rs).
//! Fluid lanes, other particles and CPUs without AVX2 take the scalar twin.

use super::{Inputs, pressure};
use crate::shared::neighbours::GridFeed;
use crate::shared::wendland::Wendland;
use rayon::prelude::*;

/// Particles per rayon task.
const CHUNK: usize = 512;

/// Every particle's pressure, chunk by chunk in parallel.
pub(super) fn run(x: &Inputs, grid: GridFeed<Wendland>, press: &mut [f32]) {
    press.par_chunks_mut(CHUNK).enumerate().for_each(|(c, out)| chunk(x, grid, c * CHUNK, out));
}

/// One chunk, in lanes where the CPU has AVX2.
fn chunk(x: &Inputs, mut grid: GridFeed<Wendland>, i0: usize, out: &mut [f32]) {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: the CPU has AVX2, just checked.
        return unsafe { avx2::blocks(x, grid, i0, out) };
    }
    for (k, o) in out.iter_mut().enumerate() {
        *o = pressure(x, &mut grid, i0 + k);
    }
}

#[cfg(target_arch = "x86_64")]
mod avx2 {
    use super::super::{Inputs, fluid_pressure, pressure};
    use crate::passes::lanes::{F, L, RowPart, dot, lane_particle, lt, row_block, splat, walk_block};
    use crate::shared::dim::{DIM, Vector, add_dot, components};
    use crate::shared::neighbours::GridFeed;
    use crate::shared::params::KIND_FLUID;
    use crate::shared::wendland::Wendland;
    use bytemuck::cast;
    use std::arch::x86_64::*;

    /// Particles i0.. of a chunk: up to 8 at a time where two or more consecutive ones lie in
    /// one or two neighbouring cells of a row and one of them is a wall particle, otherwise one
    /// by one (a fluid particle's pressure walks nothing).
    #[target_feature(enable = "avx2")]
    pub(super) fn blocks(x: &Inputs, mut grid: GridFeed<Wendland>, i0: usize, out: &mut [f32]) {
        let mut k = 0;
        while k < out.len() {
            let i = i0 + k;
            let end = i0 + out.len();
            // Only a block with a wall particle walks: the cheap test first.
            let walls_near = x.kind[i..end.min(i + L)].iter().any(|&t| t != KIND_FLUID);
            match walls_near.then(|| row_block(x.p, x.pos, grid.cell_start, i, end)).flatten() {
                Some((cells, live)) if live >= 2 && x.kind[i..i + live].iter().any(|&t| t != KIND_FLUID) => {
                    out[k..k + live].copy_from_slice(&block(x, &grid, i, cells, live)[..live]);
                    k += live;
                }
                _ => {
                    out[k] = pressure(x, &mut grid, i);
                    k += 1;
                }
            }
        }
    }

    /// The sums of `extrapolated_pressure`, one lane each: Σ p_f W, Σ W, Σ ρ_f x_wf W.
    struct Sums {
        sp: F,
        sw: F,
        sr: [F; DIM],
    }

    /// The pressures of the `live` particles from i0 in one row of cells (`cells`, in x order),
    /// one per lane (the lanes past them repeat the last).
    #[target_feature(enable = "avx2")]
    #[inline]
    fn block(x: &Inputs, grid: &GridFeed<Wendland>, i0: usize, cells: [[u32; 3]; L], live: usize) -> [f32; L] {
        let p = x.p;
        let kernel = grid.kernel.0;
        let at = |l: usize| lane_particle(i0, l, live);
        let wall: [bool; L] = std::array::from_fn(|l| x.kind[at(l)] != KIND_FLUID);
        let wall_lanes: F = cast(wall.map(|w| if w { f32::from_bits(!0) } else { 0.0 }));
        let xi: [F; DIM] =
            std::array::from_fn(|c| cast::<[f32; L], F>(std::array::from_fn(|l| components(x.pos[at(l)])[c])));
        let (support2, inv_h, sigma) = (splat(p.support2), splat(kernel.inv_h), splat(kernel.sigma));
        let mut s = Sums { sp: _mm256_setzero_ps(), sw: _mm256_setzero_ps(), sr: [_mm256_setzero_ps(); DIM] };
        let mut candidate = |j: usize, part: Option<&RowPart>| {
            if x.kind[j] != KIND_FLUID {
                return;
            }
            let xj = components(x.pos[j]);
            let d: [F; DIM] = std::array::from_fn(|c| _mm256_sub_ps(xi[c], splat(xj[c])));
            let r2 = dot(&d, &d);
            let within = match part {
                Some(part) => _mm256_and_ps(part.has(j as u32), lt(r2, support2)),
                None => lt(r2, support2),
            };
            let on = _mm256_and_ps(within, wall_lanes);
            if _mm256_movemask_ps(on) == 0 {
                return;
            }
            let w = wendland_w(_mm256_sqrt_ps(r2), inv_h, sigma);
            let rho_j = x.rho[j];
            let p_j = splat(fluid_pressure(p, rho_j));
            s.sp = _mm256_blendv_ps(s.sp, _mm256_add_ps(s.sp, _mm256_mul_ps(p_j, w)), on);
            s.sw = _mm256_blendv_ps(s.sw, _mm256_add_ps(s.sw, w), on);
            for (sr, d) in s.sr.iter_mut().zip(d) {
                *sr = _mm256_blendv_ps(*sr, _mm256_add_ps(*sr, _mm256_mul_ps(_mm256_mul_ps(splat(rho_j), d), w)), on);
            }
        };
        walk_block(p, grid.cell_start, cells, |range, part| match part {
            Some(part) => range.for_each(|j| candidate(j, Some(part))),
            None => range.for_each(|j| candidate(j, None)),
        });
        let (sp, sw): ([f32; L], [f32; L]) = (cast(s.sp), cast(s.sw));
        let sr: [[f32; L]; DIM] = s.sr.map(cast);
        std::array::from_fn(|l| {
            if !wall[l] {
                return fluid_pressure(p, x.rho[at(l)]);
            }
            let sr = Vector::from_array(std::array::from_fn(|c| sr[c][l]));
            // As `extrapolated_pressure` ends, then `pressure`'s max(·, 0).
            let extrapolated = if sw[l] > 0.0 { add_dot(sp[l], x.body, sr) / sw[l] } else { 0.0 };
            extrapolated.max(0.0)
        })
    }

    /// `Wendland::w`, lane by lane.
    #[target_feature(enable = "avx2")]
    #[inline]
    fn wendland_w(r: F, inv_h: F, sigma: F) -> F {
        let q = _mm256_mul_ps(r, inv_h);
        let t = _mm256_sub_ps(splat(1.0), _mm256_mul_ps(splat(0.5), q));
        let t2 = _mm256_mul_ps(t, t);
        let poly = _mm256_mul_ps(_mm256_mul_ps(t2, t2), _mm256_add_ps(_mm256_mul_ps(splat(2.0), q), splat(1.0)));
        _mm256_and_ps(_mm256_mul_ps(sigma, poly), lt(q, splat(2.0)))
    }
}
