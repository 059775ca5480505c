//! The discretisation error of a quantity from its values at three or more spacings: the
//! observed order of convergence, the Richardson-extrapolated value and Roache's grid convergence
//! index (GCI), by the procedure of Celik et al. (2008, J. Fluids Eng. 130, 078001), which admits
//! refinement ratios that differ between the levels. docs/outputs.md, "Spacing study", states the
//! rules; in brief:
//!
//! - with the three finest levels h₁ < h₂ < h₃ (values φ₁, φ₂, φ₃; ε₂₁ = φ₂ − φ₁, ε₃₂ = φ₃ − φ₂)
//!   the convergence is monotone when 0 < ε₂₁/ε₃₂ < 1;
//! - monotone with an observed order p in [`ORDER_RANGE`]: Fs = 1.25, GCI = Fs |ε₂₁| / (r₂₁ᵖ − 1),
//!   the extrapolated value (r₂₁ᵖ φ₁ − φ₂) / (r₂₁ᵖ − 1);
//! - otherwise (oscillating, diverging, an order outside the range, or two levels only) the
//!   conservative form: Fs = 3 with the order taken as 1, on the larger of the two finer pairs'
//!   error estimates, GCI = 3 max(|ε₂₁| / (r₂₁ − 1), |ε₃₂| / (r₃₂ − 1)) (two levels:
//!   3 |ε₂₁| / (r₂₁ − 1)), and no extrapolated value. An order above the range is no better: the
//!   levels are then not in the asymptotic range, and a small ε₂₁ is a coincidence.

use serde::{Deserialize, Serialize};

/// The orders of convergence the standard GCI is trusted for; outside it the conservative form.
pub const ORDER_RANGE: [f64; 2] = [0.5, 4.0];
/// Roache's safety factor with three or more levels that converge monotonically.
pub const FS_THREE_LEVELS: f64 = 1.25;
/// The safety factor of the conservative form (two levels, or levels that do not converge
/// monotonically at an order in `ORDER_RANGE`).
pub const FS_CONSERVATIVE: f64 = 3.0;

/// How the levels behave.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Convergence {
    /// Monotone, with an observed order in `ORDER_RANGE`: the standard GCI.
    Monotone,
    /// Monotone, but at an order outside `ORDER_RANGE`.
    OrderOutOfRange,
    /// The differences change sign.
    Oscillating,
    /// The differences do not shrink.
    Diverging,
    /// Only two levels: no order is observed.
    TwoLevels,
    /// The three values are equal.
    Unchanged,
}

impl Convergence {
    /// What a table says about the estimate (empty for the standard case).
    pub fn note(self) -> &'static str {
        match self {
            Convergence::Monotone | Convergence::Unchanged => "",
            Convergence::OrderOutOfRange => "order outside [0.5, 4]: conservative GCI",
            Convergence::Oscillating => "not monotone (oscillating): conservative GCI",
            Convergence::Diverging => "not converging: conservative GCI",
            Convergence::TwoLevels => "two levels: conservative GCI",
        }
    }
}

/// The error estimate of one quantity at the finest level.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Estimate {
    /// The value at the finest level.
    pub value: f64,
    /// The grid convergence index, in the quantity's unit: the band value ± gci.
    pub gci: f64,
    /// The safety factor it was computed with.
    pub safety: f64,
    /// The observed order of convergence (None with two levels or without monotone convergence).
    pub order: Option<f64>,
    /// The Richardson-extrapolated value (only with the standard GCI).
    pub extrapolated: Option<f64>,
    pub convergence: Convergence,
}

