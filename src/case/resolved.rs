//! The parameters derived from a case, computed once (`Resolved::of`) and read by everything
//! else: the smoothing length, the speed of sound, the time step and the step counts, the
//! excitation's start, the particle mass, the wave gauges and the surface columns.

use crate::schema::{Case, ExcitationKind, SchemeKind, TimeStep, TimeStepRule};
use serde::Serialize;

/// What a validated case resolves to.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Resolved {
    /// 2 or 3, from the tank's shape.
    pub dim: usize,
    /// Smoothing length h = h_over_dx · dx, m; the kernels' support is 2h.
    pub h: f64,
    /// The speed of sound c₀ that bounds the time step, m/s.
    pub acoustic_speed: f64,
    /// The time step, s (`time.dt`, or its rule).
    pub dt: f64,
    /// The acoustic Courant number c₀ dt / h.
    pub acoustic_cfl: f64,
    /// c of eq (17), c = η √(200 g H): the sound speed of the paper's artificial viscosity, m/s.
    pub artificial_sound_speed: f64,
    /// Steps to `time.end`.
    pub steps: u64,
    /// Steps between two rows of the time series (at least 1).
    pub output_every: u64,
    /// Steps between two snapshots; None when snapshots are off.
    pub snapshot_every: Option<u64>,
    /// When the shaking starts, s: the earliest start of the components that shake, x, y or z
    /// (`Excitation::start_time`: a record's `start`, otherwise the end of the settling); with
    /// no excitation the end of the settling (the motion after it is the run's own).
    pub excitation_start: f64,
    /// The wave gauges' (x, z): one half a spacing inside each side wall (at the first fluid
    /// column; in 3-D on the line z = depth_z/2 through the tank's axis, where the walls face
    /// the x forcing), then `output.gauges` (2-D) or `output.gauge_points` (3-D). z is 0 in 2-D.
    pub gauge_points: Vec<[f64; 2]>,
    /// The surface columns of the wave height at the walls: `output.wave_strip` spacings wide,
    /// across the tank.
    pub columns: ColumnLayout,
}

/// The surface columns across the tank.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ColumnLayout {
    pub n: usize,
    /// Width of a column, m.
    pub width: f64,
}

impl Resolved {
    /// The parameters of a validated case.
    pub fn of(c: &Case) -> Self {
        let dt = dt(c);
        let dx = c.particles.spacing;
        let dim = c.tank.shape.dim();
        let steps_of = |interval: f64| ((interval / dt).round() as u64).max(1);
        let zc = 0.5 * c.tank.depth_z();
        let mut gauge_points = vec![[0.5 * dx, zc], [c.tank.width - 0.5 * dx, zc]];
        gauge_points.extend(c.output.gauges.iter().map(|&x| [x, 0.0]));
        gauge_points.extend(&c.output.gauge_points);
        let width = c.output.wave_strip as f64 * dx;
        Resolved {
            dim,
            h: h(c),
            acoustic_speed: acoustic_speed(c),
            dt,
            acoustic_cfl: acoustic_speed(c) * dt / h(c),
            artificial_sound_speed: c.scheme.eta * (200.0 * c.gravity * c.fluid.depth).sqrt(),
            steps: (c.time.end / dt).round() as u64,
            output_every: steps_of(c.output.timeseries_interval),
            snapshot_every: (c.output.snapshot_interval > 0.0).then(|| steps_of(c.output.snapshot_interval)),
            excitation_start: excitation_start(c),
            gauge_points,
            columns: ColumnLayout { n: (c.tank.width / width - 1e-9).ceil().max(1.0) as usize, width },
        }
    }

    /// Time of step k, s.
    pub fn time_of(&self, step: u64) -> f64 {
        step as f64 * self.dt
    }
}

/// When the shaking starts (see `Resolved::excitation_start`).
fn excitation_start(c: &Case) -> f64 {
    c.first_shaking().map_or(c.time.settling, |(_, _, start)| start)
}

