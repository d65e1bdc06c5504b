//! Pseudo-arclength continuation of a one-parameter family of solutions of R(x, λ) = 0,
//! x ∈ ℝᴺ, λ ∈ ℝ (here λ = Ω, the forcing frequency, and x a periodic orbit's unknowns:
//! harmonic coefficients for harmonic balance, the initial state for shooting).
//!
//! Given: a [`Problem`] that returns R with its Jacobians R_x, R_λ and the Floquet
//! multipliers of the orbit; a starting guess at λ₀. Computed: the curve z(s) = (x, λ)(s)
//! parametrised by arclength, through folds, with the stability of every point, and the
//! located folds (saddle-node: the λ component of the tangent changes sign) and period
//! doublings (a real multiplier crosses −1: the sign of Re Π(μᵢ + 1) changes).
//!
//! Method (Keller 1977; Allgower & Georg 1990, ch. 2; Seydel 2010, §4): tangent predictor
//! z_p = z_k + h t_k; Newton corrector on [R(z); t_k·(z − z_p)] = 0; the tangent solves
//! [R_x R_λ; t_kᵀ] t = e_{N+1}; the step h grows after quick convergence and shrinks after
//! slow or failed convergence or a turn of the tangent above `max_turn`. A test function's
//! zero between two points is located by the Illinois variant of regula falsi in the
//! predictor step from the earlier point; the located point is inserted in the curve.

use crate::error::{number, require, Error, Result};
use nalgebra::{Complex, DMatrix, DVector};

/// R and its first derivatives at one (x, λ).
#[derive(Debug, Clone)]
pub struct Linearisation {
    pub residual: DVector<f64>,
    /// ∂R/∂x (N × N).
    pub jac_x: DMatrix<f64>,
    /// ∂R/∂λ (N).
    pub jac_lambda: DVector<f64>,
}

/// A family of periodic orbits R(x, λ) = 0 with their stability.
pub trait Problem {
    fn evaluate(&self, x: &DVector<f64>, lambda: f64) -> Result<Linearisation>;
    /// Floquet multipliers of the orbit at a converged (x, λ), `lin` its linearisation.
    fn multipliers(&self, x: &DVector<f64>, lambda: f64, lin: &Linearisation) -> Result<Vec<Complex<f64>>>;
}

/// Continuation settings. Steps are in the Euclidean arclength of (x, λ).
#[derive(Debug, Clone)]
pub struct Settings {
    pub initial_step: f64,
    pub min_step: f64,
    pub max_step: f64,
    /// Newton converged when the max-norm of the update is below this.
    pub tolerance: f64,
    pub max_newton: usize,
    /// Stop with an error after this many points (closed curves, isolas).
    pub max_points: usize,
    /// The continuation ends where λ leaves [λ_min, λ_max] (the end point lies on the bound).
    pub lambda_range: (f64, f64),
    /// Largest accepted angle between successive tangents (rad).
    pub max_turn: f64,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            initial_step: 0.01,
            min_step: 1e-7,
            max_step: 0.05,
            tolerance: 1e-10,
            max_newton: 12,
            max_points: 20_000,
            lambda_range: (0.0, f64::INFINITY),
            max_turn: 0.25,
        }
    }
}

