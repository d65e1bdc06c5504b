//! Convolution with a translation-invariant kernel on a rows × cols grid by real-to-complex FFTs.
//!
//! Computes u = F⁻¹[ K̂ · F(p) ] where F is the 2D discrete Fourier transform of the padded
//! grid and K̂ a real multiplier (the spectrum of an even kernel, already divided by the number
//! of grid points). The input p lives on an `active` block (the first rows_a × cols_a of the
//! grid, row-major); the rest of the grid is zero (the padding of DC-FFT, Liu, Wang & Liu 2000).
//!
//! Method: real FFT along each row (length cols → cols/2 + 1 complex), transpose, complex FFT
//! along each column, multiply, and back. Plans and buffers are made once and reused for
//! every product. Rows and columns are shared between threads (rayon); each row or column is
//! transformed by exactly one thread with the same plan, so the result does not depend on the
//! number of threads (bit for bit).

use crate::error::{Error, Result};
use rayon::prelude::*;
use realfft::{ComplexToReal, RealFftPlanner, RealToComplex};
use rustfft::num_complex::Complex;
use rustfft::{Fft, FftPlanner};
use std::sync::Arc;

/// A reusable FFT convolver: plans, multiplier and work buffers for one grid.
pub struct Convolver {
    rows: usize,
    cols: usize,
    half: usize,
    active_rows: usize,
    active_cols: usize,
    r2c: Arc<dyn RealToComplex<f64>>,
    c2r: Arc<dyn ComplexToReal<f64>>,
    col_fwd: Arc<dyn Fft<f64>>,
    col_inv: Arc<dyn Fft<f64>>,
    /// Real multiplier in transposed layout: `multiplier[kc * rows + kr]`.
    multiplier: Vec<f64>,
    real: Vec<f64>,
    spec: Vec<Complex<f64>>,
    spec_t: Vec<Complex<f64>>,
}

/// Bytes a [`Convolver`] of this size allocates (multiplier and buffers).
pub fn convolver_bytes(rows: usize, cols: usize) -> u64 {
    let half = (cols / 2 + 1) as u64;
    let (r, c) = (rows as u64, cols as u64);
    8 * r * c + 2 * 16 * r * half + 8 * r * half
}

impl Convolver {
    /// A convolver on a rows × cols grid whose input is the top-left active_rows × active_cols
    /// block. The multiplier is set afterwards ([`Convolver::set_multiplier`] or
    /// [`Convolver::set_kernel`]).
    pub fn new(rows: usize, cols: usize, active_rows: usize, active_cols: usize) -> Result<Convolver> {
        if rows == 0 || cols < 2 || active_rows > rows || active_cols > cols || active_rows == 0 || active_cols == 0 {
            return Err(Error::param("grid", format!("{rows} x {cols}"), "FFT grid must be at least 1 x 2"));
        }
        let mut real_planner = RealFftPlanner::<f64>::new();
        let mut planner = FftPlanner::<f64>::new();
        let half = cols / 2 + 1;
        Ok(Convolver {
            rows,
            cols,
            half,
            active_rows,
            active_cols,
            r2c: real_planner.plan_fft_forward(cols),
            c2r: real_planner.plan_fft_inverse(cols),
            col_fwd: planner.plan_fft_forward(rows),
            col_inv: planner.plan_fft_inverse(rows),
            multiplier: vec![0.0; half * rows],
            real: vec![0.0; rows * cols],
            spec: vec![Complex::new(0.0, 0.0); rows * half],
            spec_t: vec![Complex::new(0.0, 0.0); half * rows],
        })
    }

    pub fn rows(&self) -> usize {
        self.rows
    }
    pub fn cols(&self) -> usize {
        self.cols
    }
    /// The active block (rows, cols) that inputs and outputs live on.
    pub fn active(&self) -> (usize, usize) {
        (self.active_rows, self.active_cols)
    }

    /// Set the multiplier from a function of the signed wave numbers (kr, kc), with kr in
    /// (-rows/2, rows/2] and kc in [0, cols/2]. The function must be even in each argument.
    pub fn set_multiplier(&mut self, f: impl Fn(i64, i64) -> f64 + Sync) {
        let rows = self.rows;
        self.multiplier.par_chunks_mut(rows).enumerate().for_each(|(kc, col)| {
            for (kr, m) in col.iter_mut().enumerate() {
                let skr = if kr <= rows / 2 { kr as i64 } else { kr as i64 - rows as i64 };
                *m = f(skr, kc as i64);
            }
        });
    }

    /// Set the multiplier to the spectrum of a real even kernel given on the whole grid in
    /// wrap-around order (`kernel[r * cols + c]` at offset (r, c) modulo the grid), divided by
    /// rows × cols so that [`Convolver::apply`] is the linear (cyclic) convolution.
    pub fn set_kernel(&mut self, kernel: &[f64]) -> Result<()> {
        if kernel.len() != self.rows * self.cols {
            return Err(Error::param("kernel", kernel.len(), "kernel length must equal rows x cols"));
        }
        self.real.copy_from_slice(kernel);
        self.forward(self.rows)?;
        let scale = 1.0 / (self.rows * self.cols) as f64;
        let (spec_t, mult) = (&self.spec_t, &mut self.multiplier);
        mult.par_iter_mut().zip(spec_t.par_iter()).for_each(|(m, s)| *m = s.re * scale);
        Ok(())
    }

