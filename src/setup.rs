//! Initial particles: the fluid lattice and the layered wall particles of the tank.
//!
//! Coordinates are in the tank frame: the inner tank spans x ∈ [0, width], y ∈ [0, height].
//! Fluid particles sit at cell centres ((i + ½) dx, (j + ½) dx); wall layer k (k = 0 the inner
//! layer) lies (k + ½) dx outside the inner surface, so the first wall particle is one spacing from
//! the first fluid particle. Floor and roof rows run across the corners, so corners are filled
//! without gaps or double particles.

use crate::case::{Case, Top};
use crate::dim::{Vector, vector};
use crate::params::{GridGeometry, KIND_FLUID, KIND_WALL};

/// Which inner-layer wall particles the probes watch, by particle id, in order along the wall.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct WallProbes {
    /// Inner layer of the left wall (x = −dx/2), bottom to top.
    pub left: Vec<u32>,
    /// Inner layer of the right wall (x = width + dx/2), bottom to top.
    pub right: Vec<u32>,
    /// Inner layer of the roof (y = height + dx/2), left to right; empty for an open top.
    pub roof: Vec<u32>,
}

impl WallProbes {
    /// All watched ids: left, then right, then roof.
    pub fn all(&self) -> Vec<u32> {
        self.left.iter().chain(&self.right).chain(&self.roof).copied().collect()
    }
}

/// Particles in id order (id = index here) with what the run needs to know about them.
#[derive(Clone, Debug)]
pub struct Setup {
    pub pos: Vec<Vector>,
    pub vel: Vec<Vector>,
    pub kind: Vec<u32>,
    pub n_fluid: usize,
    pub n_wall: usize,
    pub probes: WallProbes,
    pub grid: GridGeometry,
}

