//! What is valid but probably not what the user meant, said as warnings.

use crate::lines::line_of_key;
use crate::load::LoadedCase;
use crate::numbers::short;
use crate::schema::{Case, ExcitationKind, TimeStep};

impl Case {
    /// What is valid but probably not what the user meant: (field, message) pairs. A run that
    /// ends before its excitation starts is only settling (a smoke run, or `study spacing` with a
    /// short `time.end`), so it is allowed, and said.
    pub fn warnings(&self) -> Vec<(String, String)> {
        let mut w = self.baffle_warnings();
        w.extend(self.settling_only_warning());
        w
    }

    /// A baffle thinner than the kernel's reach: the fluid on its two sides, each dx/2 from a
    /// face, lies within 2h of each other and interacts through the plate.
    fn baffle_warnings(&self) -> Vec<(String, String)> {
        let dx = self.particles.spacing;
        let support = 2.0 * self.h_over_dx() * dx;
        let thin = |t: f64| t + dx < support - 1e-9 * dx;
        self.tank
            .baffles
            .iter()
            .enumerate()
            .filter(|(_, b)| thin(b.thickness))
            .map(|(k, b)| {
                (
                    format!("tank.baffles[{k}].thickness"),
                    format!(
                        "{} m: the fluid on the baffle's two sides lies {} m apart, within the kernel's support 2h = {} m, so the two sides interact through it; make it at least {} m thick or lower scheme.h_over_dx to {}",
                        short(b.thickness),
                        short(b.thickness + dx),
                        short(support),
                        short(support - dx),
                        short(0.5 * (b.thickness + dx) / dx)
                    ),
                )
            })
            .collect()
    }

    /// A run that ends before its excitation starts (the first component that shakes).
    fn settling_only_warning(&self) -> Option<(String, String)> {
        let t = &self.time;
        let (prefix, e, at) = self.first_shaking()?;
        let field = match e.kind {
            ExcitationKind::Record => format!("{prefix}.start"),
            ExcitationKind::None | ExcitationKind::Sinusoid => "time.settling".to_string(),
        };
        let start = (field, at);
        if start.1 < t.end {
            return None;
        }
        Some((
            start.0.clone(),
            format!(
                "the excitation starts at {} s, not before time.end = {} s: this run is settling only, \
                 with no shaking. For a short run with shaking shorten {} (e.g. --set {}={}); to settle \
                 only, say so with --set excitation.kind=none",
                short(start.1),
                short(t.end),
                start.0,
                start.0,
                short(t.end / 2.0)
            ),
        ))
    }
}

impl LoadedCase {
    /// What a run would otherwise do without a word: round an output interval to whole steps,
    /// ignore a Courant number under a fixed dt.
    pub fn warnings(&self) -> Vec<String> {
        let c = &self.case;
        let r = &self.resolved();
        let mut w = Vec::new();
        let written = |key: &str| {
            line_of_key(&self.text, key).is_some_and(|l| {
                self.text
                    .lines()
                    .nth(l - 1)
                    .is_some_and(|t| t.trim_start().starts_with(key.rsplit('.').next().unwrap_or(key)))
            }) || self.overrides.iter().any(|o| o.split('=').next().map(str::trim) == Some(key))
        };
        if matches!(c.time.dt, TimeStep::Fixed(_)) && written("time.cfl") {
            w.push(format!(
                "{}: time.cfl = {} has no effect: time.dt is a fixed {} s (time.cfl applies to dt = \"cfl\")",
                self.file,
                short(c.time.cfl),
                short(r.dt)
            ));
        }
        let dt = r.dt;
        let end = c.time.end;
        let mut rounded = |field: &str, interval: f64, steps: u64| {
            // Longer than the run: nothing is rounded that the run would show (and its step
            // count may be beyond any run's).
            if interval > end {
                return;
            }
            let actual = steps as f64 * dt;
            // Half a per cent is below what a plot or a table shows: only a larger change is said.
            if (actual - interval).abs() > 5e-3 * interval.abs().max(dt) {
                w.push(format!(
                    "{}: {field} = {} s is not a whole number of steps of {} s: it is rounded to {steps} steps = {} s",
                    self.file,
                    short(interval),
                    short(dt),
                    short(actual)
                ));
            }
        };
        rounded("output.timeseries_interval", c.output.timeseries_interval, r.output_every);
        if let Some(k) = r.snapshot_every {
            rounded("output.snapshot_interval", c.output.snapshot_interval, k);
        }
        w
    }
}
