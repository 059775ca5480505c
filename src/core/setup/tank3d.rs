//! Initial particles of the 3-D tanks (docs/tanks-3d.md), y up, the plan in x–z.
//!
//! - Box (width × depth_z × height): the 2-D lattice extruded. Fluid at cell centres
//!   ((i + ½) dx, (j + ½) dx, (k + ½) dx) below the fill; every lattice site of the wall layers
//!   around the inner box (floor, sides, and the roof when there is one) is a wall particle, so
//!   edges and corners are filled without gaps or doubles.
//! - Cylinder (diameter = width, axis at x = z = R): the fluid as a particle on the axis and
//!   rings around it that fill the disc (`fluid_rings`), each particle standing for about dx³ and
//!   all of them for the whole disc πR² (a Cartesian lattice cut by the shell left the fluid
//!   1.8 % short of ρπR²H at D/dx = 50 and 4.5 % at 20, and the column settled low); the outer
//!   ring lies half a ring spacing inside the shell, as the box's fluid lies dx/2 inside its
//!   walls. The shell as rings that follow it, layer l at radius
//!   R + (l + ½) dx with round(2π r / dx) particles (alternate layers offset by half a step), one
//!   ring per lattice row; the floor (and roof) as Cartesian discs out to the outer layer.
//!
//! The watched wall particles are the inner layer's column at θ = π (x = 0 side: "left") and
//! θ = 0 (x = width side: "right"): on a box the centre line z = depth_z/2 (the nearest lattice
//! column), on a cylinder the rings' first particles there.

use super::{Placed, WallProbes};
use crate::shared::dim::{Vector, vector3};
use crate::shared::params::{KIND_FLUID, KIND_WALL};
use sloshsph_case::{Case, TankShape, Top};

/// The particles of a 3-D case.
pub fn particles(case: &Case) -> Placed {
    let p = Particles3::of(case);
    Placed { pos: p.pos, kind: p.kind, n_fluid: p.n_fluid, probes: p.probes }
}

/// The particles of a 3-D case: positions and kinds (fluid first), the fluid count, the probes.
struct Particles3 {
    pub pos: Vec<Vector>,
    pub kind: Vec<u32>,
    pub n_fluid: usize,
    pub probes: WallProbes,
}

impl Particles3 {
    fn of(case: &Case) -> Self {
        let mut p = Particles3 { pos: Vec::new(), kind: Vec::new(), n_fluid: 0, probes: WallProbes::default() };
        let lat = Lattice::new(case);
        match case.tank.shape {
            TankShape::Cylinder => {
                lat.fill_rings(&mut p);
                p.n_fluid = p.pos.len();
                lat.cylinder_walls(&mut p);
            }
            _ => {
                lat.fill(&mut p);
                p.n_fluid = p.pos.len();
                lat.box_walls(&mut p);
            }
        }
        p
    }

    fn push(&mut self, x: f64, y: f64, z: f64, kind: u32) -> u32 {
        self.pos.push(vector3(x as f32, y as f32, z as f32));
        self.kind.push(kind);
        (self.pos.len() - 1) as u32
    }
}

/// The lattice of a 3-D case: site (i, j, k) at ((i + ½) dx, (j + ½) dx, (k + ½) dx).
struct Lattice {
    dx: f64,
    nx: i64,
    ny: i64,
    nz: i64,
    /// Rows of fluid (the fill).
    nf: i64,
    layers: i64,
    radius: f64,
    roof: bool,
}

impl Lattice {
    fn new(case: &Case) -> Self {
        let dx = case.particles.spacing;
        let n = |v: f64| (v / dx).round() as i64;
        Lattice {
            dx,
            nx: n(case.tank.width),
            ny: n(case.tank.height),
            nz: n(case.tank.depth_z()),
            nf: n(case.fluid.depth),
            layers: case.tank.wall_layers as i64,
            radius: case.tank.radius(),
            roof: case.tank.top == Top::Roof,
        }
    }

    fn at(&self, i: i64) -> f64 {
        (i as f64 + 0.5) * self.dx
    }

    /// Whether (x, z) lies within R + `margin` of the axis.
    fn in_cylinder(&self, x: f64, z: f64, margin: f64) -> bool {
        let (ex, ez) = (x - self.radius, z - self.radius);
        (ex * ex + ez * ez).sqrt() <= self.radius + margin
    }

    /// A box's fluid: every lattice site below the fill, by rows (j), then z, then x.
    fn fill(&self, p: &mut Particles3) {
        for j in 0..self.nf {
            for k in 0..self.nz {
                for i in 0..self.nx {
                    p.push(self.at(i), self.at(j), self.at(k), KIND_FLUID);
                }
            }
        }
    }

