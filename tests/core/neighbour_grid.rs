//! The counting-sort grid finds exactly the neighbours a brute-force search finds.

use sloshsph2d::passes::cell_sort::cell_sort;
use sloshsph2d::passes::gather::gather;
use sloshsph2d::passes::grid_count::grid_count;
use sloshsph2d::passes::grid_scan::grid_scan;
use sloshsph2d::passes::grid_scatter::grid_scatter;
use sloshsph2d::shared::cells::cell_coords;
use sloshsph2d::shared::dim::{Vector, vector};
use sloshsph2d::shared::neighbours::for_each_in_block;
use sloshsph2d::shared::params::{GridGeometry, ProbeLayout, SimParams};
use std::collections::BTreeSet;

use crate::common;

/// A small deterministic generator (no test depends on a random crate's stream).
struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> f32 {
        self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((self.0 >> 40) as f32) / (1u64 << 24) as f32
    }
}

fn params_for(grid: &GridGeometry, n: usize, support: f32) -> SimParams {
    let mut p = common::params(&common::paper(&[]), grid, n, ProbeLayout::NONE);
    p.support2 = support * support;
    p
}

/// For the walk of one cell of 2h on each side (the paper's scheme) and of two cells of h
/// (δ-SPH).
#[test]
fn grid_neighbours_equal_brute_force_including_cell_edges() {
    for reach in [1, 2] {
        neighbours_equal_brute_force(reach);
    }
}

fn neighbours_equal_brute_force(reach: u32) {
    let support = 0.052f32;
    let grid = GridGeometry::reaching([0.0, 0.0], [0.6, 0.4], support as f64, reach);
    let mut rng = Lcg(7);
    let mut pos: Vec<Vector> = (0..3000).map(|_| vector(0.6 * rng.next(), 0.4 * rng.next())).collect();
    // Particles exactly on cell edges and corners, and pairs exactly one support apart.
    for i in 0..grid.nx {
        for j in 0..grid.ny {
            pos.push(vector(i as f32 * grid.cell, j as f32 * grid.cell));
        }
    }
    pos.push(vector(0.1, 0.1));
    pos.push(vector(0.1 + support, 0.1));
    let n = pos.len();
    let p = params_for(&grid, n, support);

    let mut cell = vec![0; n];
    let mut count = vec![0; grid.n_cells() + 1];
    let mut start = vec![0; grid.n_cells() + 1];
    let mut cursor = vec![0; grid.n_cells()];
    let mut sorted = vec![0; n];
    let id: Vec<u32> = (0..n as u32).collect();
    grid_count(&p, &pos, &id, &mut cell, &mut count).unwrap();
    grid_scan(&count, &mut start);
    grid_scatter(&cell, &start, &mut cursor, &mut sorted);
    cell_sort(&start, &id, &mut sorted);
    let mut cpos = vec![Vector::ZERO; n];
    let mut cid = vec![0; n];
    gather(&sorted, &pos, &mut cpos);
    gather(&sorted, &id, &mut cid);

    // Every cell's ids ascend.
    for c in 0..grid.n_cells() {
        let seg = &cid[start[c] as usize..start[c + 1] as usize];
        assert!(seg.windows(2).all(|w| w[0] < w[1]));
    }
    let s2 = support * support;
    let mut pairs = 0usize;
    for k in 0..n {
        let (x, y) = (cpos[k].x, cpos[k].y);
        let c = cell_coords(&p, cpos[k]).unwrap();
        let mut via_grid = BTreeSet::new();
        for_each_in_block(&p, &start, c, |j| {
            let (dx, dy) = (x - cpos[j][0], y - cpos[j][1]);
            if dx * dx + dy * dy < s2 {
                via_grid.insert(cid[j]);
            }
        });
        let brute: BTreeSet<u32> = (0..n)
            .filter(|&j| {
                let (dx, dy) = (x - pos[j][0], y - pos[j][1]);
                dx * dx + dy * dy < s2
            })
            .map(|j| j as u32)
            .collect();
        assert_eq!(via_grid, brute, "particle {}", cid[k]);
        pairs += brute.len();
    }
    assert!(pairs > 20 * n, "the test should exercise many pairs ({pairs})");
}

#[test]
fn particle_outside_the_grid_is_an_error() {
    let grid = GridGeometry::covering([0.0, 0.0], [0.5, 0.5], 0.052);
    let p = params_for(&grid, 3, 0.052);
    let mut cell = vec![0; 3];
    let id = [7u32, 5, 9];
    for bad in [[-1e-6f32, 0.2], [0.2, grid.ny as f32 * grid.cell + 1e-3], [f32::NAN, 0.1], [0.1, f32::INFINITY]] {
        let mut count = vec![0; grid.n_cells() + 1];
        let pos = vec![vector(0.1, 0.1), Vector::from_array(bad), vector(0.2, 0.2)];
        let e = grid_count(&p, &pos, &id, &mut cell, &mut count).unwrap_err();
        assert_eq!(e.id(), 5);
        // Counted in cell 0, so the histogram still holds every particle.
        assert_eq!(count.iter().sum::<u32>(), 3);
    }
    // Two outside: the larger id is reported (the GPU's atomicMax).
    let mut count = vec![0; grid.n_cells() + 1];
    let pos = [vector(-1.0, 0.0), vector(0.1, 0.1), vector(9.0, 9.0)];
    let e = grid_count(&p, &pos, &id, &mut cell, &mut count).unwrap_err();
    assert_eq!(e.id(), 9);
}