    /// The multiplier value at the unsigned wave numbers (kr, kc), kc ≤ cols/2.
    pub fn multiplier_at(&self, kr: usize, kc: usize) -> f64 {
        self.multiplier[kc * self.rows + kr]
    }

    /// u = K * p on the active block (both slices of length active_rows × active_cols).
    pub fn apply(&mut self, p: &[f64], u: &mut [f64]) -> Result<()> {
        let (ar, ac, cols) = (self.active_rows, self.active_cols, self.cols);
        if p.len() != ar * ac || u.len() != ar * ac {
            return Err(Error::param("field", p.len(), "field length must equal the active grid"));
        }
        self.real[..ar * cols].par_chunks_mut(cols).zip(p.par_chunks(ac)).for_each(|(row, src)| {
            row[..ac].copy_from_slice(src);
            row[ac..].fill(0.0);
        });
        self.forward(ar)?;
        let (rows, inv) = (self.rows, &self.col_inv);
        self.spec_t.par_chunks_mut(rows).zip(self.multiplier.par_chunks(rows)).for_each_init(
            || vec![Complex::new(0.0, 0.0); inv.get_inplace_scratch_len()],
            |scratch, (col, mult)| {
                for (s, m) in col.iter_mut().zip(mult) {
                    *s *= *m;
                }
                if rows > 1 {
                    inv.process_with_scratch(col, scratch);
                }
            },
        );
        self.inverse(ar)?;
        u.par_chunks_mut(ac).zip(self.real.par_chunks(cols)).for_each(|(dst, row)| dst.copy_from_slice(&row[..ac]));
        Ok(())
    }

    /// Real rows 0..nonzero of `real` → transposed spectrum `spec_t` (forward column FFTs done).
    fn forward(&mut self, nonzero: usize) -> Result<()> {
        let (cols, half, rows) = (self.cols, self.half, self.rows);
        let r2c = &self.r2c;
        let failed = std::sync::atomic::AtomicBool::new(false);
        self.real[..nonzero * cols]
            .par_chunks_mut(cols)
            .zip(self.spec[..nonzero * half].par_chunks_mut(half))
            .for_each_init(
                || r2c.make_scratch_vec(),
                |scratch, (row, out)| {
                    if r2c.process_with_scratch(row, out, scratch).is_err() {
                        failed.store(true, std::sync::atomic::Ordering::Relaxed);
                    }
                },
            );
        self.spec[nonzero * half..].fill(Complex::new(0.0, 0.0));
        if failed.into_inner() {
            return Err(Error::Numerical { context: "bem fft".into(), detail: "real FFT buffer size".into() });
        }
        transpose(&self.spec, &mut self.spec_t, rows, half);
        if rows > 1 {
            let fwd = &self.col_fwd;
            self.spec_t.par_chunks_mut(rows).for_each_init(
                || vec![Complex::new(0.0, 0.0); fwd.get_inplace_scratch_len()],
                |scratch, col| fwd.process_with_scratch(col, scratch),
            );
        }
        Ok(())
    }

    /// Transposed spectrum `spec_t` (inverse column FFTs done) → real rows 0..needed of `real`.
    fn inverse(&mut self, needed: usize) -> Result<()> {
        let (cols, half, rows) = (self.cols, self.half, self.rows);
        transpose(&self.spec_t, &mut self.spec, half, rows);
        let c2r = &self.c2r;
        let even = cols % 2 == 0;
        let failed = std::sync::atomic::AtomicBool::new(false);
        self.spec[..needed * half]
            .par_chunks_mut(half)
            .zip(self.real[..needed * cols].par_chunks_mut(cols))
            .for_each_init(
                || c2r.make_scratch_vec(),
                |scratch, (spec, row)| {
                    // The zero (and Nyquist) column of a real field is real: drop round-off.
                    spec[0].im = 0.0;
                    if even {
                        spec[half - 1].im = 0.0;
                    }
                    if c2r.process_with_scratch(spec, row, scratch).is_err() {
                        failed.store(true, std::sync::atomic::Ordering::Relaxed);
                    }
                },
            );
        if failed.into_inner() {
            return Err(Error::Numerical { context: "bem fft".into(), detail: "inverse real FFT input".into() });
        }
        Ok(())
    }
}

/// out (c × r) = transpose of inp (r × c), in blocks of 32 rows of the output per task.
fn transpose(inp: &[Complex<f64>], out: &mut [Complex<f64>], r: usize, c: usize) {
    const B: usize = 32;
    out.par_chunks_mut(B * r).enumerate().for_each(|(blk, chunk)| {
        let j0 = blk * B;
        let jn = chunk.len() / r;
        for i0 in (0..r).step_by(B) {
            for i in i0..(i0 + B).min(r) {
                let src = &inp[i * c + j0..i * c + j0 + jn];
                for (dj, v) in src.iter().enumerate() {
                    chunk[dj * r + i] = *v;
                }
            }
        }
    });
}

/// The smallest n ≥ m of the form 2^a 3^b 5^c (fast FFT sizes).
pub fn smooth_size(m: usize) -> usize {
    let mut n = m.max(1);
    loop {
        let mut k = n;
        for f in [2, 3, 5] {
            while k.is_multiple_of(f) {
                k /= f;
            }
        }
        if k == 1 {
            return n;
        }
        n += 1;
    }
}
