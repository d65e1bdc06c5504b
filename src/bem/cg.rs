//! Constrained conjugate gradient for the elastic (or pressure-capped, elastic-perfectly-plastic)
//! contact of a rigid flat with a half-space: the bound-constrained CG without restarts of
//! Bugnicourt, Sainsot, Dureisseix, Gauthier & Lubrecht 2018 ("FFT-based methods for solving a
//! rough adhesive contact: description and convergence study", Tribol. Lett. 66, 29; their
//! algorithm without adhesion), on the pressures, with the Fourier preconditioner of
//! [`super::precondition`], generalised to the box 0 ≤ p ≤ H (the cap as in Almqvist, Sahlin,
//! Larsson & Lundberg 2007, Tribol. Int. 40) and safeguarded to be monotone (Moré & Toraldo
//! 1991, "On the solution of large quadratic programming problems with bound constraints",
//! SIAM J. Optim. 1). The earlier Polonsky & Keer 1999 CG with restarts is
//! [`super::polonsky_keer`] ([`Method::PolonskyKeer`]).
//!
//! Given the separation at first touch s_i = z_max - z_i ≥ 0, the compliance K (u = K p) and
//! the approach δ, the cell pressures p minimise
//!
//!   f(p) = ½ pᵀK p + pᵀ(s - δ)   on the box 0 ≤ p ≤ H   (H = ∞: elastic),
//!
//! whose gradient is the gap g = u + s - δ. Its optimality conditions are the three sets of
//! the capped contact: p = 0 with g ≥ 0 (open), 0 < p < H with g = 0 (elastic contact),
//! p = H with g ≤ 0 (at the cap: the surface there has flowed plastically and may penetrate).
//!
//! Method (displacement control). The working set W holds the free points 0 < p < H and the
//! bound points whose gap points into the box (p = 0 with g < 0, p = H with g > 0); r is g on W
//! and 0 elsewhere, z = P_W M⁻¹ r its preconditioned form (M⁻¹ ≈ K⁻¹ in Fourier space). The
//! direction is t = z + β t on W (0 elsewhere) with Polak-Ribière's β = max(0, zᵀ(r - r_old) /
//! z_oldᵀr_old), the exact step τ = gᵀt / tᵀK t, then the projection p ← clamp(p - τ t, 0, H).
//! The conjugate directions are not reset when W changes (a point entering or leaving the
//! contact or the cap): that is what keeps the count flat in the contact fraction, where the
//! restart at every entering point threw them away at every iteration that added contact. β is
//! set to 0 when t would not be a clear descent direction (gᵀt < ½ zᵀr) and after a safeguard
//! step: a projected step that raised f is halved from the previous iterate (at most 40 times).
//! When the projection clipped nothing the deflection is updated as u ← u - τ K t (one product
//! by K and one by M⁻¹ per iteration), with a fresh u = K p after a clipped step, every
//! [`REFRESH`] iterations and before the answer is accepted.
//!
//! Why it terminates: every accepted iterate but the round-off-level ones lowers f (an
//! unclipped exact step along a descent direction lowers f by (gᵀt)² / (2 tᵀKt) > 0; a clipped
//! one that did not is halved back towards p, where a short projected step along a descent
//! direction lowers f), f is bounded below on the box, and a projected descent method with
//! this sufficient decrease converges to a point that meets the optimality conditions (Moré &
//! Toraldo 1991, §2). The solve stops at the stopping test below or, as a hard bound, after
//! `max_iterations` with [`Error::NotConverged`]. (The proof is for the projected-gradient
//! steps the safeguard falls back to; between them the Polak-Ribière directions are kept only
//! while they are clear descent directions, gᵀt ≥ ½ zᵀr, so each unclipped step still lowers
//! f; the iteration bound is what guarantees that every solve ends.)
//!
//! Load control (the total force W = A_cell Σ p given, δ unknown). Elastic: the same CG on the
//! hyperplane Σ p = W / A_cell (Bugnicourt et al.'s mean-value variant): δ is the mean of u + s
//! over the contact {p > 0}, r and the direction are centred on W (Σ_W r = Σ_W t = 0), and the
//! pressures are rescaled to the load after each step, so the force is W exactly (no
//! safeguard there: the rescaling breaks the monotone decrease, and termination rests on the
//! stopping test or the `max_iterations` bound alone). Capped: the
//! force F(δ) of the displacement solution is continuous and non-decreasing in δ, so δ is found
//! by a bracketed secant (Illinois) iteration on F(δ) = W, each evaluation a displacement solve
//! of the method above warm-started from the last (the rescaling would push points through the
//! cap).
//!
//! Stopping test: the relative residual ‖(g on the free set, min(g, 0) at p = 0, max(g, 0) at
//! p = H)‖₂ / (‖u‖₂ + ‖s‖₂) ≤ tolerance, checked on a freshly computed u; in capped load
//! control also |F - W| ≤ tolerance · W.
//!
//! Warm start. A solve starts from `state.p` (clamped into the box); the drivers' sweeps put
//! there the secant prediction along the branch of the two steps before
//! ([`CgState::follow_branch`], [`super::secant`]), else it is the last solution.
//!
//! Measured (`roughcontact bench --section bem`, docs/solvers.md): 8-62 iterations per step
//! from 0.1 % to 98 % contact on 128² (spectral and W-M, periodic and free), against 15-382
//! for the restarted CG; with the branch predictor, on 512² 14-52 periodic (spectral and W-M,
//! 0.08 % to 99 %) against 27-1273 and 16-56 free (with the padded preconditioner of
//! [`super::precondition`]; spectral to 70 %, W-M to 97.5 %), on 1024² 17-58 periodic against
//! 35-1593 and 17-75 free (without the predictor one W-M periodic step at 44.6 % contact took
//! 105); 21-24 per step on 4096² (12-16 s a step on the idle 2-core machine), 46 on a cold
//! 8192² step (8.06 GB peak, as estimated).
//!
//! Every reduction is a sum of fixed chunks in a fixed order, so the result does not depend on
//! the number of threads.

