//! A continuous piecewise power law: in log-log (u = ln δ*, v = ln P*) a continuous broken
//! line with S segments and breakpoints c_1 < ... < c_{S-1},
//!
//!   v = a + b u + Σ_l d_l (u - c_l)_+,
//!
//! so segment j follows P* = k_j δ*^{n_j} with n_j = b + Σ_{l<j} d_l, and neighbouring
//! segments meet at δ* = e^{c_l}. Given points (δ*_i, P*_i) and S, the breakpoints and
//! coefficients minimise Σ (v_i - v(u_i))².
//!
//! Method: for fixed breakpoints the problem is linear (hinge basis; normal equations of the
//! centred, O(1)-scaled basis accumulated in one pass and solved by SVD, residuals summed
//! directly). The breakpoints are first searched over placements at data abscissae (each
//! segment keeping at least three points), with the normal equations of each placement from
//! prefix sums of 1, u, u², v, uv, v² (O(1) per placement, `HingePrefix`): every placement
//! while there are at most [`SEARCH_BUDGET`], else a grid of them followed by coordinate
//! descent over single data steps. Then each breakpoint is refined continuously by
//! golden-section search between its neighbouring data points, in turn, until none moves.
//! Two segments on m points cost O(m) for the search and O(m) per refinement step.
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

impl PiecewiseFit {
    /// Every number of the fit is finite.
    pub fn is_finite(&self) -> bool {
        let seg_ok = self.segments.iter().all(|s| {
            [s.k, s.n, s.k_ci[0], s.k_ci[1], s.n_ci[0], s.n_ci[1], s.delta_star[0], s.delta_star[1]]
                .iter()
                .all(|v| v.is_finite())
        });
        seg_ok
            && self.breakpoints.iter().all(|v| v.is_finite())
            && self.breakpoint_ci.iter().flatten().all(|v| v.is_finite())
            && self.r2.is_finite()
            && self.sse.is_finite()
    }
}

/// Most breakpoint placements tried one by one in the search.
pub const SEARCH_BUDGET: usize = 2_000_000;

/// The hinge basis 1, u, (u - c_1)_+, ... at u.
fn basis(u: f64, knots: &[f64], row: &mut [f64]) {
    row[0] = 1.0;
    row[1] = u;
    for (l, c) in knots.iter().enumerate() {
        row[2 + l] = (u - c).max(0.0);
    }
}

/// Solve the normal equations G x = r by SVD (singular directions, e.g. a hinge beyond the
/// data, dropped).
fn solve_normal(g: &DMatrix<f64>, r: &DVector<f64>) -> Option<DVector<f64>> {
    let scale = g.diagonal().iter().fold(0.0f64, |a, &b| a.max(b.abs()));
    g.clone().svd(true, true).solve(r, 1e-13 * scale.max(f64::MIN_POSITIVE)).ok()
}

/// The linear least-squares solution for fixed (centred) breakpoints: (coefficients, SSE).
fn solve_fixed(u: &[f64], v: &[f64], knots: &[f64]) -> Option<(DVector<f64>, f64)> {
    let p = 2 + knots.len();
    let mut g = DMatrix::zeros(p, p);
    let mut r = DVector::zeros(p);
    let mut row = vec![0.0; p];
    for (&ui, &vi) in u.iter().zip(v) {
        basis(ui, knots, &mut row);
        for a in 0..p {
            r[a] += row[a] * vi;
            for b in 0..=a {
                g[(a, b)] += row[a] * row[b];
            }
        }
    }
    for a in 0..p {
        for b in 0..a {
            g[(b, a)] = g[(a, b)];
        }
    }
    let coef = solve_normal(&g, &r)?;
    let sse = u
        .iter()
        .zip(v)
        .map(|(&ui, &vi)| {
            basis(ui, knots, &mut row);
            let fit: f64 = row.iter().zip(coef.iter()).map(|(a, b)| a * b).sum();
            (vi - fit).powi(2)
        })
        .sum();
    Some((coef, sse))
}

/// Prefix sums of 1, u, u², v, uv, v² (v centred): the hinge normal equations for breakpoints
/// at data abscissae in O(p³), independent of the number of points.
struct HingePrefix {
    /// [Σ1, Σu, Σu², Σv, Σuv, Σv²] over the first k points, k = 0..=m.
    s: Vec<[f64; 6]>,
}

impl HingePrefix {
    fn new(u: &[f64], v: &[f64]) -> HingePrefix {
        let vm = v.iter().sum::<f64>() / v.len().max(1) as f64;
        let mut acc = [0.0f64; 6];
        let mut s = Vec::with_capacity(u.len() + 1);
        s.push(acc);
        for (&x, &y) in u.iter().zip(v) {
            let y = y - vm;
            for (a, t) in acc.iter_mut().zip([1.0, x, x * x, y, x * y, y * y]) {
                *a += t;
            }
            s.push(acc);
        }
        HingePrefix { s }
    }

