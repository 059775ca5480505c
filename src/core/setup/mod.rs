//! Initial particles: the fluid lattice and the layered wall particles of the tank.
//!
//! Coordinates are in the tank frame: the inner tank spans x ∈ [0, width], y ∈ [0, height].
//! Fluid particles sit at cell centres ((i + ½) dx, (j + ½) dx); wall layer k (k = 0 the inner
//! layer) lies (k + ½) dx outside the inner surface, so the first wall particle is one spacing from
//! the first fluid particle. Floor and roof rows run across the corners, so corners are filled
//! without gaps or double particles.

pub mod rectangle;
pub mod tank3d;

use crate::shared::dim::{DIM, Vector, vector};
use crate::shared::params::{GridGeometry, KIND_FLUID};
use sloshsph_case::{Case, Resolved, Top};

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

/// Positions and kinds of a tank's particles (fluid first), the fluid count and the probes: what
/// `rectangle` and `tank3d` set up.
pub struct Placed {
    pub pos: Vec<Vector>,
    pub kind: Vec<u32>,
    pub n_fluid: usize,
    pub probes: WallProbes,
}

/// Particles in id order (id = index here) with what the run needs to know about them.
#[derive(Clone, Debug)]
pub struct Setup {
    pub pos: Vec<Vector>,
    pub vel: Vec<Vector>,
    pub kind: Vec<u32>,
    /// The still fluid's hydrostatic density under the gravity at t = 0, with the scheme's
    /// c₀ (linear: ρ0 (1 + g (y_top − y) / c₀²), y_top the top of the particle's fluid block);
    /// ρ0 for walls. Used by schemes that carry the density.
    pub rho: Vec<f32>,
    pub n_fluid: usize,
    pub n_wall: usize,
    pub probes: WallProbes,
}

impl Setup {
    /// The particles of a case of this build's dimension.
    pub fn of(case: &Case, r: &Resolved) -> Self {
        let p = if case.tank.shape.dim() == 3 { tank3d::particles(case) } else { rectangle::particles(case) };
        let (n, n_fluid) = (p.pos.len(), p.n_fluid);
        let rho = hydrostatic_density((case, r), &p.pos, &p.kind);
        let vel = vec![Vector::ZERO; n];
        let (pos, kind, probes) = (p.pos, p.kind, p.probes);
        Setup { pos, vel, kind, rho, n_fluid, n_wall: n - n_fluid, probes }
    }

    /// The particles before the first step, as a scheme's `initial_state` takes them.
    pub fn initial_particles(&self) -> crate::schemes::InitialParticles {
        crate::schemes::InitialParticles {
            pos: self.pos.clone(),
            vel: self.vel.clone(),
            kind: self.kind.clone(),
            rho: self.rho.clone(),
        }
    }

    /// For each watched wall particle, the point of the wall face in front of it: half a
    /// spacing towards the fluid, on the face x = 0, x = width or y = height.
    pub fn face_points(&self, case: &Case) -> Vec<Vector> {
        let half = (0.5 * case.particles.spacing) as f32;
        let at = |id: &u32| self.pos[*id as usize];
        let left = self.probes.left.iter().map(|id| at(id) + vector(half, 0.0));
        let right = self.probes.right.iter().map(|id| at(id) - vector(half, 0.0));
        let roof = self.probes.roof.iter().map(|id| at(id) - vector(0.0, half));
        left.chain(right).chain(roof).collect()
    }
}

