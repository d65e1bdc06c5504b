//! One state of the adhesive contact of a rigid flat with a half-space at a given approach δ,
//! from the previous state.
//!
//! Equations (docs/theory.md, adhesion). With the interaction energy φ(g) of
//! [`super::adhesion`] per cell and the compliance K (u = K p), the surface deflection u
//! minimises the total potential energy at fixed δ
//!
//!   Π(u) = ½ uᵀ K⁻¹ u + Σ_i φ(g_i),   g = u + s - δ ≥ 0   (times the cell area),
//!
//! whose stationarity conditions are: p = -σ(g) where g > 0 (tension, σ = φ' ≥ 0), and
//! p = λ - σ(0), λ ≥ 0, where g = 0 (contact). φ is concave, so Π is not convex: it has several
//! local minima (out of contact, in contact, patches on or off), and which one holds is the
//! history: a step starts from the last step's state.
//!
//! Method: the convex-concave procedure (DCA: Pham Dinh Tao & Le Thi Hoai An 1997, Acta Math.
//! Vietnam. 22; Yuille & Rangarajan 2003, Neural Comput. 15). Π = convex elastic part +
//! concave interaction; each outer iteration k replaces φ by its tangent at the current gaps
//! g^k, an upper bound of φ (concave), so the subproblem is convex and its minimiser lowers Π
//! (Π(u^{k+1}) ≤ Π_k(u^{k+1}) ≤ Π_k(u^k) = Π(u^k)): the iteration is monotone and ends at a
//! stationary point (a local minimum in practice) next to the start. With σ^k = σ(g^k) fixed,
//! the subproblem is the non-adhesive contact of the repulsive part q = p + σ^k ≥ 0 with the
//! shifted separation s' = s - K σ^k:
//!
//!   q ≥ 0,  g = K q + s' - δ ≥ 0,  q g = 0,
//!
//! solved by the constrained conjugate gradient of [`super::cg`] (Polonsky & Keer 1999), warm
//! started from the last q. This holds for either boundary (periodic or free), since only
//! products with K are needed (no K⁻¹). The pressure cap H acts on the net pressure of contact
//! cells, p ≤ H, i.e. q ≤ H + σ(0). For the Maugis-Dugdale law the cell tension is the cell
//! integral of [`super::subcell`] over the interpolated gaps (Σ φ(g_i) becomes that concave
//! integral), not σ(g_i): sampled at the cell centres the contact edge is trapped on grids
//! whose cells span the cohesive zone. Its energy is piecewise linear in g (a finite set of
//! quadrature points), so the iteration ends after finitely many outer steps, when the
//! cohesive points are the same twice (with centre sampling this is the scheme of Bazrafshan,
//! de Rooij, Valefi & Schipper 2017, Tribol. Int. 112); for the exponential law it converges
//! linearly.
//!
//! Convergence test: the outer one when ‖σ(g^{k+1}) - σ^k‖₂ ≤ tolerance · (‖p‖₂ + ‖σ^k‖₂)
//! (the tension of the new gaps is the one used: the stationarity conditions hold to that
//! residual), or σ unchanged. A contact cell (q > 0) takes σ(0): its gap is 0 exactly
//! (complementarity), while the computed one is 0 only to the inner residual.
//!
//! Inner tolerances. The inner solve of the first outer iteration of an adhesive state runs to
//! [`FIRST_INNER`] (or the CG tolerance if looser: σ moves by far more than that before the
//! outer iteration ends), each later one to f × the last outer residual, f starting at
//! [`INNER_FACTOR`] and multiplied by it again whenever a plain outer step lowers the residual
//! by less than [`STALL_RATIO`] (the inner error is then what limits the outer iteration); no
//! looser than the CG tolerance, no tighter than [`inner_floor`]: 1e-4 × the outer tolerance,
//! and never below the round-off level [`INNER_ROUND_OFF`]. Why: an inner gap error δg moves
//! σ by σ'(g) δg, and with σ' up to w/ρ² the outer residual is the inner one amplified by
//! about σ'(‖u‖ + ‖s‖)/(‖p‖ + ‖σ‖) (3-30 on the rough test case). Without the stall rule the
//! outer iteration of the 64² stickiness case stalled at 1.3e-7 against a 1e-8 tolerance for
//! 5000 outer steps. The constants were chosen on the 128² bench case (below): 0.3 and 1e-4
//! took 2403 FFT products, 0.1 and 1e-6 took 2597, and a first inner tolerance of 1e-3 moved
//! the pull-off force by 3.5e-8 relative (rejected).
//!
//! Warm start. A state starts from the last one: its gaps moved by the step in δ, σ their
//! tension (the start fixes which local minimum the iteration reaches, so σ is never
//! extrapolated: a secant predictor of σ too picked other minima near instabilities, so the
//! approach-retract loop of the rough test case no longer closed to 2e-4 and a hysteresis came
//! out negative), and q from the secant predictor along the branch, q + θ (q - q_prev) clamped
//! at 0, θ = (δ - δ_k)/(δ_k - δ_{k-1}) in (0, [`super::secant::MAX_RATIO`]] (a same-direction
//! step; a reversal or the first state keeps q). q is only the inner CG's starting point: the
//! subproblem is convex, so its solution, and the state reached, do not depend on it.
//!
//! Acceleration (exponential law only). The outer iteration is a fixed point σ = T(σ) (T: the
//! tension of the gaps of the subproblem's solution) converging linearly; σ^{k+1} is taken
//! from the Anderson mixing of the last [`ANDERSON_DEPTH`] iterates ([`super::anderson`]),
//! clamped to the law's range [0, σ(0)]. A mixed step gives up the monotone decrease of Π,
//! so it is safeguarded: the first mixed step that does not lower the outer residual ends the
//! mixing for the rest of the state, which then goes on with the plain (monotone) step. The
//! Maugis-Dugdale law keeps the plain step: its iteration ends in finitely many steps when the
//! cohesive points repeat, which a mixed σ would not. On the 128² bench case (spectral H = 0.8,
//! periodic, exponential law w = 2e-5, ρ = 2e-3, δ up to 0.01 in 20 steps and back, tolerance
//! 1e-10) the sweep takes 2403 FFT products (812 CG iterations, 377 outer ones) against 849 for
//! the non-adhesive sweep, 2.8×; at 512², 3066 against 1232, 2.5×.
//!
//! Cost per outer iteration: one FFT product for K σ^k and a warm-started CG solve (a few
//! FFT products per cell-set change once the state is close; the solve starts from the stored
//! u = K q, [`CgState::reuse_deflection`], since only s' changed), plus the mixer's 2m + 1 dot
//! products. An instability (jump-in, pull-off, a patch that snaps in or off) is not a
//! failure: the plain procedure is monotone in Π and walks to the next local minimum, usually
//! in more outer iterations.
//!
//! With w = 0, σ ≡ 0, s' = s exactly and one inner solve: the non-adhesive solution bit for bit.

