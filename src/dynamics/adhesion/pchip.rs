//! Monotone piecewise-cubic Hermite interpolation (PCHIP) of tabulated y(x), x strictly
//! increasing: on [x_k, x_{k+1}] the cubic Hermite polynomial through (x_k, y_k), (x_{k+1}, y_{k+1})
//! with slopes d_k, d_{k+1}.
//!
//! Slopes (Fritsch & Carlson 1980, SIAM J. Numer. Anal. 17:238, with the weighted harmonic mean of
//! Fritsch & Butland 1984, SIAM J. Sci. Stat. Comput. 5:300): with Δ_k = (y_{k+1} - y_k)/h_k,
//! d_k = 0 where Δ_{k-1} Δ_k ≤ 0 (a local extremum of the data stays one), otherwise
//! d_k = (w₁ + w₂)/(w₁/Δ_{k-1} + w₂/Δ_k), w₁ = 2h_k + h_{k-1}, w₂ = h_k + 2h_{k-1}; at the two
//! ends the non-centred three-point slope, set to 0 if its sign differs from Δ and limited to
//! 3Δ where the data turn. These slopes satisfy the Fritsch-Carlson condition
//! 0 ≤ d_k/Δ_k, d_{k+1}/Δ_k ≤ 3, so the interpolant is monotone on every interval where the
//! data are, and never overshoots them.
//!
//! Error: the interpolant is C¹; for y ∈ C⁴ the slopes are second-order accurate and the
//! interpolation error is O(h³), |y - p| ≤ C h³ max|y'''| with h the largest spacing (third
//! order, measured in the tests: error ratio ≈ 8 per halving). Where y itself is not smooth
//! (a jump-in or pull-off between two rows), the interpolant is a monotone ramp over that one
//! interval and the error there is the size of the jump: refine the table around it.

use crate::error::{Error, Result};

/// A PCHIP interpolant of (x, y).
#[derive(Debug, Clone, PartialEq)]
pub struct Pchip {
    x: Vec<f64>,
    y: Vec<f64>,
    d: Vec<f64>,
}

impl Pchip {
    /// The interpolant of (x, y); x strictly increasing, at least 2 points, all finite.
    pub fn new(x: Vec<f64>, y: Vec<f64>) -> Result<Pchip> {
        if x.len() != y.len() || x.len() < 2 {
            return Err(Error::param("table", x.len(), "an interpolation table needs at least 2 rows of (x, y)"));
        }
        if let Some(k) = (0..x.len()).find(|&k| !x[k].is_finite() || !y[k].is_finite()) {
            return Err(Error::param("table", format!("row {k}"), "values must be finite"));
        }
        if let Some(k) = (1..x.len()).find(|&k| x[k] <= x[k - 1]) {
            return Err(Error::param(
                "table",
                format!("x[{k}] = {:e} after {:e}", x[k], x[k - 1]),
                "the abscissae are not strictly monotone",
            ));
        }
        let d = slopes(&x, &y);
        Ok(Pchip { x, y, d })
    }

    /// The abscissa range [x₀, x_last].
    pub fn range(&self) -> (f64, f64) {
        (self.x[0], self.x[self.x.len() - 1])
    }

    /// The knots.
    pub fn knots(&self) -> &[f64] {
        &self.x
    }

    fn interval(&self, x: f64) -> usize {
        let k = self.x.partition_point(|&xk| xk <= x);
        k.clamp(1, self.x.len() - 1) - 1
    }

    /// p(x) and p'(x); outside the range the end cubic is continued (callers bound x).
    pub fn eval(&self, x: f64) -> (f64, f64) {
        let k = self.interval(x);
        let h = self.x[k + 1] - self.x[k];
        let t = (x - self.x[k]) / h;
        let (y0, y1, d0, d1) = (self.y[k], self.y[k + 1], self.d[k] * h, self.d[k + 1] * h);
        let (t2, t3) = (t * t, t * t * t);
        let h00 = 2.0 * t3 - 3.0 * t2 + 1.0;
        let h10 = t3 - 2.0 * t2 + t;
        let h01 = -2.0 * t3 + 3.0 * t2;
        let h11 = t3 - t2;
        let value = h00 * y0 + h10 * d0 + h01 * y1 + h11 * d1;
        let dh00 = 6.0 * t2 - 6.0 * t;
        let dh10 = 3.0 * t2 - 4.0 * t + 1.0;
        let dh01 = -6.0 * t2 + 6.0 * t;
        let dh11 = 3.0 * t2 - 2.0 * t;
        let slope = (dh00 * y0 + dh10 * d0 + dh01 * y1 + dh11 * d1) / h;
        (value, slope)
    }