    /// Sums over points after index i (those with u > u_i).
    fn right(&self, i: usize) -> [f64; 6] {
        let (a, b) = (&self.s[i + 1], &self.s[self.s.len() - 1]);
        std::array::from_fn(|k| b[k] - a[k])
    }

    /// SSE of the hinge fit with breakpoints at u[idx[l]] (idx increasing).
    fn sse(&self, u: &[f64], idx: &[usize]) -> Option<f64> {
        let p = 2 + idx.len();
        let all = self.s[self.s.len() - 1];
        let mut g = vec![0.0; p * p];
        let mut r = vec![0.0; p];
        g[0] = all[0];
        g[1] = all[1];
        g[p + 1] = all[2];
        r[0] = all[3];
        r[1] = all[4];
        for (l, &il) in idx.iter().enumerate() {
            let (c, rl) = (u[il], self.right(il));
            g[2 + l] = rl[1] - c * rl[0];
            g[p + 2 + l] = rl[2] - c * rl[1];
            r[2 + l] = rl[4] - c * rl[3];
            for (k, &ik) in idx.iter().enumerate().skip(l) {
                let (ck, rk) = (u[ik], self.right(ik));
                g[(2 + l) * p + 2 + k] = rk[2] - (c + ck) * rk[1] + c * ck * rk[0];
            }
        }
        for a in 0..p {
            for b in 0..a {
                g[a * p + b] = g[b * p + a];
            }
        }
        let coef = solve_dense(&mut g, r.clone(), p)?;
        // Not clamped at 0: near an exact fit the rounding still orders the placements.
        Some(all[5] - coef.iter().zip(&r).map(|(a, b)| a * b).sum::<f64>())
    }
}

