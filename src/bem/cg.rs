//! Constrained conjugate gradient with an active set for the elastic (or pressure-capped)
//! contact of a rigid flat with a half-space (Polonsky & Keer 1999, "A numerical method for
//! solving rough contact problems based on the multi-level multi-summation and conjugate
//! gradient techniques", Wear 231, §3; the cap as in Almqvist, Sahlin, Larsson & Lundberg 2007,
//! "On the dry elasto-plastic contact of nominally flat surfaces", Tribol. Int. 40).
//!
//! Given the separation at first touch s_i = z_max - z_i ≥ 0, the compliance K (u = K p) and
//! either the approach δ (displacement control) or the total force W = A_cell Σ p_i (load
//! control, δ unknown), find the cell pressures p with
//!
//!   g_i = u_i + s_i - δ,   0 ≤ p_i ≤ H,   g_i ≥ 0 and p_i g_i = 0 where p_i < H,
//!
//! i.e. the minimiser of ½ pᵀK p + pᵀ(s - δ) on the box 0 ≤ p ≤ H (H = ∞: elastic). Points at
//! the cap may penetrate (g < 0): the surface there has flowed plastically.
//!
//! Method: CG on the free set F = {0 < p < H}; in load control the gap and the search
//! direction are projected on Σ_F = 0 (the mean gap over F is the approach δ) and the pressure
//! is rescaled to W after each step. Points at a bound whose gap has the wrong sign re-enter
//! with a steepest-descent step and the CG recursion restarts. Stopping test: the relative
//! residual ‖(g on F, min(g, 0) at p = 0, max(g, 0) at p = H)‖₂ / (‖u‖₂ + ‖s‖₂) ≤ tolerance.
//!
//! Every reduction is a sum of fixed chunks in a fixed order, so the result does not depend on
//! the number of threads.

use super::Influence;
use crate::error::{Error, Result};
use rayon::prelude::*;

/// What the rigid flat is given.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Control {
    /// The approach δ from first touch (m).
    Approach(f64),
    /// The total force (N; for a profile, N per unit depth).
    Load(f64),
}

/// Stopping rule and cap.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CgSettings {
    /// Relative residual to stop at.
    pub tolerance: f64,
    pub max_iterations: usize,
    /// Pressure cap H (Pa); `f64::INFINITY` for an elastic solid.
    pub hardness: f64,
}

/// The fields of one solve, reused as the warm start of the next.
#[derive(Debug, Clone)]
pub struct CgState {
    /// Cell pressures (Pa).
    pub p: Vec<f64>,
    /// Deflections u = K p (m).
    pub u: Vec<f64>,
    /// Gaps g = u + s - δ (m).
    pub g: Vec<f64>,
    t: Vec<f64>,
    r: Vec<f64>,
}

impl CgState {
    pub fn new(n: usize) -> CgState {
        CgState { p: vec![0.0; n], u: vec![0.0; n], g: vec![0.0; n], t: vec![0.0; n], r: vec![0.0; n] }
    }
    /// Bytes held by a state of n cells.
    pub fn bytes(n: usize) -> u64 {
        5 * 8 * n as u64
    }
}

/// What one solve found.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CgReport {
    pub iterations: usize,
    pub residual: f64,
    /// The approach δ (given, or found in load control) (m).
    pub approach: f64,
    /// A_cell Σ p (N, or N per unit depth for a profile).
    pub force: f64,
    /// Cells with p > 0.
    pub contact_points: usize,
    /// Cells at the cap p = H.
    pub plastic_points: usize,
}

const CHUNK: usize = 4096;

/// Σ over fixed chunks of `f(i)` (K sums at once), added in chunk order.
fn reduce<const K: usize>(n: usize, f: impl Fn(usize) -> [f64; K] + Sync) -> [f64; K] {
    let parts: Vec<[f64; K]> = (0..n.div_ceil(CHUNK))
        .into_par_iter()
        .map(|c| {
            let mut acc = [0.0; K];
            for i in c * CHUNK..((c + 1) * CHUNK).min(n) {
                let v = f(i);
                for k in 0..K {
                    acc[k] += v[k];
                }
            }
            acc
        })
        .collect();
    let mut total = [0.0; K];
    for p in parts {
        for k in 0..K {
            total[k] += p[k];
        }
    }
    total
}

fn is_free(p: f64, h: f64) -> bool {
    p > 0.0 && p < h
}

