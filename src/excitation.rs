//! The body force of the tank frame (DESIGN.md §1): gravity and the inertial force of the
//! shaking.

use crate::case::{Case, ExcitationKind};

/// a_x(t): A ω² sin(ω (t − t_s)) for t ≥ t_s (the inertial force of a tank displaced by
/// X = A sin(ω (t − t_s))), 0 before and without excitation.
pub fn body_force_x(case: &Case, t: f64) -> f64 {
    let ts = case.time.settling;
    match case.excitation.kind {
        ExcitationKind::None => 0.0,
        ExcitationKind::Sinusoid => {
            if t < ts {
                0.0
            } else {
                let a = case.excitation.amplitude.unwrap_or(0.0);
                let w = case.excitation.omega.unwrap_or(0.0);
                a * w * w * (w * (t - ts)).sin()
            }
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

/// The body force (a_x(t), −g(t)).
pub fn body_force(case: &Case, t: f64) -> [f64; 2] {
    [body_force_x(case, t), -gravity(case, t)]
}