/// Gaussian elimination with partial pivoting on the p×p row-major `g` (overwritten);
/// `None` when a pivot vanishes against the matrix's scale (a placement with an empty hinge).
fn solve_dense(g: &mut [f64], mut r: Vec<f64>, p: usize) -> Option<Vec<f64>> {
    let scale = g.iter().fold(0.0f64, |a, &b| a.max(b.abs()));
    for col in 0..p {
        let piv = (col..p).max_by(|&a, &b| g[a * p + col].abs().total_cmp(&g[b * p + col].abs()))?;
        if !(g[piv * p + col].abs() > 1e-14 * scale) {
            return None;
        }
        if piv != col {
            for k in 0..p {
                g.swap(piv * p + k, col * p + k);
            }
            r.swap(piv, col);
        }
        for row in col + 1..p {
            let f = g[row * p + col] / g[col * p + col];
            for k in col..p {
                g[row * p + k] -= f * g[col * p + k];
            }
            r[row] -= f * r[col];
        }
    }
    for col in (0..p).rev() {
        let s: f64 = (col + 1..p).map(|k| g[col * p + k] * r[k]).sum();
        r[col] = (r[col] - s) / g[col * p + col];
    }
    Some(r)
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
            // An unidentifiable breakpoint (no change of slope) has an unbounded interval: the
            // data range, where it may lie.
            let c = stats.ci(knots[l], &g);
            [(c[0].max(u[0]) + shift).exp(), (c[1].min(u[m - 1]) + shift).exp()]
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
    let gap = MIN_SEGMENT_POINTS - 1;
    let prefix = HingePrefix::new(u, v);
    // Placements: C(free + count, count) with `free` spare positions; a grid of stride
    // `stride` when that exceeds the budget.
    let span = m - 1 - gap * (count + 1); // spare indices beyond the minimum spacing
    let mut stride = 1usize;
    while placements(span / stride + 1, count) > SEARCH_BUDGET as f64 {
        stride *= 2;
    }
    let mut best: Option<(Vec<usize>, f64)> = None;
    let mut idx = Vec::with_capacity(count);
    search(&prefix, u, count, gap, stride, &mut idx, &mut best);
    let (mut idx, mut best_sse) = best?;
    if stride > 1 {
        descend(&prefix, u, gap, stride, &mut idx, &mut best_sse);
    }
    polish(u, v, gap, &mut idx);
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

/// Gauss-Newton covariance s² (JᵀJ)⁻¹ of (a, b, d_1.., c_1..), JᵀJ accumulated row by row.
fn covariance(u: &[f64], knots: &[f64], coef: &DVector<f64>, s2: f64) -> DMatrix<f64> {
    let nk = knots.len();
    let p = 2 + 2 * nk;
    let mut jtj = DMatrix::zeros(p, p);
    let mut row = vec![0.0; p];
    for &ur in u {
        basis(ur, knots, &mut row[..2 + nk]);
        for l in 0..nk {
            row[2 + nk + l] = if ur > knots[l] { -coef[2 + l] } else { 0.0 };
        }
        for a in 0..p {
            for b in 0..p {
                jtj[(a, b)] += row[a] * row[b];
            }
        }
    }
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

/// C(k + count - 1, count): the number of placements of `count` ordered breakpoints on k slots.
fn placements(k: usize, count: usize) -> f64 {
    (0..count).fold(1.0, |acc, j| acc * (k + j) as f64 / (j + 1) as f64)
}

/// Search over breakpoint indices (each at a data abscissa, consecutive breakpoints and the
/// ends at least `gap` indices apart; every `stride`-th admissible index).
fn search(
    prefix: &HingePrefix,
    u: &[f64],
    remaining: usize,
    gap: usize,
    stride: usize,
    idx: &mut Vec<usize>,
    best: &mut Option<(Vec<usize>, f64)>,
) {
    let m = u.len();
    if remaining == 0 {
        if let Some(sse) = prefix.sse(u, idx) {
            if best.as_ref().is_none_or(|b| sse < b.1) {
                *best = Some((idx.clone(), sse));
            }
        }
        return;
    }
    let first = idx.last().map_or(gap, |&i| i + gap);
    let last = m - 1 - gap * remaining;
    for i in (first..=last).step_by(stride) {
        idx.push(i);
        search(prefix, u, remaining - 1, gap, stride, idx, best);
        idx.pop();
    }
}

/// Coordinate descent after a grid search: each breakpoint in turn over every admissible index
/// within `stride` of its place, until none moves.
fn descend(prefix: &HingePrefix, u: &[f64], gap: usize, stride: usize, idx: &mut [usize], best: &mut f64) {
    let m = u.len();
    for _round in 0..50 {
        let mut moved = false;
        for l in 0..idx.len() {
            let lo = if l == 0 { gap } else { idx[l - 1] + gap };
            let hi = if l + 1 == idx.len() { m - 1 - gap } else { idx[l + 1] - gap };
            let (from, to) = (idx[l].saturating_sub(stride).max(lo), (idx[l] + stride).min(hi));
            let keep = idx[l];
            let mut choice = keep;
            for i in from..=to {
                idx[l] = i;
                if let Some(sse) = prefix.sse(u, idx) {
                    if sse < *best {
                        *best = sse;
                        choice = i;
                    }
                }
            }
            idx[l] = choice;
            moved |= choice != keep;
        }
        if !moved {
            break;
        }
    }
}

/// Single index steps of each breakpoint with the direct (two-pass) SSE, until none helps: the
/// prefix-sum SSE can misorder placements at the rounding level of an almost exact fit.
fn polish(u: &[f64], v: &[f64], gap: usize, idx: &mut [usize]) {
    let m = u.len();
    let sse_of = |idx: &[usize]| {
        let knots: Vec<f64> = idx.iter().map(|&i| u[i]).collect();
        solve_fixed(u, v, &knots).map_or(f64::INFINITY, |r| r.1)
    };
    let mut best = sse_of(idx);
    for _round in 0..20 {
        let mut moved = false;
        for l in 0..idx.len() {
            let lo = if l == 0 { gap } else { idx[l - 1] + gap };
            let hi = if l + 1 == idx.len() { m - 1 - gap } else { idx[l + 1] - gap };
            for step in [-1isize, 1] {
                let keep = idx[l];
                let Some(i) = keep.checked_add_signed(step).filter(|&i| i >= lo && i <= hi) else { continue };
                idx[l] = i;
                let sse = sse_of(idx);
                if sse < best {
                    best = sse;
                    moved = true;
                } else {
                    idx[l] = keep;
                }
            }
        }
        if !moved {
            break;
        }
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn prefix_sum_sse_equals_direct_sse() {
        // A curved noisy-looking set (deterministic): the hinge SSE for every placement of one
        // and of two breakpoints from prefix sums equals the two-pass SSE to 1e-12 relative
        // to the total sum of squares of the centred v.
        let u: Vec<f64> = (0..40).map(|i| -2.0 + 0.1 * i as f64).collect();
        let v: Vec<f64> =
            u.iter().enumerate().map(|(i, x)| 1.5 * x + 0.3 * x * x + 0.01 * ((i * 7) % 5) as f64).collect();
        let vm = v.iter().sum::<f64>() / 40.0;
        let sst: f64 = v.iter().map(|y| (y - vm).powi(2)).sum();
        let prefix = HingePrefix::new(&u, &v);
        for i in 2..38 {
            for idx in [vec![i], vec![2, i.max(4)], vec![i.min(35), 37]] {
                let knots: Vec<f64> = idx.iter().map(|&k| u[k]).collect();
                let direct = solve_fixed(&u, &v, &knots).unwrap().1;
                let fast = prefix.sse(&u, &idx).unwrap();
                assert!((direct - fast).abs() < 1e-12 * sst, "{idx:?}: {direct} vs {fast}");
            }
        }
    }
}
