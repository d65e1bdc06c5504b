//! Power spectral density of a topography, with SurfaceTopography's conventions (Jacobs,
//! Junge & Pastewka 2017, "Quantitative characterization of surface topography using spectral
//! analysis", Surf. Topogr. Metrol. Prop. 5, 013001), so that values compare:
//!
//!   h̃(q) = dx dy Σ_ij w_ij z_ij e^{-i (q_x x_i + q_y y_j)},   C(q) = |h̃(q)|² / (Lx Ly),
//!   q = (2π k / Lx, 2π l / Ly),  Lx = nx dx,  Ly = ny dy,
//!
//! normalised so that, without a window, the sum over all wavevectors of the FFT grid gives
//!
//!   ∫ C(q) d²q / (2π)²  =  Σ_q C(q) Δq_x Δq_y / (2π)²  =  <z²>  =  Rq²  (z of zero mean)
//!
//! (Parseval). The window w (optional) is the rotationally symmetric Hann window
//! w(r) = [1 + cos(π r / r_max)] / 2, r_max = min(Lx, Ly)/2, r measured from the grid point
//! (nx/2, ny/2), scaled so that <w²> = 1. The isotropic C(q) is the average of the 2D map over
//! logarithmic bins in |q| from min(2π/Lx, 2π/Ly) to π min(1/dx, 1/dy), ten bins per decade,
//! each reported at the mean |q| of its wavevectors (empty bins dropped).
//!
//! The 1D PSDs along x (and y) average over the profiles C¹ᴰ(q) = |dx Σ_i w_i z_i e^{-i q x_i}|² / Lx,
//! w the periodic Hann window 1/2 - cos(2π i/nx)/2 scaled to <w²> = 1, the ±q branches averaged,
//! binned the same way from 2π/Lx to π/dx.

use super::Topography;
use rustfft::num_complex::Complex;
use rustfft::FftPlanner;
use serde::Serialize;
use std::f64::consts::PI;

/// Window applied before the Fourier transform.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Window {
    None,
    Hann,
}

/// A spectrum: wavevectors q (1/m) and C(q) (m⁴ for the isotropic PSD, m³ for 1D PSDs).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Psd {
    pub q: Vec<f64>,
    pub c: Vec<f64>,
}

/// The rotationally symmetric Hann window of SurfaceTopography, scaled to <w²> = 1.
fn hann_2d(t: &Topography) -> Vec<f64> {
    let (nx, ny) = (t.nx, t.ny);
    let (sx, sy) = t.physical_size();
    let maxr = sx.min(sy) / 2.0;
    let mut w = vec![0.0; nx * ny];
    for i in 0..nx {
        let rx = sx * (i as f64 - (nx / 2) as f64) / nx as f64;
        for j in 0..ny {
            let ry = sy * (j as f64 - (ny / 2) as f64) / ny as f64;
            let r = (rx * rx + ry * ry).sqrt();
            w[i * ny + j] = if r > maxr { 0.0 } else { 0.5 + 0.5 * (PI * r / maxr).cos() };
        }
    }
    let norm = ((nx * ny) as f64 / w.iter().map(|v| v * v).sum::<f64>()).sqrt();
    w.iter_mut().for_each(|v| *v *= norm);
    w
}

/// The periodic Hann window of length n (scipy's `get_window('hann', n)`), scaled to <w²> = 1.
fn hann_1d(n: usize) -> Vec<f64> {
    let mut w: Vec<f64> = (0..n).map(|i| 0.5 - 0.5 * (2.0 * PI * i as f64 / n as f64).cos()).collect();
    let norm = (n as f64 / w.iter().map(|v| v * v).sum::<f64>()).sqrt();
    w.iter_mut().for_each(|v| *v *= norm);
    w
}

/// The 2D PSD map C(q) on the FFT grid, `c[k * ny + l]` at q = (2π k/Lx, 2π l/Ly) (indices
/// above n/2 are the negative wavevectors).
pub fn map_2d(t: &Topography, window: Window) -> Vec<f64> {
    let (nx, ny) = (t.nx, t.ny);
    let w = match window {
        Window::None => vec![1.0; nx * ny],
        Window::Hann => hann_2d(t),
    };
    let mut a: Vec<Complex<f64>> = t.z.iter().zip(&w).map(|(z, w)| Complex::new(z * w, 0.0)).collect();
    let mut planner = FftPlanner::<f64>::new();
    let fy = planner.plan_fft_forward(ny);
    a.chunks_exact_mut(ny).for_each(|row| fy.process(row));
    let fx = planner.plan_fft_forward(nx);
    let mut col = vec![Complex::new(0.0, 0.0); nx];
    for l in 0..ny {
        for k in 0..nx {
            col[k] = a[k * ny + l];
        }
        fx.process(&mut col);
        for k in 0..nx {
            a[k * ny + l] = col[k];
        }
    }
    let (sx, sy) = t.physical_size();
    let area_per_pt = t.dx * t.dy;
    a.iter().map(|v| (area_per_pt * v).norm_sqr() / (sx * sy)).collect()
}

