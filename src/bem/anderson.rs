//! Anderson acceleration of a fixed-point iteration x = T(x) on a field of cells (Anderson 1965,
//! J. ACM 12; in the "type II" form of Walker & Ni 2011, "Anderson acceleration for fixed-point
//! iterations", SIAM J. Numer. Anal. 49).
//!
//! Equations. With the residual f_k = T(x_k) - x_k and the last m differences
//! ΔX = [x_{i+1} - x_i], ΔF = [f_{i+1} - f_i], the next iterate is
//!
//!   x_{k+1} = T(x_k) - (ΔX + ΔF) γ,   γ = argmin_γ ‖f_k - ΔF γ‖₂,
//!
//! the combination of the last m + 1 images whose linearised residual is smallest. With no
//! history it is the plain step x_{k+1} = T(x_k). For a map that is linear near its fixed point
//! this is GMRES on (I - T') applied to the fixed-point form (Walker & Ni 2011, §2), so a
//! linearly convergent iteration with rate ρ becomes one of about the rate of GMRES, much faster
//! when ρ is near 1. The least-squares problem is solved on its m × m normal equations by an SVD
//! with a relative cutoff (columns that have become nearly dependent are dropped): m is small
//! (≤ [`MAX_DEPTH`]), and the γ it gives only weights the images.
//!
//! Nothing guarantees descent or convergence by itself: the caller safeguards (the adhesive
//! outer iteration of [`super::adhesive`] checks its residual and falls back to the plain step).
//!
//! Cost per step: 2m + 1 dot products (the Gram matrix gains one row a step), taken in one pass
//! over the cells (`cg::dots`), and two vector passes (the differences, the update);
//! memory 2 (m + 1) fields of n cells. Every sum is over fixed chunks in a fixed order, so the
//! result does not depend on the number of threads.

use super::cg::dots;
use nalgebra::{DMatrix, DVector};
use rayon::prelude::*;
use std::collections::VecDeque;

/// The deepest history allowed.
pub const MAX_DEPTH: usize = 8;
/// Relative singular-value cutoff of the normal equations.
const CUTOFF: f64 = 1e-12;

/// The mixer's history for one fixed-point iteration.
#[derive(Debug, Clone)]
pub struct Anderson {
    depth: usize,
    /// x_k and f_k of the last step, once there is one.
    last: Option<(Vec<f64>, Vec<f64>)>,
    /// Δx_i + Δf_i (what the update subtracts) and Δf_i, oldest first.
    dg: VecDeque<Vec<f64>>,
    df: VecDeque<Vec<f64>>,
    /// ΔF_aᵀ ΔF_b of the history, updated one row per step.
    gram: VecDeque<VecDeque<f64>>,
}

impl Anderson {
    /// A mixer over the last `depth` differences (clamped to 1..=[`MAX_DEPTH`]).
    pub fn new(depth: usize) -> Anderson {
        let depth = depth.clamp(1, MAX_DEPTH);
        Anderson { depth, last: None, dg: VecDeque::new(), df: VecDeque::new(), gram: VecDeque::new() }
    }

    /// Forgets the history: the next step is the plain one.
    pub fn reset(&mut self) {
        self.last = None;
        self.dg.clear();
        self.df.clear();
        self.gram.clear();
    }

    /// Bytes the mixer of `depth` holds on n cells at most.
    pub fn bytes(depth: usize, n: usize) -> u64 {
        2 * (depth.clamp(1, MAX_DEPTH) as u64 + 1) * 8 * n as u64
    }

