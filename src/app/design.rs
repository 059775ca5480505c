//! Design quantities of a run (`summary.json`, "design"): the peak wave height at each wall
//! (freeboard demand), the peak side-wall loads, the base shear and the overturning moment about
//! the tank base, each with its time, from what the run records (`timeseries.csv`,
//! `wall_pressure.csv`); beside them the same quantities of Housner's two-mass model
//! (`theory::two_mass`) and of linear potential flow (`theory::linear`) driven by the same
//! excitation history. Definitions in docs/outputs.md, "Design quantities".

use crate::theory::linear::LinearTank;
use crate::theory::two_mass::TwoMass;
use serde::{Deserialize, Serialize};
use sloshsph_case::excitation::Forcing;
use sloshsph_case::{Case, Resolved};
use std::collections::BTreeMap;
use std::path::Path;

/// Seconds before the excitation start over which the settled level and loads are averaged.
pub const SETTLED_WINDOW: f64 = 0.5;
/// Odd modes summed for the linear-theory values.
pub const LINEAR_MODES: usize = 40;

/// A peak and when it happened.
#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq)]
pub struct Peak {
    pub value: f64,
    pub t: f64,
}

/// Peaks over the shaking (t ≥ `Design::from_t`); per unit width.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct Quantities {
    /// Highest rise of the surface at the wall above its settled level, m.
    pub wave_height_left: Peak,
    pub wave_height_right: Peak,
    /// Largest total load on the wall, N/m.
    pub force_left: Peak,
    pub force_right: Peak,
    /// Largest |load − settled load| (the value keeps its sign), N/m.
    pub dynamic_force_left: Peak,
    pub dynamic_force_right: Peak,
    /// Largest |right-wall load − left-wall load| (signed; + along +x), N/m.
    pub base_shear: Peak,
    /// Largest |overturning moment about the base| from the side-wall pressures (signed), N·m/m.
    pub moment_walls: Option<Peak>,
    /// … with the floor pressure's moment added, N·m/m.
    pub moment_with_floor: Option<Peak>,
}

/// The settled state the peaks are measured from.
#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq)]
pub struct Settled {
    pub eta_left: f64,
    pub eta_right: f64,
    pub force_left: f64,
    pub force_right: f64,
}

/// The two-mass model's parameters, for the record.
#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq)]
pub struct ModelParameters {
    pub impulsive_mass: f64,
    pub convective_mass: f64,
    pub impulsive_height: f64,
    pub impulsive_height_with_floor: f64,
    pub convective_height: f64,
    pub convective_height_with_floor: f64,
    pub omega: f64,
    pub zeta: f64,
}

#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct Design {
    /// Peaks are taken over t ≥ from_t: the start of the excitation.
    pub from_t: f64,
    pub settled: Settled,
    pub sph: Quantities,
    pub two_mass: Quantities,
    pub two_mass_model: ModelParameters,
    pub linear: Quantities,
}

/// One instant of any of the three sources.
#[derive(Clone, Copy, Debug, Default)]
struct Sample {
    t: f64,
    eta_left: f64,
    eta_right: f64,
    force_left: f64,
    force_right: f64,
    moments: Option<(f64, f64)>,
}

fn sample(t: f64, eta: (f64, f64), force: (f64, f64), moments: Option<(f64, f64)>) -> Sample {
    Sample { t, eta_left: eta.0, eta_right: eta.1, force_left: force.0, force_right: force.1, moments }
}

#[derive(Deserialize)]
struct SeriesRow {
    step: u64,
    t: f64,
    eta_left: f64,
    eta_right: f64,
    force_left: f64,
    force_right: f64,
}

#[derive(Deserialize)]
struct PressureRow {
    step: u64,
    wall: String,
    y: f64,
    p: f64,
}

