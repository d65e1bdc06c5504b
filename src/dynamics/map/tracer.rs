//! Pseudo-arclength continuation of a curve F(z) = 0, F: ℝᴺ⁺¹ → ℝᴺ (the extended systems of
//! the (Ω, F̂) map: a periodic orbit and one scalar condition, continued in both parameters).
//!
//! Given: a [`System`] returning F and its N × (N+1) Jacobian J; a converged point z₀ and a
//! direction. Computed: the points and unit tangents of the curve until it leaves a box on
//! chosen components, closes on itself, exceeds a point budget or cannot be continued; the
//! reason is returned with the points ([`StopReason`]), so a curve never ends silently.
//!
//! Method (Keller 1977; Allgower & Georg 1990, ch. 2): tangent t = null vector of J from
//! [J; t_prevᵀ] t = e_{N+1}; predictor z_p = z + h t; Newton corrector on
//! [F(z); t·(z − z_p)] = 0. Steps grow ×1.5 after ≤ 3 iterations, shrink ×0.6 after more than
//! 6, halve after failure or a turn of the tangent above `max_turn`. The crossing of a box
//! face is found by Newton on [F(z); z_c − bound] = 0 from the linear interpolation.

use crate::error::{Error, Result};
use nalgebra::{DMatrix, DVector};

/// An underdetermined system F(z) = 0 with N equations in N + 1 unknowns.
pub trait System {
    /// F(z) and its Jacobian (N × (N+1)).
    fn evaluate(&self, z: &DVector<f64>) -> Result<(DVector<f64>, DMatrix<f64>)>;
}

/// A face of the box the curve must stay in: component `index` within [lo, hi].
#[derive(Debug, Clone)]
pub struct Bound {
    pub index: usize,
    pub lo: f64,
    pub hi: f64,
    /// Name used in the stop reason ("omega", "force").
    pub name: &'static str,
}

#[derive(Debug, Clone)]
pub struct TraceSettings {
    pub initial_step: f64,
    pub min_step: f64,
    pub max_step: f64,
    /// Newton converged when the max-norm of the update is below this.
    pub tolerance: f64,
    pub max_newton: usize,
    pub max_points: usize,
    /// Largest accepted angle between successive tangents (rad).
    pub max_turn: f64,
    pub bounds: Vec<Bound>,
}

impl Default for TraceSettings {
    fn default() -> Self {
        TraceSettings {
            initial_step: 0.005,
            min_step: 1e-6,
            max_step: 0.04,
            tolerance: 1e-8,
            max_newton: 10,
            max_points: 600,
            max_turn: 0.2,
            bounds: vec![],
        }
    }
}

/// Why a curve ends (each end of every curve of the map carries one).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(tag = "reason", rename_all = "snake_case")]
pub enum StopReason {
    /// The curve leaves the parameter box through `parameter` = `value`.
    Boundary { parameter: String, value: f64 },
    /// The curve returned to its first point (a closed curve).
    Closed,
    /// The point budget was exhausted.
    PointLimit { points: usize },
    /// The continuation could not go on: step below the minimum, singular system, failed
    /// integration; `detail` says which.
    Failed { detail: String },
}

/// A traced curve.
#[derive(Debug, Clone)]
pub struct Traced {
    pub points: Vec<DVector<f64>>,
    pub tangents: Vec<DVector<f64>>,
    pub stop: StopReason,
}

fn max_abs(v: &DVector<f64>) -> f64 {
    v.iter().fold(0.0, |m, a| m.max(a.abs()))
}

fn singular(context: &str) -> Error {
    Error::Numerical { context: context.into(), detail: "singular bordered Jacobian".into() }
}

/// Newton on the square system [F(z); row·z − value] = 0 from `guess`.
pub fn correct(
    system: &dyn System,
    guess: &DVector<f64>,
    row: &DVector<f64>,
    value: f64,
    s: &TraceSettings,
) -> Result<(DVector<f64>, usize)> {
    let mut z = guess.clone();
    let n = z.len();
    let mut last = f64::INFINITY;
    for it in 1..=s.max_newton {
        let (f, j) = system.evaluate(&z)?;
        let mut a = DMatrix::zeros(n, n);
        a.view_mut((0, 0), (n - 1, n)).copy_from(&j);
        let mut rhs = DVector::zeros(n);
        rhs.rows_mut(0, n - 1).copy_from(&(-&f));
        for k in 0..n {
            a[(n - 1, k)] = row[k];
        }
        rhs[n - 1] = value - row.dot(&z);
        let dz = a.lu().solve(&rhs).ok_or_else(|| singular("map corrector"))?;
        let size = max_abs(&dz);
        if !size.is_finite() || (it > 2 && size > 2.0 * last) {
            break;
        }
        last = size;
        z += &dz;
        if size < s.tolerance {
            return Ok((z, it));
        }
    }
    Err(Error::NotConverged { method: "map corrector".into(), detail: format!("{} Newton iterations", s.max_newton) })
}

