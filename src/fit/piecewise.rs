//! A continuous piecewise power law: in log-log (u = ln δ*, v = ln P*) a continuous broken
//! line with S segments and breakpoints c_1 < ... < c_{S-1},
//!
//!   v = a + b u + Σ_l d_l (u - c_l)_+,
//!
//! so segment j follows P* = k_j δ*^{n_j} with n_j = b + Σ_{l<j} d_l, and neighbouring
//! segments meet at δ* = e^{c_l}. Given points (δ*_i, P*_i) and S, the breakpoints and
//! coefficients minimise Σ (v_i - v(u_i))².
//!
//! Method: for fixed breakpoints the problem is linear (hinge basis, solved by SVD). The
//! breakpoints are first searched over all placements at data abscissae (each segment keeping
//! at least three points), then refined continuously by golden-section search on each
//! breakpoint in turn between its neighbouring data points, until no breakpoint moves.
//! Confidence intervals: the Gauss-Newton covariance s² (JᵀJ)⁻¹ of the full nonlinear
//! problem (coefficients and breakpoints; ∂v/∂c_l = -d_l 1(u > c_l)), s² = SSE / (m - 2S),
//! Student's t_{0.975, m-2S}; k_j and n_j are linear in the parameters (delta method).
//! Reference: Hudson (1966), J. Am. Stat. Assoc. 61, 1097 (fitting segmented curves whose
//! join points have to be estimated); Muggeo (2003), Stat. Med. 22, 3055.

use super::t_quantile_975;
use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

/// Minimum number of data points per segment in the breakpoint search.
pub const MIN_SEGMENT_POINTS: usize = 3;

/// One segment of a piecewise power law: P* = k δ*^n on `[delta_star[0], delta_star[1]]`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Segment {
    /// δ* range of the segment: from the first data point (or breakpoint) to the next
    /// breakpoint (or last data point).
    pub delta_star: [f64; 2],
    pub k: f64,
    pub n: f64,
    pub k_ci: [f64; 2],
    pub n_ci: [f64; 2],
    /// Data points that fall in the segment.
    pub points: usize,
}

/// The fitted piecewise law.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PiecewiseFit {
    pub segments: Vec<Segment>,
    /// δ* of each breakpoint.
    pub breakpoints: Vec<f64>,
    /// 95 % confidence interval of each breakpoint's δ*.
    pub breakpoint_ci: Vec<[f64; 2]>,
    /// R² in log-log.
    pub r2: f64,
    /// Sum of squared residuals in log-log.
    pub sse: f64,
}

/// Index of the segment holding δ* given the breakpoints (the first / last outside them):
/// the number of breakpoints below δ*. The one piecewise-law lookup of the crate.
pub fn segment_index(breakpoints: &[f64], delta_star: f64) -> usize {
    breakpoints.iter().filter(|&&c| delta_star > c).count()
}

impl PiecewiseFit {
    /// The segment whose δ* range holds `delta_star` (the first / last outside the data).
    pub fn segment_at(&self, delta_star: f64) -> &Segment {
        &self.segments[segment_index(&self.breakpoints, delta_star)]
    }
    /// P* of the fitted law at δ*.
    pub fn eval(&self, delta_star: f64) -> f64 {
        let s = self.segment_at(delta_star);
        s.k * delta_star.powf(s.n)
    }
}

/// The linear least-squares solution for fixed (centred) breakpoints: (coefficients, SSE).
fn solve_fixed(u: &[f64], v: &[f64], knots: &[f64]) -> Option<(DVector<f64>, f64)> {
    let p = 2 + knots.len();
    let a = DMatrix::from_fn(u.len(), p, |r, c| match c {
        0 => 1.0,
        1 => u[r],
        _ => (u[r] - knots[c - 2]).max(0.0),
    });
    let b = DVector::from_column_slice(v);
    let coef = a.clone().svd(true, true).solve(&b, 1e-13).ok()?;
    let sse = (&a * &coef - &b).norm_squared();
    Some((coef, sse))
}

