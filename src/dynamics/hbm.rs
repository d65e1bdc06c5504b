//! Harmonic balance with alternating frequency-time (AFT) for the periodic forced response of
//! u'' + 2ζu' + g(u) = p(τ) (`docs/theory.md` §3), and Hill's method for its stability.
//!
//! Given: an [`Oscillator`] and the number of harmonics H. Unknowns: the coefficients
//! x = (a₀, a₁, b₁, …, a_H, b_H) of u(θ) = a₀ + Σ a_k cos kθ + b_k sin kθ, θ = Ωτ.
//! Residual (Galerkin projection on the same basis, D the θ-derivative):
//!
//! ```text
//! R(x, Ω) = (Ω² D² + 2ζΩ D) x + P g(E x) − P p(θ/Ω)
//! ```
//!
//! with E the synthesis at N equispaced θ_j (N ≥ 8H, at least 64) and P the discrete Fourier
//! projection: g is evaluated in time, projected in frequency (Cameron & Griffin 1989).
//! R_x = Ω²D² + 2ζΩD + P diag g'(u_j) E; R_Ω is exact for the linear part and a central
//! difference of p in Ω at fixed θ (p is at most quadratic in Ω: exact to rounding).
//!
//! Stability (Hill's method; Lazarus & Thomas 2010, Peletan et al. 2013): a perturbation
//! e^{σθ} φ(θ) with φ in the same basis solves the quadratic eigenproblem
//! [σ²Ω² I + σ(2Ω² D + 2ζΩ I) + R_x] φ = 0; of its 2(2H+1) roots the two with the smallest
//! |Im σ| are the Floquet exponents, the multipliers are μ = exp(2πσ). Hill's matrix is the
//! leading block of at most [`HILL_HARMONICS`] harmonics of R_x.
//!
//! Validity: the method assumes u(θ) smooth. With the exact law and contact loss (u < −1
//! during part of the period) g has a kink (n > 1) or an infinite derivative (n < 1) at
//! u = −1, the coefficients decay algebraically and the truncation error stays far above
//! 1e-6; shooting is then the valid method (see `shooting`).

use crate::dynamics::continuation::{Linearisation, Problem};
use crate::dynamics::model::Oscillator;
use crate::error::{require, Result};
use nalgebra::{Complex, DMatrix, DVector};
use std::f64::consts::PI;

/// Harmonics kept in Hill's matrix: the Floquet exponents converge much faster in the
/// truncation than the orbit (and the eigenvalue cost grows as H³).
pub const HILL_HARMONICS: usize = 8;

/// The harmonic-balance discretisation of one oscillator (its `omega` is overridden by λ).
#[derive(Debug, Clone)]
pub struct HarmonicBalance {
    pub oscillator: Oscillator,
    pub harmonics: usize,
    /// N × (2H+1): u_j = (E x)_j.
    synthesis: DMatrix<f64>,
    /// (2H+1) × N: the coefficients of samples f_j.
    projection: DMatrix<f64>,
    /// D: the θ-derivative on the coefficients.
    derivative: DMatrix<f64>,
}

impl HarmonicBalance {
    pub fn new(oscillator: Oscillator, harmonics: usize) -> Result<HarmonicBalance> {
        oscillator.validate()?;
        require(
            (1..=512).contains(&harmonics),
            "harmonics",
            harmonics,
            "the number of harmonics H must be in 1..=512",
        )?;
        let m = 2 * harmonics + 1;
        let samples = (8 * harmonics).max(64);
        let mut synthesis = DMatrix::zeros(samples, m);
        let mut projection = DMatrix::zeros(m, samples);
        for j in 0..samples {
            let theta = 2.0 * PI * j as f64 / samples as f64;
            synthesis[(j, 0)] = 1.0;
            projection[(0, j)] = 1.0 / samples as f64;
            for k in 1..=harmonics {
                let (s, c) = (k as f64 * theta).sin_cos();
                synthesis[(j, 2 * k - 1)] = c;
                synthesis[(j, 2 * k)] = s;
                projection[(2 * k - 1, j)] = 2.0 * c / samples as f64;
                projection[(2 * k, j)] = 2.0 * s / samples as f64;
            }
        }
        let mut derivative = DMatrix::zeros(m, m);
        for k in 1..=harmonics {
            derivative[(2 * k - 1, 2 * k)] = k as f64;
            derivative[(2 * k, 2 * k - 1)] = -(k as f64);
        }
        Ok(HarmonicBalance { oscillator, harmonics, synthesis, projection, derivative })
    }