/// The design quantities of the run in `dir` (its timeseries.csv and wall_pressure.csv).
pub fn for_run(dir: &Path, case: &Case) -> Result<Design, String> {
    let rows: Vec<SeriesRow> = crate::run_files::read_csv(&dir.join("timeseries.csv"))?;
    let last = rows.last().ok_or_else(|| format!("{}/timeseries.csv has no rows", dir.display()))?;
    let moments = wall_moments(&dir.join("wall_pressure.csv"), case)?;
    let from_t = Resolved::of(case).excitation_start;
    let sph: Vec<Sample> = rows
        .iter()
        .map(|r| Sample {
            t: r.t,
            eta_left: r.eta_left,
            eta_right: r.eta_right,
            force_left: r.force_left,
            force_right: r.force_right,
            moments: moments.get(&r.step).copied(),
        })
        .collect();
    let before: Vec<&Sample> = sph.iter().filter(|s| s.t >= from_t - SETTLED_WINDOW && s.t < from_t).collect();
    let settled = if before.is_empty() {
        let hyd = 0.5 * case.fluid.density * case.gravity * case.fluid.depth.powi(2);
        Settled { eta_left: 0.0, eta_right: 0.0, force_left: hyd, force_right: hyd }
    } else {
        let mean = |f: fn(&Sample) -> f64| before.iter().map(|s| f(s)).sum::<f64>() / before.len() as f64;
        Settled {
            eta_left: mean(|s| s.eta_left),
            eta_right: mean(|s| s.eta_right),
            force_left: mean(|s| s.force_left),
            force_right: mean(|s| s.force_right),
        }
    };
    let sph = peaks(&sph, from_t, &settled).ok_or_else(|| before_the_shaking(last.t, from_t))?;
    let (two_mass, linear) = models(case, last.step)?;
    let m = model(case);
    Ok(Design {
        from_t,
        settled,
        sph,
        two_mass,
        two_mass_model: ModelParameters {
            impulsive_mass: m.impulsive_mass(),
            convective_mass: m.convective_mass(),
            impulsive_height: m.impulsive_height(false),
            impulsive_height_with_floor: m.impulsive_height(true),
            convective_height: m.convective_height(false),
            convective_height_with_floor: m.convective_height(true),
            omega: m.omega,
            zeta: m.zeta,
        },
        linear,
    })
}

/// Why a run that ends at `end` has no design quantities: it ends before the shaking starts at
/// `from_t`; and the time.end that gives them (an output row at or after `from_t`).
fn before_the_shaking(end: f64, from_t: f64) -> String {
    format!(
        "the run's output ends at t = {} s, before the shaking starts at t = {} s (they are peaks over the shaking); a run with time.end ≥ {} s gives them",
        crate::numbers::short(end),
        crate::numbers::short(from_t),
        crate::compare::time_end_reaching(from_t)
    )
}

/// The two-mass model of the case's tank.
pub fn model(case: &Case) -> TwoMass {
    TwoMass::for_tank(case.fluid.density, case.gravity, case.fluid.depth, case.tank.width)
}

/// The two-mass model's and linear theory's peaks for the case's excitation over steps 0…`steps`.
pub fn models(case: &Case, steps: u64) -> Result<(Quantities, Quantities), String> {
    let forcing = Forcing::from_case(case).map_err(|e| e.to_string())?;
    let r = Resolved::of(case);
    let (dt, from_t) = (r.dt, r.excitation_start);
    let a: Vec<f64> = (0..=steps).map(|k| forcing.a_x(k as f64 * dt)).collect();
    let hyd = 0.5 * case.fluid.density * case.gravity * case.fluid.depth.powi(2);
    let still = Settled { eta_left: 0.0, eta_right: 0.0, force_left: hyd, force_right: hyd };
    let two: Vec<Sample> = model(case)
        .response(&a, dt)
        .iter()
        .enumerate()
        .map(|(k, s)| {
            let moments = Some((s.moment_walls, s.moment_with_floor));
            sample(k as f64 * dt, (s.eta_left, s.eta_right), (s.force_left, s.force_right), moments)
        })
        .collect();
    let tank = LinearTank { modes: LINEAR_MODES, ..LinearTank::strip(case) };
    let lin: Vec<Sample> = tank
        .response(&a, dt)
        .iter()
        .enumerate()
        .map(|(k, s)| sample(k as f64 * dt, (s.eta_left, s.eta_right), (s.force_left, s.force_right), None))
        .collect();
    let none = || before_the_shaking(steps as f64 * dt, from_t);
    Ok((peaks(&two, from_t, &still).ok_or_else(none)?, peaks(&lin, from_t, &still).ok_or_else(none)?))
}

