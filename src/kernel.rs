//! The smoothing kernels: the Monaghan–Lattanzio cubic spline of the paper's scheme and the
//! Wendland C2 kernel of the δ-SPH scheme (docs/design.md), each chosen by its scheme.
//!
//! Both have support radius 2h; the normalisations come from `dim` (2-D: cubic σ = 10 / (7 π h²),
//! Wendland σ = 7 / (4 π h²)). The gradient is returned as
//! (dW/dr) / r so that ∇ᵢWᵢⱼ = grad_w_over_r · (xᵢ − xⱼ); the factor is finite at r = 0, so
//! neighbour loops need no special case for the self term (its x_ij is zero).
//!
//! The arithmetic here is mirrored operation for operation by `passes/kernel.wgsl` (cubic) and
//! `passes/wendland.wgsl`.

use crate::params::SimParams;

/// What a neighbour walk evaluates per pair: W(r) and (dW/dr)/r, from the constants a scheme
/// put in `SimParams` (h, 1/h, σ, σ/h², (2h)²).
pub trait Kernel: Copy + Send + Sync {
    fn from_params(p: &SimParams) -> Self;
    fn w(&self, r: f32) -> f32;
    /// (dW/dr) / r, finite at r = 0.
    fn grad_w_over_r(&self, r: f32) -> f32;
}

/// Which kernel a scheme uses (`SimParams::kernel`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum KernelKind {
    CubicSpline = 0,
    Wendland = 1,
}

impl KernelKind {
    /// The constants of this kernel for smoothing length h, as the shaders see them.
    pub fn constants(self, h: f32) -> CubicSpline {
        match self {
            KernelKind::CubicSpline => CubicSpline::new(h),
            KernelKind::Wendland => Wendland::new(h).0,
        }
    }
}

/// Wendland C2: W = σ (1 − q/2)⁴ (2q + 1) for q = r/h < 2, (dW/dr)/r = −5 σ/h² (1 − q/2)³.
/// The same five constants as the cubic spline, with the Wendland σ.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Wendland(pub CubicSpline);

impl Wendland {
    pub fn new(h: f32) -> Self {
        let hd = h as f64;
        let sigma = crate::dim::wendland_sigma(hd);
        Wendland(CubicSpline {
            h,
            inv_h: (1.0 / hd) as f32,
            sigma: sigma as f32,
            grad_sigma: (sigma / (hd * hd)) as f32,
            support2: (4.0 * hd * hd) as f32,
        })
    }
}

impl Kernel for Wendland {
    fn from_params(p: &SimParams) -> Self {
        Wendland(p.kernel())
    }

    #[inline(always)]
    fn w(&self, r: f32) -> f32 {
        let q = r * self.0.inv_h;
        if q < 2.0 {
            let t = 1.0 - 0.5 * q;
            let t2 = t * t;
            self.0.sigma * (t2 * t2 * (2.0 * q + 1.0))
        } else {
            0.0
        }
    }

    #[inline(always)]
    fn grad_w_over_r(&self, r: f32) -> f32 {
        let q = r * self.0.inv_h;
        if q < 2.0 {
            let t = 1.0 - 0.5 * q;
            -5.0 * self.0.grad_sigma * (t * t * t)
        } else {
            0.0
        }
    }
}

impl Kernel for CubicSpline {
    fn from_params(p: &SimParams) -> Self {
        p.kernel()
    }

    #[inline(always)]
    fn w(&self, r: f32) -> f32 {
        CubicSpline::w(self, r)
    }

    #[inline(always)]
    fn grad_w_over_r(&self, r: f32) -> f32 {
        CubicSpline::grad_w_over_r(self, r)
    }
}

/// Kernel constants derived once from h (kept in `f32`, as the shaders see them).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CubicSpline {
    pub h: f32,
    pub inv_h: f32,
    /// σ = 10 / (7 π h²)
    pub sigma: f32,
    /// σ / h², the prefactor of (dW/dr)/r
    pub grad_sigma: f32,
    /// (2h)²
    pub support2: f32,
}

impl CubicSpline {
    pub fn new(h: f32) -> Self {
        let hd = h as f64;
        let sigma = crate::dim::cubic_spline_sigma(hd);
        CubicSpline {
            h,
            inv_h: (1.0 / hd) as f32,
            sigma: sigma as f32,
            grad_sigma: (sigma / (hd * hd)) as f32,
            support2: (4.0 * hd * hd) as f32,
        }
    }

    /// Support radius 2h.
    pub fn support(&self) -> f32 {
        2.0 * self.h
    }

    /// W(r).
    #[inline(always)]
    pub fn w(&self, r: f32) -> f32 {
        let q = r * self.inv_h;
        if q < 1.0 {
            self.sigma * (1.0 - q * q * (1.5 - 0.75 * q))
        } else if q < 2.0 {
            let t = 2.0 - q;
            self.sigma * (0.25 * t * t * t)
        } else {
            0.0
        }
    }

    /// (dW/dr) / r, finite at r = 0.
    #[inline(always)]
    pub fn grad_w_over_r(&self, r: f32) -> f32 {
        let q = r * self.inv_h;
        if q < 1.0 {
            self.grad_sigma * (2.25 * q - 3.0)
        } else if q < 2.0 {
            let t = 2.0 - q;
            -self.grad_sigma * (0.75 * t * t / q)
        } else {
            0.0
        }
    }

