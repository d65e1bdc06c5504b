//! Adhesive contact of a rigid flat with an elastic sphere (paraboloid z = -r²/(2R)) under a
//! Dugdale law (constant attraction σ₀ up to the gap h₀ = w/σ₀): Maugis 1992 ("Adhesion of
//! spheres: the JKR-DMT transition using a Dugdale model", J. Colloid Interface Sci. 150,
//! eqs. 6.17, 6.20, 6.21; Johnson & Greenwood 1997, J. Colloid Interface Sci. 192, eqs. 2-4),
//! with its two limits.
//!
//! Maugis's units, K = 4 E*/3: Ā = a (K/(π w R²))^(1/3), P̄ = P/(π w R),
//! Δ = δ (K²/(π² w² R))^(1/3), λ = 2 σ₀ (R/(π w K²))^(1/3) (the Maugis-Tabor parameter).
//! Parametric in m = c/a > 1 (c: the edge of the cohesive zone):
//!
//!   1 = (λ Ā²/2) [√(m²-1) + (m²-2) arcsec m] + (4 λ² Ā/3) [√(m²-1) arcsec m - m + 1],
//!   P̄ = Ā³ - λ Ā² [√(m²-1) + m² arcsec m],
//!   Δ = Ā² - (4/3) λ Ā √(m²-1),
//!
//! the first (the energy balance at the crack tip) a quadratic in Ā. Limits: λ → ∞ is JKR
//! (Johnson, Kendall & Roberts 1971, Proc. R. Soc. A 324): P = 4E*a³/(3R) - √(8π w E* a³),
//! δ = a²/R - √(2π w a/E*), pull-off -3/2 π w R under load control; λ → 0 is DMT (Derjaguin,
//! Muller & Toporov 1975, J. Colloid Interface Sci. 53): Hertz shifted by -2π w R; w = 0 is Hertz
//! ([`super::hertz`]).

use std::f64::consts::PI;

/// The Maugis-Dugdale sphere: modulus E*, radius R, work w, cohesive stress σ₀.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MaugisSphere {
    pub e_star: f64,
    pub radius: f64,
    pub work: f64,
    pub stress: f64,
}

/// One point of the parametric solution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MaugisPoint {
    /// m = c/a.
    pub m: f64,
    /// Contact radius a (m).
    pub a: f64,
    /// Outer radius of the cohesive zone c = m a (m).
    pub c: f64,
    /// Force P (N, negative in tension).
    pub force: f64,
    /// Approach δ (m).
    pub delta: f64,
}

impl MaugisSphere {
    /// The sphere whose Maugis parameter is λ (σ₀ = λ/2 (π w K²/R)^(1/3)).
    pub fn with_lambda(e_star: f64, radius: f64, work: f64, lambda: f64) -> MaugisSphere {
        let k = 4.0 * e_star / 3.0;
        let stress = 0.5 * lambda * (PI * work * k * k / radius).cbrt();
        MaugisSphere { e_star, radius, work, stress }
    }

    fn k(&self) -> f64 {
        4.0 * self.e_star / 3.0
    }

    /// The Maugis parameter λ = 2 σ₀ (R/(π w K²))^(1/3).
    pub fn lambda(&self) -> f64 {
        2.0 * self.stress * (self.radius / (PI * self.work * self.k() * self.k())).cbrt()
    }

    /// Units of a, P and δ.
    fn units(&self) -> (f64, f64, f64) {
        let (k, r, w) = (self.k(), self.radius, self.work);
        ((PI * w * r * r / k).cbrt(), PI * w * r, (PI * PI * w * w * r / (k * k)).cbrt())
    }

    /// The solution at m = c/a > 1.
    pub fn at(&self, m: f64) -> MaugisPoint {
        let l = self.lambda();
        let root = (m * m - 1.0).sqrt();
        let sec = (1.0 / m).acos();
        let (qa, qb) = (0.5 * l * (root + (m * m - 2.0) * sec), 4.0 / 3.0 * l * l * (root * sec - m + 1.0));
        // qa Ā² + qb Ā - 1 = 0, the positive root (qa > 0; qb < 0 but qb² + 4 qa > 0).
        let abar = 2.0 / (qb + (qb * qb + 4.0 * qa).sqrt());
        let pbar = abar.powi(3) - l * abar * abar * (root + m * m * sec);
        let dbar = abar * abar - 4.0 / 3.0 * l * abar * root;
        let (ua, up, ud) = self.units();
        MaugisPoint { m, a: abar * ua, c: m * abar * ua, force: pbar * up, delta: dbar * ud }
    }

    /// Points on m = 1 + e^t for t from ln(m_max - 1) down to ln(m_min - 1) (a from small to
    /// large), `n` of them.
    pub fn curve(&self, n: usize) -> Vec<MaugisPoint> {
        let (lo, hi) = ((1e-9f64).ln(), (1e4f64).ln());
        (0..n).map(|i| self.at(1.0 + (hi - (hi - lo) * i as f64 / (n - 1) as f64).exp())).collect()
    }

    /// The pull-off force under load control: the minimum of P over the curve (N).
    pub fn pull_off_force(&self) -> f64 {
        let f = |t: f64| self.at(1.0 + t.exp()).force;
        minimise(f, (1e-9f64).ln(), (1e4f64).ln())
    }

    /// The displacement-controlled separation: the minimum of δ over the curve (m).
    pub fn minimum_approach(&self) -> MaugisPoint {
        let t = argmin(|t: f64| self.at(1.0 + t.exp()).delta, (1e-9f64).ln(), (1e4f64).ln());
        self.at(1.0 + t.exp())
    }

