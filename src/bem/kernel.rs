//! The periodic spectral Boussinesq kernel: surface deflection of an elastic half-space under a
//! periodic normal pressure.
//!
//!   ũ(q) = 2 p̃(q) / (E* |q|),   q ≠ 0,   E* = E / (1 - ν²),
//!
//! on the discrete wave vectors q = 2π (k_r / L_r, k_c / L_c) of a rows × cols periodic grid
//! (L_r = rows h_r, L_c = cols h_c). The q = 0 mode is left out: the mean deflection of a
//! periodic half-space is the rigid approach, fixed by the contact problem (Stanley & Kato 1997,
//! "An FFT-based method for rough surface contact", J. Tribol. 119; Johnson, Contact
//! Mechanics, 1985, §13.2). The same multiplier holds for a plane-strain profile (rows = 1):
//! p cos(qx) deflects the half-plane by 2 p cos(qx) / (E* q); a profile cell has unit depth.

use super::fft::Convolver;
use super::Influence;
use crate::error::Result;
use std::f64::consts::PI;

/// Periodic compliance on a rows × cols grid of spacing (h_r, h_c).
pub fn periodic(rows: usize, cols: usize, hr: f64, hc: f64, e_star: f64) -> Result<Influence> {
    let mut conv = Convolver::new(rows, cols, rows, cols)?;
    let (lr, lc) = (rows as f64 * hr, cols as f64 * hc);
    let norm = 1.0 / (rows * cols) as f64;
    conv.set_multiplier(|kr, kc| {
        if kr == 0 && kc == 0 {
            return 0.0;
        }
        let q = 2.0 * PI * ((kr as f64 / lr).powi(2) + (kc as f64 / lc).powi(2)).sqrt();
        2.0 / (e_star * q) * norm
    });
    // K_00 = Σ over the full spectrum of the multiplier (columns 1..cols/2 stand for ±k_c).
    let half = cols / 2 + 1;
    let mut diagonal = 0.0;
    for kc in 0..half {
        let weight = if kc == 0 || (cols.is_multiple_of(2) && kc == half - 1) { 1.0 } else { 2.0 };
        let col: f64 = (0..rows).map(|kr| conv.multiplier_at(kr, kc)).sum();
        diagonal += weight * col;
    }
    let cell_area = if rows == 1 { hc } else { hr * hc };
    Ok(Influence { conv, diagonal, cell_area })
}