/// Wall probes (from the floor up) whose mean pressure stands for the pressure at the foot of a
/// wall: the dynamic pressure's vertical derivative vanishes at the floor, so the mean of the
/// lowest three is the floor value to second order, with less noise than one probe.
pub const FOOT_PROBES: usize = 3;

/// Per output step, the overturning moments (walls only, walls + floor) from the wall pressures:
/// M_w = dx Σ y (p_right − p_left) and the floor's (p_right,foot − p_left,foot) l²/3, the moment of
/// a floor pressure linear between the pressures at the foot of the two walls.
fn wall_moments(path: &Path, case: &Case) -> Result<BTreeMap<u64, (f64, f64)>, String> {
    let rows: Vec<PressureRow> = crate::run_files::read_csv(path)?;
    let dx = case.particles.spacing;
    let l = 0.5 * case.tank.width;
    // step → (Σ y p right − Σ y p left, (y, p) of the left wall's probes, of the right wall's)
    type Acc = (f64, Vec<(f64, f64)>, Vec<(f64, f64)>);
    let mut acc: BTreeMap<u64, Acc> = BTreeMap::new();
    for r in &rows {
        let e = acc.entry(r.step).or_insert((0.0, vec![], vec![]));
        let (sign, probes) = match r.wall.as_str() {
            "left" => (-1.0, &mut e.1),
            "right" => (1.0, &mut e.2),
            other => return Err(format!("{}: unknown wall {other:?}", path.display())),
        };
        e.0 += sign * r.y * r.p;
        probes.push((r.y, r.p));
    }
    let foot = |probes: &mut Vec<(f64, f64)>| {
        probes.sort_by(|a, b| a.0.total_cmp(&b.0));
        let n = probes.len().clamp(1, FOOT_PROBES);
        probes.iter().take(n).map(|p| p.1).sum::<f64>() / n as f64
    };
    Ok(acc
        .into_iter()
        .map(|(step, (m, mut left, mut right))| {
            let walls = m * dx;
            (step, (walls, walls + (foot(&mut right) - foot(&mut left)) * l * l / 3.0))
        })
        .collect())
}