    /// dW/dr (for tests and diagnostics).
    pub fn dw_dr(&self, r: f32) -> f32 {
        self.grad_w_over_r(r) * r
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Σ dx² W over a square lattice is 1 within 1e-3 for h = 1.3 dx (the paper's) and 2.6 dx
    /// (the sensitivity case). (At 1.5 dx the lattice sum is 1.0034: a property of the kernel on
    /// a square lattice, not of the code.)
    #[test]
    fn normalised_on_a_lattice() {
        for &ratio in &[1.2f32, 1.3, 2.6] {
            let dx = 0.02f32;
            let k = CubicSpline::new(ratio * dx);
            let mut sum = 0.0f64;
            for i in -10..=10 {
                for j in -10..=10 {
                    let r = ((i * i + j * j) as f32).sqrt() * dx;
                    sum += (dx * dx * k.w(r)) as f64;
                }
            }
            assert!((sum - 1.0).abs() < 1e-3, "h = {ratio} dx: sum = {sum}");
        }
    }

    /// ∫ W dA = 1 by fine quadrature (independent of lattice effects).
    #[test]
    fn normalised_by_quadrature() {
        let k = CubicSpline::new(0.026);
        let n = 20_000;
        let rmax = 2.0 * 0.026f64;
        let dr = rmax / n as f64;
        let mut sum = 0.0;
        for i in 0..n {
            let r = (i as f64 + 0.5) * dr;
            sum += 2.0 * std::f64::consts::PI * r * k.w(r as f32) as f64 * dr;
        }
        assert!((sum - 1.0).abs() < 1e-5, "∫W = {sum}");
    }

    #[test]
    fn zero_beyond_support_and_continuous() {
        let k = CubicSpline::new(0.026);
        assert!(k.w(0.052) < 1e-12 * k.sigma);
        assert_eq!(k.w(0.0521), 0.0);
        assert_eq!(k.w(0.06), 0.0);
        assert_eq!(k.grad_w_over_r(0.0521), 0.0);
        assert_eq!(k.grad_w_over_r(1.0), 0.0);
        // Continuity at q = 1 of W and dW/dr.
        let a = k.w(0.026 * (1.0 - 1e-6));
        let b = k.w(0.026 * (1.0 + 1e-6));
        assert!((a - b).abs() < 1e-3 * a);
        let a = k.dw_dr(0.026 * (1.0 - 1e-6));
        let b = k.dw_dr(0.026 * (1.0 + 1e-6));
        assert!((a - b).abs() < 1e-3 * a.abs());
    }

    /// ∇ᵢWᵢⱼ = −∇ⱼWⱼᵢ exactly, and dW/dr matches a finite difference of W.
    #[test]
    fn gradient_antisymmetric_and_consistent() {
        let k = CubicSpline::new(0.026);
        let pts = [(0.0f32, 0.0f32), (0.011, -0.007), (0.03, 0.012), (-0.02, 0.035)];
        for &(xi, yi) in &pts {
            for &(xj, yj) in &pts {
                let (dxij, dyij) = (xi - xj, yi - yj);
                let (dxji, dyji) = (xj - xi, yj - yi);
                let rij = (dxij * dxij + dyij * dyij).sqrt();
                let rji = (dxji * dxji + dyji * dyji).sqrt();
                let gi = (k.grad_w_over_r(rij) * dxij, k.grad_w_over_r(rij) * dyij);
                let gj = (k.grad_w_over_r(rji) * dxji, k.grad_w_over_r(rji) * dyji);
                assert_eq!(gi.0, -gj.0);
                assert_eq!(gi.1, -gj.1);
            }
        }
        for i in 1..100 {
            let r = 0.052 * i as f64 / 100.0;
            let e = 1e-6;
            let fd = (k.w((r + e) as f32) as f64 - k.w((r - e) as f32) as f64) / (2.0 * e);
            let an = k.dw_dr(r as f32) as f64;
            assert!((fd - an).abs() < 2e-2 * k.sigma as f64 / 0.026, "r={r}: {fd} vs {an}");
        }
    }

    /// Wendland C2: ∫ W dA = 1 by fine quadrature; the square-lattice sum Σ dx² W within 0.6 %
    /// at h = 1.5 dx (the δ-SPH default; measured 1.0051, a property of the kernel on a square
    /// lattice); W and (dW/dr)/r vanish at the support 2h; and (dW/dr)/r · r matches a finite
    /// difference of W.
    #[test]
    fn wendland_normalised_compact_and_consistent() {
        let h = 0.03f32;
        let k = Wendland::new(h);
        let n = 20_000;
        let rmax = 2.0 * h as f64;
        let dr = rmax / n as f64;
        let area: f64 = (0..n)
            .map(|i| {
                let r = (i as f64 + 0.5) * dr;
                2.0 * std::f64::consts::PI * r * Kernel::w(&k, r as f32) as f64 * dr
            })
            .sum();
        assert!((area - 1.0).abs() < 1e-5, "∫W = {area}");
        let dx = h / 1.5;
        let mut lattice = 0.0f64;
        for i in -6..=6 {
            for j in -6..=6 {
                let r = ((i * i + j * j) as f32).sqrt() * dx;
                lattice += (dx * dx * Kernel::w(&k, r)) as f64;
            }
        }
        assert!((lattice - 1.0).abs() < 6e-3, "lattice sum {lattice}");
        assert_eq!(Kernel::w(&k, 2.0 * h), 0.0);
        assert_eq!(k.grad_w_over_r(2.0 * h), 0.0);
        for i in 1..100 {
            let r = rmax * i as f64 / 100.0;
            let e = 1e-6;
            let fd = (Kernel::w(&k, (r + e) as f32) as f64 - Kernel::w(&k, (r - e) as f32) as f64) / (2.0 * e);
            let an = k.grad_w_over_r(r as f32) as f64 * r;
            assert!((fd - an).abs() < 2e-2 * k.0.sigma as f64 / h as f64, "r={r}: {fd} vs {an}");
        }
    }
}