/// Σ_q C(q) Δq_x Δq_y / (2π)² of a 2D PSD map: equals <z²> without a window.
pub fn integral(t: &Topography, map: &[f64]) -> f64 {
    let (sx, sy) = t.physical_size();
    map.iter().sum::<f64>() * (2.0 * PI / sx) * (2.0 * PI / sy) / (4.0 * PI * PI)
}

/// Logarithmic bin edges as SurfaceTopography's `make_grid('log', ...)`: ten per decade.
/// No edges (an empty spectrum) when the range is not finite and positive.
fn log_edges(min: f64, max: f64) -> Vec<f64> {
    if !(min > 0.0 && max >= min && max.is_finite()) {
        return vec![];
    }
    let per_decade = 10.0;
    let n = (((max.log10() - min.log10() + 1.0) * per_decade).ceil() as usize).max(2);
    let (a, b) = (min.log10() - 0.01, max.log10() + 0.01);
    let step = (b - a) / (n - 1) as f64;
    (0..n).map(|i| if i + 1 == n { b } else { i as f64 * step + a }).map(|e| 10f64.powf(e)).collect()
}

/// Average (q, c) pairs in the bins of `edges` (a value on an edge belongs to the bin below,
/// as numpy's `searchsorted`); empty bins are dropped.
fn bin_average(edges: &[f64], pairs: impl Iterator<Item = (f64, f64)>) -> Psd {
    let m = edges.len();
    if m < 2 {
        return Psd { q: vec![], c: vec![] };
    }
    let mut acc = vec![(0.0, 0.0, 0usize); m + 1];
    for (q, c) in pairs {
        let k = edges.partition_point(|&e| e < q);
        acc[k] = (acc[k].0 + q, acc[k].1 + c, acc[k].2 + 1);
    }
    let (mut qs, mut cs) = (Vec::new(), Vec::new());
    for &(sq, sc, count) in &acc[1..m] {
        if count > 0 {
            qs.push(sq / count as f64);
            cs.push(sc / count as f64);
        }
    }
    Psd { q: qs, c: cs }
}

/// The isotropic (radially averaged) PSD, and the 2D map it came from.
pub fn isotropic(t: &Topography, window: Window) -> (Psd, Vec<f64>) {
    let map = map_2d(t, window);
    let (nx, ny) = (t.nx, t.ny);
    let (sx, sy) = t.physical_size();
    let (px, py) = (2.0 * PI * nx as f64 / sx, 2.0 * PI * ny as f64 / sy);
    let (ux, uy) = (px / nx as f64, py / ny as f64);
    let qmax = PI * (nx as f64 / sx).min(ny as f64 / sy);
    let edges = log_edges(ux.min(uy), qmax);
    let fold = |k: usize, n: usize| if k > n / 2 { n - k } else { k } as f64;
    let pairs = (0..nx * ny).map(|p| {
        let (x, y) = (ux * fold(p / ny, nx), uy * fold(p % ny, ny));
        ((x * x + y * y).sqrt(), map[p])
    });
    (bin_average(&edges, pairs), map)
}

/// The 1D PSD along x averaged over all profiles (along y: of the transposed topography).
pub fn along(t: &Topography, window: Window, along_y: bool) -> Psd {
    let (n, m, d) = if along_y { (t.ny, t.nx, t.dy) } else { (t.nx, t.ny, t.dx) };
    let at = |k: usize, p: usize| if along_y { t.at(p, k) } else { t.at(k, p) };
    let w = match window {
        Window::None => vec![1.0; n],
        Window::Hann => hann_1d(n),
    };
    let s = n as f64 * d;
    let fft = FftPlanner::<f64>::new().plan_fft_forward(n);
    let mut mean = vec![0.0; n / 2];
    let mut buf = vec![Complex::new(0.0, 0.0); n];
    for p in 0..m {
        for k in 0..n {
            buf[k] = Complex::new(at(k, p) * w[k], 0.0);
        }
        fft.process(&mut buf);
        let raw = |k: usize| (s / n as f64 * buf[k]).norm_sqr() / s;
        for (k, v) in mean.iter_mut().enumerate() {
            *v += if k == 0 { raw(0) } else { 0.5 * (raw(k) + raw(n - k)) };
        }
    }
    mean.iter_mut().for_each(|v| *v /= m as f64);
    let dq = 2.0 * PI / s;
    let edges = log_edges(dq, PI * n as f64 / s);
    bin_average(&edges, (1..n / 2).map(|k| (dq * k as f64, mean[k])))
}
