//! The neighbour walk, written once (twin of `shaders/shared/neighbours.wgsl`), and the two ways
//! the CPU feeds a pass body with neighbours.
//!
//! The walk visits the block of grid cells `walk_reach` cells on each side of a point's cell
//! (3×3 cells of 2h, or 5×5 cells of h; in 3-D ×3 or ×5 planes, plane by plane in z) row by row
//! (bottom to top); within a row the cells are contiguous in cell order, so each row is one
//! range of the cell-ordered particle arrays. A pass body sees each neighbour j with r² < (2h)² as a `Pair`
//! and is written once, against `Neighbours`:
//!
//! - `GridFeed` walks the grid for every particle (what the shaders do);
//! - `ListFeed` replays neighbour lists recorded by the step's first walk (`ListRecorder`,
//!   used by `density`), the CPU backend's fast path. It yields the same pairs in the same order
//!   with the same W and (dW/dr)/r (the same functions of the same r), so every sum keeps its
//!   bits; `tests/core/determinism.rs` asserts it.

use crate::shared::cells::cell_coords;
use crate::shared::dim::{Vector, norm2};
use crate::shared::kernel::{CubicSpline, Kernel};
use crate::shared::params::SimParams;

/// Calls `f(j)` for every particle j in the cells `walk_reach` around `c`, in walk order.
#[inline(always)]
pub fn for_each_in_block(p: &SimParams, cell_start: &[u32], [cx, cy, cz]: [u32; 3], mut f: impl FnMut(usize)) {
    let r = p.walk_reach;
    let x0 = cx.saturating_sub(r);
    let x1 = (cx + r).min(p.grid_nx - 1);
    let y0 = cy.saturating_sub(r);
    let y1 = (cy + r).min(p.grid_ny - 1);
    let z0 = cz.saturating_sub(r);
    let z1 = (cz + r).min(p.grid_nz - 1);
    for plane in z0..=z1 {
        for row in y0..=y1 {
            let base = ((plane * p.grid_ny + row) * p.grid_nx) as usize;
            for j in cell_start[base + x0 as usize]..cell_start[base + x1 as usize + 1] {
                f(j as usize);
            }
        }
    }
}

/// A neighbour j of particle i within the support: x_ij = xᵢ − xⱼ, r², W and (dW/dr)/r.
#[derive(Clone, Copy, Debug)]
pub struct Pair {
    pub j: usize,
    pub d: Vector,
    pub r2: f32,
    pub w: f32,
    pub g: f32,
}

/// What a pass body walks: the neighbours of particle i (at xᵢ) within the support, in walk order.
pub trait Neighbours {
    fn visit(&mut self, i: usize, xi: Vector, f: impl FnMut(Pair));
}

/// The grid walk, as the shaders do it, evaluating the kernel K (the scheme's).
#[derive(Clone, Copy)]
pub struct GridFeed<'a, K: Kernel = CubicSpline> {
    pub p: &'a SimParams,
    pub kernel: K,
    pub cell_start: &'a [u32],
    pub pos: &'a [Vector],
}

impl<'a> GridFeed<'a> {
    /// The walk with the cubic spline (the paper's scheme).
    pub fn new(p: &'a SimParams, cell_start: &'a [u32], pos: &'a [Vector]) -> Self {
        Self::with_kernel(p, cell_start, pos)
    }
}

impl<'a, K: Kernel> GridFeed<'a, K> {
    pub fn with_kernel(p: &'a SimParams, cell_start: &'a [u32], pos: &'a [Vector]) -> Self {
        GridFeed { p, kernel: K::from_constants(p.kernel_constants()), cell_start, pos }
    }
}

impl<K: Kernel> Neighbours for GridFeed<'_, K> {
    #[inline(always)]
    fn visit(&mut self, _i: usize, xi: Vector, mut f: impl FnMut(Pair)) {
        let c = cell_coords(self.p, xi).expect("binned by grid_count");
        for_each_in_block(self.p, self.cell_start, c, |j| {
            let d = xi - self.pos[j];
            let r2 = norm2(d);
            if r2 < self.p.support2 {
                let r = r2.sqrt();
                f(Pair { j, d, r2, w: self.kernel.w(r), g: self.kernel.grad_w_over_r(r) });
            }
        });
    }
}

/// Particles per block of neighbour lists (one rayon task each when recording).
pub const BLOCK: usize = 256;

