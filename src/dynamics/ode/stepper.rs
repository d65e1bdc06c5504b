//! The Dormand-Prince 5(4) step: one trial step y_n → y_{n+1} of y' = f(t, y) with its embedded
//! error estimate and its continuous extension, and the starting step size.
//!
//! Method: the 7-stage FSAL pair of Dormand & Prince (1980, J. Comput. Appl. Math. 6:19-26),
//! coefficients as in Hairer, Nørsett & Wanner, *Solving ODEs I*, 2nd ed., Table II.5.2; local
//! extrapolation (the 5th-order solution is propagated); error norm
//! ‖e_i / (atol + rtol·max(|y_i|, |y_i^new|))‖_2/√d. Dense output: the 4th-order continuous
//! extension of HNW I §II.6 (their code DOPRI5, `contd5`), exact at both step ends. Starting
//! step: the estimate of HNW I §II.4.

use super::{Options, Stats, System};

// Butcher tableau, HNW I Table II.5.2 (Dormand & Prince 1980).
const C: [f64; 7] = [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0];
const A: [[f64; 6]; 7] = [
    [0.0; 6],
    [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [19372.0 / 6561.0, -25360.0 / 2187.0, 64448.0 / 6561.0, -212.0 / 729.0, 0.0, 0.0],
    [9017.0 / 3168.0, -355.0 / 33.0, 46732.0 / 5247.0, 49.0 / 176.0, -5103.0 / 18656.0, 0.0],
    [35.0 / 384.0, 0.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0],
];
/// b - b̂: the 5th-order weights (row 7 of A) minus the embedded 4th-order ones.
const E: [f64; 7] =
    [71.0 / 57600.0, 0.0, -71.0 / 16695.0, 71.0 / 1920.0, -17253.0 / 339200.0, 22.0 / 525.0, -1.0 / 40.0];
/// Dense output coefficients (HNW I §II.6, DOPRI5 `d1..d7`).
const D: [f64; 7] = [
    -12715105075.0 / 11282082432.0,
    0.0,
    87487479700.0 / 32700410799.0,
    -10690763975.0 / 1880347072.0,
    701980252875.0 / 199316789632.0,
    -1453857185.0 / 822651844.0,
    69997945.0 / 29380423.0,
];

/// One trial step: its end, error estimate and dense-output polynomial (buffers reused).
pub(super) struct Step {
    pub t0: f64,
    pub h: f64,
    pub y1: Vec<f64>,
    /// f(t0+h, y1) (the FSAL stage).
    pub f1: Vec<f64>,
    pub err: f64,
    /// y(t0 + θh) = r0 + θ(r1 + (1-θ)(r2 + θ(r3 + (1-θ) r4))).
    r: [Vec<f64>; 5],
    /// The stage derivatives k_1..k_7.
    k: [Vec<f64>; 7],
}

impl Step {
    /// Buffers for a state of dimension d; the first step starts at t0.
    pub fn new(t0: f64, d: usize) -> Step {
        Step {
            t0,
            h: 0.0,
            y1: vec![0.0; d],
            f1: vec![0.0; d],
            err: 0.0,
            r: std::array::from_fn(|_| vec![0.0; d]),
            k: std::array::from_fn(|_| vec![0.0; d]),
        }
    }

    /// The dense output y(t), t in [t0, t0 + h].
    pub fn dense(&self, t: f64, out: &mut [f64]) {
        let th = (t - self.t0) / self.h;
        let th1 = 1.0 - th;
        let [r0, r1, r2, r3, r4] = &self.r;
        for i in 0..out.len() {
            out[i] = r0[i] + th * (r1[i] + th1 * (r2[i] + th * (r3[i] + th1 * r4[i])));
        }
    }

    /// The step end t0 + h.
    pub fn t1(&self) -> f64 {
        self.t0 + self.h
    }

    /// One trial step of size h from (t, y) with f0 = f(t, y) (6 new evaluations of f).
    pub fn take<S: System + ?Sized>(&mut self, sys: &S, t: f64, y: &[f64], f0: &[f64], h: f64, o: &Options) {
        let d = y.len();
        let k = &mut self.k;
        k[0].copy_from_slice(f0);
        let ys = &mut self.y1;
        for s in 1..7 {
            for i in 0..d {
                let mut acc = 0.0;
                for j in 0..s {
                    acc += A[s][j] * k[j][i];
                }
                ys[i] = y[i] + h * acc;
            }
            sys.rhs(t + C[s] * h, ys, &mut k[s]);
        }
        // ys now holds y1 (stage 7 is evaluated at the 5th-order solution).
        let mut sum = 0.0;
        let [r0, r1, r2, r3, r4] = &mut self.r;
        for i in 0..d {
            let mut e = 0.0;
            let mut dd = 0.0;
            for s in 0..7 {
                e += E[s] * k[s][i];
                dd += D[s] * k[s][i];
            }
            let sc = o.atol + o.rtol * y[i].abs().max(ys[i].abs());
            sum += (h * e / sc).powi(2);
            r0[i] = y[i];
            r1[i] = ys[i] - y[i];
            r2[i] = h * k[0][i] - r1[i];
            r3[i] = r1[i] - h * k[6][i] - r2[i];
            r4[i] = h * dd;
        }
        self.f1.copy_from_slice(&k[6]);
        let err = (sum / d as f64).sqrt();
        self.err = if err.is_nan() { f64::INFINITY } else { err };
        self.t0 = t;
        self.h = h;
    }
}

/// Initial step estimate (HNW I §II.4, "starting step size", order 5).
pub(super) fn initial_step<S: System + ?Sized>(
    sys: &S,
    t: f64,
    y: &[f64],
    f0: &[f64],
    o: &Options,
    stats: &mut Stats,
) -> f64 {
    let d = y.len() as f64;
    let sc: Vec<f64> = y.iter().map(|v| o.atol + o.rtol * v.abs()).collect();
    let norm = |v: &[f64]| (v.iter().zip(&sc).map(|(a, s)| (a / s).powi(2)).sum::<f64>() / d).sqrt();
    let (d0, d1) = (norm(y), norm(f0));
    let mut h0 = if d0 < 1e-5 || d1 < 1e-5 { 1e-6 } else { 0.01 * d0 / d1 };
    h0 = h0.min(o.h_max);
    let y1: Vec<f64> = y.iter().zip(f0).map(|(a, b)| a + h0 * b).collect();
    let mut f1 = vec![0.0; y.len()];
    sys.rhs(t + h0, &y1, &mut f1);
    stats.rhs_evaluations += 1;
    let diff: Vec<f64> = f1.iter().zip(f0).map(|(a, b)| a - b).collect();
    let d2 = norm(&diff) / h0;
    let h1 = if d1.max(d2) <= 1e-15 { (h0 * 1e-3).max(1e-6) } else { (0.01 / d1.max(d2)).powf(0.2) };
    (100.0 * h0).min(h1).min(o.h_max)
}