impl Settings {
    /// Steps and tolerances that can make progress, checked before a curve is traced: a
    /// largest step of at least the smallest one, and a λ range that `max_points` steps of
    /// the largest step can cross (the arclength of a curve is at least its λ range), so a
    /// step that cannot reach the end is an error before the run, not an empty curve.
    pub fn validate(&self) -> Result<()> {
        let (lo, hi) = self.lambda_range;
        require(self.min_step.is_finite() && self.min_step > 0.0, "min_step", number(self.min_step), "must be > 0")?;
        require(
            self.max_step.is_finite() && self.max_step >= self.min_step,
            "max_step",
            number(self.max_step),
            &format!("the largest step must be finite and at least the smallest step {}", number(self.min_step)),
        )?;
        require(
            self.tolerance.is_finite() && self.tolerance > 0.0,
            "tolerance",
            number(self.tolerance),
            "must be > 0",
        )?;
        require(lo.is_finite() && hi >= lo, "lambda_range", format!("[{}, {}]", number(lo), number(hi)), "empty")?;
        if hi.is_finite() {
            let steps = (hi - lo) / self.max_step;
            require(
                steps <= self.max_points as f64,
                "max_step",
                number(self.max_step),
                &format!(
                    "crossing the range [{}, {}] takes {} steps of at most {}, more than the {} points a curve may have (narrow the range or raise the step)",
                    number(lo),
                    number(hi),
                    if steps.is_finite() { format!("at least {}", number(steps.ceil())) } else { "more than 1e308".into() },
                    number(self.max_step),
                    self.max_points
                ),
            )?;
        }
        Ok(())
    }
}