/// Unit tangent at z (null vector of J), oriented along `orient`.
pub fn tangent(system: &dyn System, z: &DVector<f64>, orient: &DVector<f64>) -> Result<DVector<f64>> {
    let (_, j) = system.evaluate(z)?;
    let n = z.len();
    let mut a = DMatrix::zeros(n, n);
    a.view_mut((0, 0), (n - 1, n)).copy_from(&j);
    for k in 0..n {
        a[(n - 1, k)] = orient[k];
    }
    let mut rhs = DVector::zeros(n);
    rhs[n - 1] = 1.0;
    let t = a.lu().solve(&rhs).ok_or_else(|| singular("map tangent"))?;
    let norm = t.norm();
    if !(norm.is_finite() && norm > 0.0) {
        return Err(singular("map tangent"));
    }
    let t = t / norm;
    Ok(if t.dot(orient) < 0.0 { -t } else { t })
}

/// One predictor-corrector step of length h from (z, t): the new point, its tangent and the
/// Newton iterations.
pub fn step(
    system: &dyn System,
    z: &DVector<f64>,
    t: &DVector<f64>,
    h: f64,
    s: &TraceSettings,
) -> Result<(DVector<f64>, DVector<f64>, usize)> {
    let zp = z + h * t;
    let (znew, it) = correct(system, &zp, t, t.dot(&zp), s)?;
    let tnew = tangent(system, &znew, t)?;
    Ok((znew, tnew, it))
}

fn outside(z: &DVector<f64>, bounds: &[Bound]) -> Option<(usize, f64)> {
    bounds.iter().enumerate().find_map(|(k, b)| {
        if z[b.index] > b.hi {
            Some((k, b.hi))
        } else if z[b.index] < b.lo {
            Some((k, b.lo))
        } else {
            None
        }
    })
}

/// Trace from the converged point `z0` along `t0` (unit, oriented) until a stop.
pub fn trace(system: &dyn System, z0: &DVector<f64>, t0: &DVector<f64>, s: &TraceSettings) -> Traced {
    let mut points = vec![z0.clone()];
    let mut tangents = vec![t0.clone()];
    let mut h = s.initial_step.min(s.max_step);
    let mut travelled = 0.0;
    while points.len() < s.max_points {
        let (z, t) = (points.last().unwrap().clone(), tangents.last().unwrap().clone());
        let attempt = step(system, &z, &t, h, s).and_then(|r| {
            if r.1.dot(&t) < s.max_turn.cos() {
                Err(Error::Other("tangent turned too far".into()))
            } else {
                Ok(r)
            }
        });
        let (zn, tn, it) = match attempt {
            Ok(r) => r,
            Err(e) => {
                h *= 0.5;
                if h < s.min_step {
                    let detail = format!("step below {:e} after {} points: {e}", s.min_step, points.len());
                    return Traced { points, tangents, stop: StopReason::Failed { detail } };
                }
                continue;
            }
        };
        if let Some((k, bound)) = outside(&zn, &s.bounds) {
            let b = &s.bounds[k];
            let w = (bound - z[b.index]) / (zn[b.index] - z[b.index]);
            let guess = &z + w * (&zn - &z);
            let mut row = DVector::zeros(z.len());
            row[b.index] = 1.0;
            let stop = StopReason::Boundary { parameter: b.name.to_string(), value: bound };
            match correct(system, &guess, &row, bound, s).and_then(|(ze, _)| Ok((tangent(system, &ze, &tn)?, ze))) {
                Ok((te, ze)) => {
                    points.push(ze);
                    tangents.push(te);
                }
                Err(_) => {
                    points.push(guess);
                    tangents.push(tn);
                }
            }
            return Traced { points, tangents, stop };
        }
        travelled += h;
        let back = (&zn - z0).norm();
        if points.len() > 4 && travelled > 4.0 * h && back < 0.6 * h {
            points.push(zn);
            tangents.push(tn);
            points.push(z0.clone());
            tangents.push(t0.clone());
            return Traced { points, tangents, stop: StopReason::Closed };
        }
        points.push(zn);
        tangents.push(tn);
        h = if it <= 3 {
            (1.5 * h).min(s.max_step)
        } else if it > 6 {
            0.6 * h
        } else {
            h
        };
    }
    let stop = StopReason::PointLimit { points: points.len() };
    Traced { points, tangents, stop }
}