/// The peaks of the samples at t ≥ from_t; None when there is none.
fn peaks(samples: &[Sample], from_t: f64, settled: &Settled) -> Option<Quantities> {
    let s: Vec<&Sample> = samples.iter().filter(|s| s.t >= from_t).collect();
    s.first()?;
    let max = |f: &dyn Fn(&Sample) -> f64| {
        s.iter().fold(Peak { value: f64::NEG_INFINITY, t: 0.0 }, |p, x| {
            if f(x) > p.value { Peak { value: f(x), t: x.t } } else { p }
        })
    };
    let max_abs = |f: &dyn Fn(&Sample) -> f64| {
        s.iter().fold(Peak { value: 0.0, t: s[0].t }, |p, x| {
            if f(x).abs() > p.value.abs() { Peak { value: f(x), t: x.t } } else { p }
        })
    };
    let moment = |k: usize| {
        s.iter()
            .all(|x| x.moments.is_some())
            .then(|| max_abs(&|x| x.moments.map_or(0.0, |m| if k == 0 { m.0 } else { m.1 })))
    };
    Some(Quantities {
        wave_height_left: max(&|x| x.eta_left - settled.eta_left),
        wave_height_right: max(&|x| x.eta_right - settled.eta_right),
        force_left: max(&|x| x.force_left),
        force_right: max(&|x| x.force_right),
        dynamic_force_left: max_abs(&|x| x.force_left - settled.force_left),
        dynamic_force_right: max_abs(&|x| x.force_right - settled.force_right),
        base_shear: max_abs(&|x| x.force_right - x.force_left),
        moment_walls: moment(0),
        moment_with_floor: moment(1),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample(t: f64, el: f64, er: f64, fl: f64, fr: f64) -> Sample {
        Sample {
            t,
            eta_left: el,
            eta_right: er,
            force_left: fl,
            force_right: fr,
            moments: Some((fr - fl, 2.0 * (fr - fl))),
        }
    }

    /// Peaks are measured from the settled state, only after the start, with their times and signs.
    #[test]
    fn peaks_by_hand() {
        let st = Settled { eta_left: -0.01, eta_right: -0.01, force_left: 1200.0, force_right: 1200.0 };
        let s = [
            sample(0.5, 0.5, 0.5, 9000.0, 9000.0), // before the start: ignored
            sample(1.0, 0.02, -0.03, 1150.0, 1260.0),
            sample(1.1, -0.04, 0.05, 1300.0, 1100.0),
        ];
        let q = peaks(&s, 1.0, &st).unwrap();
        assert_eq!(q.wave_height_left, Peak { value: 0.02 + 0.01, t: 1.0 });
        assert_eq!(q.wave_height_right, Peak { value: 0.05 + 0.01, t: 1.1 });
        assert_eq!(q.force_left, Peak { value: 1300.0, t: 1.1 });
        assert_eq!(q.dynamic_force_right, Peak { value: -100.0, t: 1.1 });
        assert_eq!(q.base_shear, Peak { value: -200.0, t: 1.1 });
        assert_eq!(q.moment_with_floor, Some(Peak { value: -400.0, t: 1.1 }));
        assert!(peaks(&s, 2.0, &st).is_none());
    }

    /// The moments of a hand-made pressure file: the hydrostatic state gives none; a tilted
    /// (linear in x) pressure p = ρ g (H − y) + ρ a x gives the walls' ρ a l H² and the floor's
    /// (2ρ a l) l²/3, the exact moments of that field (the floor term is exact for it).
    #[test]
    fn moments_of_a_tilted_hydrostatic_field() {
        let dir = crate::tempdir::tempdir().unwrap();
        let case = sloshsph_case::Case::from_text("paper", include_str!("../../cases/ono2007-sloshing.toml"), &[])
            .unwrap()
            .case;
        let (rho, g, h, l, dx, a) = (1000.0, 9.8, 0.5, 0.5, 0.02, 0.3);
        let mut text = String::from("step,t,wall,y,p,p_housner\n");
        for step in [0u64, 10] {
            let tilt = if step == 0 { 0.0 } else { a };
            for (wall, x) in [("left", -l), ("right", l)] {
                for k in 0..25 {
                    let y = (k as f64 + 0.5) * dx;
                    let p = rho * g * (h - y) + rho * tilt * x;
                    text += &format!("{step},{},{wall},{y},{p},0\n", step as f64 * 1e-3);
                }
            }
        }
        std::fs::write(dir.path().join("wall_pressure.csv"), text).unwrap();
        let m = wall_moments(&dir.path().join("wall_pressure.csv"), &case).unwrap();
        assert!(m[&0].0.abs() < 1e-9 && m[&0].1.abs() < 1e-9);
        // Σ y dx over 25 midpoints = H²/2 exactly; the wall part is 2 ρ a l Σ y dx.
        let walls = 2.0 * rho * a * l * h * h / 2.0;
        let floor = 2.0 * rho * a * l * l * l / 3.0;
        assert!((m[&10].0 - walls).abs() < 1e-9 * walls, "{:?}", m[&10]);
        assert!((m[&10].1 - walls - floor).abs() < 1e-9 * walls);
    }
}