/// Solve one contact state; `state.p` is the warm start (all zero: a cold start).
pub fn solve(
    op: &mut Influence,
    s: &[f64],
    control: Control,
    set: &CgSettings,
    state: &mut CgState,
) -> Result<CgReport> {
    let n = s.len();
    let h = set.hardness;
    let area = op.cell_area;
    if state.p.len() != n {
        *state = CgState::new(n);
    }
    initial_guess(op, s, control, h, &mut state.p)?;
    let s_norm = reduce(n, |i| [s[i] * s[i]])[0].sqrt();
    let (mut g_old, mut restart, mut tau) = (1.0, true, 1.0 / op.diagonal);
    let mut approach = if let Control::Approach(d) = control { d } else { 0.0 };
    for it in 0..=set.max_iterations {
        op.conv.apply(&state.p, &mut state.u)?;
        let (p, u) = (&state.p, &state.u);
        let delta0 = approach;
        state.g.par_iter_mut().enumerate().for_each(|(i, g)| *g = u[i] + s[i] - delta0);
        if let Control::Load(_) = control {
            let g = &state.g;
            let [sum, count] = reduce(n, |i| if is_free(p[i], h) { [g[i], 1.0] } else { [0.0; 2] });
            let shift = if count > 0.0 { sum / count } else { 0.0 };
            approach += shift;
            state.g.par_iter_mut().for_each(|g| *g -= shift);
        }
        let g = &state.g;
        let [gg, res, uu] = reduce(n, |i| {
            let (pi, gi) = (p[i], g[i]);
            let r = if is_free(pi, h) {
                gi
            } else if pi <= 0.0 {
                gi.min(0.0)
            } else {
                gi.max(0.0)
            };
            [if is_free(pi, h) { gi * gi } else { 0.0 }, r * r, u[i] * u[i]]
        });
        let scale = uu.sqrt() + s_norm;
        let residual = if scale > 0.0 { res.sqrt() / scale } else { res.sqrt() };
        if !residual.is_finite() {
            return Err(Error::Numerical {
                context: "bem constrained CG".into(),
                detail: format!("residual {residual}"),
            });
        }
        if residual <= set.tolerance {
            return Ok(report(state, h, area, it, residual, approach));
        }
        let beta = if restart { 0.0 } else { gg / g_old };
        g_old = gg;
        state
            .t
            .par_iter_mut()
            .enumerate()
            .for_each(|(i, t)| *t = if is_free(p[i], h) { g[i] + beta * *t } else { 0.0 });
        op.conv.apply(&state.t, &mut state.r)?;
        let (t, r) = (&state.t, &state.r);
        let [sr, sgt, srt, st] =
            reduce(n, |i| if is_free(p[i], h) { [r[i], g[i] * t[i], r[i] * t[i], t[i]] } else { [0.0; 4] });
        let denom = match control {
            Control::Load(_) => {
                let [count] = reduce(n, |i| [if is_free(p[i], h) { 1.0 } else { 0.0 }]);
                srt - if count > 0.0 { sr / count * st } else { 0.0 }
            }
            Control::Approach(_) => srt,
        };
        if denom > 0.0 && sgt.is_finite() {
            tau = sgt / denom;
        }
        restart = step(&mut state.p, g, t, tau, h);
        if let Control::Load(w) = control {
            rescale(&mut state.p, w / area, h);
        }
    }
    Err(Error::NotConverged {
        method: "bem constrained CG".into(),
        detail: format!("{} iterations, tolerance {}", set.max_iterations, set.tolerance),
    })
}

/// A start where the warm start is empty: δ - s over the diagonal (displacement control) or a
/// uniform pressure (load control).
fn initial_guess(op: &Influence, s: &[f64], control: Control, h: f64, p: &mut [f64]) -> Result<()> {
    let total: f64 = p.iter().sum();
    match control {
        Control::Approach(d) => {
            if total <= 0.0 {
                let k = op.diagonal;
                p.par_iter_mut().zip(s.par_iter()).for_each(|(p, &s)| *p = ((d - s).max(0.0) / k).min(h));
            }
        }
        Control::Load(w) => {
            let target = w / op.cell_area;
            if target > h * p.len() as f64 {
                return Err(Error::param(
                    "load",
                    w,
                    &format!("exceeds the fully plastic load H A_0 = {:e} N", h * op.cell_area * p.len() as f64),
                ));
            }
            if total <= 0.0 {
                let mean = target / p.len() as f64;
                p.par_iter_mut().for_each(|p| *p = mean);
            }
            rescale(p, target, h);
        }
    }
    Ok(())
}

/// p ← clamp(p - τ t) on the free set; bound points with a wrong-sign gap take p - τ g.
/// Returns true when some bound point re-entered (the CG recursion restarts).
fn step(p: &mut [f64], g: &[f64], t: &[f64], tau: f64, h: f64) -> bool {
    let entered = AtomicFlag::default();
    p.par_iter_mut().enumerate().for_each(|(i, pi)| {
        if is_free(*pi, h) {
            *pi = (*pi - tau * t[i]).clamp(0.0, h);
        } else if (*pi <= 0.0 && g[i] < 0.0) || (*pi >= h && g[i] > 0.0) {
            *pi = (*pi - tau * g[i]).clamp(0.0, h);
            entered.set();
        }
    });
    entered.get()
}

/// Scale the free pressures so that Σ p = target (capped points stay at H).
fn rescale(p: &mut [f64], target: f64, h: f64) {
    let n = p.len();
    let pr = &*p;
    let [free_sum, capped] = reduce(n, |i| {
        if is_free(pr[i], h) {
            [pr[i], 0.0]
        } else if pr[i] >= h {
            [0.0, 1.0]
        } else {
            [0.0; 2]
        }
    });
    let want = target - if capped > 0.0 { capped * h } else { 0.0 };
    if free_sum > 0.0 {
        let f = (want / free_sum).max(0.0);
        p.par_iter_mut().for_each(|v| {
            if is_free(*v, h) {
                *v = (*v * f).min(h);
            }
        });
    } else if want > 0.0 {
        let open = n as f64 - capped;
        p.par_iter_mut().for_each(|v| {
            if *v < h {
                *v = (want / open).min(h);
            }
        });
    }
}

fn report(state: &CgState, h: f64, area: f64, iterations: usize, residual: f64, approach: f64) -> CgReport {
    let p = &state.p;
    let [sum, contact, plastic] =
        reduce(p.len(), |i| [p[i], if p[i] > 0.0 { 1.0 } else { 0.0 }, if p[i] >= h { 1.0 } else { 0.0 }]);
    CgReport {
        iterations,
        residual,
        approach,
        force: sum * area,
        contact_points: contact as usize,
        plastic_points: plastic as usize,
    }
}

#[derive(Default)]
struct AtomicFlag(std::sync::atomic::AtomicBool);

impl AtomicFlag {
    fn set(&self) {
        self.0.store(true, std::sync::atomic::Ordering::Relaxed);
    }
    fn get(&self) -> bool {
        self.0.load(std::sync::atomic::Ordering::Relaxed)
    }
}