impl Setup {
    pub fn from_case(case: &Case) -> Self {
        let dx = case.particles.spacing;
        let nx = (case.tank.width / dx).round() as i64;
        let ny = (case.tank.height / dx).round() as i64;
        let nf = (case.fluid.depth / dx).round() as i64;
        let layers = case.tank.wall_layers as i64;
        let at = |i: i64| ((i as f64 + 0.5) * dx) as f32;

        let centre = |i: i64| (i as f64 + 0.5) * dx;
        let inside = |r: &[f64; 4], x: f64, y: f64| x > r[0] && x < r[1] && y > r[2] && y < r[3];
        let baffles: Vec<[f64; 4]> = case.tank.baffles.iter().map(|b| b.rect(&case.tank)).collect();
        let blocks: Vec<[f64; 4]> = if case.fluid.blocks.is_empty() {
            vec![[0.0, case.tank.width, 0.0, nf as f64 * dx]]
        } else {
            case.fluid.blocks.iter().map(|b| [b.x[0], b.x[1], b.y[0], b.y[1]]).collect()
        };
        // Every lattice site inside the tank is fluid (in a block), a baffle particle, or empty.
        let mut pos = Vec::new();
        let mut kind = Vec::new();
        for j in 0..ny {
            for i in 0..nx {
                let (x, y) = (centre(i), centre(j));
                if baffles.iter().any(|r| inside(r, x, y)) {
                    continue;
                }
                if blocks.iter().any(|r| inside(r, x, y)) {
                    pos.push(vector(at(i), at(j)));
                    kind.push(KIND_FLUID);
                }
            }
        }
        let n_fluid = pos.len();
        for j in 0..ny {
            for i in 0..nx {
                let (x, y) = (centre(i), centre(j));
                if baffles.iter().any(|r| inside(r, x, y)) {
                    pos.push(vector(at(i), at(j)));
                    kind.push(KIND_WALL);
                }
            }
        }
        let mut probes = WallProbes::default();
        let wall = |p: Vector, kind: &mut Vec<u32>, pos: &mut Vec<Vector>| -> u32 {
            pos.push(p);
            kind.push(KIND_WALL);
            (pos.len() - 1) as u32
        };
        // Floor (and roof) rows include the corner blocks.
        for k in 0..layers {
            for i in -layers..nx + layers {
                wall(vector(at(i), at(-1 - k)), &mut kind, &mut pos);
            }
        }
        for k in 0..layers {
            for j in 0..ny {
                let id = wall(vector(at(-1 - k), at(j)), &mut kind, &mut pos);
                if k == 0 {
                    probes.left.push(id);
                }
            }
            for j in 0..ny {
                let id = wall(vector(at(nx + k), at(j)), &mut kind, &mut pos);
                if k == 0 {
                    probes.right.push(id);
                }
            }
        }
        if case.tank.top == Top::Roof {
            for k in 0..layers {
                for i in -layers..nx + layers {
                    let id = wall(vector(at(i), at(ny + k)), &mut kind, &mut pos);
                    if k == 0 && (0..nx).contains(&i) {
                        probes.roof.push(id);
                    }
                }
            }
        }
        let n_wall = pos.len() - n_fluid;

        // The grid covers the walls plus one cell; an open tank gets its height again as head room
        // for splashes. A particle that leaves it stops the run with an error.
        let h = case.h();
        let support = 2.0 * h;
        let outer = layers as f64 * dx;
        let lo = [-outer - support, -outer - support];
        let top = match case.tank.top {
            Top::Roof => case.tank.height + outer + support,
            Top::Open => 2.0 * case.tank.height + outer + support,
        };
        let hi = [case.tank.width + outer + support, top];
        let grid = GridGeometry::covering(lo, hi, support);
        let vel = vec![Vector::ZERO; pos.len()];
        Setup { pos, vel, kind, n_fluid, n_wall, probes, grid }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::case::Case;

    fn paper() -> Case {
        Case::from_text("paper", include_str!("../cases/ono2007-sloshing.toml"), &[]).unwrap().case
    }

    #[test]
    fn paper_counts() {
        let s = Setup::from_case(&paper());
        assert_eq!(s.n_fluid, 50 * 25);
        assert_eq!(s.n_wall, 2 * 3 * 56 + 2 * 3 * 50);
        assert_eq!(s.probes.left.len(), 50);
        assert_eq!(s.probes.roof.len(), 50);
    }

    /// No two particles closer than dx (no doubles at corners and joints) and every particle's
    /// nearest neighbour at exactly dx (no gaps), for the paper's tank, the baffled tank and the
    /// dam break.
    #[test]
    fn spacing_has_no_gaps_or_doubles() {
        for (text, dx) in [
            (include_str!("../cases/ono2007-sloshing.toml"), 0.02f32),
            (include_str!("../cases/baffled-tank.toml"), 0.02),
            (include_str!("../cases/dam-break.toml"), 0.01),
        ] {
            let case = Case::from_text("case", text, &[]).unwrap().case;
            check_spacing(&Setup::from_case(&case), dx);
        }
    }

    #[test]
    fn baffle_and_blocks_counts() {
        let b = Case::from_text("b", include_str!("../cases/baffled-tank.toml"), &[]).unwrap().case;
        let s = Setup::from_case(&b);
        // The plate (2 × 13 sites) replaces fluid below the surface.
        assert_eq!(s.n_fluid, 1250 - 2 * 13);
        assert_eq!(s.n_wall, 636 + 2 * 13);
        let d = Case::from_text("d", include_str!("../cases/dam-break.toml"), &[]).unwrap().case;
        let s = Setup::from_case(&d);
        assert_eq!(s.n_fluid, 30 * 60);
        assert!(s.pos[..s.n_fluid].iter().all(|p| p[0] < 0.3 && p[1] < 0.6));
    }

    fn check_spacing(s: &Setup, dx: f32) {
        let n = s.pos.len();
        for i in 0..n {
            let mut nearest = f32::MAX;
            for j in 0..n {
                if i != j {
                    let d = ((s.pos[i][0] - s.pos[j][0]).powi(2) + (s.pos[i][1] - s.pos[j][1]).powi(2)).sqrt();
                    nearest = nearest.min(d);
                }
            }
            assert!((nearest - dx).abs() < 1e-5, "particle {i} nearest {nearest}");
        }
    }
}