/// The estimate from `(spacing, value)` at two or more levels, in any order (the three finest
/// are used); None with fewer than two levels, repeated spacings or a value that is not finite.
pub fn estimate(levels: &[(f64, f64)]) -> Option<Estimate> {
    let mut l: Vec<(f64, f64)> = levels.to_vec();
    if l.len() < 2 || l.iter().any(|(h, v)| !(h.is_finite() && *h > 0.0 && v.is_finite())) {
        return None;
    }
    l.sort_by(|a, b| a.0.total_cmp(&b.0));
    if l.windows(2).any(|w| w[0].0 >= w[1].0) {
        return None;
    }
    let (h1, f1) = l[0];
    let (h2, f2) = l[1];
    let r21 = h2 / h1;
    let e21 = f2 - f1;
    // The first-order error estimate of the finest level, or the larger of the two finer pairs'.
    let conservative = |convergence: Convergence, first_order: f64| Estimate {
        value: f1,
        gci: FS_CONSERVATIVE * first_order,
        safety: FS_CONSERVATIVE,
        order: None,
        extrapolated: None,
        convergence,
    };
    let Some(&(h3, f3)) = l.get(2) else {
        return Some(conservative(Convergence::TwoLevels, e21.abs() / (r21 - 1.0)));
    };
    let (r32, e32) = (h3 / h2, f3 - f2);
    let largest = (e21.abs() / (r21 - 1.0)).max(e32.abs() / (r32 - 1.0));
    if e21 == 0.0 && e32 == 0.0 {
        return Some(Estimate {
            value: f1,
            gci: 0.0,
            safety: FS_THREE_LEVELS,
            order: None,
            extrapolated: Some(f1),
            convergence: Convergence::Unchanged,
        });
    }
    let ratio = e21 / e32;
    if ratio < 0.0 {
        return Some(conservative(Convergence::Oscillating, largest));
    }
    if ratio >= 1.0 {
        return Some(conservative(Convergence::Diverging, largest));
    }
    let p = match observed_order(r21, r32, e21, e32) {
        Some(p) if (ORDER_RANGE[0]..=ORDER_RANGE[1]).contains(&p) => p,
        Some(p) => return Some(Estimate { order: Some(p), ..conservative(Convergence::OrderOutOfRange, largest) }),
        None => return Some(conservative(Convergence::OrderOutOfRange, largest)),
    };
    let rp = r21.powf(p);
    Some(Estimate {
        value: f1,
        gci: FS_THREE_LEVELS * e21.abs() / (rp - 1.0),
        safety: FS_THREE_LEVELS,
        order: Some(p),
        extrapolated: Some((rp * f1 - f2) / (rp - 1.0)),
        convergence: Convergence::Monotone,
    })
}

