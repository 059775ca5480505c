//! The CPU's fast path of `delta_force`: 8 particles of one row of grid cells walk the
//! neighbour rows together, one particle per AVX2 lane. Particles are in cell order, so 8
//! consecutive ones in at most two neighbouring cells of a row walk the same rows; each lane
//! takes, in walk order, the pairs its own walk has (its cells of each row: an index range) and
//! does the scalar walk's operations on them, those of `pair_terms` written with the intrinsics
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
    use crate::shared::cells::cell_coords;
    use crate::shared::dim::{DIM, Vector, components};
    use crate::shared::neighbours::GridFeed;
    use crate::shared::params::KIND_FLUID;
    use crate::shared::wendland::Wendland;
    use bytemuck::cast;
    use std::arch::x86_64::*;

    const L: usize = 8;
    type F = __m256;

    /// Particles i0.. of a chunk: 8 at a time where 8 consecutive ones lie in one or two
    /// neighbouring cells of a row, otherwise one by one with the scalar walk.
    #[target_feature(enable = "avx2")]
    pub(super) fn blocks(x: &Inputs, mut grid: GridFeed<Wendland>, i0: usize, acc: &mut [Vector], drho: &mut [f32]) {
        let mut k = 0;
        while k < acc.len() {
            if k + L <= acc.len()
                && let Some(cells) = row_block(x, i0 + k)
            {
                let out = block(x, &grid, i0 + k, cells);
                for (l, (a, d)) in out.into_iter().enumerate() {
                    (acc[k + l], drho[k + l]) = (a, d);
                }
                k += L;
            } else {
                (acc[k], drho[k]) = particle(x, &mut grid, i0 + k);
                k += 1;
            }
        }
    }

    /// The cells of particles i.. i+8 if they share a row (y, z), in x order over at most two
    /// neighbouring cells: then each lane walks the block's rows, in each row one index range
    /// within the block's.
    #[inline]
    fn row_block(x: &Inputs, i: usize) -> Option<[[u32; 3]; L]> {
        let first = cell_coords(x.p, x.pos[i])?;
        let mut cells = [first; L];
        for l in 1..L {
            let c = cell_coords(x.p, x.pos[i + l])?;
            if c[1..] != first[1..] || c[0] < cells[l - 1][0] || c[0] > first[0] + 1 {
                return None;
            }
            cells[l] = c;
        }
        Some(cells)
    }

    /// The lanes' particles i0..i0+8 (one register per field) and their sums.
    struct Lanes {
        x: [F; DIM],
        v: [F; DIM],
        rho: F,
        fluid: F,
        any_fluid: bool,
        p: F,
        push: F,
        a: [F; DIM],
        dr: F,
    }

    #[target_feature(enable = "avx2")]
    #[inline]
    fn lanes_of(x: &Inputs, i0: usize) -> (Lanes, [Side; L]) {
        let s: [Side; L] = std::array::from_fn(|l| Side::of(x, i0 + l));
        let f = |f: &dyn Fn(&Side) -> f32| -> F { cast(s.map(|s| f(&s))) };
        let comp = |v: &dyn Fn(&Side) -> Vector| -> [F; DIM] {
            std::array::from_fn(|c| cast(s.map(|s| components(v(&s))[c])))
        };
        let fluid = f(&|s| if s.fluid { f32::from_bits(!0) } else { 0.0 });
        let lanes = Lanes {
            x: comp(&|s| s.x),
            v: comp(&|s| s.v),
            rho: f(&|s| s.rho),
            fluid,
            any_fluid: s.iter().any(|s| s.fluid),
            p: f(&|s| s.p),
            push: f(&|s| s.push),
            a: [_mm256_setzero_ps(); DIM],
            dr: _mm256_setzero_ps(),
        };
        (lanes, s)
    }

    /// The walk of 8 particles of one row of cells (`cells`, in x order) from particle i0.
    #[target_feature(enable = "avx2")]
    #[inline]
    fn block(x: &Inputs, grid: &GridFeed<Wendland>, i0: usize, cells: [[u32; 3]; L]) -> [(Vector, f32); L] {
        let p = x.p;
        let (mut ln, sides) = lanes_of(x, i0);
        let k = Consts::of(x, &grid.kernel);
        let r = p.walk_reach;
        let x_lo = cells.map(|c| c[0].saturating_sub(r) as usize);
        let x_hi = cells.map(|c| (c[0] + r).min(p.grid_nx - 1) as usize + 1);
        let [_, cy, cz] = cells[0];
        let cs = grid.cell_start;
        for plane in cz.saturating_sub(r)..=(cz + r).min(p.grid_nz - 1) {
            for row in cy.saturating_sub(r)..=(cy + r).min(p.grid_ny - 1) {
                let base = ((plane * p.grid_ny + row) * p.grid_nx) as usize;
                // Lane l's part of the row: particles lo[l]..hi[l].
                let lo: __m256i = cast(x_lo.map(|c| cs[base + c]));
                let hi: __m256i = cast(x_hi.map(|c| cs[base + c]));
                for j in cs[base + x_lo[0]]..cs[base + x_hi[L - 1]] {
                    if ln.any_fluid || x.kind[j as usize] == KIND_FLUID {
                        let other = Side::of(x, j as usize);
                        let jv = _mm256_set1_epi32(j as i32);
                        let in_row = _mm256_andnot_si256(_mm256_cmpgt_epi32(lo, jv), _mm256_cmpgt_epi32(hi, jv));
                        pair(x, &k, &mut ln, _mm256_castsi256_ps(in_row), j as usize, &other);
                    }
                }
            }
        }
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
            }
        }
    }

    #[target_feature(enable = "avx2")]
    #[inline]
    fn splat(v: f32) -> F {
        _mm256_set1_ps(v)
    }

    /// a·b summed x, y (then z), as `dim::dot`.
    #[target_feature(enable = "avx2")]
    #[inline]
    fn dot(a: &[F; DIM], b: &[F; DIM]) -> F {
        let mut s = _mm256_mul_ps(a[0], b[0]);
        for c in 1..DIM {
            s = _mm256_add_ps(s, _mm256_mul_ps(a[c], b[c]));
        }
        s
    }

    #[target_feature(enable = "avx2")]
    #[inline]
    fn lt(a: F, b: F) -> F {
        _mm256_cmp_ps::<_CMP_LT_OQ>(a, b)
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

    /// Neighbour j (`o`) for every lane: the lanes whose walk has the pair (j in their part of
    /// the row, within the support, not two walls) add its terms as `particle` does, the others
    /// keep their sums.
    #[target_feature(enable = "avx2")]
    #[inline]
    fn pair(x: &Inputs, k: &Consts, ln: &mut Lanes, in_row: F, j: usize, o: &Side) {
        let d: [F; DIM] = std::array::from_fn(|c| _mm256_sub_ps(ln.x[c], splat(components(o.x)[c])));
        let r2 = dot(&d, &d);
        let not_two_walls = if o.fluid { _mm256_castsi256_ps(_mm256_set1_epi32(-1)) } else { ln.fluid };
        let on = _mm256_and_ps(_mm256_and_ps(in_row, lt(r2, k.support2)), not_two_walls);
        if _mm256_movemask_ps(on) == 0 {
            return;
        }
        let g = grad_w_over_r(k, _mm256_sqrt_ps(r2));
        let dv: [F; DIM] = std::array::from_fn(|c| _mm256_sub_ps(ln.v[c], splat(components(o.v)[c])));
        let vdotx = dot(&dv, &d);
        let rho_j = splat(o.rho);
        let pi = viscosity_pi(k, vdotx, r2, ln.rho, rho_j);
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
