//! Fits that read a sloshing record the way a laboratory reads a wave gauge: the first harmonic
//! of a signal over a window (least squares on a cos ωt + b sin ωt + c), the first harmonic per
//! forcing period, and the damping ratio and period of a free decay — from the decay of its
//! peak-to-peak heights and from the decay of its first harmonic period by period, which higher
//! modes and the crest–trough asymmetry of steep waves disturb less; and the mean period between
//! upward crossings of a record's mean.

/// The amplitude √(a² + b²) of the least-squares fit a cos ωt + b sin ωt + c to `pts`; None
/// with fewer than four points or a window too short to tell the terms apart.
pub fn first_harmonic(pts: &[(f64, f64)], omega: f64) -> Option<f64> {
    if pts.len() < 4 {
        return None;
    }
    let t0 = pts[0].0;
    let mut m = [[0.0f64; 3]; 3];
    let mut rhs = [0.0f64; 3];
    for &(t, y) in pts {
        let basis = [(omega * (t - t0)).cos(), (omega * (t - t0)).sin(), 1.0];
        for i in 0..3 {
            rhs[i] += basis[i] * y;
            for j in 0..3 {
                m[i][j] += basis[i] * basis[j];
            }
        }
    }
    let [a, b, _] = solve3(m, rhs)?;
    Some(a.hypot(b))
}

/// Solves the 3 × 3 system m x = r by Gaussian elimination with partial pivoting; None when m
/// is singular to working precision.
fn solve3(mut m: [[f64; 3]; 3], mut r: [f64; 3]) -> Option<[f64; 3]> {
    let scale = m.iter().flatten().fold(0.0f64, |s, v| s.max(v.abs()));
    for col in 0..3 {
        let pivot = (col..3).max_by(|&i, &j| m[i][col].abs().total_cmp(&m[j][col].abs()))?;
        if m[pivot][col].abs() <= 1e-12 * scale {
            return None;
        }
        m.swap(col, pivot);
        r.swap(col, pivot);
        let (pivot_row, pivot_r) = (m[col], r[col]);
        for (row, rr) in m.iter_mut().zip(r.iter_mut()).skip(col + 1) {
            let f = row[col] / pivot_row[col];
            for (v, pv) in row.iter_mut().zip(pivot_row).skip(col) {
                *v -= f * pv;
            }
            *rr -= f * pivot_r;
        }
    }
    let mut x = [0.0; 3];
    for row in (0..3).rev() {
        let s: f64 = (row + 1..3).map(|k| m[row][k] * x[k]).sum();
        x[row] = (r[row] - s) / m[row][row];
    }
    Some(x)
}

/// The first harmonic at ω of each whole window [t0 + kT, t0 + (k + 1)T) that `pts` (evenly
/// sampled) covers, T = 2π/ω: one amplitude a window, in order.
pub fn per_period(pts: &[(f64, f64)], omega: f64, t0: f64) -> Vec<f64> {
    let period = std::f64::consts::TAU / omega;
    // The samples end one sampling step before the window they cover does.
    let end = match pts {
        [.., a, b] => b.0 + (b.0 - a.0),
        _ => t0,
    };
    let count = ((end - t0) / period + 1e-9).floor().max(0.0) as usize;
    (0..count)
        .filter_map(|k| {
            let (a, b) = (t0 + k as f64 * period, t0 + (k + 1) as f64 * period);
            let window: Vec<(f64, f64)> = pts.iter().copied().filter(|p| p.0 >= a && p.0 < b).collect();
            first_harmonic(&window, omega)
        })
        .collect()
}

/// A free decay read off one signal.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FreeDecay {
    /// The window fitted, s.
    pub from: f64,
    pub to: f64,
    /// The mean period of the extrema (twice the mean time between a crest and the next trough).
    pub period: f64,
    /// The half-cycles whose peak-to-peak heights were fitted.
    pub half_cycles: usize,
    /// ζ from the slope of ln(peak-to-peak height) against time, over ω = 2π/period.
    pub zeta_peaks: f64,
    /// ζ from the slope of ln(first-harmonic amplitude) over the whole periods of the window.
    pub zeta_harmonic: Option<f64>,
}

/// The damping ratio and period of the free oscillation in `pts` (one sample per output row,
/// evenly spaced), whose period is near `period_guess`: None with fewer than four half-cycles.
pub fn free_decay(pts: &[(f64, f64)], period_guess: f64) -> Option<FreeDecay> {
    let ext = alternating_extrema(pts, 0.25 * period_guess);
    if ext.len() < 5 {
        return None;
    }
    let period = 2.0 * (ext[ext.len() - 1].0 - ext[0].0) / (ext.len() - 1) as f64;
    let omega = std::f64::consts::TAU / period;
    let heights: Vec<(f64, f64)> =
        ext.windows(2).map(|w| (0.5 * (w[0].0 + w[1].0), (w[0].1 - w[1].1).abs().ln())).collect();
    let zeta_peaks = -slope(&heights)? / omega;
    let (from, to) = (pts[0].0, pts[pts.len() - 1].0);
    let amps: Vec<(f64, f64)> = per_period(pts, omega, from)
        .iter()
        .enumerate()
        .filter(|(_, a)| **a > 0.0)
        .map(|(k, a)| (from + (k as f64 + 0.5) * period, a.ln()))
        .collect();
    let zeta_harmonic = (amps.len() >= 3).then(|| slope(&amps)).flatten().map(|s| -s / omega);
    Some(FreeDecay { from, to, period, half_cycles: heights.len(), zeta_peaks, zeta_harmonic })
}

