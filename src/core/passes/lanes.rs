//! What the CPU's AVX2 fast paths of the neighbour passes (`delta_force/lanes.rs`,
//! `wall_pressure/lanes.rs`) share: up to 8 particles of one row of grid cells in 8 f32 lanes, and
//! the walk of their neighbour rows. Particles are in cell order, so consecutive ones in at most
//! two neighbouring cells of a row walk the same rows; in each row a lane's own walk is an index
//! range within the block's, and a candidate j of the block's range is the lane's when it lies in
//! that range. Each lane so sees the pairs of its scalar walk in walk order, and the sums keep
//! their bits.

use crate::shared::cells::{cell_coords, cell_index};
use crate::shared::dim::{DIM, Vector};
use crate::shared::params::SimParams;
use bytemuck::cast;
use std::arch::x86_64::*;

/// Particles per block: one per lane.
pub const L: usize = 8;
/// One f32 per lane.
pub type F = __m256;

#[target_feature(enable = "avx2")]
#[inline]
pub fn splat(v: f32) -> F {
    _mm256_set1_ps(v)
}

/// a < b lane by lane (all bits set where true).
#[target_feature(enable = "avx2")]
#[inline]
pub fn lt(a: F, b: F) -> F {
    _mm256_cmp_ps::<_CMP_LT_OQ>(a, b)
}

/// a·b summed x, y (then z), as `dim::dot`.
#[target_feature(enable = "avx2")]
#[inline]
pub fn dot(a: &[F; DIM], b: &[F; DIM]) -> F {
    let mut s = _mm256_mul_ps(a[0], b[0]);
    for c in 1..DIM {
        s = _mm256_add_ps(s, _mm256_mul_ps(a[c], b[c]));
    }
    s
}

/// A block of lanes from particle i: the particles i.. (at most 8, and below `end`) that lie in
/// its cell or the next cell of its row, `live` of them (≥ 1), and each lane's cell, in x order;
/// then each lane walks the block's rows, in each row one index range within the block's. A
/// lane past the live ones walks as the last live one (its sums are dropped), so that a short
/// block, at a chunk's end or where few particles share a cell, still takes the lanes. The
/// particles are in cell order, so the cells' starts (`cell_start`) bound them.
#[inline]
pub fn row_block(
    p: &SimParams,
    pos: &[Vector],
    cell_start: &[u32],
    i: usize,
    end: usize,
) -> Option<([[u32; 3]; L], usize)> {
    let first = cell_coords(p, pos[i])?;
    let cell = cell_index(p, first) as usize;
    let next = *cell_start.get(cell + 1)? as usize;
    let stop = if first[0] + 1 < p.grid_nx { *cell_start.get(cell + 2)? as usize } else { next };
    if i >= next {
        return None;
    }
    let live = stop.min(end).min(i + L) - i;
    let mut cells = [first; L];
    for (l, c) in cells.iter_mut().enumerate() {
        if lane_particle(i, l, live) >= next {
            c[0] = first[0] + 1;
        }
    }
    Some((cells, live))
}

/// Particle i + l of a block with `live` lanes, or the last live one for a lane past them.
#[inline(always)]
pub fn lane_particle(i: usize, l: usize, live: usize) -> usize {
    i + l.min(live - 1)
}

/// Lane l's part of one row of the walk: particles lo[l]..hi[l].
pub struct RowPart {
    lo: __m256i,
    hi: __m256i,
}

impl RowPart {
    /// The lanes whose part of the row holds particle j.
    #[target_feature(enable = "avx2")]
    #[inline]
    pub fn has(&self, j: u32) -> F {
        let jv = _mm256_set1_epi32(j as i32);
        _mm256_castsi256_ps(_mm256_andnot_si256(_mm256_cmpgt_epi32(self.lo, jv), _mm256_cmpgt_epi32(self.hi, jv)))
    }
}

/// The walk of a block of 8 particles in `cells` (in x order): the candidates of the block's
/// rows, row by row (plane by plane in z) and in index order within a row, as consecutive index
/// ranges `f(range, part)`: `part` is the lanes' parts of the row at its two ends, where only
/// some lanes' walks have a candidate, and None in its middle, where every lane's walk has it
/// (the lanes' cells are in x order, so their parts' starts and ends are too).
#[target_feature(enable = "avx2")]
#[inline]
pub fn walk_block(
    p: &SimParams,
    cell_start: &[u32],
    cells: [[u32; 3]; L],
    mut f: impl FnMut(std::ops::Range<usize>, Option<&RowPart>),
) {
    let r = p.walk_reach;
    let x_lo = cells.map(|c| c[0].saturating_sub(r) as usize);
    let x_hi = cells.map(|c| (c[0] + r).min(p.grid_nx - 1) as usize + 1);
    let [_, cy, cz] = cells[0];
    let cs = cell_start;
    for plane in cz.saturating_sub(r)..=(cz + r).min(p.grid_nz - 1) {
        for row in cy.saturating_sub(r)..=(cy + r).min(p.grid_ny - 1) {
            let base = ((plane * p.grid_ny + row) * p.grid_nx) as usize;
            let lo = x_lo.map(|c| cs[base + c]);
            let hi = x_hi.map(|c| cs[base + c]);
            let part = RowPart { lo: cast(lo), hi: cast(hi) };
            let [first, all_from, all_to, last] = [lo[0], lo[L - 1], hi[0], hi[L - 1]].map(|k| k as usize);
            f(first..all_from, Some(&part));
            f(all_from..all_to, None);
            f(all_to..last, Some(&part));
        }
    }
}