#[derive(Clone, Debug, Default)]
pub struct ListBlock {
    /// offsets[k]..offsets[k+1]: the neighbours of particle k of the block
    offsets: Vec<u32>,
    j: Vec<u32>,
    w: Vec<f32>,
    g: Vec<f32>,
}

/// Neighbour lists of every particle in blocks of `BLOCK`, whose storage is reused from step to
/// step, so a step allocates nothing once the lists have reached their working size.
#[derive(Clone, Debug, Default)]
pub struct NeighbourLists {
    pub blocks: Vec<ListBlock>,
    /// mⱼ/ρⱼ of the summed densities, once per particle (the twin divides per pair: same bits).
    pub vol: Vec<f32>,
    /// Recorded at this step's positions: the CPU engine clears it whenever positions may have
    /// moved (before every compute phase), the recording pass sets it; a pass replays the lists
    /// only when it is set, and otherwise walks the grid.
    pub fresh: bool,
}

impl NeighbourLists {
    /// The lists if they were recorded at this step's positions.
    pub fn if_fresh(lists: Option<&mut NeighbourLists>) -> Option<&mut NeighbourLists> {
        lists.filter(|l| l.fresh)
    }

    /// One block per `BLOCK` particles, each emptied (the caller records them and sets `fresh`).
    pub fn reset(&mut self, n: usize) -> &mut [ListBlock] {
        self.blocks.resize_with(n.div_ceil(BLOCK), ListBlock::default);
        &mut self.blocks
    }

    /// Total neighbour entries (for the mean neighbour count).
    pub fn entries(&self) -> usize {
        self.blocks.iter().map(|b| b.j.len()).sum()
    }
}

impl ListBlock {
    pub fn clear(&mut self) {
        self.offsets.clear();
        self.j.clear();
        self.w.clear();
        self.g.clear();
        self.offsets.push(0);
    }
}

/// The grid walk that also appends every pair to the block's lists (particles of a block in
/// order, one `visit` each).
pub struct ListRecorder<'a, 'b, K: Kernel = CubicSpline> {
    pub grid: GridFeed<'a, K>,
    pub block: &'b mut ListBlock,
}

impl<K: Kernel> Neighbours for ListRecorder<'_, '_, K> {
    #[inline(always)]
    fn visit(&mut self, _i: usize, xi: Vector, mut f: impl FnMut(Pair)) {
        let blk = &mut *self.block;
        self.grid.visit(0, xi, |q| {
            blk.j.push(q.j as u32);
            blk.w.push(q.w);
            blk.g.push(q.g);
            f(q);
        });
        blk.offsets.push(blk.j.len() as u32);
    }
}

/// Runs `body(i, neighbours)` for every particle in parallel, writing `out[i]`: the driver of
/// every pass body that walks with a copyable feed (the grid, or the recorded lists).
#[inline(always)]
pub fn for_each_particle<T: Send, N: Neighbours + Copy + Sync>(
    out: &mut [T],
    near: N,
    body: impl Fn(usize, &mut N) -> T + Sync,
) {
    use rayon::prelude::*;
    out.par_iter_mut().enumerate().for_each(|(i, o)| {
        let mut n = near;
        *o = body(i, &mut n);
    });
}

/// As `for_each_particle`, for a body with two outputs.
#[inline(always)]
pub fn for_each_particle2<A: Send, B: Send, N: Neighbours + Copy + Sync>(
    out_a: &mut [A],
    out_b: &mut [B],
    near: N,
    body: impl Fn(usize, &mut N) -> (A, B) + Sync,
) {
    use rayon::prelude::*;
    out_a.par_iter_mut().zip(out_b.par_iter_mut()).enumerate().for_each(|(i, (a, b))| {
        let mut n = near;
        (*a, *b) = body(i, &mut n);
    });
}

/// The recorded lists, replayed.
#[derive(Clone, Copy)]
pub struct ListFeed<'a> {
    pub lists: &'a NeighbourLists,
    pub pos: &'a [Vector],
}

impl Neighbours for ListFeed<'_> {
    #[inline(always)]
    fn visit(&mut self, i: usize, xi: Vector, mut f: impl FnMut(Pair)) {
        let blk = &self.lists.blocks[i / BLOCK];
        let k = i % BLOCK;
        for e in blk.offsets[k] as usize..blk.offsets[k + 1] as usize {
            let j = blk.j[e] as usize;
            let d = xi - self.pos[j];
            f(Pair { j, d, r2: norm2(d), w: blk.w[e], g: blk.g[e] });
        }
    }
}