/// Fit a continuous piecewise power law with `segments` ≥ 2 segments to `points` (δ*, P* > 0,
/// δ* increasing). `None` when there are fewer than 3 points per segment.
pub fn piecewise_power_law(points: &[(f64, f64)], segments: usize) -> Option<PiecewiseFit> {
    let m = points.len();
    let s = segments.max(2);
    if m < MIN_SEGMENT_POINTS * s || m <= 2 * s {
        return None;
    }
    let shift = points.iter().map(|p| p.0.ln()).sum::<f64>() / m as f64;
    let u: Vec<f64> = points.iter().map(|p| p.0.ln() - shift).collect();
    let v: Vec<f64> = points.iter().map(|p| p.1.ln()).collect();
    let knots = place_breakpoints(&u, &v, s - 1)?;
    let (coef, sse) = solve_fixed(&u, &v, &knots)?;
    let dof = m - 2 * s;
    let stats = Uncertainty { cov: covariance(&u, &knots, &coef, sse / dof as f64), t: t_quantile_975(dof) };
    let segs = (0..s).map(|seg| segment(&u, &knots, &coef, shift, seg, &stats)).collect();
    let nk = knots.len();
    let breakpoint_ci = (0..nk)
        .map(|l| {
            let mut g = DVector::zeros(2 + 2 * nk);
            g[2 + nk + l] = 1.0;
            let c = stats.ci(knots[l], &g);
            [(c[0] + shift).exp(), (c[1] + shift).exp()]
        })
        .collect();
    let total_ss: f64 = {
        let vm = v.iter().sum::<f64>() / m as f64;
        v.iter().map(|x| (x - vm).powi(2)).sum()
    };
    Some(PiecewiseFit {
        segments: segs,
        breakpoints: knots.iter().map(|c| (c + shift).exp()).collect(),
        breakpoint_ci,
        r2: if total_ss > 0.0 { 1.0 - sse / total_ss } else { 1.0 },
        sse,
    })
}

/// The least-squares breakpoints (centred ln δ*): the best placement at data abscissae, each
/// segment holding at least MIN_SEGMENT_POINTS points (a breakpoint point counts for both
/// neighbours), refined continuously one breakpoint at a time between neighbouring data points.
fn place_breakpoints(u: &[f64], v: &[f64], count: usize) -> Option<Vec<f64>> {
    let m = u.len();
    let mut best: Option<(Vec<usize>, f64)> = None;
    let mut idx = Vec::with_capacity(count);
    search(u, v, count, MIN_SEGMENT_POINTS - 1, &mut idx, &mut best);
    let (idx, _) = best?;
    let mut knots: Vec<f64> = idx.iter().map(|&i| u[i]).collect();
    for _sweep in 0..20 {
        let mut moved = 0.0_f64;
        for l in 0..knots.len() {
            let i = u.partition_point(|&x| x < knots[l]).min(m - 1);
            let mut lo = u[i.saturating_sub(1)];
            let mut hi = u[(i + 1).min(m - 1)];
            if l > 0 {
                lo = lo.max(knots[l - 1]);
            }
            if l + 1 < knots.len() {
                hi = hi.min(knots[l + 1]);
            }
            let old = knots[l];
            let f = |c: f64| {
                let mut k = knots.clone();
                k[l] = c;
                solve_fixed(u, v, &k).map(|r| r.1).unwrap_or(f64::INFINITY)
            };
            let c = golden_min(f, lo, hi, old);
            knots[l] = c;
            moved = moved.max((c - old).abs());
        }
        if moved <= 1e-14 * (1.0 + u[m - 1] - u[0]) {
            break;
        }
    }
    Some(knots)
}

/// Gauss-Newton covariance s² (JᵀJ)⁻¹ of (a, b, d_1.., c_1..).
fn covariance(u: &[f64], knots: &[f64], coef: &DVector<f64>, s2: f64) -> DMatrix<f64> {
    let nk = knots.len();
    let p = 2 + 2 * nk;
    let j = DMatrix::from_fn(u.len(), p, |r, c| match c {
        0 => 1.0,
        1 => u[r],
        c if c < 2 + nk => (u[r] - knots[c - 2]).max(0.0),
        c => {
            let l = c - 2 - nk;
            if u[r] > knots[l] {
                -coef[2 + l]
            } else {
                0.0
            }
        }
    });
    let jtj = j.transpose() * &j;
    // A breakpoint without a change of slope makes JᵀJ singular: fall back to the
    // pseudo-inverse (that breakpoint's own interval is then meaningless, the slopes' are not).
    match jtj.clone().try_inverse() {
        Some(inv) => inv * s2,
        None => {
            let eps = 1e-12 * jtj.norm();
            jtj.pseudo_inverse(eps).map(|c| c * s2).unwrap_or_else(|_| DMatrix::zeros(p, p))
        }
    }
}

