//! The quantities a spacing study estimates the error of, measured on one level's time series
//! (docs/outputs.md, "Spacing study"):
//!
//! - the settled load: on each side wall in 2-D (the mean over the `design::SETTLED_WINDOW`
//!   before the shaking of the wall load, `TimeseriesRow::load_left`/`load_right`), on the floor in 3-D;
//! - the free-surface period at a wall gauge: of the free sloshing after a sinusoid that stops,
//!   otherwise over the shaking (`harmonics::mean_period`);
//! - per forcing period (a record: over the whole record, `forcing_windows`) the peak-to-peak
//!   wave height at each wall gauge and the peak-to-peak wall loads: in 2-D the dynamic load on
//!   each side wall and the base shear; in 3-D the base shear and the overturning moments,
//!   without and with the floor (along z too where the case shakes along z).

use crate::output::TimeseriesRow;
use sloshsph_case::{Case, ExcitationKind};

/// A window of the shaking the peaks are taken over.
#[derive(Clone, Debug, PartialEq)]
pub struct Window {
    /// "period 3", or "whole record".
    pub name: String,
    pub from: f64,
    pub to: f64,
    /// The forcing period's number (1, 2, …); None for a record.
    pub period: Option<usize>,
}

/// The windows of the shaking up to `end`: each whole period of a sinusoid along x from its
/// start (up to its duration and `end`), or the whole shaking otherwise (from the start of the
/// first component that shakes).
pub fn forcing_windows(case: &Case, end: f64) -> Vec<Window> {
    let e = &case.excitation;
    match (e.kind, e.omega) {
        (ExcitationKind::Sinusoid, Some(w)) => {
            let start = e.start_time(&case.time);
            let period = std::f64::consts::TAU / w;
            let forced_end = (start + e.duration.unwrap_or(f64::INFINITY)).min(end);
            let n = ((forced_end - start) / period + 1e-3).floor().max(0.0) as usize;
            (0..n)
                .map(|k| Window {
                    name: format!("period {}", k + 1),
                    from: start + k as f64 * period,
                    to: start + (k + 1) as f64 * period,
                    period: Some(k + 1),
                })
                .collect()
        }
        _ => {
            let start = sloshsph_case::Resolved::of(case).excitation_start;
            vec![Window { name: "whole record".into(), from: start, to: end, period: None }]
        }
    }
}

/// One measured value of a level.
#[derive(Clone, Debug, PartialEq)]
pub struct Measured {
    /// What it is, e.g. "wave height p2p, left-wall gauge".
    pub quantity: &'static str,
    pub unit: &'static str,
    /// The window ("period 2", "whole record") or the run's part it is taken over.
    pub window: String,
    /// The forcing period's number, for the figures.
    pub period: Option<usize>,
    pub value: f64,
}

type Get = fn(&TimeseriesRow) -> f64;

fn nan(v: Option<f64>) -> f64 {
    v.unwrap_or(f64::NAN)
}

/// The peak-to-peak quantities of each window: (name, unit, value of a row).
fn per_window(case: &Case) -> Vec<(&'static str, &'static str, Get)> {
    if case.tank.shape.dim() == 2 {
        return vec![
            ("wave height p2p, left-wall gauge", "m", |r| r.gauge_left),
            ("wave height p2p, right-wall gauge", "m", |r| r.gauge_right),
            ("dynamic load p2p, left wall", "N/m", TimeseriesRow::load_left),
            ("dynamic load p2p, right wall", "N/m", TimeseriesRow::load_right),
            ("base shear p2p", "N/m", TimeseriesRow::base_shear_2d),
        ];
    }
    let mut v: Vec<(&'static str, &'static str, Get)> = vec![
        ("wave height p2p, −x-wall gauge", "m", |r| r.gauge_left),
        ("wave height p2p, +x-wall gauge", "m", |r| r.gauge_right),
        ("base shear Vx p2p", "N", |r| nan(r.base_shear)),
        ("overturning moment p2p, walls (x)", "N·m", |r| nan(r.overturning_x)),
        ("overturning moment p2p, with the floor (x)", "N·m", |r| nan(r.overturning_x_floor)),
    ];
    if case.excitation_z.as_ref().is_some_and(|e| e.kind != ExcitationKind::None) {
        v.push(("base shear Vz p2p", "N", |r| nan(r.base_shear_z)));
        v.push(("overturning moment p2p, walls (z)", "N·m", |r| nan(r.overturning_z)));
        v.push(("overturning moment p2p, with the floor (z)", "N·m", |r| nan(r.overturning_z_floor)));
    }
    v
}

/// Peak-to-peak of `get` over the rows in [from, to); NaN with fewer than three rows.
fn p2p(rows: &[TimeseriesRow], from: f64, to: f64, get: Get) -> f64 {
    let seg: Vec<f64> = rows.iter().filter(|r| r.t >= from && r.t < to).map(get).collect();
    if seg.len() < 3 {
        return f64::NAN;
    }
    let (lo, hi) = seg.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| (l.min(*v), h.max(*v)));
    hi - lo
}