/// The observed order of monotone convergence: p = |ln|ε₃₂/ε₂₁| + q(p)| / ln r₂₁ with
/// q(p) = ln((r₂₁ᵖ − 1)/(r₃₂ᵖ − 1)), by fixed-point iteration (q = 0 for equal ratios); None
/// when the iteration does not settle.
fn observed_order(r21: f64, r32: f64, e21: f64, e32: f64) -> Option<f64> {
    let base = (e32 / e21).abs().ln();
    let mut p = (base / r21.ln()).abs();
    for _ in 0..200 {
        let q = ((r21.powf(p) - 1.0) / (r32.powf(p) - 1.0)).ln();
        let next = ((base + q) / r21.ln()).abs();
        if !next.is_finite() {
            return None;
        }
        if (next - p).abs() <= 1e-12 * next.max(1.0) {
            return Some(next);
        }
        p = next;
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    /// φ(h) = φ₀ + C hᵖ, the values of a scheme of order p exactly.
    fn manufactured(phi0: f64, c: f64, p: f64, hs: &[f64]) -> Vec<(f64, f64)> {
        hs.iter().map(|&h| (h, phi0 + c * h.powf(p))).collect()
    }

    /// A second-order sequence halved twice: the order is 2, the extrapolation is φ₀, and the
    /// GCI is 1.25 times the finest level's true error (whose estimate ε₂₁/(r^p − 1) is exact here).
    #[test]
    fn a_manufactured_second_order_sequence() {
        let e = estimate(&manufactured(1.0, 0.3, 2.0, &[0.04, 0.02, 0.01])).unwrap();
        assert_eq!(e.convergence, Convergence::Monotone);
        assert!((e.order.unwrap() - 2.0).abs() < 1e-9, "{e:?}");
        assert!((e.extrapolated.unwrap() - 1.0).abs() < 1e-12, "{e:?}");
        let true_error = 0.3 * 0.01f64.powi(2);
        assert!((e.gci - 1.25 * true_error).abs() < 1e-12, "{e:?}");
        assert_eq!(e.value, 1.0 + true_error);
    }

    /// Unequal ratios (h = 0.03, 0.02, 0.01: r₂₁ = 2, r₃₂ = 1.5) and order 1.5: the iteration
    /// finds the order; the levels may come in any order.
    #[test]
    fn unequal_ratios_and_a_fractional_order() {
        let mut l = manufactured(-2.0, 5.0, 1.5, &[0.01, 0.02, 0.03]);
        l.reverse();
        let e = estimate(&l).unwrap();
        assert!((e.order.unwrap() - 1.5).abs() < 1e-9, "{e:?}");
        assert!((e.extrapolated.unwrap() + 2.0).abs() < 1e-9, "{e:?}");
    }

    /// Only the three finest levels count: a wild coarsest level changes nothing.
    #[test]
    fn the_three_finest_levels_are_used() {
        let mut l = manufactured(1.0, 0.3, 2.0, &[0.04, 0.02, 0.01]);
        let three = estimate(&l).unwrap();
        l.push((0.08, 1e6));
        assert_eq!(estimate(&l).unwrap(), three);
    }

    /// Oscillating, diverging, too fast and two-level sequences are flagged and get the
    /// conservative band 3 max(|ε₂₁|/(r₂₁ − 1), |ε₃₂|/(r₃₂ − 1)), with no extrapolation.
    #[test]
    fn what_does_not_converge_monotonically_is_flagged_and_bounded_conservatively() {
        let osc = estimate(&[(0.04, 1.0), (0.02, 1.2), (0.01, 1.1)]).unwrap();
        assert_eq!(osc.convergence, Convergence::Oscillating);
        assert!((osc.gci - 3.0 * 0.2).abs() < 1e-12 && osc.extrapolated.is_none(), "{osc:?}");
        let div = estimate(&[(0.04, 1.0), (0.02, 1.1), (0.01, 1.3)]).unwrap();
        assert_eq!(div.convergence, Convergence::Diverging);
        assert!((div.gci - 3.0 * 0.2).abs() < 1e-12, "{div:?}");
        // ε shrinking 64-fold per halving: order 6, outside [0.5, 4].
        let fast = estimate(&manufactured(1.0, 1.0, 6.0, &[0.4, 0.2, 0.1])).unwrap();
        assert_eq!(fast.convergence, Convergence::OrderOutOfRange);
        assert!((fast.order.unwrap() - 6.0).abs() < 1e-9 && fast.extrapolated.is_none(), "{fast:?}");
        // Not in the asymptotic range: the coarser pair's difference bounds it.
        assert!((fast.gci - 3.0 * (0.4f64.powi(6) - 0.2f64.powi(6))).abs() < 1e-12, "{fast:?}");
        // Unequal ratios (r₂₁ = 4/3, r₃₂ = 1.5): each pair's difference over its own ratio − 1.
        let uneven = estimate(&[(0.03, 0.95), (0.02, 1.05), (0.015, 1.0)]).unwrap();
        assert_eq!(uneven.convergence, Convergence::Oscillating);
        assert!((uneven.gci - 3.0 * (0.1f64 / 0.5).max(0.05 / (1.0 / 3.0))).abs() < 1e-9, "{uneven:?}");
        let two = estimate(&[(0.02, 1.0), (0.01, 1.1)]).unwrap();
        assert_eq!(two.convergence, Convergence::TwoLevels);
        assert!((two.gci - 0.3).abs() < 1e-12 && two.value == 1.1, "{two:?}");
        assert!(estimate(&[(0.02, 1.0)]).is_none());
        assert!(estimate(&[(0.02, 1.0), (0.01, f64::NAN)]).is_none());
        let same = estimate(&[(0.04, 2.0), (0.02, 2.0), (0.01, 2.0)]).unwrap();
        assert_eq!((same.convergence, same.gci), (Convergence::Unchanged, 0.0));
    }
}
