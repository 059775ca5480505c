//! A case set up and stepping: the particles, the solver, the probes and the references.
//! Used by `run` (which adds the outputs) and directly by tests.

use crate::case::Case;
use crate::cpu::{CpuSolver, OutsideGrid, ProbeLayout, StepProbes};
use crate::excitation::{body_force, body_force_x};
use crate::params::SimParams;
use crate::probes::Columns;
use crate::setup::{Setup, WallProbes};
use crate::theory::Housner;
use std::fmt;

/// Why a step could not be taken.
#[derive(Clone, Debug, PartialEq)]
pub struct StepError {
    pub step: u64,
    pub t: f64,
    pub outside: OutsideGrid,
    pub acoustic_cfl: f64,
}

impl fmt::Display for StepError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let what = if self.outside.x.is_finite() && self.outside.y.is_finite() {
            format!("left the computational domain at ({:.4}, {:.4}) m", self.outside.x, self.outside.y)
        } else {
            "has a non-finite position (the solution blew up)".to_string()
        };
        write!(
            f,
            "step {} (t = {:.4} s): particle {} {what}. The acoustic CFL number c0·dt/h is {:.3}; \
             try a smaller time step (e.g. time.dt = \"cfl\" with time.cfl = 0.25) or scheme.negative_pressure = \"clamp\"",
            self.step, self.t, self.outside.index, self.acoustic_cfl
        )
    }
}

impl std::error::Error for StepError {}

pub struct Simulation {
    pub case: Case,
    pub n_fluid: usize,
    pub n_wall: usize,
    pub wall_probes: WallProbes,
    pub solver: CpuSolver,
    pub layout: ProbeLayout,
    pub columns: Columns,
    pub housner: Housner,
    /// Index of the next step to compute (t = step · dt).
    pub step: u64,
    pub probes: StepProbes,
}

impl Simulation {
    pub fn new(case: &Case) -> Self {
        let setup = Setup::from_case(case);
        let params = SimParams::new(case, &setup.grid, setup.pos.len());
        let columns = Columns::new(case.tank.width, case.particles.spacing, case.output.wave_strip, case.fluid.depth);
        let layout = ProbeLayout {
            watched: setup.probes.all(),
            epsilon: case.output.pressure_smoothing as f32,
            inv_column_width: (1.0 / columns.width) as f32,
            n_columns: columns.n as u32,
        };
        let housner = Housner {
            rho: case.fluid.density,
            g: case.gravity,
            depth: case.fluid.depth,
            half_width: 0.5 * case.tank.width,
        };
        Simulation {
            n_fluid: setup.n_fluid,
            n_wall: setup.n_wall,
            wall_probes: setup.probes.clone(),
            solver: CpuSolver::new(params, setup.pos, setup.vel, setup.kind),
            layout,
            columns,
            housner,
            step: 0,
            probes: StepProbes { wall_pressure: vec![], column_top: vec![], kinetic_energy: 0.0 },
            case: case.clone(),
        }
    }

    pub fn dt(&self) -> f64 {
        self.case.dt()
    }

    /// Time of the next step to compute.
    pub fn time(&self) -> f64 {
        self.step as f64 * self.dt()
    }

    /// The body force a_x at the next step.
    pub fn body_x(&self) -> f64 {
        body_force_x(&self.case, self.time())
    }

    /// Computes densities, pressures and accelerations at the current state and its probes.
    pub fn compute(&mut self) -> Result<(), StepError> {
        let [fx, fy] = body_force(&self.case, self.time());
        self.solver.compute([fx as f32, fy as f32]).map_err(|outside| StepError {
            step: self.step,
            t: self.time(),
            outside,
            acoustic_cfl: self.case.acoustic_cfl(),
        })?;
        self.solver.probe(&self.layout, &mut self.probes);
        Ok(())
    }

    /// Leap-frog to the next step (after `compute`).
    pub fn advance(&mut self) {
        self.solver.advance();
        self.step += 1;
    }

    /// `compute` then `advance`.
    pub fn step(&mut self) -> Result<(), StepError> {
        self.compute()?;
        self.advance();
        Ok(())
    }

    /// Total fluid mass per unit width, kg/m.
    pub fn fluid_mass(&self) -> f64 {
        self.n_fluid as f64 * self.solver.params.mass as f64
    }
}