use super::adhesion::AdhesionLaw;
use super::anderson::Anderson;
use super::cg::{reduce, solve, CgReport, CgSettings, CgState, Control};
use super::secant::Secant;
use super::subcell::{dugdale_tension, CellGrid};
use super::Influence;
use crate::error::{Error, Result};
use rayon::prelude::*;

/// Settings of the adhesive solve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AdhesiveSettings {
    /// The inner constrained CG (its `hardness` is the cap H on the net pressure).
    pub cg: CgSettings,
    /// Relative residual of the outer iteration (tension of the gaps against the one used).
    pub tolerance: f64,
    /// Outer iterations allowed per state.
    pub max_outer: usize,
}

/// The fields of one adhesive state, the warm start of the next.
#[derive(Debug, Clone)]
pub struct AdhesiveState {
    /// The inner state: `p` is the repulsive part q = p + σ, `g` the gaps.
    pub cg: CgState,
    /// The tension σ^k of the last inner solve (Pa).
    pub sigma: Vec<f64>,
    /// Whether any state has been solved (else the gaps are s - δ).
    pub solved: bool,
    shifted: Vec<f64>,
    ksigma: Vec<f64>,
    next: Vec<f64>,
    /// The state before the last one (its δ and q), for the secant predictor of q.
    before: Secant,
}

impl AdhesiveState {
    pub fn new(n: usize) -> AdhesiveState {
        AdhesiveState {
            cg: CgState::new(n),
            sigma: vec![0.0; n],
            solved: false,
            shifted: vec![0.0; n],
            ksigma: vec![0.0; n],
            next: vec![0.0; n],
            before: Secant::new(),
        }
    }

    /// Net cell pressures p = q - σ (Pa; negative in tension).
    pub fn pressure(&self) -> Vec<f64> {
        self.cg.p.iter().zip(&self.sigma).map(|(q, s)| q - s).collect()
    }

    /// Bytes held by a state of n cells (with the outer iteration's Anderson history and the
    /// predictor's previous state).
    pub fn bytes(n: usize) -> u64 {
        CgState::bytes(n) + 4 * 8 * n as u64 + Secant::bytes(n) + Anderson::bytes(ANDERSON_DEPTH, n)
    }

    /// The secant predictor of the warm start q at `delta` (module doc), in place; whether it
    /// applied. Either way the current state becomes the one before.
    fn predict(&mut self, delta: f64) -> bool {
        self.before.predict(self.cg.approach, delta, &mut self.cg.p)
    }
}

