//! The body force of the tank frame (docs/design.md): gravity and the inertial force of the
//! shaking, evaluated on the host (in f64) for every step.
//!
//! - sinusoid: the tank is displaced by X = A sin(ω (t − t_s)) from t_s = `time.settling`, so the
//!   liquid feels a_x = A ω² sin(ω (t − t_s)); 0 before, and after `duration` seconds if given.
//! - record: a ground acceleration a_g(t) from a file (`crate::records`), scaled, starting at
//!   `excitation.start` (default: the settling time); the liquid feels a_x = −scale · a_g(t − start),
//!   0 before the start and after the end of the record.

use crate::records::{Record, RecordError};
use crate::schema::{Case, Excitation, ExcitationKind};
use std::sync::Arc;

/// The horizontal forcing of a case, with its record loaded.
#[derive(Clone, Debug, PartialEq)]
pub enum Forcing {
    None,
    /// From `start` for `duration` seconds (∞: to the end).
    Sinusoid {
        amplitude: f64,
        omega: f64,
        start: f64,
        duration: f64,
    },
    Record {
        record: Arc<Record>,
        scale: f64,
        start: f64,
    },
}

impl Forcing {
    /// Builds the forcing along x of a validated case, reading its record file if it has one.
    pub fn from_case(case: &Case) -> Result<Forcing, RecordError> {
        Self::from_excitation(&case.excitation, case)
    }

    /// The forcing of one component (`excitation`, `excitation_y`, `excitation_z`) of a case;
    /// None for a component the case does not give.
    pub fn of_axis(e: Option<&Excitation>, case: &Case) -> Result<Forcing, RecordError> {
        e.map_or(Ok(Forcing::None), |e| Self::from_excitation(e, case))
    }

    /// The forcing one excitation table describes (the body force along its axis).
    pub fn from_excitation(e: &Excitation, case: &Case) -> Result<Forcing, RecordError> {
        Ok(match e.kind {
            ExcitationKind::None => Forcing::None,
            ExcitationKind::Sinusoid => Forcing::Sinusoid {
                amplitude: e.amplitude.unwrap_or(0.0),
                omega: e.omega.unwrap_or(0.0),
                start: e.start_time(&case.time),
                duration: e.duration.unwrap_or(f64::INFINITY),
            },
            ExcitationKind::Record => {
                let record: Record = e.read_record()?;
                Forcing::Record {
                    record: Arc::new(record),
                    scale: e.scale.unwrap_or(1.0),
                    start: e.start_time(&case.time),
                }
            }
        })
    }

    /// The body force of this component at t (a_x for the x component), m/s².
    pub fn a_x(&self, t: f64) -> f64 {
        match self {
            Forcing::None => 0.0,
            Forcing::Sinusoid { amplitude, omega, start, duration } => {
                if t < *start || t - start >= *duration {
                    0.0
                } else {
                    amplitude * omega * omega * (omega * (t - start)).sin()
                }
            }
            Forcing::Record { record, scale, start } => -scale * record.at(t - start),
        }
    }
}

/// Gravity at time t: g, or during `time.gravity_ramp` seconds from the start the smooth rise
/// g (1 − cos(π t / T)) / 2, which lets the fluid settle without an acoustic shock.
pub fn gravity(case: &Case, t: f64) -> f64 {
    let ramp = case.time.gravity_ramp;
    if ramp > 0.0 && t < ramp {
        case.gravity * 0.5 * (1.0 - (std::f64::consts::PI * t / ramp).cos())
    } else {
        case.gravity
    }
}