/// The hydrostatic density of each fluid particle under the gravity at t = 0 (see `Setup::rho`).
fn hydrostatic_density((case, r): (&Case, &Resolved), pos: &[Vector], kind: &[u32]) -> Vec<f32> {
    let rho0 = case.fluid.density;
    let c0 = r.acoustic_speed;
    let g = sloshsph_case::excitation::gravity(case, 0.0);
    let dx = case.particles.spacing;
    let default_top = (case.fluid.depth / dx).round() * dx;
    let top_at = |x: f64, y: f64| -> f64 {
        let inside = case.fluid.blocks.iter().filter(|b| x > b.x[0] && x < b.x[1] && y > b.y[0] && y < b.y[1]);
        inside.map(|b| b.y[1]).fold(None, |m: Option<f64>, t| Some(m.map_or(t, |m| m.max(t)))).unwrap_or(default_top)
    };
    pos.iter()
        .zip(kind)
        .map(|(p, &k)| {
            if k != KIND_FLUID {
                return rho0 as f32;
            }
            let (x, y) = (p.x as f64, p.y as f64);
            (rho0 * (1.0 + g * (top_at(x, y) - y) / (c0 * c0))) as f32
        })
        .collect()
}

/// The grid of a case, walked `reach` cells on each side (the scheme's): it covers the walls
/// plus one support; an open tank gets its height again as head room for splashes. A particle
/// that leaves it stops the run with an error.
pub fn grid(case: &Case, r: &Resolved, reach: u32) -> GridGeometry {
    let support = 2.0 * r.h;
    let outer = case.wall_layers() as f64 * case.particles.spacing;
    let margin = aligned_margin(outer + support, support / reach as f64);
    let top = match case.tank.top {
        Top::Roof => case.tank.height + outer + support,
        Top::Open => 2.0 * case.tank.height + outer + support,
    };
    let lo = [-margin; DIM];
    let mut hi = [case.tank.width + outer + support; DIM];
    hi[1] = top;
    if DIM == 3 {
        hi[DIM - 1] = case.tank.depth_z() + outer + support;
    }
    GridGeometry::reaching(lo, hi, support, reach)
}

/// The grid's margin below the tank's inner faces: at least `reach_out` (the walls and one
/// support), rounded up to whole cells of `cell` so that the floor (and the x = 0 and z = 0
/// walls) fall on cell boundaries (to the grid's 10⁻⁴ widening of its cells: a few 10⁻⁴ of a
/// cell, where the nearest particles lie half a spacing away). Cells then hold wall or fluid particles, not both, along
/// those faces, and the lane blocks of the pair loops stay all-fluid or all-wall there (a
/// mixed block walks its wall lanes for nothing). A margin that is already whole cells (within
/// rounding) is kept as it is; so is every 2-D margin (the δ-SPH ones are whole cells already, and
/// the paper scheme's outputs stay those it has always given).
fn aligned_margin(reach_out: f64, cell: f64) -> f64 {
    let cells = reach_out / cell;
    if DIM == 2 || (cells - cells.round()).abs() < 1e-6 { reach_out } else { cells.ceil() * cell }
}

#[cfg(all(test, feature = "dim2"))]
mod tests {
    use super::*;
    use sloshsph_case::Case;

    fn setup(case: &Case) -> Setup {
        Setup::of(case, &sloshsph_case::Resolved::of(case))
    }

    fn paper() -> Case {
        Case::from_text("paper", include_str!("../../../cases/ono2007-sloshing.toml"), &[]).unwrap().case
    }

    #[test]
    fn paper_counts() {
        let s = setup(&paper());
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
            (include_str!("../../../cases/ono2007-sloshing.toml"), 0.02f32),
            (include_str!("../../../cases/baffled-tank.toml"), 0.02),
            (include_str!("../../../cases/dam-break.toml"), 0.01),
        ] {
            let case = Case::from_text("case", text, &[]).unwrap().case;
            check_spacing(&setup(&case), dx);
        }
    }

    #[test]
    fn baffle_and_blocks_counts() {
        let b = Case::from_text("b", include_str!("../../../cases/baffled-tank.toml"), &[]).unwrap().case;
        let s = setup(&b);
        // The plate (2 × 13 sites) replaces fluid below the surface.
        assert_eq!(s.n_fluid, 1250 - 2 * 13);
        assert_eq!(s.n_wall, 636 + 2 * 13);
        let d = Case::from_text("d", include_str!("../../../cases/dam-break.toml"), &[]).unwrap().case;
        let s = setup(&d);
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
