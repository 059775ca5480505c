//! The 2-D tank (the paper's rectangle): the fluid lattice, baffles and the layered walls.

use super::{Placed, WallProbes};
use crate::shared::dim::{Vector, vector};
use crate::shared::params::{KIND_FLUID, KIND_WALL};
use sloshsph_case::{Case, Top};

/// The particles of a 2-D case: fluid (in its blocks, less the baffles), then the baffles, then
/// the wall layers.
pub fn particles(case: &Case) -> Placed {
    let mut sites = Sites::new(case);
    let n_fluid = sites.fluid_and_baffles(case);
    let probes = sites.walls(case);
    Placed { pos: sites.pos, kind: sites.kind, n_fluid, probes }
}

/// The lattice of a case: sites at cell centres ((i + ½) dx, (j + ½) dx), i and j counted from
/// the inner tank corner (negative outside it), and the particles placed so far.
struct Sites {
    dx: f64,
    nx: i64,
    ny: i64,
    layers: i64,
    pos: Vec<Vector>,
    kind: Vec<u32>,
}

impl Sites {
    fn new(case: &Case) -> Self {
        let dx = case.particles.spacing;
        Sites {
            dx,
            nx: (case.tank.width / dx).round() as i64,
            ny: (case.tank.height / dx).round() as i64,
            layers: case.wall_layers() as i64,
            pos: Vec::new(),
            kind: Vec::new(),
        }
    }

    fn at(&self, i: i64) -> f32 {
        ((i as f64 + 0.5) * self.dx) as f32
    }

    fn push(&mut self, i: i64, j: i64, kind: u32) -> u32 {
        self.pos.push(vector(self.at(i), self.at(j)));
        self.kind.push(kind);
        (self.pos.len() - 1) as u32
    }

    /// Every site inside the tank is fluid (in a block), a baffle particle, or empty: the fluid
    /// first, then the baffles. Returns the number of fluid particles.
    fn fluid_and_baffles(&mut self, case: &Case) -> usize {
        let dx = self.dx;
        let nf = (case.fluid.depth / dx).round() as i64;
        let centre = |i: i64| (i as f64 + 0.5) * dx;
        let inside = |r: &[f64; 4], x: f64, y: f64| x > r[0] && x < r[1] && y > r[2] && y < r[3];
        let baffles: Vec<[f64; 4]> = case.tank.baffles.iter().map(|b| b.rect(&case.tank)).collect();
        let blocks: Vec<[f64; 4]> = if case.fluid.blocks.is_empty() {
            vec![[0.0, case.tank.width, 0.0, nf as f64 * dx]]
        } else {
            case.fluid.blocks.iter().map(|b| [b.x[0], b.x[1], b.y[0], b.y[1]]).collect()
        };
        let in_baffle = |i: i64, j: i64| baffles.iter().any(|r| inside(r, centre(i), centre(j)));
        let in_block = |i: i64, j: i64| blocks.iter().any(|r| inside(r, centre(i), centre(j)));
        for (kind, wanted) in [(KIND_FLUID, true), (KIND_WALL, false)] {
            for j in 0..self.ny {
                for i in 0..self.nx {
                    let take = if wanted { !in_baffle(i, j) && in_block(i, j) } else { in_baffle(i, j) };
                    if take {
                        self.push(i, j, kind);
                    }
                }
            }
        }
        self.kind.iter().filter(|&&k| k == KIND_FLUID).count()
    }

    /// The wall layers: floor (and roof) rows run across the corner blocks; the inner layer of
    /// each wall is watched by the probes.
    fn walls(&mut self, case: &Case) -> WallProbes {
        let (nx, ny, layers) = (self.nx, self.ny, self.layers);
        let mut probes = WallProbes::default();
        for k in 0..layers {
            for i in -layers..nx + layers {
                self.push(i, -1 - k, KIND_WALL);
            }
        }
        for k in 0..layers {
            for j in 0..ny {
                let id = self.push(-1 - k, j, KIND_WALL);
                if k == 0 {
                    probes.left.push(id);
                }
            }
            for j in 0..ny {
                let id = self.push(nx + k, j, KIND_WALL);
                if k == 0 {
                    probes.right.push(id);
                }
            }
        }
        if case.tank.top == Top::Roof {
            for k in 0..layers {
                for i in -layers..nx + layers {
                    let id = self.push(i, ny + k, KIND_WALL);
                    if k == 0 && (0..nx).contains(&i) {
                        probes.roof.push(id);
                    }
                }
            }
        }
        probes
    }
}