/// The parameter covariance and Student's t quantile: 95 % intervals of linear functions.
struct Uncertainty {
    cov: DMatrix<f64>,
    t: f64,
}

impl Uncertainty {
    /// The 95 % interval of `value`, a function of the parameters with gradient `g`.
    fn ci(&self, value: f64, g: &DVector<f64>) -> [f64; 2] {
        let var = (g.transpose() * &self.cov * g)[(0, 0)];
        let var = if var.is_finite() { var.max(0.0) } else { f64::INFINITY };
        let h = self.t * var.sqrt();
        if h.is_finite() {
            [value - h, value + h]
        } else {
            [f64::MIN, f64::MAX]
        }
    }
}

/// Segment `seg`: slope n_j = b + Σ_{l<j} d_l; intercept (in ln δ*)
/// A_j = a - b shift - Σ_{l<j} d_l (c_l + shift); intervals by the delta method.
fn segment(u: &[f64], knots: &[f64], coef: &DVector<f64>, shift: f64, seg: usize, stats: &Uncertainty) -> Segment {
    let (m, nk) = (u.len(), knots.len());
    let p = 2 + 2 * nk;
    let mut gn = DVector::zeros(p);
    let mut ga = DVector::zeros(p);
    gn[1] = 1.0;
    ga[0] = 1.0;
    ga[1] = -shift;
    let mut n = coef[1];
    let mut a = coef[0] - coef[1] * shift;
    for l in 0..seg {
        gn[2 + l] = 1.0;
        ga[2 + l] = -(knots[l] + shift);
        ga[2 + nk + l] = -coef[2 + l];
        n += coef[2 + l];
        a -= coef[2 + l] * (knots[l] + shift);
    }
    let lo = if seg == 0 { u[0] } else { knots[seg - 1] };
    let hi = if seg == nk { u[m - 1] } else { knots[seg] };
    let a_ci = stats.ci(a, &ga);
    Segment {
        delta_star: [(lo + shift).exp(), (hi + shift).exp()],
        k: a.exp(),
        n,
        k_ci: [a_ci[0].exp(), a_ci[1].exp()],
        n_ci: stats.ci(n, &gn),
        points: u.iter().filter(|&&x| x >= lo && x <= hi).count(),
    }
}

/// Exhaustive search over breakpoint indices (each breakpoint at a data abscissa, consecutive
/// breakpoints and the ends at least `gap` indices apart).
fn search(
    u: &[f64],
    v: &[f64],
    remaining: usize,
    gap: usize,
    idx: &mut Vec<usize>,
    best: &mut Option<(Vec<usize>, f64)>,
) {
    let m = u.len();
    if remaining == 0 {
        let knots: Vec<f64> = idx.iter().map(|&i| u[i]).collect();
        if let Some((_, sse)) = solve_fixed(u, v, &knots) {
            if best.as_ref().is_none_or(|b| sse < b.1) {
                *best = Some((idx.clone(), sse));
            }
        }
        return;
    }
    let first = idx.last().map_or(gap, |&i| i + gap);
    let last = m - 1 - gap * remaining;
    for i in first..=last {
        idx.push(i);
        search(u, v, remaining - 1, gap, idx, best);
        idx.pop();
    }
}

/// Minimum of `f` on [lo, hi] by golden-section search, never worse than `start`.
fn golden_min(f: impl Fn(f64) -> f64, lo: f64, hi: f64, start: f64) -> f64 {
    let r = 0.5 * (5f64.sqrt() - 1.0);
    let (mut a, mut b) = (lo, hi);
    let mut x1 = b - r * (b - a);
    let mut x2 = a + r * (b - a);
    let (mut f1, mut f2) = (f(x1), f(x2));
    for _ in 0..200 {
        if (b - a) <= 1e-15 * (1.0 + a.abs().max(b.abs())) {
            break;
        }
        if f1 <= f2 {
            b = x2;
            x2 = x1;
            f2 = f1;
            x1 = b - r * (b - a);
            f1 = f(x1);
        } else {
            a = x1;
            x1 = x2;
            f1 = f2;
            x2 = a + r * (b - a);
            f2 = f(x2);
        }
    }
    let (x, fx) = if f1 <= f2 { (x1, f1) } else { (x2, f2) };
    if fx <= f(start) {
        x
    } else {
        start
    }
}