use super::precondition::{preconditioner_bytes, Preconditioner};
use super::secant::Secant;
use super::{polonsky_keer, Influence};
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
    /// Iterations (FFT products of the search direction) allowed per solve; in load control,
    /// for all the evaluations of F(δ) of one load together.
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
    /// The approach of the last solve (m); 0 before the first.
    pub approach: f64,
    pub(super) t: Vec<f64>,
    pub(super) r: Vec<f64>,
    pub(super) previous: Vec<f64>,
    /// The projected gradient of the previous iteration (Polak-Ribière's β).
    pub(super) r_old: Vec<f64>,
    /// The Fourier preconditioner of the grid, made at the first solve.
    pub(super) precond: PreconditionerCache,
    /// Whether `u` is the product K p of the current `p` (as the last accepted solve left it).
    u_matches: bool,
    /// Whether the next solve may start from that `u` ([`CgState::reuse_deflection`]).
    reuse: bool,
    /// Whether a displacement solve may end on its updated `u` ([`CgState::accept_updated`]).
    accept_updated: bool,
    /// The secant predictor of the next displacement solve's start ([`CgState::follow_branch`]).
    branch: Option<Secant>,
}

/// A [`Preconditioner`] kept with the state; a clone starts without one (it is rebuilt).
#[derive(Default)]
pub(super) struct PreconditionerCache(pub(super) Option<Preconditioner>);

impl Clone for PreconditionerCache {
    fn clone(&self) -> Self {
        PreconditionerCache(None)
    }
}

impl std::fmt::Debug for PreconditionerCache {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match &self.0 {
            Some(m) => write!(f, "Preconditioner {:?}", m.grid()),
            None => write!(f, "no preconditioner"),
        }
    }
}

impl CgState {
    pub fn new(n: usize) -> CgState {
        CgState {
            p: vec![0.0; n],
            u: vec![0.0; n],
            g: vec![0.0; n],
            approach: 0.0,
            t: vec![0.0; n],
            r: vec![0.0; n],
            previous: vec![0.0; n],
            r_old: vec![0.0; n],
            precond: PreconditionerCache(None),
            u_matches: false,
            reuse: false,
            accept_updated: false,
            branch: None,
        }
    }