/// The speed of sound that bounds the time step, c₀ = √(γB/ρ0).
/// (Paper's scheme: c₀ = √(γB/ρ0); δ-SPH: `scheme.sound_speed`, default 10 √(g H).)
pub(crate) fn acoustic_speed(c: &Case) -> f64 {
    match c.scheme.kind {
        SchemeKind::Ono2007 => (c.scheme.gamma as f64 * c.scheme.b / c.fluid.density).sqrt(),
        SchemeKind::DeltaSph => c.scheme.sound_speed.unwrap_or(10.0 * (c.gravity * c.fluid.depth).sqrt()),
    }
}

/// Smoothing length h = h_over_dx · dx.
pub(crate) fn h(c: &Case) -> f64 {
    c.h_over_dx() * c.particles.spacing
}

/// The resolved time step. `"cfl"`: the acoustic limit cfl · h / c₀; for δ-SPH also the
/// viscous limit 0.125 h² / ν and the body-force limit 0.25 √(h / |f|max) (gravity plus the
/// sinusoid's peak; a record's peak is not known before it is read, and is far below the
/// acoustic limit at any practical resolution: docs/delta-sph.md), and for δ-SPH rounded
/// down to divide `output.timeseries_interval`.
pub(crate) fn dt(c: &Case) -> f64 {
    match c.time.dt {
        TimeStep::Fixed(dt) => dt,
        TimeStep::Rule(TimeStepRule::Cfl) => {
            if c.scheme.kind == SchemeKind::Ono2007 {
                return cfl_limit(c);
            }
            // The largest step within the limits that divides the output interval, so that
            // rows fall on whole steps.
            let limit = cfl_limit(c);
            let interval = c.output.timeseries_interval;
            if interval.is_finite() && interval > 0.0 { interval / (interval / limit).ceil().max(1.0) } else { limit }
        }
    }
}

/// The largest time step `dt = "cfl"` allows: the acoustic limit, and for δ-SPH also the
/// viscous and body-force limits.
pub(crate) fn cfl_limit(c: &Case) -> f64 {
    let acoustic = c.time.cfl * h(c) / acoustic_speed(c);
    if c.scheme.kind == SchemeKind::Ono2007 {
        return acoustic;
    }
    {
        {
            let h = h(c);
            let nu = c.fluid.viscosity / c.fluid.density;
            let viscous = if nu > 0.0 { 0.125 * h * h / nu } else { f64::INFINITY };
            let peak = match c.excitation.kind {
                ExcitationKind::Sinusoid => {
                    c.excitation.amplitude.unwrap_or(0.0) * c.excitation.omega.unwrap_or(0.0).powi(2)
                }
                _ => 0.0,
            };
            let force = 0.25 * (h / (c.gravity + peak.abs())).sqrt();
            acoustic.min(viscous).min(force)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cylinder(overrides: &[&str]) -> Case {
        let o: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
        Case::from_text("cylinder", include_str!("../../cases/cylinder-lab.toml"), &o).unwrap().case
    }

    /// The shaking starts with the first component that shakes, whichever axis: a record along
    /// z (or y) that starts before the x sinusoid's settling sets the start, and so does one
    /// alone; with nothing shaking it is the end of the settling.
    #[test]
    fn the_excitation_starts_with_the_first_component_that_shakes() {
        let record = |axis: &str, start: &str| {
            [
                format!("{axis}.kind=\"record\""),
                format!("{axis}.file=\"a.csv\""),
                format!("{axis}.format=\"csv\""),
                format!("{axis}.start={start}"),
            ]
        };
        assert_eq!(Resolved::of(&cylinder(&[])).excitation_start, 1.0);
        let z = record("excitation_z", "0.4");
        let c = cylinder(&z.iter().map(String::as_str).collect::<Vec<_>>());
        assert_eq!(Resolved::of(&c).excitation_start, 0.4);
        let mut y: Vec<String> = record("excitation_y", "1.5").to_vec();
        y.push("excitation.kind=\"none\"".into());
        let c = cylinder(&y.iter().map(String::as_str).collect::<Vec<_>>());
        assert_eq!(Resolved::of(&c).excitation_start, 1.5);
        assert_eq!(c.first_shaking().map(|f| f.0), Some("excitation_y"));
        let c = cylinder(&["excitation.kind=\"none\""]);
        assert_eq!((Resolved::of(&c).excitation_start, c.first_shaking().is_none()), (1.0, true));
    }
}
