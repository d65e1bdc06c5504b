//! The earlier constrained CG of [`super::cg`], kept callable ([`super::cg::Method::PolonskyKeer`])
//! so that the `bem` benchmark can put its iteration counts beside the current method's.
//!
//! It solves the same bounded quadratic programme (min ½pᵀKp + pᵀ(s - δ) on 0 ≤ p ≤ H) by
//! Polonsky & Keer 1999 (Wear 231, §3) with restarts: CG on the working set W (free points and
//! bound points whose gap points into the box), the recursion restarted (β = 0) whenever a
//! bound point enters W and whenever a projected step failed to lower f (that step is then
//! halved from the previous iterate: projected steepest descent with backtracking, monotone
//! and convergent). Elastic load control is Polonsky & Keer's own scheme: CG on {p > 0} with
//! the gap and the direction projected on Σ = 0 there, points p = 0 with g < 0 re-entering by
//! p - τ g with a restart, the pressure rescaled to the load after each step. The restarts are
//! why its iteration count grows with the contact area (each step that adds contact points
//! throws the conjugate directions away). Stopping test as in [`super::cg`].

use super::cg::{
    enters, is_free, not_converged, point_residual, reduce, report, rescale, AtomicFlag, CgReport, CgSettings, CgState,
    MAX_HALVINGS, REFRESH,
};
use super::Influence;
use crate::error::{Error, Result};
use rayon::prelude::*;

/// Displacement control: the restarted projected CG of the module doc at the approach `delta`, from the
/// warm start in `state.p` (clamped into the box). Returns (iterations, residual).
pub(super) fn solve_approach(
    op: &mut Influence,
    s: &[f64],
    delta: f64,
    set: &CgSettings,
    max_iterations: usize,
    state: &mut CgState,
) -> Result<(usize, f64)> {
    let n = s.len();
    let h = set.hardness;
    state.approach = delta;
    let total = reduce(n, |i| [state.p[i]])[0];
    if total > 0.0 {
        state.p.par_iter_mut().for_each(|p| *p = p.clamp(0.0, h));
    } else {
        let k = op.diagonal;
        state.p.par_iter_mut().zip(s.par_iter()).for_each(|(p, &s)| *p = ((delta - s).max(0.0) / k).min(h));
    }
    state.t.par_iter_mut().for_each(|t| *t = 0.0);
    let s_norm = reduce(n, |i| [s[i] * s[i]])[0].sqrt();
    let (mut gg_old, mut restart, mut tau) = (1.0, true, 0.0);
    // `fresh`: u must be recomputed as K p; `since`: iterations since the last fresh u.
    let (mut fresh, mut since) = (true, 0usize);
    let (mut f_old, mut halvings) = (f64::INFINITY, 0usize);
    let mut iterations = 0;
    loop {
        if fresh || since >= REFRESH {
            op.conv.apply(&state.p, &mut state.u)?;
            (fresh, since) = (false, 0);
        }
        let (p, u) = (&state.p, &state.u);
        state.g.par_iter_mut().enumerate().for_each(|(i, g)| *g = u[i] + s[i] - delta);
        let g = &state.g;
        let [f, fscale, res, uu] = reduce(n, |i| {
            let (pi, gi) = (p[i], g[i]);
            let r = point_residual(pi, gi, h);
            let b = s[i] - delta;
            [pi * (0.5 * u[i] + b), pi.abs() * (0.5 * u[i].abs() + b.abs()), r * r, u[i] * u[i]]
        });
        let scale = uu.sqrt() + s_norm;
        let residual = if scale > 0.0 { res.sqrt() / scale } else { res.sqrt() };
        if !residual.is_finite() || !f.is_finite() {
            return Err(Error::Numerical {
                context: "bem constrained CG".into(),
                detail: format!("residual {residual}, objective {f}"),
            });
        }
        // The safeguard: a projected step that raised f is halved from the previous iterate.
        if f > f_old + 1e-13 * fscale && halvings < MAX_HALVINGS && tau > 0.0 {
            halvings += 1;
            tau *= 0.5;
            let (prev, t) = (&state.previous, &state.t);
            state.p.par_iter_mut().enumerate().for_each(|(i, p)| *p = (prev[i] - tau * t[i]).clamp(0.0, h));
            (fresh, restart) = (true, true);
            iterations += 1;
            if iterations > max_iterations {
                return Err(not_converged(set, residual));
            }
            continue;
        }
        halvings = 0;
        if residual <= set.tolerance {
            if since == 0 {
                return Ok((iterations, residual));
            }
            // Accept only on a fresh product.
            fresh = true;
            continue;
        }
        if iterations >= max_iterations {
            return Err(not_converged(set, residual));
        }
        iterations += 1;
        f_old = f;
        let [gg, entering] = reduce(n, |i| {
            let (pi, gi) = (p[i], g[i]);
            if is_free(pi, h) {
                [gi * gi, 0.0]
            } else if enters(pi, gi, h) {
                [gi * gi, 1.0]
            } else {
                [0.0; 2]
            }
        });
        let beta = if restart || entering > 0.0 { 0.0 } else { gg / gg_old };
        gg_old = gg;
        state.t.par_iter_mut().enumerate().for_each(|(i, t)| {
            let (pi, gi) = (p[i], g[i]);
            *t = if is_free(pi, h) || enters(pi, gi, h) { gi + beta * *t } else { 0.0 };
        });
        op.conv.apply(&state.t, &mut state.r)?;
        let (t, r) = (&state.t, &state.r);
        let [gt, tkt] = reduce(n, |i| [g[i] * t[i], r[i] * t[i]]);
        tau = if tkt > 0.0 && gt.is_finite() {
            gt / tkt
        } else {
            // No curvature along t (the mean mode of a periodic surface): f is linear there,
            // so go as far as the box allows.
            t.par_iter()
                .zip(p.par_iter())
                .map(|(&ti, &pi)| {
                    if ti > 0.0 {
                        pi / ti
                    } else if ti < 0.0 && h.is_finite() {
                        (pi - h) / ti
                    } else {
                        0.0
                    }
                })
                .reduce(|| 0.0, f64::max)
        };
        state.previous.par_iter_mut().zip(state.p.par_iter()).for_each(|(q, p)| *q = *p);
        let clipped = AtomicFlag::default();
        state.p.par_iter_mut().enumerate().for_each(|(i, pi)| {
            if t[i] != 0.0 {
                let v = *pi - tau * t[i];
                let c = v.clamp(0.0, h);
                if c != v {
                    clipped.set();
                }
                *pi = c;
            }
        });
        restart = false;
        if clipped.get() {
            fresh = true;
        } else {
            state.u.par_iter_mut().zip(r.par_iter()).for_each(|(u, r)| *u -= tau * r);
            since += 1;
        }
    }
}