    /// Lets the next solve start from the stored deflection instead of a fresh product u = K p:
    /// the caller states that it has not changed `p` since the last solve returned (the gaps
    /// and the separation may change: u depends on p only). Without effect when that solve did
    /// not end on a fresh product (only an accepted displacement solve does), and for one solve
    /// only. It saves one FFT product per solve of a sequence that changes only s or δ, as the
    /// adhesive outer iteration does ([`super::adhesive`]); the u it starts from is bit for bit
    /// the one a fresh product would give (the same product of the same p), unless that solve
    /// ended on an updated u ([`CgState::accept_updated`]).
    pub fn reuse_deflection(&mut self) {
        self.reuse = self.u_matches;
    }

    /// Lets every later displacement solve end on its incrementally updated u (u ← u - τ K t,
    /// fewer than [`REFRESH`] updates since the last product) instead of checking the converged
    /// iterate on a fresh product u = K p: u then equals K p only to the round-off of those
    /// updates (about 1e-16 relative each), and the solve saves one FFT product. For callers
    /// whose tolerance is far above that round-off and that solve many times from a close
    /// start, as the inner solves of the adhesive outer iteration ([`super::adhesive`]).
    pub fn accept_updated(&mut self, on: bool) {
        self.accept_updated = on;
    }
    /// Lets every later displacement solve of the Bugnicourt CG start from the secant
    /// prediction along the branch of the last two solved states ([`super::secant`]) instead of
    /// the last state's pressures: for a sweep whose caller does not change `p` between solves
    /// (the drivers' [`super::Problem::run_each`]). Only the start moves; the problem is convex,
    /// so the answer is the same to the stopping tolerance.
    pub fn follow_branch(&mut self) {
        self.branch.get_or_insert_with(Secant::new);
    }