    /// ∫_a^b p, exact (3-point Gauss-Legendre on each piece, exact for cubics); a, b in range.
    pub fn integral(&self, a: f64, b: f64) -> f64 {
        if b < a {
            return -self.integral(b, a);
        }
        let mut cuts = vec![a];
        cuts.extend(self.x.iter().copied().filter(|&x| x > a && x < b));
        cuts.push(b);
        let g = (0.6f64).sqrt();
        cuts.windows(2)
            .map(|w| {
                let (c, r) = (0.5 * (w[0] + w[1]), 0.5 * (w[1] - w[0]));
                r * (5.0 * self.eval(c - g * r).0 + 8.0 * self.eval(c).0 + 5.0 * self.eval(c + g * r).0) / 9.0
            })
            .sum()
    }
}

fn slopes(x: &[f64], y: &[f64]) -> Vec<f64> {
    let m = x.len();
    let h: Vec<f64> = x.windows(2).map(|w| w[1] - w[0]).collect();
    let del: Vec<f64> = (0..m - 1).map(|k| (y[k + 1] - y[k]) / h[k]).collect();
    let mut d = vec![0.0; m];
    if m == 2 {
        d[0] = del[0];
        d[1] = del[0];
        return d;
    }
    for k in 1..m - 1 {
        let (a, b) = (del[k - 1], del[k]);
        if a * b > 0.0 {
            let w1 = 2.0 * h[k] + h[k - 1];
            let w2 = h[k] + 2.0 * h[k - 1];
            d[k] = (w1 + w2) / (w1 / a + w2 / b);
        }
    }
    d[0] = end_slope(h[0], h[1], del[0], del[1]);
    d[m - 1] = end_slope(h[m - 2], h[m - 3], del[m - 2], del[m - 3]);
    d
}

/// The shape-preserving non-centred three-point end slope.
fn end_slope(h0: f64, h1: f64, del0: f64, del1: f64) -> f64 {
    let d = ((2.0 * h0 + h1) * del0 - h0 * del1) / (h0 + h1);
    if d * del0 <= 0.0 {
        0.0
    } else if del0 * del1 <= 0.0 && d.abs() > 3.0 * del0.abs() {
        3.0 * del0
    } else {
        d
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reproduces_cubics_data_and_monotonicity() {
        // Interpolates the data, keeps monotone data monotone, no overshoot at a step.
        let x: Vec<f64> = (0..8).map(|k| k as f64).collect();
        let y = vec![0.0, 0.0, 0.0, 1.0, 1.0, 1.0, 2.0, 2.5];
        let p = Pchip::new(x.clone(), y.clone()).unwrap();
        for k in 0..8 {
            assert_eq!(p.eval(x[k]).0, y[k]);
        }
        let mut last = f64::NEG_INFINITY;
        for j in 0..=700 {
            let v = p.eval(j as f64 * 0.01).0;
            assert!(v >= last - 1e-15 && (-1e-15..=2.5 + 1e-15).contains(&v), "x = {}", j as f64 * 0.01);
            last = v;
        }
        // Linear data: exact, and so is the integral.
        let q = Pchip::new(vec![0.0, 0.3, 1.0, 1.7], vec![1.0, 1.6, 3.0, 4.4]).unwrap();
        assert!((q.eval(0.77).0 - (1.0 + 2.0 * 0.77)).abs() < 1e-14);
        assert!((q.integral(0.1, 1.5) - (1.4 + (1.5f64.powi(2) - 0.01))).abs() < 1e-14);
    }

    #[test]
    fn third_order_on_smooth_data() {
        let f = |x: f64| (1.0 + x).powf(1.5);
        let err = |m: usize| {
            let x: Vec<f64> = (0..=m).map(|k| -0.5 + 1.5 * k as f64 / m as f64).collect();
            let p = Pchip::new(x.clone(), x.iter().map(|&v| f(v)).collect()).unwrap();
            (0..=3000).map(|j| -0.4 + 1.3 * j as f64 / 3000.0).map(|v| (p.eval(v).0 - f(v)).abs()).fold(0.0, f64::max)
        };
        let (e1, e2, e3) = (err(40), err(80), err(160));
        let (o1, o2) = ((e1 / e2).log2(), (e2 / e3).log2());
        assert!(o1 > 2.7 && o2 > 2.7, "orders {o1} {o2} ({e1:e} {e2:e} {e3:e})");
    }

    #[test]
    fn non_monotone_abscissae_are_an_error() {
        let e = Pchip::new(vec![0.0, 1.0, 0.5], vec![0.0, 1.0, 2.0]).unwrap_err().to_string();
        assert!(e.contains("not strictly monotone") && e.contains("x[2]"), "{e}");
    }
}