    /// Number of unknowns 2H + 1.
    pub fn dim(&self) -> usize {
        2 * self.harmonics + 1
    }

    fn at(&self, omega: f64) -> Oscillator {
        Oscillator { omega, ..self.oscillator }
    }

    fn thetas(&self) -> impl Iterator<Item = f64> + '_ {
        let n = self.synthesis.nrows();
        (0..n).map(move |j| 2.0 * PI * j as f64 / n as f64)
    }

    /// Coefficients of p(θ/Ω) at frequency Ω.
    fn forcing_coefficients(&self, omega: f64) -> DVector<f64> {
        let osc = self.at(omega);
        let p = DVector::from_iterator(self.synthesis.nrows(), self.thetas().map(|t| osc.forcing(t / omega)));
        &self.projection * p
    }

    /// Ω²D² + 2ζΩD: 2 × 2 blocks [−k²Ω², 2ζkΩ; −2ζkΩ, −k²Ω²].
    fn linear_part(&self, omega: f64) -> DMatrix<f64> {
        let mut a = DMatrix::zeros(self.dim(), self.dim());
        for k in 1..=self.harmonics {
            let (kw, c, s) = (k as f64 * omega, 2 * k - 1, 2 * k);
            let damp = 2.0 * self.oscillator.damping_ratio * kw;
            a[(c, c)] = -kw * kw;
            a[(s, s)] = -kw * kw;
            a[(c, s)] = damp;
            a[(s, c)] = -damp;
        }
        a
    }

    /// P diag(w_j) E from the discrete Fourier coefficients of w up to order 2H, by
    /// cos kθ cos lθ = ½[cos(k−l)θ + cos(k+l)θ] and its sine analogues (exact for the discrete
    /// sums since k + l ≤ 2H < N/2).
    fn galerkin(&self, w: &DVector<f64>) -> DMatrix<f64> {
        let h = self.harmonics;
        let n = w.len() as f64;
        // c[m] = (1/N) Σ w_j cos mθ_j, s[m] likewise with sin, m = 0..=2H
        let mut c = vec![0.0; 2 * h + 1];
        let mut s = vec![0.0; 2 * h + 1];
        for (j, theta) in self.thetas().enumerate() {
            let (s1, c1) = theta.sin_cos();
            let (mut sm, mut cm) = (0.0, 1.0);
            for m in 0..=2 * h {
                c[m] += w[j] * cm;
                s[m] += w[j] * sm;
                (sm, cm) = (sm * c1 + cm * s1, cm * c1 - sm * s1);
            }
        }
        for m in 0..=2 * h {
            c[m] /= n;
            s[m] /= n;
        }
        // cos(−m) = cos m, sin(−m) = −sin m
        let cc = |m: isize| c[m.unsigned_abs()];
        let ss = |m: isize| if m < 0 { -s[m.unsigned_abs()] } else { s[m as usize] };
        let mut a = DMatrix::zeros(self.dim(), self.dim());
        // basis functions: index 0 → 1, 2k−1 → cos kθ, 2k → sin kθ; rows are projections
        // with weight 1 (row 0) or 2 (rows k ≥ 1).
        let func = |i: usize| -> (isize, bool) {
            if i == 0 {
                (0, true)
            } else {
                (i.div_ceil(2) as isize, i % 2 == 1)
            }
        };
        for i in 0..self.dim() {
            let (k, kc) = func(i);
            let weight = if i == 0 { 1.0 } else { 2.0 };
            for j in 0..self.dim() {
                let (l, lc) = func(j);
                // mean of w · f_k · f_l
                let v = match (kc, lc) {
                    (true, true) => 0.5 * (cc(k - l) + cc(k + l)),
                    (false, false) => 0.5 * (cc(k - l) - cc(k + l)),
                    (true, false) => 0.5 * (ss(l + k) + ss(l - k)),
                    (false, true) => 0.5 * (ss(k + l) + ss(k - l)),
                };
                a[(i, j)] = weight * v;
            }
        }
        a
    }

    /// The solution of the linearised problem (g(u) ≈ u): a starting guess.
    pub fn linear_guess(&self, omega: f64) -> Result<DVector<f64>> {
        let a = self.linear_part(omega) + DMatrix::identity(self.dim(), self.dim());
        a.lu().solve(&self.forcing_coefficients(omega)).ok_or_else(|| crate::error::Error::Numerical {
            context: "hbm::linear_guess".into(),
            detail: format!("singular linear operator at Ω = {omega} (undamped resonance)"),
        })
    }

    /// The coefficients of the orbit through the state `y0` at τ = 0, integrated over one
    /// period at frequency Ω (a starting guess where the linear one fails).
    pub fn from_orbit(&self, omega: f64, y0: [f64; 2]) -> Result<DVector<f64>> {
        use crate::dynamics::ode::{Direction, Dopri5, Event, Options};
        let osc = self.at(omega);
        let times: Vec<f64> = self.thetas().map(|t| t / omega).collect();
        let o = Options { rtol: 1e-10, atol: 1e-12, h_max: osc.forcing_period() / 16.0, ..Options::default() };
        let solver = Dopri5::new(o)
            .with_sample_times(times)
            .with_event(Event::new(|_, y: &[f64]| y[0] + 1.0, Direction::Both).switching());
        let sol = solver.solve(&osc, 0.0, &y0, osc.forcing_period())?;
        let u = DVector::from_iterator(sol.samples.len(), sol.samples.iter().map(|(_, y)| y[0]));
        Ok(&self.projection * u)
    }

    /// The state (u, u') at τ = 0 of the orbit x at frequency Ω: (Σ a_k, Ω Σ k b_k), the
    /// shooting unknowns of the same orbit.
    pub fn initial_state(&self, x: &DVector<f64>, omega: f64) -> [f64; 2] {
        let u = x[0] + (1..=self.harmonics).map(|k| x[2 * k - 1]).sum::<f64>();
        let v = omega * (1..=self.harmonics).map(|k| k as f64 * x[2 * k]).sum::<f64>();
        [u, v]
    }

    /// u(θ) at θ.
    pub fn displacement(&self, x: &DVector<f64>, theta: f64) -> f64 {
        (1..=self.harmonics).fold(x[0], |acc, k| {
            let (s, c) = (k as f64 * theta).sin_cos();
            acc + x[2 * k - 1] * c + x[2 * k] * s
        })
    }

    /// (u', u'') in θ at θ.
    fn slope_curvature(&self, x: &DVector<f64>, theta: f64) -> (f64, f64) {
        (1..=self.harmonics).fold((0.0, 0.0), |(d1, d2), k| {
            let kf = k as f64;
            let (s, c) = (kf * theta).sin_cos();
            let (a, b) = (x[2 * k - 1], x[2 * k]);
            (d1 + kf * (b * c - a * s), d2 - kf * kf * (a * c + b * s))
        })
    }

    /// (max u, min u) over the period: dense sampling, then Newton on u'(θ) = 0.
    pub fn extremes(&self, x: &DVector<f64>) -> (f64, f64) {
        let n = 4 * self.synthesis.nrows();
        let u: Vec<f64> = (0..n).map(|j| self.displacement(x, 2.0 * PI * j as f64 / n as f64)).collect();
        let refine = |j: usize| {
            let mut theta = 2.0 * PI * j as f64 / n as f64;
            let step = 2.0 * PI / n as f64;
            for _ in 0..20 {
                let (d1, d2) = self.slope_curvature(x, theta);
                if d2 == 0.0 {
                    break;
                }
                let dt = (-d1 / d2).clamp(-step, step);
                theta += dt;
                if dt.abs() < 1e-15 {
                    break;
                }
            }
            self.displacement(x, theta)
        };
        let imax = (0..n).max_by(|&a, &b| u[a].total_cmp(&u[b])).unwrap();
        let imin = (0..n).min_by(|&a, &b| u[a].total_cmp(&u[b])).unwrap();
        (refine(imax).max(u[imax]), refine(imin).min(u[imin]))
    }

    /// √(a₁² + b₁²).
    pub fn first_harmonic(&self, x: &DVector<f64>) -> f64 {
        x[1].hypot(x[2])
    }

    /// √(a_H² + b_H²): the size of the last retained harmonic (truncation indicator).
    pub fn tail(&self, x: &DVector<f64>) -> f64 {
        x[2 * self.harmonics - 1].hypot(x[2 * self.harmonics])
    }
}