    /// The force on the branch stable in displacement control (dδ/da > 0) at approach δ, None
    /// below its lowest δ.
    pub fn force_at(&self, delta: f64) -> Option<MaugisPoint> {
        let low = self.minimum_approach();
        if delta < low.delta {
            return None;
        }
        // From m at the minimum of δ down to m → 1 the approach grows with a.
        let (mut lo, mut hi) = ((1e-12f64).ln(), (low.m - 1.0).ln());
        if self.at(1.0 + lo.exp()).delta < delta {
            return None;
        }
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if self.at(1.0 + mid.exp()).delta > delta {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        Some(self.at(1.0 + (0.5 * (lo + hi)).exp()))
    }
}

/// JKR: force at contact radius a (N).
pub fn jkr_force(e_star: f64, radius: f64, work: f64, a: f64) -> f64 {
    4.0 * e_star * a.powi(3) / (3.0 * radius) - (8.0 * PI * work * e_star * a.powi(3)).sqrt()
}

/// JKR: approach at contact radius a (m).
pub fn jkr_approach(e_star: f64, radius: f64, work: f64, a: f64) -> f64 {
    a * a / radius - (2.0 * PI * work * a / e_star).sqrt()
}

/// JKR pull-off force under load control, -3/2 π w R (N).
pub fn jkr_pull_off(radius: f64, work: f64) -> f64 {
    -1.5 * PI * work * radius
}

/// DMT pull-off force, -2 π w R (N).
pub fn dmt_pull_off(radius: f64, work: f64) -> f64 {
    -2.0 * PI * work * radius
}

/// DMT force at approach δ ≥ 0 (N): Hertz less 2π w R.
pub fn dmt_force(e_star: f64, radius: f64, work: f64, delta: f64) -> f64 {
    super::hertz::force(e_star, radius, delta) - 2.0 * PI * work * radius
}

/// The minimum of a unimodal f on [lo, hi] by golden section (200 steps).
fn minimise(f: impl Fn(f64) -> f64, lo: f64, hi: f64) -> f64 {
    f(argmin(&f, lo, hi))
}

fn argmin(f: impl Fn(f64) -> f64, mut lo: f64, mut hi: f64) -> f64 {
    let g = 0.5 * (5f64.sqrt() - 1.0);
    let (mut x1, mut x2) = (hi - g * (hi - lo), lo + g * (hi - lo));
    let (mut f1, mut f2) = (f(x1), f(x2));
    for _ in 0..200 {
        if f1 < f2 {
            hi = x2;
            (x2, f2) = (x1, f1);
            x1 = hi - g * (hi - lo);
            f1 = f(x1);
        } else {
            lo = x1;
            (x1, f1) = (x2, f2);
            x2 = lo + g * (hi - lo);
            f2 = f(x2);
        }
    }
    0.5 * (lo + hi)
}

#[cfg(test)]
mod tests {
    use super::*;

    const E: f64 = 1e9;
    const R: f64 = 1e-3;
    const W: f64 = 0.05;

    #[test]
    fn large_lambda_is_jkr() {
        let s = MaugisSphere::with_lambda(E, R, W, 1e3);
        assert!((s.lambda() - 1e3).abs() < 1e-9);
        let p = s.pull_off_force() / jkr_pull_off(R, W);
        assert!((p - 1.0).abs() < 2e-3, "{p}");
        // Along the curve, (a, P) and (a, δ) are JKR's.
        for m in [1.0001, 1.001, 1.01] {
            let q = s.at(m);
            let (pj, dj) = (jkr_force(E, R, W, q.a), jkr_approach(E, R, W, q.a));
            assert!((q.force - pj).abs() < 5e-3 * PI * W * R, "m {m}: {} vs {pj}", q.force);
            assert!((q.delta - dj).abs() < 5e-3 * dj.abs().max(q.a * q.a / R), "m {m}: {} vs {dj}", q.delta);
        }
    }

    #[test]
    fn small_lambda_is_dmt() {
        let s = MaugisSphere::with_lambda(E, R, W, 1e-3);
        let p = s.pull_off_force() / dmt_pull_off(R, W);
        assert!((p - 1.0).abs() < 2e-3, "{p}");
        // In contact the curve is Hertz less 2π w R at the same approach (a² = R δ).
        let q = s.force_at(1e-6).unwrap();
        let d = dmt_force(E, R, W, 1e-6);
        assert!((q.force - d).abs() < 2e-3 * d.abs(), "{} vs {d}", q.force);
        assert!((q.a * q.a / R / 1e-6 - 1.0).abs() < 2e-3);
    }

    #[test]
    fn pull_off_is_between_the_limits_and_monotone_in_lambda() {
        // Maugis 1992 fig. 4: P̄ from -2 (DMT) to -1.5 (JKR), about -1.6 at λ = 1 (Johnson &
        // Greenwood 1997, fig. 2).
        let mut last = -2.0;
        for l in [0.1, 0.3, 1.0, 3.0, 10.0] {
            let p = MaugisSphere::with_lambda(E, R, W, l).pull_off_force() / (PI * W * R);
            assert!(p > last && p < -1.5, "λ = {l}: {p}");
            last = p;
        }
        let p1 = MaugisSphere::with_lambda(E, R, W, 1.0).pull_off_force() / (PI * W * R);
        assert!(p1 > -1.70 && p1 < -1.55, "{p1}");
    }

    #[test]
    fn zero_stress_range_is_hertz_in_compression() {
        // Large λ with w → 0 scaling: at a load much above π w R the force is Hertz's at δ.
        let s = MaugisSphere::with_lambda(E, R, W, 1.0);
        let d = 1e-5;
        let q = s.force_at(d).unwrap();
        let h = super::super::hertz::force(E, R, d);
        assert!(q.force < h && (h - q.force) < 0.1 * h, "{} vs {h}", q.force);
        assert!(q.c > q.a);
    }
}