/// Mean of `get` over the rows in [from, to); NaN when there is none.
fn mean(rows: &[TimeseriesRow], from: f64, to: f64, get: Get) -> f64 {
    let seg: Vec<f64> = rows.iter().filter(|r| r.t >= from && r.t < to).map(get).collect();
    if seg.is_empty() { f64::NAN } else { seg.iter().sum::<f64>() / seg.len() as f64 }
}

/// The settled loads and the free-surface period of a level.
fn whole_run(case: &Case, start: f64, rows: &[TimeseriesRow]) -> Vec<Measured> {
    let settled = format!("{} s before the shaking", crate::design::SETTLED_WINDOW);
    let before = start - crate::design::SETTLED_WINDOW;
    let m =
        |quantity, unit, window: &str, value| Measured { quantity, unit, window: window.into(), period: None, value };
    let mut v = if case.tank.shape.dim() == 2 {
        vec![
            m("settled load, left wall", "N/m", &settled, mean(rows, before, start, TimeseriesRow::load_left)),
            m("settled load, right wall", "N/m", &settled, mean(rows, before, start, TimeseriesRow::load_right)),
        ]
    } else {
        vec![m("settled floor load", "N", &settled, mean(rows, before, start, |r| nan(r.floor_load)))]
    };
    let e = &case.excitation;
    let free_from = e.duration.filter(|_| e.kind == ExcitationKind::Sinusoid).map(|d| start + d);
    let (from, window) = match free_from {
        Some(f) => (f, format!("free sloshing, t ≥ {f:.3} s")),
        None => (start, "the shaking".to_string()),
    };
    let (name, get): (&'static str, Get) = if case.tank.shape.dim() == 2 {
        ("free-surface period, left-wall gauge", |r| r.gauge_left)
    } else {
        ("free-surface period, +x-wall gauge", |r| r.gauge_right)
    };
    let pts: Vec<(f64, f64)> = rows.iter().filter(|r| r.t >= from).map(|r| (r.t, get(r))).collect();
    let period = crate::harmonics::mean_period(&pts).unwrap_or(f64::NAN);
    v.push(m(name, "s", &window, period));
    v
}

/// Every quantity of a level: the whole-run ones, then each window's peak-to-peak values.
pub fn measure(case: &Case, start: f64, rows: &[TimeseriesRow]) -> Vec<Measured> {
    let mut v = whole_run(case, start, rows);
    let end = rows.last().map_or(start, |r| r.t);
    let quantities = per_window(case);
    for w in forcing_windows(case, end) {
        for (quantity, unit, get) in &quantities {
            let value = p2p(rows, w.from, w.to, *get);
            v.push(Measured { quantity, unit, window: w.name.clone(), period: w.period, value });
        }
    }
    v
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(t: f64, gauge: f64, load: f64) -> TimeseriesRow {
        let mut r: TimeseriesRow = serde_json::from_value(serde_json::json!({
            "step": 0, "t": t, "a_x": 0.0, "eta_left": 0.0, "eta_right": 0.0, "theta": 0.0,
            "front": 0.0, "force_left": load, "force_right": load, "force_roof": 0.0,
            "housner_force_left": 0.0, "housner_force_right": 0.0, "kinetic_energy": 0.0,
            "mass": 0.0, "gauge_left": gauge, "gauge_right": -gauge
        }))
        .unwrap();
        r.step = (t * 100.0).round() as u64;
        r
    }

    /// A paper-tank sinusoid (T = 2π/5.311 s from t = 2 s) over a made-up time series: whole
    /// periods only, the peak-to-peak of each, the settled load of the 0.5 s before.
    #[test]
    fn peaks_per_forcing_period_and_the_settled_load() {
        let case = sloshsph_case::Case::from_text("paper", include_str!("../../../cases/ono2007-sloshing.toml"), &[])
            .unwrap()
            .case;
        let w = std::f64::consts::TAU / 5.311;
        let rows: Vec<TimeseriesRow> = (0..500)
            .map(|k| {
                let t = k as f64 * 0.01;
                let shaking = (t - 2.0).max(0.0);
                row(t, 0.01 * (1.0 + shaking) * (5.311 * shaking).sin(), 1200.0 + if t < 2.0 { 25.0 } else { 0.0 })
            })
            .collect();
        let m = measure(&case, 2.0, &rows);
        let find = |q: &str, w: &str| m.iter().find(|x| x.quantity == q && x.window == w).map(|x| x.value);
        assert_eq!(find("settled load, left wall", "0.5 s before the shaking"), Some(1225.0));
        assert_eq!(forcing_windows(&case, rows.last().unwrap().t).len(), ((4.99 - 2.0) / w) as usize);
        let p1 = find("wave height p2p, left-wall gauge", "period 1").unwrap();
        assert!(p1 > 0.02 && p1 < 0.02 * (1.0 + w), "{p1}");
        assert!(find("wave height p2p, left-wall gauge", "period 3").is_none());
        let period = find("free-surface period, left-wall gauge", "the shaking").unwrap();
        assert!((period - w).abs() < 0.02, "{period} against {w}");
    }
}
