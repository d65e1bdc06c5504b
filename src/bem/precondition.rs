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
//! the kernel's). For a free (DC-FFT) patch, 1 / K̂ of its compliance's padded kernel on the
//! padded grid: z = P_W F⁻¹[F(r zero-padded) / K̂] cropped to the patch. The free compliance is
//! the padded circulant C restricted to the patch (K = P C P), so the free problem is the
//! periodic problem of the padded grid whose contact set lies in the patch, and z = P_W C⁻¹
//! P_W r is the periodic preconditioner of that problem. The padded K̂ is positive at every
//! wave number (the sampled 1/|x| kernel summed over the padded grid is finite at q = 0), so
//! no mode needs a special value. It costs one FFT pair on the padded grid (like the
//! compliance's) instead of one on the patch, about 1.6 times the patch version per
//! iteration, and 84 bytes more per cell. Measured (the spectral H = 0.8 free sweep of
//! `roughcontact bench --section bem`, `examples/bem_parts.rs case G 0 free 0`, 11 steps from
//! 0.1 % to 70-75 % contact, load average 17-18): the most iterations per step fall from 50, 61
//! and 91 (the periodic symbol of the patch, |q| h = 2π √((k_r / rows)² + (k_c / cols)²), its
//! mean mode the smallest nonzero |q|) to 33, 38 and 56 on 128², 256² and 512² (all steps: 300,
//! 359, 457 against 231, 279, 340), the sweep's wall time 8.5, 31.3, 112.6 s against 8.7, 24.5,
//! 114.3 s: fewer iterations at about the same time, and a count that grows more slowly with
//! the grid (at most 71 per step on 1024², docs/solvers.md). The patch version grew with the
//! grid because its periodic wrap joins opposite edges of the patch, which the free compliance
//! does not couple, and its mean mode had no counterpart in K. (The inverse kernel decays like
//! 1/|x|³, so a grid padded by a few cells may do as well at the patch's cost: not tried.)
//!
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
        let periodic = op.conv.rows() == rows && op.conv.cols() == cols;
        if !periodic {
            return Preconditioner::padded(op);
        }
        let mut conv = Convolver::new(rows, cols, rows, cols)?;
        let norm = 1.0 / (rows * cols) as f64;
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
        Ok(Preconditioner { conv, rows, cols })
    }

    /// The free patch's preconditioner on the padded grid of its compliance: the inverse of the
    /// padded circulant, 1 / K̂ at every wave number of the padded grid.
    fn padded(op: &Influence) -> Result<Preconditioner> {
        let (rows, cols) = op.conv.active();
        let (pr, pc) = (op.conv.rows(), op.conv.cols());
        let mut conv = Convolver::new(pr, pc, rows, cols)?;
        let norm = 1.0 / (pr * pc) as f64;
        let mut k_max = 0.0f64;
        for kc in 0..=pc / 2 {
            for kr in 0..pr {
                k_max = k_max.max(op.conv.multiplier_at(kr, kc));
            }
        }
        conv.set_multiplier(|kr, kc| {
            let kr = if kr < 0 { (kr + pr as i64) as usize } else { kr as usize };
            let k = op.conv.multiplier_at(kr, kc as usize);
            // A nonpositive value (none expected: the padded kernel is positive definite) gets
            // the softest stiffness.
            norm * norm / if k > 0.0 { k } else { k_max }
        });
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