    /// The next iterate from x_k (`x`) and its image T(x_k) (`image`) into `out`; returns the
    /// number of differences used (0: the plain step).
    pub fn step(&mut self, x: &[f64], image: &[f64], out: &mut [f64]) -> usize {
        let n = x.len();
        let (mut x_last, mut f) = self.last.take().unwrap_or_else(|| (Vec::new(), Vec::new()));
        let mut rhs = Vec::new();
        if x_last.len() == n {
            // Δx = x - x_old and Δf = f - f_old, in recycled columns once the history is full.
            let (mut dg, mut df) = if self.df.len() == self.depth {
                self.gram.pop_front();
                self.gram.iter_mut().for_each(|row| {
                    row.pop_front();
                });
                (self.dg.pop_front().unwrap_or_default(), self.df.pop_front().unwrap_or_default())
            } else {
                (vec![0.0; n], vec![0.0; n])
            };
            dg.resize(n, 0.0);
            df.resize(n, 0.0);
            (&mut df[..], &mut dg[..], &mut f[..], (x, image, &x_last[..])).into_par_iter().for_each(
                |(dfi, dgi, fi, (&xi, &ti, &li))| {
                    let new = ti - xi;
                    *dfi = new - *fi;
                    *dgi = xi - li + *dfi;
                    *fi = new;
                },
            );
            // The new row and column of the Gram matrix and the right-hand side ΔFᵀ f, in one
            // pass over the cells.
            let m_old = self.df.len();
            let mut pairs: Vec<(&[f64], &[f64])> = self.df.iter().map(|fa| (&fa[..], &df[..])).collect();
            pairs.push((&df, &df));
            pairs.extend(self.df.iter().map(|fa| (&fa[..], &f[..])));
            pairs.push((&df, &f));
            let products = dots(&pairs);
            let row: VecDeque<f64> = products[..=m_old].iter().copied().collect();
            for (a, r) in self.gram.iter_mut().enumerate() {
                r.push_back(row[a]);
            }
            self.gram.push_back(row);
            rhs = products[m_old + 1..].to_vec();
            self.dg.push_back(dg);
            self.df.push_back(df);
        } else {
            self.reset();
            f = image.iter().zip(x).map(|(t, x)| t - x).collect();
        }
        x_last.clear();
        x_last.extend_from_slice(x);
        let m = self.df.len();
        let gamma = if m > 0 { self.coefficients(rhs) } else { DVector::zeros(0) };
        let terms: Vec<(f64, &[f64])> = gamma
            .iter()
            .zip(&self.dg)
            .filter(|(g, _)| **g != 0.0 && g.is_finite())
            .map(|(g, d)| (*g, &d[..]))
            .collect();
        out.par_iter_mut().zip(image).enumerate().for_each(|(i, (o, &t))| {
            *o = t - terms.iter().map(|(g, d)| g * d[i]).sum::<f64>();
        });
        self.last = Some((x_last, f));
        m
    }

    /// γ = argmin ‖f - ΔF γ‖₂ from the normal equations (ΔFᵀΔF) γ = ΔFᵀ f.
    /// `rhs`: ΔFᵀ f.
    fn coefficients(&self, rhs: Vec<f64>) -> DVector<f64> {
        let m = self.df.len();
        let gram = DMatrix::<f64>::from_fn(m, m, |a, b| self.gram[a][b]);
        let rhs = DVector::<f64>::from_vec(rhs);
        let largest = (0..m).map(|a| gram[(a, a)]).fold(0.0, f64::max);
        if !(largest > 0.0 && largest.is_finite()) {
            return DVector::zeros(m);
        }
        gram.svd(true, true).solve(&rhs, CUTOFF * largest).unwrap_or_else(|_| DVector::zeros(m))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A linear contraction x = A x + b with rate 0.95: the plain iteration needs about 450
    /// steps to 1e-10. Anderson with a history as deep as the dimension (6) is GMRES on
    /// (I - A) and ends in about dimension + 2 steps; with a shallower history (5) it
    /// restarts in effect, yet stays at least ten times faster than the plain step.
    #[test]
    fn accelerates_a_slow_linear_contraction() {
        let diag = [0.95, 0.9, 0.5, -0.3, 0.7, 0.2];
        let b = [1.0, -2.0, 0.5, 0.25, 3.0, -1.0];
        let fixed: Vec<f64> = (0..6).map(|i| b[i] / (1.0 - diag[i])).collect();
        let map = |x: &[f64]| -> Vec<f64> { (0..6).map(|i| diag[i] * x[i] + b[i]).collect() };
        let err = |x: &[f64]| x.iter().zip(&fixed).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        let (mut plain, mut steps_plain) = (vec![0.0; 6], 0);
        while err(&plain) > 1e-10 {
            plain = map(&plain);
            steps_plain += 1;
        }
        let accelerated = |depth: usize| {
            let mut mixer = Anderson::new(depth);
            let (mut x, mut steps) = (vec![0.0; 6], 0);
            let mut out = vec![0.0; 6];
            while err(&x) > 1e-10 && steps < 1000 {
                let t = map(&x);
                mixer.step(&x, &t, &mut out);
                x.copy_from_slice(&out);
                steps += 1;
            }
            steps
        };
        assert!(steps_plain > 400, "plain {steps_plain}");
        let (full, shallow) = (accelerated(6), accelerated(5));
        assert!(full <= 9, "anderson(6) {full} steps");
        assert!(10 * shallow < steps_plain, "anderson(5) {shallow} steps against {steps_plain}");
    }

    #[test]
    fn without_history_is_the_plain_step_and_reset_forgets() {
        let mut mixer = Anderson::new(3);
        let mut out = vec![0.0; 2];
        assert_eq!(mixer.step(&[1.0, 2.0], &[3.0, 5.0], &mut out), 0);
        assert_eq!(out, vec![3.0, 5.0]);
        assert_eq!(mixer.step(&[3.0, 5.0], &[4.0, 6.5], &mut out), 1);
        mixer.reset();
        assert_eq!(mixer.step(&[3.0, 5.0], &[4.0, 6.5], &mut out), 0);
        assert_eq!(out, vec![4.0, 6.5]);
    }
}