impl Problem for HarmonicBalance {
    fn evaluate(&self, x: &DVector<f64>, omega: f64) -> Result<Linearisation> {
        require(omega.is_finite() && omega > 0.0, "omega", omega, "the frequency Ω must be finite and > 0")?;
        let osc = self.at(omega);
        let u = &self.synthesis * x;
        let g = u.map(|v| osc.restoring_force(v));
        let dg = u.map(|v| osc.restoring_stiffness(v));
        let linear = self.linear_part(omega);
        let residual = &linear * x + &self.projection * g - self.forcing_coefficients(omega);
        let jac_x = linear + self.galerkin(&dg);
        let dx = &self.derivative * x;
        let ddx = &self.derivative * &dx;
        let h = 1e-5 * omega;
        let dp = (self.forcing_coefficients(omega + h) - self.forcing_coefficients(omega - h)) / (2.0 * h);
        let jac_lambda = ddx * (2.0 * omega) + dx * (2.0 * self.oscillator.damping_ratio) - dp;
        Ok(Linearisation { residual, jac_x, jac_lambda })
    }

    fn multipliers(&self, _x: &DVector<f64>, omega: f64, lin: &Linearisation) -> Result<Vec<Complex<f64>>> {
        let m = 2 * self.harmonics.min(HILL_HARMONICS) + 1;
        let zeta = self.oscillator.damping_ratio;
        let mut a = DMatrix::zeros(2 * m, 2 * m);
        a.view_mut((0, m), (m, m)).fill_with_identity();
        a.view_mut((m, 0), (m, m)).copy_from(&(-lin.jac_x.view((0, 0), (m, m)) / (omega * omega)));
        let damping = self.derivative.view((0, 0), (m, m)) * -2.0 - DMatrix::identity(m, m) * (2.0 * zeta / omega);
        a.view_mut((m, m), (m, m)).copy_from(&damping);
        let mut sigma: Vec<Complex<f64>> = a.complex_eigenvalues().iter().cloned().collect();
        if sigma.iter().any(|s| !(s.re.is_finite() && s.im.is_finite())) {
            return Err(crate::error::Error::Numerical {
                context: "Hill's method".into(),
                detail: format!("eigenvalues not finite at Ω = {omega}"),
            });
        }
        sigma.sort_by(|p, q| p.im.abs().total_cmp(&q.im.abs()));
        Ok(sigma[..2].iter().map(|s| (s * (2.0 * PI)).exp()).collect())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::model::{Excitation, Restoring};

    fn duffing_like(n: f64, restoring: Restoring) -> Oscillator {
        Oscillator {
            exponent: n,
            damping_ratio: 0.05,
            excitation: Excitation::Force { amplitude: 0.1 },
            restoring,
            omega: 0.8,
        }
    }

    /// R_x and R_Ω against central differences (docs/architecture.md, convention 6).
    #[test]
    fn jacobian_matches_finite_differences() {
        for exc in [
            Excitation::Force { amplitude: 0.1 },
            Excitation::Base { amplitude: 0.05 },
            Excitation::BaseThesis { amplitude: 0.05 },
        ] {
            let hb = HarmonicBalance::new(Oscillator { excitation: exc, ..duffing_like(1.5372, Restoring::Exact) }, 5)
                .unwrap();
            let x = DVector::from_fn(11, |i, _| 0.05 / (1.0 + i as f64) * if i % 2 == 0 { 1.0 } else { -1.0 });
            let w = 0.8;
            let lin = hb.evaluate(&x, w).unwrap();
            let h = 1e-6;
            for i in 0..11 {
                let mut xp = x.clone();
                xp[i] += h;
                let mut xm = x.clone();
                xm[i] -= h;
                let fd = (hb.evaluate(&xp, w).unwrap().residual - hb.evaluate(&xm, w).unwrap().residual) / (2.0 * h);
                assert!((fd - lin.jac_x.column(i)).amax() < 1e-7, "column {i}");
            }
            let fd = (hb.evaluate(&x, w + h).unwrap().residual - hb.evaluate(&x, w - h).unwrap().residual) / (2.0 * h);
            assert!((fd - &lin.jac_lambda).amax() < 1e-7);
        }
    }

    /// Linear oscillator: Hill's multipliers are exp((−ζ ± i√(1−ζ²))T) exactly.
    #[test]
    fn hill_multipliers_linear() {
        let hb = HarmonicBalance::new(duffing_like(1.0, Restoring::Exact), 6).unwrap();
        let w = 0.8;
        let x = hb.linear_guess(w).unwrap();
        let lin = hb.evaluate(&x, w).unwrap();
        assert!(lin.residual.amax() < 1e-14);
        let mu = hb.multipliers(&x, w, &lin).unwrap();
        let t = 2.0 * PI / w;
        let z = 0.05f64;
        let exact = (Complex::new(-z, (1.0 - z * z).sqrt()) * t).exp();
        for m in mu {
            assert!((m - exact).norm().min((m - exact.conj()).norm()) < 1e-10, "{m}");
        }
    }
}
