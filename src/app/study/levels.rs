//! The levels of a spacing study: the case at dx/k for each factor k, loaded as a plain run of
//! the case with the same `--set` values would be (`LoadedCase::with_overrides`), so that every
//! level's h, dt, step counts and output steps are resolved from its own case. The refinement
//! keeps h/dx (`scheme.h_over_dx` is not touched), scales a fixed `time.dt` by 1/k (a `"cfl"`
//! step is resolved afresh at each level), keeps the output intervals in time (they are given
//! in seconds) and scales what is counted in steps — the probes' time window and the
//! checkpoint interval — by k, so that each spans the same time at every level.

use sloshsph_case::{Case, LoadedCase, TimeStep};

/// The keys the refinement sets; a `--set` of one of them is replaced by the level's value.
const REFINED_KEYS: [&str; 4] = ["particles.spacing", "time.dt", "output.time_window", "output.checkpoint_every"];

/// Checks `--factors`: positive, each given once, increasing (the levels go from coarse to fine).
pub fn check_factors(factors: &[u32]) -> Result<(), String> {
    if factors.is_empty() {
        return Err("--factors must name at least one factor, e.g. 1,2,4".into());
    }
    if let Some(k) = factors.iter().find(|k| **k == 0) {
        return Err(format!(
            "--factors: factor {k} is not allowed: each factor is a positive integer k (spacing dx/k)"
        ));
    }
    if let Some(k) = factors.iter().enumerate().find_map(|(i, k)| factors[..i].contains(k).then_some(k)) {
        return Err(format!("--factors names {k} twice: each factor is one run, give each once"));
    }
    if let Some(w) = factors.windows(2).find(|w| w[1] < w[0]) {
        return Err(format!(
            "--factors: factor {} follows {}: give the factors increasing, from the coarsest level to the finest (e.g. 1,2,4)",
            w[1], w[0]
        ));
    }
    Ok(())
}

/// Whether `--set` value `o` sets one of the keys the refinement sets.
pub fn is_refined_key(o: &str) -> bool {
    REFINED_KEYS.contains(&o.split_once('=').map_or(o, |(k, _)| k).trim())
}

/// The `--set` values the refinement of `case` by k sets: the spacing dx/k, a fixed time step
/// dt/k, the time window and the checkpoint interval × k (those the case counts in steps).
pub fn refined(case: &Case, k: u32) -> Vec<String> {
    let kf = k as f64;
    let mut v = vec![format!("particles.spacing={}", case.particles.spacing / kf)];
    if let TimeStep::Fixed(dt) = case.time.dt {
        v.push(format!("time.dt={}", dt / kf));
    }
    if case.output.time_window > 0 {
        v.push(format!("output.time_window={}", case.output.time_window as u64 * k as u64));
    }
    if case.output.checkpoint_every > 0 {
        v.push(format!("output.checkpoint_every={}", case.output.checkpoint_every.saturating_mul(k as u64)));
    }
    v
}

/// The `--set` values of level k: the base's own, less those the refinement sets, then the
/// refined ones (`refined`).
pub fn overrides(base: &LoadedCase, k: u32) -> Vec<String> {
    let kept = base.overrides.iter().filter(|o| !is_refined_key(o)).cloned();
    kept.chain(refined(&base.case, k)).collect()
}

/// The case of level k, validated as a plain run with its overrides is; an error names the
/// factor and the field.
pub fn level(base: &LoadedCase, k: u32) -> Result<LoadedCase, String> {
    let dx = base.case.particles.spacing / k as f64;
    base.with_overrides(&overrides(base, k)).map_err(|e| format!("--factors: factor {k} (dx/{k} = {dx} m): {e}"))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn paper(overrides: &[&str]) -> LoadedCase {
        let o: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
        Case::from_text("paper", include_str!("../../../cases/ono2007-sloshing.toml"), &o).unwrap()
    }

    #[test]
    fn factors_increase_and_are_given_once() {
        assert!(check_factors(&[1, 2, 4]).is_ok());
        assert!(check_factors(&[2, 3]).is_ok());
        assert!(check_factors(&[1, 1]).unwrap_err().contains("names 1 twice"));
        assert!(check_factors(&[4, 2, 1]).unwrap_err().contains("factor 2 follows 4"));
        assert!(check_factors(&[0, 1]).unwrap_err().contains("factor 0"));
        assert!(check_factors(&[]).is_err());
    }

    /// Level k of the paper's case is the plain case with dx/k, dt/k and the time window ×k:
    /// h/dx is kept, the output interval in time too, and a base override of a refined key is
    /// replaced, not given twice.
    #[test]
    fn a_level_is_the_case_at_dx_over_k_resolved_afresh() {
        let base = paper(&["time.end=0.5", "particles.spacing=0.05"]);
        let l = level(&base, 4).unwrap();
        let (c, r) = (&l.case, l.resolved());
        assert_eq!(c.particles.spacing, 0.0125);
        assert_eq!(r.h.to_bits(), (1.3 * 0.0125f64).to_bits());
        assert_eq!(r.dt, 2.5e-4);
        assert_eq!(c.output.time_window, 80);
        assert_eq!(r.output_every, 40);
        assert_eq!(r.steps, 2000);
        assert_eq!(
            l.overrides,
            ["time.end=0.5", "particles.spacing=0.0125", "time.dt=0.00025", "output.time_window=80"]
        );
        let plain = paper(&["time.end=0.5", "particles.spacing=0.0125", "time.dt=0.00025", "output.time_window=80"]);
        assert_eq!(l.resolved(), plain.resolved());
    }

    /// A level the case's limits refuse is refused naming the factor and the field.
    #[test]
    fn an_invalid_level_names_its_factor() {
        let e = level(&paper(&[]), 1000).unwrap_err();
        assert!(e.contains("factor 1000") && e.contains("particles.spacing"), "{e}");
    }
}