/// Trace both ways from a converged point: backwards along −t0, then forwards along t0.
/// Returns the joined curve (backward part reversed) and the two stop reasons (start, end).
/// A direction that leaves the box at once (the seed on a face) gives that face as its reason.
pub fn trace_both(system: &dyn System, z0: &DVector<f64>, t0: &DVector<f64>, s: &TraceSettings) -> Joined {
    let leaves = |t: &DVector<f64>| {
        s.bounds.iter().find_map(|b| {
            let on_hi = (z0[b.index] - b.hi).abs() <= 1e-12 * (1.0 + b.hi.abs()) && t[b.index] > 0.0;
            let on_lo = (z0[b.index] - b.lo).abs() <= 1e-12 * (1.0 + b.lo.abs()) && t[b.index] < 0.0;
            (on_hi || on_lo)
                .then(|| StopReason::Boundary { parameter: b.name.to_string(), value: if on_hi { b.hi } else { b.lo } })
        })
    };
    let forward = match leaves(t0) {
        Some(stop) => Traced { points: vec![z0.clone()], tangents: vec![t0.clone()], stop },
        None => trace(system, z0, t0, s),
    };
    if forward.stop == StopReason::Closed {
        return Joined {
            points: forward.points,
            tangents: forward.tangents,
            start: StopReason::Closed,
            end: StopReason::Closed,
        };
    }
    let minus = -t0;
    let backward = match leaves(&minus) {
        Some(stop) => Traced { points: vec![z0.clone()], tangents: vec![minus.clone()], stop },
        None => trace(system, z0, &minus, s),
    };
    let mut points: Vec<DVector<f64>> = backward.points.iter().skip(1).rev().cloned().collect();
    let mut tangents: Vec<DVector<f64>> = backward.tangents.iter().skip(1).rev().map(|t| -t).collect();
    points.extend(forward.points);
    tangents.extend(forward.tangents);
    Joined { points, tangents, start: backward.stop, end: forward.stop }
}

/// A curve traced both ways, tangents oriented from start to end.
#[derive(Debug, Clone)]
pub struct Joined {
    pub points: Vec<DVector<f64>>,
    pub tangents: Vec<DVector<f64>>,
    pub start: StopReason,
    pub end: StopReason,
}

/// Locate a zero of `test(z, t)` between point `k` and `k + 1` of a curve (values of opposite
/// sign) by the Illinois variant of regula falsi on the step length from point k.
pub fn locate(
    system: &dyn System,
    curve: &Joined,
    k: usize,
    test: &dyn Fn(&DVector<f64>, &DVector<f64>) -> f64,
    s: &TraceSettings,
) -> Result<(DVector<f64>, DVector<f64>)> {
    let (z, t) = (&curve.points[k], &curve.tangents[k]);
    let h = t.dot(&(&curve.points[k + 1] - z));
    let (flo, fhi) = (test(z, t), test(&curve.points[k + 1], &curve.tangents[k + 1]));
    let best = crate::dynamics::illinois::illinois(
        |c| {
            let (zc, tc, _) = step(system, z, t, c, s)?;
            Ok((test(&zc, &tc), (zc, tc)))
        },
        (0.0, h),
        (flo, fhi),
        1e-12,
        1e-12,
    )?;
    Ok(best.unwrap_or_else(|| (curve.points[k + 1].clone(), curve.tangents[k + 1].clone())))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The circle z₀² + z₁² = 1: closed, and stops at a box face with the crossing on the face.
    struct Circle;
    impl System for Circle {
        fn evaluate(&self, z: &DVector<f64>) -> Result<(DVector<f64>, DMatrix<f64>)> {
            let f = DVector::from_element(1, z[0] * z[0] + z[1] * z[1] - 1.0);
            Ok((f, DMatrix::from_row_slice(1, 2, &[2.0 * z[0], 2.0 * z[1]])))
        }
    }

    #[test]
    fn circle_closes_and_stops_on_a_face() {
        let s = TraceSettings { max_step: 0.1, tolerance: 1e-12, ..Default::default() };
        let z0 = DVector::from_vec(vec![1.0, 0.0]);
        let t0 = DVector::from_vec(vec![0.0, 1.0]);
        let c = trace(&Circle, &z0, &t0, &s);
        assert_eq!(c.stop, StopReason::Closed);
        for p in &c.points {
            assert!((p.norm() - 1.0).abs() < 1e-10, "on the circle to Newton's tolerance: {p}");
        }
        let bounded = TraceSettings { bounds: vec![Bound { index: 1, lo: -2.0, hi: 0.5, name: "y" }], ..s };
        let c = trace_both(&Circle, &z0, &t0, &bounded);
        // exact: the face y = 0.5 meets the circle at x = √0.75, reached going forwards.
        let last = c.points.last().unwrap();
        assert!((last[1] - 0.5).abs() < 1e-12 && (last[0] - 0.75f64.sqrt()).abs() < 1e-10, "{last}");
        assert_eq!(c.end, StopReason::Boundary { parameter: "y".into(), value: 0.5 });
    }
}
