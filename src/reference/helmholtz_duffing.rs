//! Small-amplitude primary resonance of the Helmholtz-Duffing oscillator
//! u'' + 2ζu' + u + α₂u² + α₃u³ = P cos(Ωτ) by first-order harmonic balance with the
//! second-order effective cubic coefficient (multiple scales; Nayfeh & Mook 1979, *Nonlinear
//! Oscillations*, §4.1.5 and §4.2): with Ω = 1 + σ and A = a² (a the first-harmonic amplitude),
//!
//! ```text
//! f(A, σ) = (σ − κA)² + ζ² − P²/(4A) = 0,   κ = 3α₃/8 − 5α₂²/12,
//! ```
//!
//! the fold (jump) points are f = ∂f/∂A = 0: σ = κA + P²/(8κA²) with A a root of the quartic
//! P⁴/(64κ²) + ζ²A⁴ − P²A³/4 = 0 (two positive roots above the cusp, none below); the cusp is
//! f = f_A = f_AA = 0: |κ|A = 2ζ/√3, σ = sign(κ)√3 ζ, P² = 32ζ³/(3√3|κ|). Valid as ζ, P → 0
//! (a² = O(ζ) at the cusp), with relative errors O(a²).

use super::oscillator::helmholtz_duffing_coefficient;

/// The approximation for one oscillator.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HelmholtzDuffing {
    pub alpha2: f64,
    pub alpha3: f64,
    pub damping_ratio: f64,
}

/// A point (Ω, P, a) of the approximation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HdPoint {
    pub omega: f64,
    /// Forcing amplitude P (for Model I of the contact oscillator, P = F̂/n).
    pub forcing: f64,
    /// First-harmonic amplitude a.
    pub amplitude: f64,
}

impl HelmholtzDuffing {
    /// From the contact exponent n: α₂ = (n−1)/2, α₃ = (n−1)(n−2)/6 (thesis eq. 3.5).
    pub fn contact(n: f64, damping_ratio: f64) -> HelmholtzDuffing {
        HelmholtzDuffing { alpha2: (n - 1.0) / 2.0, alpha3: (n - 1.0) * (n - 2.0) / 6.0, damping_ratio }
    }

    pub fn kappa(&self) -> f64 {
        helmholtz_duffing_coefficient(self.alpha2, self.alpha3)
    }

    /// The cusp, or `None` for κ = 0 (no folds at this order) or ζ = 0 (cusp at P = 0).
    pub fn cusp(&self) -> Option<HdPoint> {
        let (k, z) = (self.kappa(), self.damping_ratio);
        if k == 0.0 || z <= 0.0 {
            return None;
        }
        let a2 = 2.0 * z / (3f64.sqrt() * k.abs());
        let p = (32.0 * z.powi(3) / (3.0 * 3f64.sqrt() * k.abs())).sqrt();
        Some(HdPoint { omega: 1.0 + k.signum() * 3f64.sqrt() * z, forcing: p, amplitude: a2.sqrt() })
    }

    /// The two fold points at forcing P (lower amplitude first), none below the cusp.
    pub fn folds(&self, p: f64) -> Vec<HdPoint> {
        let (k, z) = (self.kappa(), self.damping_ratio);
        if k == 0.0 || z <= 0.0 || p <= 0.0 {
            return vec![];
        }
        // q(A) = P²A³/4 − ζ²A⁴ − P⁴/(64κ²): maximal at A* = 3P²/(16ζ²), q(0) < 0, q(P²/(4ζ²)) < 0.
        let q = |a: f64| p * p * a.powi(3) / 4.0 - z * z * a.powi(4) - p.powi(4) / (64.0 * k * k);
        let top = 3.0 * p * p / (16.0 * z * z);
        if q(top) <= 0.0 {
            return vec![];
        }
        let root = |mut lo: f64, mut hi: f64| {
            let rising = q(hi) > q(lo);
            for _ in 0..200 {
                let mid = 0.5 * (lo + hi);
                if (q(mid) > 0.0) == rising {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            0.5 * (lo + hi)
        };
        [root(0.0, top), root(top, p * p / (4.0 * z * z))]
            .iter()
            .map(|&a| HdPoint { omega: 1.0 + k * a + p * p / (8.0 * k * a * a), forcing: p, amplitude: a.sqrt() })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn folds_solve_f_and_fa_and_merge_at_the_cusp() {
        let hd = HelmholtzDuffing::contact(1.5372, 0.01);
        let c = hd.cusp().unwrap();
        let (k, z) = (hd.kappa(), hd.damping_ratio);
        for p in [1.2 * c.forcing, 3.0 * c.forcing] {
            let folds = hd.folds(p);
            assert_eq!(folds.len(), 2);
            for f in folds {
                let (a, s) = (f.amplitude * f.amplitude, f.omega - 1.0);
                let fv = (s - k * a).powi(2) + z * z - p * p / (4.0 * a);
                let fa = -2.0 * k * (s - k * a) + p * p / (4.0 * a * a);
                // both conditions to rounding relative to their terms (z² ≈ 1e-4)
                assert!(fv.abs() < 1e-14 && fa.abs() < 1e-10, "f = {fv}, f_A = {fa}");
            }
        }
        // Just above the cusp the two folds coincide with it (error O(√(P − P_c))), below: none.
        let near = hd.folds(c.forcing * (1.0 + 1e-8));
        assert!(near.iter().all(|f| (f.omega - c.omega).abs() < 1e-5 && (f.amplitude - c.amplitude).abs() < 1e-3));
        assert!(hd.folds(c.forcing * (1.0 - 1e-6)).is_empty());
    }
}
