//! Prefix sums for least-squares lines over index ranges: given points (x_i, y_i), the sums
//! Σ1, Σx, Σy, Σx², Σxy, Σy² over the first k points for every k, so that the straight line
//! y = a + b x over any run lo..=hi ([`super::line`] on that run) costs O(1) instead of O(run).
//!
//! Method: x and y are centred on their means over all points first (the sums then hold no
//! large common offset), and each prefix sum is kept unrounded as Neumaier's compensated pair
//! (sum, compensation) (Neumaier 1974, ZAMM 54, 39): the sum over a run, the difference of two
//! prefixes taken part by part, is then good to the rounding of the run's own sum, not of the
//! prefix. The run's centred moments Sxx = Σx² - (Σx)²/m etc. lose about log10(m x̄²/Sxx)
//! digits more; runs of at most [`DIRECT_POINTS`] points (where that loss is largest) are
//! fitted directly in two passes. Every run's line equals the direct fit to ~1e-13 on curves
//! spanning a few decades (tests/hostile_num_fit.rs); the window's reported fit is computed
//! directly in any case.

/// Runs of at most this many points are fitted directly.
pub const DIRECT_POINTS: usize = 16;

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
    /// self - other, part by part.
    fn minus(&self, other: &Neumaier) -> f64 {
        (self.sum - other.sum) + (self.comp - other.comp)
    }
}

/// The prefix sums of centred (x, y).
#[derive(Debug, Clone)]
pub struct LinePrefix {
    x0: f64,
    y0: f64,
    /// The centred points.
    xy: Vec<(f64, f64)>,
    /// [Σx, Σy, Σx², Σxy, Σy²] over the first k points, k = 0..=m, as compensated pairs.
    s: Vec<[Neumaier; 5]>,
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
        let xy: Vec<(f64, f64)> = points.iter().map(|p| (p.0 - x0, p.1 - y0)).collect();
        s.push(acc);
        for &(x, y) in &xy {
            for (a, v) in acc.iter_mut().zip([x, y, x * x, x * y, y * y]) {
                a.add(v);
            }
            s.push(acc);
        }
        LinePrefix { x0, y0, xy, s }
    }

    /// The line over points lo..=hi; `None` for fewer than 2 points or no spread in x.
    pub fn line(&self, lo: usize, hi: usize) -> Option<RunLine> {
        if hi <= lo || hi + 1 >= self.s.len() {
            return None;
        }
        let m = (hi - lo + 1) as f64;
        let (xm, ym, sxx, sxy, syy) = if hi - lo < DIRECT_POINTS {
            let run = &self.xy[lo..=hi];
            let xm = run.iter().map(|p| p.0).sum::<f64>() / m;
            let ym = run.iter().map(|p| p.1).sum::<f64>() / m;
            let (mut sxx, mut sxy, mut syy) = (0.0, 0.0, 0.0);
            for &(x, y) in run {
                let (dx, dy) = (x - xm, y - ym);
                sxx += dx * dx;
                sxy += dx * dy;
                syy += dy * dy;
            }
            (xm, ym, sxx, sxy, syy)
        } else {
            let (a, b) = (&self.s[lo], &self.s[hi + 1]);
            let d: [f64; 5] = std::array::from_fn(|k| b[k].minus(&a[k]));
            let (xm, ym) = (d[0] / m, d[1] / m);
            (xm, ym, d[2] - d[0] * xm, d[3] - d[0] * ym, d[4] - d[1] * ym)
        };
        let slope = sxy / sxx;
        let intercept = (ym + self.y0) - slope * (xm + self.x0);
        Some(RunLine { intercept, slope, sse: (syy - slope * sxy).max(0.0) })
    }
}