    /// Bytes held by a state of n cells (with its preconditioner; without the branch
    /// predictor's previous state, [`Secant::bytes`], held once [`CgState::follow_branch`] is on).
    pub fn bytes(n: usize) -> u64 {
        7 * 8 * n as u64 + preconditioner_bytes(n)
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
/// Iterations between fresh products u = K p when u is updated incrementally.
pub const REFRESH: usize = 32;
/// Consecutive step halvings before a non-decreasing step is accepted (round-off level).
pub(super) const MAX_HALVINGS: usize = 40;

/// Σ over fixed chunks of `f(i)` (K sums at once), added in chunk order.
pub(super) fn reduce<const K: usize>(n: usize, f: impl Fn(usize) -> [f64; K] + Sync) -> [f64; K] {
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

/// The dot products aᵀb of all `pairs` (slices of one length) in one pass over the cells, each
/// summed as [`reduce`] sums it (bit for bit one `reduce` per pair): a chunk of every pair is
/// read while it is in cache.
pub(super) fn dots(pairs: &[(&[f64], &[f64])]) -> Vec<f64> {
    let n = pairs.first().map_or(0, |(a, _)| a.len());
    let parts: Vec<Vec<f64>> = (0..n.div_ceil(CHUNK))
        .into_par_iter()
        .map(|c| {
            let cells = c * CHUNK..((c + 1) * CHUNK).min(n);
            pairs
                .iter()
                .map(|(a, b)| a[cells.clone()].iter().zip(&b[cells.clone()]).fold(0.0, |s, (x, y)| s + x * y))
                .collect()
        })
        .collect();
    let mut total = vec![0.0; pairs.len()];
    for part in parts {
        total.iter_mut().zip(part).for_each(|(t, v)| *t += v);
    }
    total
}

pub(super) fn is_free(p: f64, h: f64) -> bool {
    p > 0.0 && p < h
}

/// A bound point whose gap points into the box (it may leave its bound).
pub(super) fn enters(p: f64, g: f64, h: f64) -> bool {
    (p <= 0.0 && g < 0.0) || (p >= h && g > 0.0)
}

/// The optimality residual of one point (zero when its condition holds).
pub(super) fn point_residual(p: f64, g: f64, h: f64) -> f64 {
    if is_free(p, h) {
        g
    } else if p <= 0.0 {
        g.min(0.0)
    } else {
        g.max(0.0)
    }
}

/// The constrained CG variant.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Method {
    /// Projected CG without restarts (this module; Bugnicourt et al. 2018).
    #[default]
    Bugnicourt,
    /// The earlier Polonsky-Keer CG with restarts ([`super::polonsky_keer`]), kept for the
    /// benchmark's side-by-side iteration counts.
    PolonskyKeer,
}

/// A displacement solve: (op, s, δ, settings, iteration budget, state) -> (iterations, residual).
type ApproachSolve = fn(&mut Influence, &[f64], f64, &CgSettings, usize, &mut CgState) -> Result<(usize, f64)>;

/// Solve one contact state; `state.p` is the warm start (all zero: a cold start).
pub fn solve(
    op: &mut Influence,
    s: &[f64],
    control: Control,
    set: &CgSettings,
    state: &mut CgState,
) -> Result<CgReport> {
    solve_with(Method::default(), op, s, control, set, state)
}

/// [`solve`] by the given variant.
pub fn solve_with(
    method: Method,
    op: &mut Influence,
    s: &[f64],
    control: Control,
    set: &CgSettings,
    state: &mut CgState,
) -> Result<CgReport> {
    let n = s.len();
    if state.p.len() != n {
        *state = CgState::new(n);
    }
    if method == Method::Bugnicourt && state.precond.0.as_ref().is_none_or(|m| m.grid() != op.conv.active()) {
        state.precond = PreconditionerCache(Some(Preconditioner::new(op)?));
    }
    let approach: ApproachSolve = match method {
        Method::Bugnicourt => solve_approach,
        Method::PolonskyKeer => polonsky_keer::solve_approach,
    };
    // Only a Bugnicourt displacement solve starts from a reused u; every solve but an
    // accepted one of those leaves u unknown.
    let reuse = std::mem::take(&mut state.reuse) && method == Method::Bugnicourt;
    state.u_matches = false;
    match control {
        Control::Approach(d) => {
            // The predicted start: its u is not the stored one.
            let predicted = method == Method::Bugnicourt
                && state.branch.as_mut().is_some_and(|b| b.predict(state.approach, d, &mut state.p));
            state.reuse = reuse && !predicted;
            let solved = approach(op, s, d, set, set.max_iterations, state);
            state.reuse = false;
            let (iterations, residual) = solved?;
            state.u_matches = method == Method::Bugnicourt;
            Ok(report(state, set.hardness, op.cell_area, iterations, residual, d))
        }
        Control::Load(w) if set.hardness.is_infinite() => match method {
            Method::Bugnicourt => solve_load_elastic(op, s, w, set, state),
            Method::PolonskyKeer => polonsky_keer::solve_load_elastic(op, s, w, set, state),
        },
        Control::Load(w) => solve_load(approach, op, s, w, set, state),
    }
}

/// Displacement control: the projected CG without restarts of the module doc at the approach
/// `delta`, from the warm start in `state.p` (clamped into the box). Returns (iterations,
/// residual).
fn solve_approach(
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
    // A reused u (CgState::reuse_deflection) holds while the clamp changes no p.
    let mut reused = std::mem::take(&mut state.reuse) && total > 0.0;
    if total > 0.0 {
        let clipped = AtomicFlag::default();
        state.p.par_iter_mut().for_each(|p| {
            let c = p.clamp(0.0, h);
            if c != *p {
                clipped.set();
            }
            *p = c;
        });
        reused &= !clipped.get();
    } else {
        let k = op.diagonal;
        state.p.par_iter_mut().zip(s.par_iter()).for_each(|(p, &s)| *p = ((delta - s).max(0.0) / k).min(h));
        // No cell touches yet: u = K 0 = 0 without a product.
        if reduce(n, |i| [state.p[i]])[0] == 0.0 {
            state.u.par_iter_mut().for_each(|u| *u = 0.0);
            reused = true;
        }
    }
    state.t.par_iter_mut().for_each(|t| *t = 0.0);
    state.r_old.par_iter_mut().for_each(|r| *r = 0.0);
    let s_norm = reduce(n, |i| [s[i] * s[i]])[0].sqrt();
    // `restart`: the next direction is the preconditioned projected gradient (β = 0);
    // `zr_old`: zᵀr of the previous iteration.
    let (mut restart, mut tau, mut zr_old) = (true, 0.0, 0.0);
    // `fresh`: u must be recomputed as K p; `since`: iterations since the last fresh u.
    let (mut fresh, mut since) = (!reused, 0usize);
    let (mut f_old, mut halvings) = (f64::INFINITY, 0usize);
    let mut iterations = 0;
    loop {
        crate::runctl::check("the bem constrained CG")?;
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
            if since == 0 || state.accept_updated {
                return Ok((iterations, residual));
            }
            // Accept only on a fresh product (unless told otherwise).
            fresh = true;
            continue;
        }
        if iterations >= max_iterations {
            return Err(not_converged(set, residual));
        }
        iterations += 1;
        f_old = f;
        // The projected gradient r (g on W, 0 elsewhere) in `state.r`, the preconditioned one
        // z = P_W M⁻¹ r in `state.previous` (free until p is saved below).
        let in_w = |i: usize| is_free(p[i], h) || enters(p[i], g[i], h);
        state.r.par_iter_mut().enumerate().for_each(|(i, r)| *r = if in_w(i) { g[i] } else { 0.0 });
        match state.precond.0.as_mut() {
            Some(m) => m.apply(&state.r, &mut state.previous)?,
            None => state.previous.copy_from_slice(&state.r),
        }
        let (t, r, z, r_old) = (&state.t, &state.r, &state.previous, &state.r_old);
        // Polak-Ribière's zᵀ(r - r_old) and the slope rᵀt_old of the previous direction.
        let [zr, zdr, rt_old] =
            reduce(n, |i| if in_w(i) { [z[i] * r[i], z[i] * (r[i] - r_old[i]), r[i] * t[i]] } else { [0.0; 3] });
        let mut beta = if restart || zr_old <= 0.0 { 0.0 } else { (zdr / zr_old).max(0.0) };
        // Keep t a descent direction: gᵀt = zᵀr + β rᵀt_old well above 0.
        if zr + beta * rt_old <= 0.5 * zr {
            beta = 0.0;
        }
        zr_old = zr;
        let z = &state.previous;
        state.t.par_iter_mut().zip(state.r_old.par_iter_mut()).enumerate().for_each(|(i, (t, ro))| {
            if in_w(i) {
                *t = z[i] + beta * *t;
                *ro = g[i];
            } else {
                *t = 0.0;
                *ro = 0.0;
            }
        });
        op.conv.apply(&state.t, &mut state.r)?;
        let (t, r) = (&state.t, &state.r);
        let [gt, tkt] = reduce(n, |i| [g[i] * t[i], r[i] * t[i]]);
        tau = if tkt > 0.0 && gt.is_finite() { gt / tkt } else { box_step(t, p, h) };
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

/// The step along -t to the far side of the box, for a direction without curvature (the mean
/// mode of a periodic surface: f is linear along it).
pub(super) fn box_step(t: &[f64], p: &[f64], h: f64) -> f64 {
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
}

/// Load control: δ from F(δ) = W by the bracketed secant (Illinois) iteration of the module doc.
fn solve_load(
    approach: ApproachSolve,
    op: &mut Influence,
    s: &[f64],
    w: f64,
    set: &CgSettings,
    state: &mut CgState,
) -> Result<CgReport> {
    let n = s.len();
    let h = set.hardness;
    let area = op.cell_area;
    let target = w / area;
    if target > h * n as f64 {
        return Err(Error::param(
            "load",
            w,
            &format!("exceeds the fully plastic load H A_0 = {:e} N", h * area * n as f64),
        ));
    }
    if target <= 0.0 {
        state.p.par_iter_mut().for_each(|p| *p = 0.0);
        let (iterations, residual) = approach(op, s, 0.0, set, set.max_iterations, state)?;
        return Ok(report(state, h, area, iterations, residual, 0.0));
    }
    // A periodic elastic surface is in full contact at δ = mean(s), where F → ∞.
    let periodic = op.conv.multiplier_at(0, 0) == 0.0;
    let ceiling = if periodic && h.is_infinite() { reduce(n, |i| [s[i]])[0] / n as f64 } else { f64::INFINITY };
    let mut hi = if state.approach > 0.0 { state.approach } else { op.diagonal * target };
    hi = hi.min(0.5 * ceiling);
    let mut used = 0;
    // F(δ) - target and the residual of the displacement solve at δ.
    let mut eval = |delta: f64, state: &mut CgState, used: &mut usize| -> Result<(f64, f64)> {
        let (it, res) = approach(op, s, delta, set, set.max_iterations.saturating_sub(*used), state)?;
        *used += it;
        Ok((reduce(n, |i| [state.p[i]])[0] - target, res))
    };
    // Bracket: F(0) = 0 < target ≤ F(hi).
    let (mut lo, mut f_lo) = (0.0, -target);
    let (mut f_hi, mut res) = eval(hi, state, &mut used)?;
    let mut expansions = 0;
    while f_hi < 0.0 {
        (lo, f_lo) = (hi, f_hi);
        hi = if ceiling.is_finite() { 0.5 * (hi + ceiling) } else { 2.0 * hi };
        (f_hi, res) = eval(hi, state, &mut used)?;
        expansions += 1;
        if expansions > 200 {
            return Err(not_converged(set, res));
        }
    }
    let mut delta = hi;
    let mut f_delta = f_hi;
    // Illinois: a regula falsi whose retained end's value is halved when it is kept twice.
    let mut side = 0i8;
    for _ in 0..200 {
        if f_delta.abs() <= set.tolerance * target || (hi - lo) <= 1e-15 * hi {
            return Ok(report(state, h, area, used, res, delta));
        }
        delta = (lo * f_hi - hi * f_lo) / (f_hi - f_lo);
        if !(delta > lo && delta < hi) {
            delta = 0.5 * (lo + hi);
        }
        (f_delta, res) = eval(delta, state, &mut used)?;
        if f_delta < 0.0 {
            (lo, f_lo) = (delta, f_delta);
            if side == -1 {
                f_hi *= 0.5;
            }
            side = -1;
        } else {
            (hi, f_hi) = (delta, f_delta);
            if side == 1 {
                f_lo *= 0.5;
            }
            side = 1;
        }
    }
    Err(not_converged(set, res))
}

/// Elastic load control (H = ∞): the CG without restarts of the module doc on the hyperplane
/// Σ p = W / A_cell. The approach is the mean of u + s over the contact {p > 0}; the projected
/// gradient and the direction are centred on the working set (Σ_W r = Σ_W t = 0), and the
/// pressures are rescaled to the load after each step, so the force is the load exactly.
fn solve_load_elastic(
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
    state.t.par_iter_mut().for_each(|t| *t = 0.0);
    state.r_old.par_iter_mut().for_each(|r| *r = 0.0);
    let s_norm = reduce(n, |i| [s[i] * s[i]])[0].sqrt();
    let (mut restart, mut zr_old) = (true, 0.0);
    let (mut fresh, mut since) = (true, 0usize);
    let mut iterations = 0;
    loop {
        if fresh || since >= REFRESH {
            op.conv.apply(&state.p, &mut state.u)?;
            (fresh, since) = (false, 0);
        }
        let (p, u) = (&state.p, &state.u);
        let [sum, count] = reduce(n, |i| if p[i] > 0.0 { [u[i] + s[i], 1.0] } else { [0.0; 2] });
        let approach = if count > 0.0 { sum / count } else { 0.0 };
        state.g.par_iter_mut().enumerate().for_each(|(i, g)| *g = u[i] + s[i] - approach);
        let g = &state.g;
        let [res, uu, gw, nw] = reduce(n, |i| {
            let r = point_residual(p[i], g[i], f64::INFINITY);
            let inside = p[i] > 0.0 || g[i] < 0.0;
            [r * r, u[i] * u[i], if inside { g[i] } else { 0.0 }, if inside { 1.0 } else { 0.0 }]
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
            if since == 0 {
                state.approach = approach;
                return Ok(report(state, f64::INFINITY, area, iterations, residual, approach));
            }
            fresh = true;
            continue;
        }
        if iterations >= set.max_iterations {
            state.approach = approach;
            return Err(not_converged(set, residual));
        }
        iterations += 1;
        // W = {p > 0} ∪ {p = 0, g < 0}; r = g - mean_W g on W (in `state.r`), and the
        // preconditioned z = P_W M⁻¹ r centred on W (in `state.previous`).
        let m = if nw > 0.0 { gw / nw } else { 0.0 };
        let inside = |i: usize| p[i] > 0.0 || g[i] < 0.0;
        state.r.par_iter_mut().enumerate().for_each(|(i, r)| *r = if inside(i) { g[i] - m } else { 0.0 });
        match state.precond.0.as_mut() {
            Some(pc) => pc.apply(&state.r, &mut state.previous)?,
            None => state.previous.copy_from_slice(&state.r),
        }
        let (t, r, z, r_old) = (&state.t, &state.r, &state.previous, &state.r_old);
        let [zw] = reduce(n, |i| [if inside(i) { z[i] } else { 0.0 }]);
        let zm = if nw > 0.0 { zw / nw } else { 0.0 };
        // With Σ_W r = 0, zᵀr and zᵀ(r - r_old) do not change when z is centred.
        let [zr, zdr, rt_old] =
            reduce(
                n,
                |i| if inside(i) { [z[i] * r[i], (z[i] - zm) * (r[i] - r_old[i]), r[i] * t[i]] } else { [0.0; 3] },
            );
        let mut beta = if restart || zr_old <= 0.0 { 0.0 } else { (zdr / zr_old).max(0.0) };
        if zr + beta * rt_old <= 0.5 * zr {
            beta = 0.0;
        }
        zr_old = zr;
        let [tw] = reduce(n, |i| [if inside(i) { z[i] - zm + beta * t[i] } else { 0.0 }]);
        let tm = if nw > 0.0 { tw / nw } else { 0.0 };
        let z = &state.previous;
        state.t.par_iter_mut().zip(state.r_old.par_iter_mut()).enumerate().for_each(|(i, (t, ro))| {
            if inside(i) {
                *ro = g[i] - m;
                *t = z[i] - zm + beta * *t - tm;
            } else {
                *t = 0.0;
                *ro = 0.0;
            }
        });
        op.conv.apply(&state.t, &mut state.r)?;
        let (t, r) = (&state.t, &state.r);
        let [gt, tkt] = reduce(n, |i| [g[i] * t[i], r[i] * t[i]]);
        let tau = if tkt > 0.0 && gt.is_finite() { gt / tkt } else { 1.0 / op.diagonal };
        let clipped = AtomicFlag::default();
        state.p.par_iter_mut().enumerate().for_each(|(i, pi)| {
            if t[i] != 0.0 {
                let v = *pi - tau * t[i];
                if v < 0.0 {
                    clipped.set();
                }
                *pi = v.max(0.0);
            }
        });
        restart = false;
        let factor = rescale(&mut state.p, target);
        if clipped.get() || !factor.is_finite() {
            fresh = true;
        } else {
            state.u.par_iter_mut().zip(r.par_iter()).for_each(|(u, r)| *u = factor * (*u - tau * r));
            since += 1;
        }
    }
}

/// Scale the pressures so that Σ p = target (a uniform pressure if all are zero).
/// Returns the factor applied (NaN when the pressures were reset to a uniform one).
pub(super) fn rescale(p: &mut [f64], target: f64) -> f64 {
    let sum = reduce(p.len(), |i| [p[i]])[0];
    if sum > 0.0 {
        let f = target / sum;
        p.par_iter_mut().for_each(|v| *v *= f);
        f
    } else {
        let mean = target / p.len() as f64;
        p.par_iter_mut().for_each(|v| *v = mean);
        f64::NAN
    }
}

pub(super) fn not_converged(set: &CgSettings, residual: f64) -> Error {
    Error::NotConverged {
        method: "bem constrained CG".into(),
        detail: format!(
            "{} iterations, tolerance {}, residual reached {residual:e}",
            set.max_iterations, set.tolerance
        ),
    }
}

pub(super) fn report(state: &CgState, h: f64, area: f64, iterations: usize, residual: f64, approach: f64) -> CgReport {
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
pub(super) struct AtomicFlag(std::sync::atomic::AtomicBool);

impl AtomicFlag {
    pub(super) fn set(&self) {
        self.0.store(true, std::sync::atomic::Ordering::Relaxed);
    }
    pub(super) fn get(&self) -> bool {
        self.0.load(std::sync::atomic::Ordering::Relaxed)
    }
}
