//! The CPU's fast path of `delta_force`: 8 particles of one row of grid cells walk the
//! neighbour rows together, one particle per AVX2 lane (`passes/lanes.rs`); each lane takes, in
//! walk order, the pairs its own walk has and does the scalar walk's operations on them, those of `pair_terms` written with the intrinsics
//! in the same order (Rust contracts nothing into FMA). A pair the scalar walk skips leaves the
//! lane's sums as they are (a blend: + 0.0 would turn a −0 sum into +0), so every particle gets
//! the twin's bits (tests/core/twin.rs). Other particles, and CPUs without AVX2, take the
//! scalar walk.

use super::{Inputs, particle};
use crate::shared::dim::Vector;
use crate::shared::neighbours::GridFeed;
use crate::shared::wendland::Wendland;
use rayon::prelude::*;

/// Particles per rayon task.
const CHUNK: usize = 512;

/// Every particle's (aᵢ, dρᵢ/dt), chunk by chunk in parallel.
pub(super) fn run(x: &Inputs, grid: GridFeed<Wendland>, acc: &mut [Vector], drho: &mut [f32]) {
    let chunks = acc.par_chunks_mut(CHUNK).zip(drho.par_chunks_mut(CHUNK));
    chunks.enumerate().for_each(|(c, (a, d))| chunk(x, grid, c * CHUNK, a, d));
}

/// One chunk, in lanes where the CPU has AVX2.
fn chunk(x: &Inputs, mut grid: GridFeed<Wendland>, i0: usize, acc: &mut [Vector], drho: &mut [f32]) {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: the CPU has AVX2, just checked.
        return unsafe { avx2::blocks(x, grid, i0, acc, drho) };
    }
    for (k, (a, d)) in acc.iter_mut().zip(drho.iter_mut()).enumerate() {
        (*a, *d) = particle(x, &mut grid, i0 + k);
    }
}

#[cfg(target_arch = "x86_64")]
mod avx2 {
    use super::super::{Inputs, Side, finish, particle};
    use crate::passes::lanes::{F, L, RowPart, dot, lane_particle, lt, row_block, splat, walk_block};
    use crate::shared::dim::{DIM, Vector, components};
    use crate::shared::neighbours::GridFeed;
    use crate::shared::params::KIND_FLUID;
    use crate::shared::wendland::Wendland;
    use bytemuck::cast;
    use std::arch::x86_64::*;

    /// Particles i0.. of a chunk: up to 8 at a time where two or more consecutive ones lie in
    /// one or two neighbouring cells of a row, otherwise one by one with the scalar walk; a wall
    /// particle at the head of a block on a step without wall loads alone (it walks nothing).
    #[target_feature(enable = "avx2")]
    pub(super) fn blocks(x: &Inputs, mut grid: GridFeed<Wendland>, i0: usize, acc: &mut [Vector], drho: &mut [f32]) {
        let mut k = 0;
        while k < acc.len() {
            let no_walk = !x.wall_loads && x.kind[i0 + k] != KIND_FLUID;
            let lanes = if no_walk { None } else { row_block(x.p, x.pos, grid.cell_start, i0 + k, i0 + acc.len()) };
            match lanes {
                Some((cells, live)) if live >= 2 => {
                    let out = block(x, &grid, i0 + k, cells, live);
                    for (l, (a, d)) in out.into_iter().take(live).enumerate() {
                        (acc[k + l], drho[k + l]) = (a, d);
                    }
                    k += live;
                }
                _ => {
                    (acc[k], drho[k]) = particle(x, &mut grid, i0 + k);
                    k += 1;
                }
            }
        }
    }

    /// The lanes' particles from i0 (one register per field) and their sums.
    struct Lanes {
        x: [F; DIM],
        v: [F; DIM],
        rho: F,
        fluid: F,
        any_fluid: bool,
        /// Every lane fluid: every candidate within a lane's support is its pair, whatever its
        /// kind, so the kind is read only for the pairs.
        all_fluid: bool,
        p: F,
        push: F,
        a: [F; DIM],
        dr: F,
    }

