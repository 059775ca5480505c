//! Why a step stops a run: the fault a pass detected (both engines name the same particle), and
//! the message the run gives for it.

use sloshsph_case::numbers::short;
use std::fmt;

/// Why a step stopped the run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Fault {
    /// Left the neighbour grid (the tank and its margin), or a non-finite position.
    OutsideGrid { id: usize, x: f32, y: f32 },
    /// ρ/ρ0 after the free-surface reset outside `scheme.density_band` (or not finite).
    Density { id: usize, ratio: f32 },
    /// A non-finite acceleration.
    NonFinite { id: usize },
    /// The GPU device reported an error or was lost (the batch's detail says which).
    Device,
}

impl Fault {
    pub fn id(&self) -> usize {
        match *self {
            Fault::OutsideGrid { id, .. } | Fault::Density { id, .. } | Fault::NonFinite { id } => id,
            Fault::Device => 0,
        }
    }
}

/// Why a step stopped the run, with when and what to try.
#[derive(Clone, Debug, PartialEq)]
pub struct StepError {
    pub step: u64,
    pub t: f64,
    pub fault: Fault,
    pub acoustic_cfl: f64,
    /// What the GPU device said, for a device fault.
    pub detail: Option<String>,
}

impl StepError {
    /// The message with the remedies that fit `case`: a smaller step of the kind it uses, the
    /// clamp only for the paper's scheme without it, more artificial viscosity otherwise.
    pub fn describe(&self, case: &sloshsph_case::Case) -> String {
        use sloshsph_case::{NegativePressure, SchemeKind, TimeStep};
        let dt = match case.time.dt {
            TimeStep::Fixed(_) => "a smaller time step (e.g. time.dt = \"cfl\" with time.cfl = 0.25)".to_string(),
            TimeStep::Rule(_) => format!("a smaller time.cfl (e.g. {})", short(0.5 * case.time.cfl)),
        };
        let scheme =
            if case.scheme.kind == SchemeKind::Ono2007 && case.scheme.negative_pressure == NegativePressure::Keep {
                "scheme.negative_pressure = \"clamp\"".to_string()
            } else {
                format!("more artificial viscosity (scheme.alpha_pi above its {})", short(case.scheme.alpha_pi()))
            };
        self.message(&format!("{dt} or {scheme}"))
    }

    /// The message, with `remedy` as what to try.
    fn message(&self, remedy: &str) -> String {
        let t = short(self.t);
        if self.fault == Fault::Device {
            return format!(
                "step {} (t = {t} s): the GPU device failed or was lost ({}). The run stopped with what it had recorded; \
                 rerun with --backend cpu, or continue from the last checkpoint with --resume",
                self.step,
                self.detail.as_deref().unwrap_or("no detail")
            );
        }
        let what = match self.fault {
            Fault::Device => unreachable!("handled above"),
            Fault::OutsideGrid { x, y, .. } if x.is_finite() && y.is_finite() => {
                format!("left the computational domain at ({}, {}) m", short(x as f64), short(y as f64))
            }
            Fault::OutsideGrid { .. } => "left the computational domain or has a non-finite position".to_string(),
            Fault::Density { ratio, .. } => format!("has ρ/ρ0 = {}, outside scheme.density_band", short(ratio as f64)),
            Fault::NonFinite { .. } => "has a non-finite acceleration".to_string(),
        };
        format!(
            "step {} (t = {t} s): particle {} {what}: the solution blew up. The acoustic CFL number c0·dt/h is {}; try {remedy}",
            self.step,
            self.fault.id(),
            sloshsph_case::numbers::derived(self.acoustic_cfl)
        )
    }
}

impl fmt::Display for StepError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message(
            "a smaller time step (e.g. time.dt = \"cfl\" with time.cfl = 0.25) or, for the paper's scheme, scheme.negative_pressure = \"clamp\"",
        ))
    }
}

impl std::error::Error for StepError {}

#[cfg(test)]
mod tests {
    use super::*;

    /// A blow-up far outside the tank is said with a few digits, not as
    /// "(-100000006789162338353152.0000, …)".
    #[test]
    fn positions_and_times_are_short() {
        let e = StepError {
            step: 438,
            t: 0.438,
            fault: Fault::OutsideGrid { id: 7, x: -1.0e23, y: 3.5 },
            acoustic_cfl: 1.0240001,
            detail: None,
        };
        let m = e.to_string();
        assert!(m.contains("at (-1e23, 3.5) m") && m.contains("t = 0.438 s") && m.contains("is 1.024;"), "{m}");
    }
}