/// The crests and troughs of `pts` (mean removed), each refined by the parabola through its
/// sample and the two beside it, alternating in sign and at least `gap` apart (of two crests in
/// a row the higher is kept: the ripple of a higher mode is not a half-cycle).
fn alternating_extrema(pts: &[(f64, f64)], gap: f64) -> Vec<(f64, f64)> {
    let mean = pts.iter().map(|p| p.1).sum::<f64>() / pts.len().max(1) as f64;
    let mut out: Vec<(f64, f64)> = Vec::new();
    for w in pts.windows(3) {
        let (a, b, c) = (w[0].1 - mean, w[1].1 - mean, w[2].1 - mean);
        if !((b > a && b >= c) || (b < a && b <= c)) {
            continue;
        }
        let den = a - 2.0 * b + c;
        let off = if den != 0.0 { 0.5 * (a - c) / den } else { 0.0 };
        let e = (w[1].0 + off * (w[2].0 - w[1].0), b - 0.25 * (a - c) * off);
        match out.last_mut() {
            Some(last) if (last.1 > 0.0) == (e.1 > 0.0) => {
                if e.1.abs() > last.1.abs() {
                    *last = e;
                }
            }
            Some(last) if e.0 - last.0 < gap => {}
            _ => out.push(e),
        }
    }
    out
}

/// The least-squares slope of y on t; None with fewer than two distinct times.
fn slope(pts: &[(f64, f64)]) -> Option<f64> {
    let n = pts.len() as f64;
    let (mt, my) = (pts.iter().map(|p| p.0).sum::<f64>() / n, pts.iter().map(|p| p.1).sum::<f64>() / n);
    let sxx: f64 = pts.iter().map(|p| (p.0 - mt).powi(2)).sum();
    let sxy: f64 = pts.iter().map(|p| (p.0 - mt) * (p.1 - my)).sum();
    (sxx > 0.0).then(|| sxy / sxx)
}

/// The mean period between upward crossings of the mean of `pts` (None with fewer than two).
pub fn mean_period(pts: &[(f64, f64)]) -> Option<f64> {
    let mean = pts.iter().map(|p| p.1).sum::<f64>() / pts.len().max(1) as f64;
    let ups: Vec<f64> = pts
        .windows(2)
        .filter(|w| w[0].1 < mean && w[1].1 >= mean)
        .map(|w| w[0].0 + (w[1].0 - w[0].0) * (mean - w[0].1) / (w[1].1 - w[0].1))
        .collect();
    (ups.len() >= 2).then(|| (ups[ups.len() - 1] - ups[0]) / (ups.len() - 1) as f64)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn decaying(zeta: f64, omega: f64, to: f64) -> Vec<(f64, f64)> {
        let wd = omega * (1.0 - zeta * zeta).sqrt();
        (0..=(to / 0.01) as usize)
            .map(|i| {
                let t = i as f64 * 0.01;
                (t, 0.05 * (-zeta * omega * t).exp() * (wd * t + 0.3).cos() + 0.002 * (3.0 * omega * t).sin() - 0.001)
            })
            .collect()
    }

    /// A pure sinusoid's amplitude, with an offset and a phase, to 1e-9.
    #[test]
    fn first_harmonic_of_a_sinusoid() {
        let pts: Vec<(f64, f64)> =
            (0..118).map(|i| (i as f64 * 0.01, 0.7 + 0.042 * (5.3 * i as f64 * 0.01 + 1.1).sin())).collect();
        let a = first_harmonic(&pts, 5.3).unwrap();
        assert!((a - 0.042).abs() < 1e-9, "{a}");
    }

    /// A decay of ζ = 0.5 % with a small third harmonic and an offset: both estimates within
    /// 0.02 % of ζ, the period within 0.2 % of 2π/ω_d.
    #[test]
    fn free_decay_reads_the_damping_ratio_and_period() {
        let (zeta, omega) = (0.005, 5.3138);
        let d = free_decay(&decaying(zeta, omega, 8.0), 1.18).unwrap();
        assert!((d.zeta_peaks - zeta).abs() < 2e-4, "{d:?}");
        assert!((d.zeta_harmonic.unwrap() - zeta).abs() < 2e-4, "{d:?}");
        let td = std::f64::consts::TAU / (omega * (1.0 - zeta * zeta).sqrt());
        assert!((d.period / td - 1.0).abs() < 2e-3, "{d:?}");
    }

    /// A still signal has no half-cycles to fit.
    #[test]
    fn no_decay_without_oscillation() {
        let pts: Vec<(f64, f64)> = (0..500).map(|i| (i as f64 * 0.01, 0.1)).collect();
        assert_eq!(free_decay(&pts, 1.18), None);
    }
}