    #[target_feature(enable = "avx2")]
    #[inline]
    fn lanes_of(x: &Inputs, i0: usize, live: usize) -> (Lanes, [Side; L]) {
        let at = |l: usize| lane_particle(i0, l, live);
        let s: [Side; L] = std::array::from_fn(|l| Side::of(x, at(l)));
        // Plain copies of the particles' fields, lane by lane (no arithmetic: the same bits).
        let load = |a: &[f32]| -> F { cast::<[f32; L], F>(std::array::from_fn(|l| a[at(l)])) };
        let comp = |a: &[Vector]| -> [F; DIM] {
            std::array::from_fn(|c| cast::<[f32; L], F>(std::array::from_fn(|l| components(a[at(l)])[c])))
        };
        let fluid: F = cast(s.map(|s| if s.fluid { f32::from_bits(!0) } else { 0.0 }));
        let lanes = Lanes {
            x: comp(x.pos),
            v: comp(x.vpred),
            rho: load(x.rho),
            fluid,
            any_fluid: s.iter().any(|s| s.fluid),
            all_fluid: s.iter().all(|s| s.fluid),
            p: load(x.p_rho2),
            push: cast(s.map(|s| s.push)),
            a: [_mm256_setzero_ps(); DIM],
            dr: _mm256_setzero_ps(),
        };
        (lanes, s)
    }

    /// The walk of the `live` particles from i0 in one row of cells (`cells`, in x order), one
    /// per lane (the lanes past them repeat the last).
    #[target_feature(enable = "avx2")]
    #[inline]
    fn block(
        x: &Inputs,
        grid: &GridFeed<Wendland>,
        i0: usize,
        cells: [[u32; 3]; L],
        live: usize,
    ) -> [(Vector, f32); L] {
        let (mut ln, sides) = lanes_of(x, i0, live);
        let k = Consts::of(x, &grid.kernel);
        walk_block(x.p, grid.cell_start, cells, |range, part| match part {
            Some(part) => range.for_each(|j| pair(x, &k, &mut ln, Some(part), j)),
            None => range.for_each(|j| pair(x, &k, &mut ln, None, j)),
        });
        let a: [[f32; L]; DIM] = ln.a.map(cast);
        let dr: [f32; L] = cast(ln.dr);
        std::array::from_fn(|l| finish(x, &sides[l], Vector::from_array(std::array::from_fn(|c| a[c][l])), dr[l]))
    }

    /// The constants of `pair_terms` and the kernel, one per lane, each computed as there.
    struct Consts {
        support2: F,
        inv_h: F,
        neg_5_grad_sigma: F,
        neg_av_hc0: F,
        eta2: F,
        av_wall: F,
        mass: F,
        neg_rho0_inv_c0_sq: F,
        delta_hc0: F,
        body: [F; DIM],
        /// α ≠ 0. With α = 0 (the default) the scalar Π is +0 where vᵢⱼ·xᵢⱼ < 0 (−0·vᵢⱼ·xᵢⱼ over
        /// a positive denominator: the densities are positive once `wall_pressure` has passed)
        /// and 0 elsewhere, and a ±0 Π cannot change aᵢ (aᵢ − c xᵢⱼ with c = m(pp ± 0)g), so the
        /// lanes leave its division out: the same bits. Only a non-finite vᵢⱼ·xᵢⱼ (−∞) would
        /// differ: the scalar Π is then NaN and faults as a non-finite acceleration that step,
        /// where the lanes fault on the density one step later.
        viscous: bool,
    }

    impl Consts {
        #[target_feature(enable = "avx2")]
        #[inline]
        fn of(x: &Inputs, k: &Wendland) -> Self {
            let p = x.p;
            Consts {
                support2: splat(p.support2),
                inv_h: splat(k.0.inv_h),
                neg_5_grad_sigma: splat(-5.0 * k.0.grad_sigma),
                neg_av_hc0: splat(-p.av_hc0),
                eta2: splat(p.eta2),
                av_wall: splat(p.av_wall),
                mass: splat(p.mass),
                neg_rho0_inv_c0_sq: splat(-(p.rho0 * p.inv_c0_sq)),
                delta_hc0: splat(p.delta_hc0),
                body: components(x.body).map(|b| splat(b)),
                viscous: p.av_hc0 != 0.0,
            }
        }
    }