/// One converged adhesive state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AdhesiveReport {
    /// Approach δ (m; negative: the flat is pulled away from first touch).
    pub delta: f64,
    /// Net force A_cell Σ p (N; negative in tension).
    pub force: f64,
    /// Cells in contact (g = 0, q > 0).
    pub contact_points: usize,
    /// Cells in tension within the law's reach (p < 0, g ≤ [`AdhesionLaw::reach`]).
    pub attractive_points: usize,
    /// Cells at the cap.
    pub plastic_points: usize,
    /// CG iterations of all the inner solves.
    pub iterations: usize,
    /// Outer (DCA) iterations.
    pub outer: usize,
    /// Final outer residual.
    pub residual: f64,
}

/// The adhesive state at approach `delta` from the warm start in `state`.
pub fn solve_adhesive(
    op: &mut Influence,
    grid: CellGrid,
    s: &[f64],
    law: &AdhesionLaw,
    delta: f64,
    set: &AdhesiveSettings,
    state: &mut AdhesiveState,
) -> Result<AdhesiveReport> {
    let n = s.len();
    if state.sigma.len() != n {
        *state = AdhesiveState::new(n);
    }
    // The gaps of the last state moved to the new approach (u unchanged).
    if state.solved {
        let shift = state.cg.approach - delta;
        state.cg.g.par_iter_mut().for_each(|g| *g += shift);
    } else {
        state.cg.g.par_iter_mut().zip(s).for_each(|(g, s)| *g = s - delta);
    }
    let mut inner = CgSettings { hardness: set.cg.hardness + law.tension(0.0), ..set.cg };
    let floor = inner_floor(set);
    if !law.is_inert() {
        inner.tolerance = inner.tolerance.max(FIRST_INNER);
    }
    // The first σ: the tension of the moved gaps (the start fixes which local minimum the
    // iteration reaches); the first q: the secant predictor along the branch.
    tensions(law, grid, &state.cg.g, None, &mut state.sigma);
    let predicted = state.solved && !law.is_inert() && state.predict(delta);
    // At w = 0 a state is one solve: that of the non-adhesive drivers, with their predictor.
    if law.is_inert() {
        state.cg.follow_branch();
    }
    // The inner solves end on their updated u (one FFT product fewer each), not at w = 0.
    state.cg.accept_updated(!law.is_inert());
    // Anderson mixing of σ for the smooth (exponential) law, dropped for the rest of the state
    // after a mixed step that did not lower the outer residual (module doc).
    let mut mixer = matches!(law, AdhesionLaw::Exponential { .. }).then(|| Anderson::new(ANDERSON_DEPTH));
    let (mut mixed, mut residual_last) = (false, f64::INFINITY);
    // The inner tolerance against the outer residual, tightened where the outer one stalls.
    let mut factor = INNER_FACTOR;
    let (mut iterations, mut outer) = (0usize, 0usize);
    loop {
        if state.sigma.iter().any(|&v| v != 0.0) {
            op.conv.apply(&state.sigma, &mut state.ksigma)?;
            state.shifted.par_iter_mut().zip(s).zip(&state.ksigma).for_each(|((d, s), k)| *d = s - k);
        } else {
            state.shifted.copy_from_slice(s);
        }
        // q is the last solve's (only s' and δ changed): its product K q is still u; not so
        // for a predicted q.
        if outer > 0 || !predicted {
            state.cg.reuse_deflection();
        }
        let r = solve(op, &state.shifted, Control::Approach(delta), &inner, &mut state.cg)?;
        iterations += r.iterations;
        state.solved = true;
        // A contact cell's gap is 0 (q g = 0); its computed gap is that to the inner
        // residual, which σ' would amplify.
        tensions(law, grid, &state.cg.g, Some(&state.cg.p), &mut state.next);
        let (next, sigma, q) = (&state.next, &state.sigma, &state.cg.p);
        let [change, sig, pres] = reduce(n, |i| {
            let (d, p) = (next[i] - sigma[i], q[i] - sigma[i]);
            [d * d, sigma[i] * sigma[i], p * p]
        });
        let scale = sig.sqrt() + pres.sqrt();
        let residual = if scale > 0.0 { change.sqrt() / scale } else { 0.0 };
        if !residual.is_finite() {
            return Err(Error::Numerical { context: "bem adhesion".into(), detail: format!("residual {residual}") });
        }
        if change == 0.0 || residual <= set.tolerance {
            return Ok(report(state, law, &r, set.cg.hardness, op.cell_area, iterations, outer, residual));
        }
        outer += 1;
        if outer > set.max_outer {
            return Err(Error::NotConverged {
                method: "bem adhesion (convex-concave iteration)".into(),
                detail: format!(
                    "{} outer iterations at δ = {delta:e} m, tolerance {}, residual reached {residual:e}",
                    set.max_outer, set.tolerance
                ),
            });
        }
        // A mixed step that did not lower the residual ends the mixing for this state; a plain
        // one that lowered it by less than STALL_RATIO tightens the inner solves.
        if mixed && residual > residual_last {
            mixer = None;
        } else if !mixed && residual > STALL_RATIO * residual_last {
            factor *= INNER_FACTOR;
        }
        inner.tolerance = (factor * residual).clamp(floor, set.cg.tolerance);
        residual_last = residual;
        match mixer.as_mut() {
            Some(m) => {
                // σ^{k+1} from the history, kept in the law's range [0, σ(0)].
                let top = law.tension(0.0);
                mixed = m.step(&state.sigma, &state.next, &mut state.shifted) > 0;
                state.shifted.par_iter_mut().for_each(|v| *v = v.clamp(0.0, top));
                std::mem::swap(&mut state.sigma, &mut state.shifted);
            }
            None => {
                mixed = false;
                std::mem::swap(&mut state.sigma, &mut state.next);
            }
        }
    }
}