/// One point of the curve.
#[derive(Debug, Clone)]
pub struct Point {
    pub x: DVector<f64>,
    pub lambda: f64,
    /// Unit tangent (x, λ) in the direction of the continuation.
    pub tangent: DVector<f64>,
    pub multipliers: Vec<Complex<f64>>,
    /// All multipliers strictly inside the unit circle.
    pub stable: bool,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum BifurcationKind {
    /// Saddle-node: a multiplier crosses +1, the curve turns back in λ.
    Fold,
    /// A real multiplier crosses −1.
    PeriodDoubling,
}

/// A located bifurcation: `point` is its index in [`Curve::points`].
#[derive(Debug, Clone)]
pub struct Bifurcation {
    pub kind: BifurcationKind,
    pub point: usize,
}

#[derive(Debug, Clone)]
pub struct Curve {
    pub points: Vec<Point>,
    pub bifurcations: Vec<Bifurcation>,
}

fn max_abs(v: &DVector<f64>) -> f64 {
    v.iter().fold(0.0, |m, a| m.max(a.abs()))
}

fn finite(v: &DVector<f64>) -> bool {
    v.iter().all(|a| a.is_finite())
}

/// Newton on R(x, λ) = 0 at fixed λ from the guess `x`; returns the converged point.
pub fn correct_at<P: Problem + ?Sized>(problem: &P, x: &DVector<f64>, lambda: f64, s: &Settings) -> Result<Point> {
    let mut x = x.clone();
    for _ in 0..s.max_newton {
        let lin = problem.evaluate(&x, lambda)?;
        let dx = lin.jac_x.clone().lu().solve(&(-&lin.residual)).ok_or_else(|| Error::Numerical {
            context: "continuation::correct_at".into(),
            detail: format!("singular Jacobian at λ = {lambda}"),
        })?;
        if !finite(&dx) {
            break;
        }
        x += &dx;
        if max_abs(&dx) < s.tolerance {
            let lin = problem.evaluate(&x, lambda)?;
            return finish(problem, x, lambda, &lin, None);
        }
    }
    Err(Error::NotConverged {
        method: "Newton at fixed λ".into(),
        detail: format!("λ = {lambda}, {} iterations", s.max_newton),
    })
}

/// Unit tangent of the curve at a converged point, oriented along `previous` (or along +λ).
fn tangent(lin: &Linearisation, previous: Option<&DVector<f64>>) -> Result<DVector<f64>> {
    let n = lin.jac_x.nrows();
    let orient = previous.cloned().unwrap_or_else(|| {
        let mut e = DVector::zeros(n + 1);
        e[n] = 1.0;
        e
    });
    let a = bordered(lin, &orient);
    let mut rhs = DVector::zeros(n + 1);
    rhs[n] = 1.0;
    let mut t = a.lu().solve(&rhs).ok_or_else(|| Error::Numerical {
        context: "continuation tangent".into(),
        detail: "singular bordered Jacobian".into(),
    })?;
    let norm = t.norm();
    if !(norm.is_finite() && norm > 0.0) {
        return Err(Error::Numerical {
            context: "continuation tangent".into(),
            detail: "tangent is not finite".into(),
        });
    }
    t /= norm;
    if t.dot(&orient) < 0.0 {
        t = -t;
    }
    Ok(t)
}

fn bordered(lin: &Linearisation, border: &DVector<f64>) -> DMatrix<f64> {
    let n = lin.jac_x.nrows();
    let mut a = DMatrix::zeros(n + 1, n + 1);
    a.view_mut((0, 0), (n, n)).copy_from(&lin.jac_x);
    a.view_mut((0, n), (n, 1)).copy_from(&lin.jac_lambda);
    for j in 0..=n {
        a[(n, j)] = border[j];
    }
    a
}

fn finish<P: Problem + ?Sized>(
    problem: &P,
    x: DVector<f64>,
    lambda: f64,
    lin: &Linearisation,
    previous: Option<&DVector<f64>>,
) -> Result<Point> {
    let tangent = tangent(lin, previous)?;
    let multipliers = problem.multipliers(&x, lambda, lin)?;
    let stable = multipliers.iter().all(|m| m.norm() < 1.0);
    Ok(Point { x, lambda, tangent, multipliers, stable })
}

fn split(z: &DVector<f64>) -> (DVector<f64>, f64) {
    let n = z.len() - 1;
    (z.rows(0, n).into_owned(), z[n])
}

fn join(x: &DVector<f64>, lambda: f64) -> DVector<f64> {
    let mut z = DVector::zeros(x.len() + 1);
    z.rows_mut(0, x.len()).copy_from(x);
    z[x.len()] = lambda;
    z
}

/// Predictor step `h` from `from`, then the pseudo-arclength corrector.
/// Returns the point and the number of Newton iterations.
fn step<P: Problem + ?Sized>(problem: &P, from: &Point, h: f64, s: &Settings) -> Result<(Point, usize)> {
    let zp = join(&from.x, from.lambda) + h * &from.tangent;
    let mut z = zp.clone();
    let mut last = f64::INFINITY;
    for it in 1..=s.max_newton {
        let (x, lambda) = split(&z);
        let lin = problem.evaluate(&x, lambda)?;
        let n = x.len();
        let mut rhs = DVector::zeros(n + 1);
        rhs.rows_mut(0, n).copy_from(&(-&lin.residual));
        rhs[n] = -from.tangent.dot(&(&z - &zp));
        let dz = bordered(&lin, &from.tangent).lu().solve(&rhs).ok_or_else(|| Error::Numerical {
            context: "continuation corrector".into(),
            detail: format!("singular bordered Jacobian at λ = {lambda}"),
        })?;
        let size = max_abs(&dz);
        if !size.is_finite() || (it > 2 && size > 2.0 * last) {
            break;
        }
        last = size;
        z += &dz;
        if size < s.tolerance {
            let (x, lambda) = split(&z);
            let lin = problem.evaluate(&x, lambda)?;
            return Ok((finish(problem, x, lambda, &lin, Some(&from.tangent))?, it));
        }
    }
    Err(Error::NotConverged {
        method: "pseudo-arclength corrector".into(),
        detail: format!("from λ = {}, step {h}", from.lambda),
    })
}

/// Period-doubling test function: Re Π (μᵢ + 1) (a complex pair contributes |μ + 1|² > 0).
fn period_doubling_test(p: &Point) -> f64 {
    p.multipliers.iter().fold(Complex::new(1.0, 0.0), |acc, m| acc * (m + 1.0)).re
}

fn fold_test(p: &Point) -> f64 {
    p.tangent[p.tangent.len() - 1]
}

/// Locate the zero of `test` between `a` (at step 0) and the point reached by step `h`
/// from `a` (value `fb`), by Illinois regula falsi on the step length.
fn locate<P: Problem + ?Sized>(
    problem: &P,
    a: &Point,
    h: f64,
    fb: f64,
    test: fn(&Point) -> f64,
    s: &Settings,
) -> Result<Point> {
    let best = super::illinois::illinois(
        |c| {
            let (p, _) = step(problem, a, c, s)?;
            Ok((test(&p), p))
        },
        (0.0, h),
        (test(a), fb),
        1e-12,
        1e-13,
    )?;
    best.ok_or_else(|| Error::Other("bifurcation location made no step".into()))
}

/// Trace the curve from the guess `x0` at `lambda0` in the direction `direction` (+1: λ
/// increasing at the start, −1: decreasing) until λ leaves `s.lambda_range`.
pub fn trace<P: Problem + ?Sized>(
    problem: &P,
    x0: &DVector<f64>,
    lambda0: f64,
    direction: f64,
    s: &Settings,
) -> Result<Curve> {
    s.validate()?;
    let mut first = correct_at(problem, x0, lambda0, s)?;
    if (fold_test(&first) > 0.0) != (direction > 0.0) {
        first.tangent = -first.tangent;
    }
    let (curve, stop) = trace_from(problem, first, s);
    match stop {
        None => Ok(curve),
        Some(e) => Err(e),
    }
}

/// One corrector step of length `h` from `from` (public for callers that bisect a step).
pub fn try_step<P: Problem + ?Sized>(problem: &P, from: &Point, h: f64, s: &Settings) -> Result<Point> {
    step(problem, from, h, s).map(|(p, _)| p)
}

/// [`trace`] from a converged, oriented first point; the curve is returned with the points
/// found so far also when the continuation stops early (the error, `Some`), so a caller with
/// a piecewise-smooth problem can restart past the point where it stopped.
pub fn trace_from<P: Problem + ?Sized>(problem: &P, first: Point, s: &Settings) -> (Curve, Option<Error>) {
    let mut points = vec![first];
    let mut bifurcations = Vec::new();
    match trace_loop(problem, &mut points, &mut bifurcations, s) {
        Ok(()) => (Curve { points, bifurcations }, None),
        Err(e) => (Curve { points, bifurcations }, Some(e)),
    }
}

fn trace_loop<P: Problem + ?Sized>(
    problem: &P,
    points: &mut Vec<Point>,
    bifurcations: &mut Vec<Bifurcation>,
    s: &Settings,
) -> Result<()> {
    let (lmin, lmax) = s.lambda_range;
    let mut h = s.initial_step.min(s.max_step);
    while points.len() < s.max_points {
        let prev = points.last().unwrap().clone();
        let attempt = step(problem, &prev, h, s).and_then(|(p, it)| {
            if p.tangent.dot(&prev.tangent) < s.max_turn.cos() {
                Err(Error::Other("tangent turned too far".into()))
            } else {
                Ok((p, it))
            }
        });
        let (p, iterations) = match attempt {
            Ok(r) => r,
            Err(e) => {
                h *= 0.5;
                if h < s.min_step {
                    return Err(Error::NotConverged {
                        method: "pseudo-arclength continuation".into(),
                        detail: format!("step below {} at λ = {}: {e}", s.min_step, prev.lambda),
                    });
                }
                continue;
            }
        };
        // Test functions between prev and p: insert the located points in order of λ-arclength.
        let mut found: Vec<(BifurcationKind, Point)> = Vec::new();
        if fold_test(&prev).signum() != fold_test(&p).signum() {
            found.push((BifurcationKind::Fold, locate(problem, &prev, h, fold_test(&p), fold_test, s)?));
        }
        if period_doubling_test(&prev).signum() != period_doubling_test(&p).signum() {
            found.push((
                BifurcationKind::PeriodDoubling,
                locate(problem, &prev, h, period_doubling_test(&p), period_doubling_test, s)?,
            ));
        }
        let dist = |q: &Point| (join(&q.x, q.lambda) - join(&prev.x, prev.lambda)).norm();
        found.sort_by(|a, b| dist(&a.1).total_cmp(&dist(&b.1)));
        for (kind, q) in found {
            if q.lambda >= lmin && q.lambda <= lmax {
                bifurcations.push(Bifurcation { kind, point: points.len() });
                points.push(q);
            }
        }
        if p.lambda > lmax || p.lambda < lmin {
            let bound = if p.lambda > lmax { lmax } else { lmin };
            let w = (bound - prev.lambda) / (p.lambda - prev.lambda);
            let guess = &prev.x + w * (&p.x - &prev.x);
            let mut end = correct_at(problem, &guess, bound, s)?;
            if end.tangent.dot(&p.tangent) < 0.0 {
                end.tangent = -end.tangent;
            }
            points.push(end);
            return Ok(());
        }
        points.push(p);
        h = if iterations <= 3 {
            (1.5 * h).min(s.max_step)
        } else if iterations > 6 {
            0.6 * h
        } else {
            h
        };
    }
    Err(Error::NotConverged {
        method: "pseudo-arclength continuation".into(),
        detail: format!("{} points without leaving λ ∈ [{lmin}, {lmax}] (closed curve?)", s.max_points),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The cubic x³ − x + λ = 0: folds at λ = ±2/(3√3), x = ±1/√3 (R = R_x = 0).
    struct Cubic;
    impl Problem for Cubic {
        fn evaluate(&self, x: &DVector<f64>, lambda: f64) -> Result<Linearisation> {
            Ok(Linearisation {
                residual: DVector::from_element(1, x[0].powi(3) - x[0] + lambda),
                jac_x: DMatrix::from_element(1, 1, 3.0 * x[0] * x[0] - 1.0),
                jac_lambda: DVector::from_element(1, 1.0),
            })
        }
        fn multipliers(&self, x: &DVector<f64>, _l: f64, _lin: &Linearisation) -> Result<Vec<Complex<f64>>> {
            // Pretend multiplier 1 − R_x: stable for 0 < R_x < 2, i.e. 1/√3 < |x| < 1;
            // it crosses +1 at the folds and −1 (period doubling) at x = ±1, λ = 0.
            Ok(vec![Complex::new(1.0 - (3.0 * x[0] * x[0] - 1.0), 0.0)])
        }
    }

    #[test]
    fn cubic_folds_located() {
        let s = Settings { lambda_range: (-1.0, 1.0), max_step: 0.1, ..Default::default() };
        let c = trace(&Cubic, &DVector::from_element(1, 1.3), -1.0, 1.0, &s).unwrap();
        let folds: Vec<&Point> =
            c.bifurcations.iter().filter(|b| b.kind == BifurcationKind::Fold).map(|b| &c.points[b.point]).collect();
        assert_eq!(folds.len(), 2);
        let lf = 2.0 / (3.0 * 3f64.sqrt());
        // exact: fold at λ = 2/(3√3), x = 1/√3 first (x decreasing from +1.3), then λ = -2/(3√3).
        assert!((folds[0].lambda - lf).abs() < 1e-10, "{}", folds[0].lambda);
        assert!((folds[1].lambda + lf).abs() < 1e-10, "{}", folds[1].lambda);
        assert!((folds[0].x[0] - 1.0 / 3f64.sqrt()).abs() < 1e-5);
        assert!((c.points.last().unwrap().lambda - 1.0).abs() < 1e-14);
        let pds: Vec<&Point> = c
            .bifurcations
            .iter()
            .filter(|b| b.kind == BifurcationKind::PeriodDoubling)
            .map(|b| &c.points[b.point])
            .collect();
        assert_eq!(pds.len(), 2);
        assert!(pds[0].lambda.abs() < 1e-10 && (pds[0].x[0] - 1.0).abs() < 1e-9, "{:?}", pds[0].x);
        assert!(pds[1].lambda.abs() < 1e-10 && (pds[1].x[0] + 1.0).abs() < 1e-9, "{:?}", pds[1].x);
        for p in &c.points {
            let a = p.x[0].abs();
            if !(0.5..=1.05).contains(&a) {
                assert!(!p.stable);
            }
            if a > 0.65 && a < 0.95 {
                assert!(p.stable);
            }
        }
    }
}