    /// `Wendland::grad_w_over_r`, lane by lane.
    #[target_feature(enable = "avx2")]
    #[inline]
    fn grad_w_over_r(k: &Consts, r: F) -> F {
        let q = _mm256_mul_ps(r, k.inv_h);
        let t = _mm256_sub_ps(splat(1.0), _mm256_mul_ps(splat(0.5), q));
        let g = _mm256_mul_ps(k.neg_5_grad_sigma, _mm256_mul_ps(_mm256_mul_ps(t, t), t));
        _mm256_and_ps(g, lt(q, splat(2.0)))
    }

    /// `viscosity_pi`, lane by lane.
    #[target_feature(enable = "avx2")]
    #[inline]
    fn viscosity_pi(k: &Consts, vdotx: F, r2: F, rho_i: F, rho_j: F) -> F {
        let num = _mm256_mul_ps(k.neg_av_hc0, vdotx);
        let den = _mm256_mul_ps(_mm256_add_ps(r2, k.eta2), _mm256_mul_ps(splat(0.5), _mm256_add_ps(rho_i, rho_j)));
        _mm256_and_ps(_mm256_div_ps(num, den), lt(vdotx, _mm256_setzero_ps()))
    }

    /// Neighbour j (fluid or not) for every lane: the lanes whose walk has the pair (j in their
    /// part of the row — every lane's where `part` is None —, within the support, not two walls)
    /// add its terms as `particle` does, the others keep their sums. Only j's position (and its
    /// kind, unless every lane is fluid) is read before the lanes are known (most candidates
    /// have none); then the rest of its `Side`.
    #[target_feature(enable = "avx2")]
    #[inline]
    fn pair(x: &Inputs, k: &Consts, ln: &mut Lanes, part: Option<&RowPart>, j: usize) {
        let wall_j = !ln.all_fluid && x.kind[j] != KIND_FLUID;
        if wall_j && !ln.any_fluid {
            return;
        }
        let xj = components(x.pos[j]);
        let d: [F; DIM] = std::array::from_fn(|c| _mm256_sub_ps(ln.x[c], splat(xj[c])));
        let r2 = dot(&d, &d);
        let within = match part {
            Some(part) => _mm256_and_ps(part.has(j as u32), lt(r2, k.support2)),
            None => lt(r2, k.support2),
        };
        let on = if wall_j { _mm256_and_ps(within, ln.fluid) } else { within };
        if _mm256_movemask_ps(on) == 0 {
            return;
        }
        let o = Side::of(x, j);
        let g = grad_w_over_r(k, _mm256_sqrt_ps(r2));
        let dv: [F; DIM] = std::array::from_fn(|c| _mm256_sub_ps(ln.v[c], splat(components(o.v)[c])));
        let vdotx = dot(&dv, &d);
        let rho_j = splat(o.rho);
        let pi = if k.viscous { viscosity_pi(k, vdotx, r2, ln.rho, rho_j) } else { _mm256_setzero_ps() };
        let both = if o.fluid { ln.fluid } else { _mm256_setzero_ps() };
        let pp = _mm256_blendv_ps(_mm256_add_ps(ln.push, splat(o.push)), _mm256_add_ps(ln.p, splat(o.p)), both);
        let pi = _mm256_blendv_ps(_mm256_mul_ps(k.av_wall, pi), pi, both);
        let c = _mm256_mul_ps(_mm256_mul_ps(k.mass, _mm256_add_ps(pp, pi)), g);
        for (a, d) in ln.a.iter_mut().zip(d) {
            *a = _mm256_blendv_ps(*a, _mm256_sub_ps(*a, _mm256_mul_ps(c, d)), on);
        }
        let on_fluid = _mm256_and_ps(on, ln.fluid);
        let continuity = _mm256_mul_ps(_mm256_mul_ps(k.mass, g), vdotx);
        ln.dr = _mm256_blendv_ps(ln.dr, _mm256_add_ps(ln.dr, continuity), on_fluid);
        if o.fluid {
            let rho_h = _mm256_mul_ps(k.neg_rho0_inv_c0_sq, dot(&k.body, &d));
            let jump = _mm256_mul_ps(splat(2.0), _mm256_sub_ps(_mm256_sub_ps(rho_j, ln.rho), rho_h));
            let diffusion = _mm256_mul_ps(_mm256_mul_ps(_mm256_mul_ps(k.delta_hc0, jump), g), splat(x.vol[j]));
            ln.dr = _mm256_blendv_ps(ln.dr, _mm256_sub_ps(ln.dr, diffusion), on_fluid);
        }
    }
}
