//! A Fourier-space preconditioner for the constrained CG ([`super::cg`]): the inverse of the
//! half-space compliance, z = M⁻¹ r with the multiplier M̂⁻¹(q) = 1 / K̂(q) ∝ E* |q| / 2 on the
//! active grid taken as periodic (Johnson 1985, §13.2: K̂(q) = 2 / (E* |q|)).
//!
//! The compliance K is an operator of order -1 (its symbol falls like 1/|q|), so CG on the
//! contact set needs a number of iterations that grows like the square root of the grid's
//! bandwidth (about √N on N × N); an operator of the opposite order, restricted to the same
//! set, makes the preconditioned operator of order 0 and the count nearly independent of the
//! grid (operator preconditioning: Steinbach & Wendland 1998, "The construction of some
//! efficient preconditioners in the boundary element method", Adv. Comput. Math. 9). In full
//! contact it is K⁻¹ itself on a periodic grid. Given the residual r on the working set, the
//! CG uses z = P_W M⁻¹ P_W r (P_W: zero off the set), which is symmetric positive definite on
//! the set because M⁻¹ is.
//!
//! Multiplier: for a periodic problem 1 / K̂ of its own kernel (so the cell aspect ratio is
//! the kernel's); for a free (DC-FFT) patch the periodic symbol of its active grid with square
//! cells, |q| h = 2π √((k_r / rows)² + (k_c / cols)²), its mean mode the smallest nonzero |q|.
//! On a periodic grid K̂(0) = 0: f is linear along the mean pressure, which only the contact
//! constraints fix, and near full contact the constant-on-the-contact direction is the
//! nearly singular one (its curvature comes from the few open points). Its multiplier is the
//! largest stiffness of the other modes, 1 / min K̂: measured (`roughcontact bench --section
//! bem --quick`, 128²), the softest stiffness instead lets the counts grow to 150-480 per step
//! past 90 % contact, the largest keeps them at 20-60. M⁻¹ stays definite either way. The
//! overall scale does not matter (the CG step and β are invariant to it).

use super::fft::{convolver_bytes, Convolver};
use super::Influence;
use crate::error::Result;
use std::f64::consts::PI;

/// The preconditioner of one active grid.
pub struct Preconditioner {
    conv: Convolver,
    rows: usize,
    cols: usize,
}

impl Preconditioner {
    /// The preconditioner for the compliance `op` on its active rows × cols grid.
    pub fn new(op: &Influence) -> Result<Preconditioner> {
        let (rows, cols) = op.conv.active();
        let mut conv = Convolver::new(rows, cols, rows, cols)?;
        let norm = 1.0 / (rows * cols) as f64;
        let periodic = op.conv.rows() == rows && op.conv.cols() == cols;
        let symbol = |kr: i64, kc: i64| {
            2.0 * PI * ((kr as f64 / rows as f64).powi(2) + (kc as f64 / cols as f64).powi(2)).sqrt()
        };
        // The smallest nonzero |q| h (for the mean mode).
        let q_min = if rows > 1 { symbol(1, 0).min(symbol(0, 1)) } else { symbol(0, 1) };
        if periodic {
            // 1 / K̂ of the kernel at the unsigned wave numbers (K̂ = 0 at the mean mode), with
            // the 1 / (rows cols) of the multipliers; the mean mode gets the largest stiffness.
            let mut k_min = f64::INFINITY;
            let mut kinv = vec![0.0; rows * (cols / 2 + 1)];
            for kc in 0..=cols / 2 {
                for kr in 0..rows {
                    let k = op.conv.multiplier_at(kr, kc);
                    if k > 0.0 {
                        kinv[kc * rows + kr] = norm * norm / k;
                        k_min = k_min.min(k);
                    }
                }
            }
            let mean = if k_min.is_finite() { norm * norm / k_min } else { norm };
            conv.set_multiplier(|kr, kc| {
                let kr = if kr < 0 { (kr + rows as i64) as usize } else { kr as usize };
                let v = kinv[kc as usize * rows + kr];
                if v > 0.0 {
                    v
                } else {
                    mean
                }
            });
        } else {
            conv.set_multiplier(|kr, kc| if kr == 0 && kc == 0 { q_min * norm } else { symbol(kr, kc) * norm });
        }
        Ok(Preconditioner { conv, rows, cols })
    }

    /// z = M⁻¹ r on the active grid.
    pub fn apply(&mut self, r: &[f64], z: &mut [f64]) -> Result<()> {
        self.conv.apply(r, z)
    }

    /// The active grid (rows, cols).
    pub fn grid(&self) -> (usize, usize) {
        (self.rows, self.cols)
    }
}

/// Bytes a preconditioner on n active cells allocates (about; one row of n for a profile).
pub fn preconditioner_bytes(n: usize) -> u64 {
    convolver_bytes(1, n)
}
