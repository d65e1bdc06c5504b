//! Prefix sums for least-squares lines over index ranges: given points (x_i, y_i), the sums
//! Σ1, Σx, Σy, Σx², Σxy, Σy² over the first k points for every k, so that the straight line
//! y = a + b x over any run lo..=hi ([`super::line`] on that run) costs O(1) instead of O(run).
//!
//! Method: x and y are centred on their means over all points first (the sums then hold no
//! large common offset), each prefix sum is accumulated with Neumaier's compensated summation
//! (Neumaier 1974, ZAMM 54, 39), and the run's centred moments are formed as
//! Sxx = Σx² - (Σx)²/m etc., so the slope equals the direct two-pass fit to ~1e-13 relative
//! for well-spread runs (tests/hostile_num_fit.rs).

/// Compensated running sum (Neumaier): the value is `sum + comp`.
#[derive(Debug, Clone, Copy, Default)]
struct Neumaier {
    sum: f64,
    comp: f64,
}

impl Neumaier {
    fn add(&mut self, x: f64) {
        let t = self.sum + x;
        if self.sum.abs() >= x.abs() {
            self.comp += (self.sum - t) + x;
        } else {
            self.comp += (x - t) + self.sum;
        }
        self.sum = t;
    }
    fn value(&self) -> f64 {
        self.sum + self.comp
    }
}

/// The prefix sums of centred (x, y).
#[derive(Debug, Clone)]
pub struct LinePrefix {
    x0: f64,
    y0: f64,
    /// [Σx, Σy, Σx², Σxy, Σy²] over the first k points, k = 0..=m.
    s: Vec<[f64; 5]>,
}

/// The least-squares line over a run: slope, intercept (in the original x, y) and SSE.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunLine {
    pub intercept: f64,
    pub slope: f64,
    pub sse: f64,
}

impl LinePrefix {
    pub fn new(points: &[(f64, f64)]) -> LinePrefix {
        let m = points.len().max(1) as f64;
        let x0 = points.iter().map(|p| p.0).sum::<f64>() / m;
        let y0 = points.iter().map(|p| p.1).sum::<f64>() / m;
        let mut acc = [Neumaier::default(); 5];
        let mut s = Vec::with_capacity(points.len() + 1);
        s.push([0.0; 5]);
        for p in points {
            let (x, y) = (p.0 - x0, p.1 - y0);
            for (a, v) in acc.iter_mut().zip([x, y, x * x, x * y, y * y]) {
                a.add(v);
            }
            s.push([acc[0].value(), acc[1].value(), acc[2].value(), acc[3].value(), acc[4].value()]);
        }
        LinePrefix { x0, y0, s }
    }

    /// The line over points lo..=hi; `None` for fewer than 2 points or no spread in x.
    pub fn line(&self, lo: usize, hi: usize) -> Option<RunLine> {
        if hi <= lo || hi + 1 >= self.s.len() + 1 {
            return None;
        }
        let (a, b) = (&self.s[lo], &self.s[hi + 1]);
        let d: Vec<f64> = (0..5).map(|k| b[k] - a[k]).collect();
        let m = (hi - lo + 1) as f64;
        let (xm, ym) = (d[0] / m, d[1] / m);
        let sxx = d[2] - d[0] * xm;
        let sxy = d[3] - d[0] * ym;
        let syy = d[4] - d[1] * ym;
        if sxx.is_nan() || sxx <= 0.0 {
            return None;
        }
        let slope = sxy / sxx;
        let intercept = (ym + self.y0) - slope * (xm + self.x0);
        Some(RunLine { intercept, slope, sse: (syy - slope * sxy).max(0.0) })
    }
}