/// Elastic load control (H = ∞), Polonsky & Keer's own scheme: CG on the contact set
/// {p > 0} with the gap and the direction projected on Σ = 0 there (the mean gap over the
/// contact is the approach δ), points p = 0 with g < 0 re-entering by p - τ g with a restart,
/// and the pressure rescaled to the load after each step, so the force is the load exactly.
pub(super) fn solve_load_elastic(
    op: &mut Influence,
    s: &[f64],
    w: f64,
    set: &CgSettings,
    state: &mut CgState,
) -> Result<CgReport> {
    let n = s.len();
    let area = op.cell_area;
    let target = w / area;
    let total = reduce(n, |i| [state.p[i]])[0];
    if total <= 0.0 {
        state.p.par_iter_mut().for_each(|p| *p = target / n as f64);
    }
    rescale(&mut state.p, target);
    let s_norm = reduce(n, |i| [s[i] * s[i]])[0].sqrt();
    let (mut g_old, mut restart, mut tau) = (1.0, true, 1.0 / op.diagonal);
    let mut approach = 0.0;
    for it in 0..=set.max_iterations {
        op.conv.apply(&state.p, &mut state.u)?;
        let (p, u) = (&state.p, &state.u);
        let [sum, count] = reduce(n, |i| if p[i] > 0.0 { [u[i] + s[i], 1.0] } else { [0.0; 2] });
        approach = if count > 0.0 { sum / count } else { 0.0 };
        let delta = approach;
        state.g.par_iter_mut().enumerate().for_each(|(i, g)| *g = u[i] + s[i] - delta);
        let g = &state.g;
        let [gg, res, uu] = reduce(n, |i| {
            let r = point_residual(p[i], g[i], f64::INFINITY);
            [if p[i] > 0.0 { g[i] * g[i] } else { 0.0 }, r * r, u[i] * u[i]]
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
            state.approach = approach;
            return Ok(report(state, f64::INFINITY, area, it, residual, approach));
        }
        let beta = if restart { 0.0 } else { gg / g_old };
        g_old = gg;
        state.t.par_iter_mut().enumerate().for_each(|(i, t)| *t = if p[i] > 0.0 { g[i] + beta * *t } else { 0.0 });
        op.conv.apply(&state.t, &mut state.r)?;
        let (t, r) = (&state.t, &state.r);
        let [sr, sgt, srt, st, count] =
            reduce(n, |i| if p[i] > 0.0 { [r[i], g[i] * t[i], r[i] * t[i], t[i], 1.0] } else { [0.0; 5] });
        let denom = srt - if count > 0.0 { sr / count * st } else { 0.0 };
        if denom > 0.0 && sgt.is_finite() {
            tau = sgt / denom;
        }
        let entered = AtomicFlag::default();
        state.p.par_iter_mut().enumerate().for_each(|(i, pi)| {
            if *pi > 0.0 {
                *pi = (*pi - tau * t[i]).max(0.0);
            } else if g[i] < 0.0 {
                *pi = -tau * g[i];
                entered.set();
            }
        });
        restart = entered.get();
        rescale(&mut state.p, target);
    }
    state.approach = approach;
    Err(not_converged(set, f64::NAN))
}