/// Differences of the outer iteration's σ kept by its Anderson mixer. On the 512² bench case
/// depths 3, 5 and 8 took 386, 392 and 393 outer iterations (1062, 1061, 1060 CG ones); the
/// shallowest history costs the fewest vector passes.
pub const ANDERSON_DEPTH: usize = 3;
/// The tension of every cell from the gaps `g` into `out`, the cells with q > 0 (when `q` is
/// given) at gap 0: σ(g_i) at the cell centre for the exponential law, the cell integral of
/// [`super::subcell`] for the Maugis-Dugdale law; 0 everywhere when w = 0.
fn tensions(law: &AdhesionLaw, grid: CellGrid, g: &[f64], q: Option<&[f64]>, out: &mut [f64]) {
    let contact = |i: usize| q.is_some_and(|q| q[i] > 0.0);
    if law.is_inert() {
        out.iter_mut().for_each(|v| *v = 0.0);
        return;
    }
    match *law {
        AdhesionLaw::Maugis { stress, .. } => dugdale_tension(grid, g, contact, stress, law.range(), out),
        AdhesionLaw::Exponential { .. } => {
            out.par_iter_mut().enumerate().for_each(|(i, v)| *v = law.tension(if contact(i) { 0.0 } else { g[i] }));
        }
    }
}

/// The inner tolerance of the first outer iteration of an adhesive state (no tighter than
/// that of the CG settings): the tension moves by far more than this before the outer
/// iteration converges, so a tighter first solve is wasted.
pub const FIRST_INNER: f64 = 1e-4;
/// The inner tolerance of outer iteration k + 1 against the outer residual r_k of iteration k
/// (multiplied by itself each time the outer iteration stalls, [`STALL_RATIO`]).
pub const INNER_FACTOR: f64 = 0.3;
/// A plain outer step whose residual is above this fraction of the last one stalls: the inner
/// error is then what limits the outer iteration.
pub const STALL_RATIO: f64 = 0.9;
/// The smallest inner tolerance, against the outer tolerance (and never below
/// [`INNER_ROUND_OFF`]).
pub const INNER_FLOOR_FACTOR: f64 = 1e-4;
/// A relative gap residual the constrained CG reaches in double precision on any grid.
pub const INNER_ROUND_OFF: f64 = 1e-14;

/// The lowest inner tolerance of a solve with these settings.
pub fn inner_floor(set: &AdhesiveSettings) -> f64 {
    (INNER_FLOOR_FACTOR * set.tolerance).max(INNER_ROUND_OFF).min(set.cg.tolerance)
}

#[allow(clippy::too_many_arguments)]
fn report(
    state: &AdhesiveState,
    law: &AdhesionLaw,
    cg: &CgReport,
    hardness: f64,
    area: f64,
    iterations: usize,
    outer: usize,
    residual: f64,
) -> AdhesiveReport {
    let reach = law.reach();
    // The net force is the inner one less the tension: exactly the inner force when σ ≡ 0.
    let (mut tension, mut attractive, mut plastic) = (0.0, 0, 0);
    for i in 0..state.sigma.len() {
        let (q, g) = (state.cg.p[i], state.cg.g[i]);
        let p = q - state.sigma[i];
        tension += state.sigma[i];
        if p < 0.0 && g <= reach {
            attractive += 1;
        }
        if p >= hardness {
            plastic += 1;
        }
    }
    AdhesiveReport {
        delta: cg.approach,
        force: cg.force - tension * area,
        contact_points: cg.contact_points,
        attractive_points: attractive,
        plastic_points: plastic,
        iterations,
        outer,
        residual,
    }
}