    /// A cylinder's fluid: in every row of the fill a particle on the axis and rings around it,
    /// by rows (j), then rings from the axis out, then angle.
    fn fill_rings(&self, p: &mut Particles3) {
        let r0 = self.radius;
        for j in 0..self.nf {
            for (r, count, offset) in self.fluid_rings() {
                for m in 0..count {
                    let th = std::f64::consts::TAU * (m as f64 + offset) / count as f64;
                    p.push(r0 + r * th.cos(), self.at(j), r0 + r * th.sin(), KIND_FLUID);
                }
            }
        }
    }

    /// The fluid's rings in the plan: (radius, particles, angular offset in steps). A particle on
    /// the axis and n = floor(R/dx) rings, ring k of round(2π k s²) particles, s² chosen so that
    /// their nominal total fills πR²/dx² (s ≈ 1), the last ring taking the rounding remainder, so
    /// that the disc holds round(πR²/dx²) particles. Each ring stands for the annulus between the
    /// radii b = dx √(C/π), C the particles up to and including it: every particle stands for
    /// exactly dx² of the plan (no particle heavier than its share, which would leave the
    /// settled pressure off near the axis), the outer annulus ends at R, and each ring sits at
    /// the middle of its annulus, the outer one about dx/2 inside the shell. Alternate rings are
    /// offset by half a step.
    fn fluid_rings(&self) -> Vec<(f64, i64, f64)> {
        let ratio = self.radius / self.dx;
        let n = ratio.floor().max(1.0) as i64;
        let total = (std::f64::consts::PI * ratio * ratio).round() as i64;
        let s2 = (ratio * ratio - 1.0 / std::f64::consts::PI) / (n * (n + 1)) as f64;
        let edge = |c: i64| self.dx * (c as f64 / std::f64::consts::PI).sqrt();
        let mut rings = vec![(0.0, 1, 0.0)];
        let mut inside = 1;
        for k in 1..=n {
            let nominal = (std::f64::consts::TAU * k as f64 * s2).round().max(1.0) as i64;
            let count = if k == n { (total - inside).max(1) } else { nominal };
            let r = 0.5 * (edge(inside) + edge(inside + count));
            rings.push((r, count, if k % 2 == 0 { 0.5 } else { 0.0 }));
            inside += count;
        }
        rings
    }

    /// The rows of wall lattice: below the floor, and above the roof when there is one.
    fn cap_rows(&self) -> Vec<i64> {
        let mut rows: Vec<i64> = (1..=self.layers).map(|k| -k).collect();
        if self.roof {
            rows.extend((0..self.layers).map(|k| self.ny + k));
        }
        rows
    }

    /// A box's walls: every site of the layers around the inner box, floor and roof across the
    /// edges; the centre columns of the inner side layers at x = 0 and x = width are watched.
    fn box_walls(&self, p: &mut Particles3) {
        let l = self.layers;
        let top = if self.roof { self.ny + l } else { self.ny };
        let kc = self.nz / 2;
        for j in -l..top {
            for k in -l..self.nz + l {
                for i in -l..self.nx + l {
                    let inner = (0..self.nx).contains(&i) && (0..self.ny).contains(&j) && (0..self.nz).contains(&k);
                    if inner {
                        continue;
                    }
                    let id = p.push(self.at(i), self.at(j), self.at(k), KIND_WALL);
                    if k == kc && (0..self.ny).contains(&j) {
                        if i == -1 {
                            p.probes.left.push(id);
                        } else if i == self.nx {
                            p.probes.right.push(id);
                        }
                    }
                }
            }
        }
    }

    /// A cylinder's walls: the shell's rings row by row, then the floor (and roof) discs.
    fn cylinder_walls(&self, p: &mut Particles3) {
        let (r0, dx) = (self.radius, self.dx);
        for j in 0..self.ny {
            for l in 0..self.layers {
                let r = r0 + (l as f64 + 0.5) * dx;
                // An even count puts a particle at θ = π as well as at θ = 0.
                let n = 2 * (std::f64::consts::PI * r / dx).round().max(2.0) as i64;
                let offset = if l % 2 == 1 { 0.5 } else { 0.0 };
                for m in 0..n {
                    let th = std::f64::consts::TAU * (m as f64 + offset) / n as f64;
                    let id = p.push(r0 + r * th.cos(), self.at(j), r0 + r * th.sin(), KIND_WALL);
                    if l == 0 && m == 0 {
                        p.probes.right.push(id);
                    } else if l == 0 && m == n / 2 {
                        p.probes.left.push(id);
                    }
                }
            }
        }
        let reach = self.layers as f64 * dx;
        for j in self.cap_rows() {
            for k in -self.layers..self.nz + self.layers {
                for i in -self.layers..self.nx + self.layers {
                    if self.in_cylinder(self.at(i), self.at(k), reach) {
                        p.push(self.at(i), self.at(j), self.at(k), KIND_WALL);
                    }
                }
            }
        }
    }
}
