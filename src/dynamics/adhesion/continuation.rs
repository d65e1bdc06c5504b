//! Frequency-response curves of the adhesive oscillator by shooting and pseudo-arclength
//! continuation (`docs/theory.md` §3.1.1): stable and unstable periodic orbits, folds, and the
//! grazing orbits where the curve is not smooth.
//!
//! Problem: R(x, Ω) = φ_T(x, s; Ω) − x = 0 for the state x = (u, u') at τ = 0 on the branch s,
//! with R_x = Φ(T) − I and R_Ω = dφ_T/dΩ from the variational equations and the saltation
//! matrices of the switches ([`crate::dynamics::adhesion::saltation`]); the Floquet
//! multipliers are the eigenvalues of Φ(T). The continuation is that of
//! [`crate::dynamics::continuation`] (tangent predictor, Newton corrector on the arclength
//! condition, folds located where the Ω component of the tangent changes sign).
//!
//! φ_T is smooth only while the switch sequence (the branches entered at the switches over
//! one period, the *signature*) stays the same: at a grazing orbit a switch appears or
//! disappears and φ_T jumps (a pull-off that just happens dissipates the whole loop area E_h,
//! one that just does not dissipates nothing). So each piece of the curve is traced with its
//! signature fixed: an iterate with another signature is a failed corrector step, the step is
//! halved, and the piece ends within `min_step` (arclength) of the grazing orbit, reported as a
//! [`Grazing`] event with its margin. The curve is restarted on the other side: from the
//! grazing state at Ω_g ± 10⁻³ by Newton with the signature free (an orbit with another
//! signature is a new piece), and failing that from the steady state that the hybrid Poincaré
//! map reaches there (the orbit a slow sweep jumps to). A piece that stops for another reason
//! (typically a switch crossing the section τ = 0, where the branch at τ = 0 changes) is
//! restarted from its last state on the other branch, at its Ω and at Ω(1 ± 10⁻³) (at the
//! crossing itself the switch sits on the section, where neither branch may close the orbit). Seeds: the steady states reached
//! from rest at Ω_min and Ω_max; each seed is traced in both directions; a seed that lies on a
//! traced piece is dropped. At most [`MAX_PIECES`] pieces; isolas not reached this way are not
//! found.
//!
//! For n < 1 (closed form) g' is unbounded at the contact edge u = −1, as in
//! [`crate::dynamics::shooting`]: R_x and R_Ω are then central differences of the hybrid
//! period map (step 10⁻⁶ relative).

use crate::dynamics::adhesion::hybrid::AdhesiveOscillator;
use crate::dynamics::adhesion::law::{Branches, Contact};
use crate::dynamics::adhesion::periodic::{AdhesiveOrbit, ShootingSettings};
use crate::dynamics::adhesion::sweep::{adhesive_steady_state, AdhesiveSweepSettings};
use crate::dynamics::continuation::{self, BifurcationKind, Linearisation, Point, Problem, Settings};
use crate::dynamics::ode::Options;
use crate::dynamics::shooting::eigenvalues_2x2;
use crate::error::{require, Error, Result};
use nalgebra::{Complex, DMatrix, DVector};

/// The largest number of pieces a curve is assembled from.
pub const MAX_PIECES: usize = 12;

/// Margin below which a piece's end is reported as grazing (module doc; the margin at a
/// piece end is of the order of `min_step` for a turning point and its square root for a
/// switch velocity).
pub const GRAZING_MARGIN: f64 = 1e-2;

/// The shooting problem with a fixed branch at τ = 0 and, optionally, a fixed signature.
#[derive(Debug, Clone)]
pub struct AdhesiveShooting<'a> {
    pub oscillator: &'a AdhesiveOscillator,
    pub contact: Contact,
    /// `None`: any switch sequence (a restart's Newton).
    pub signature: Option<Vec<Contact>>,
    pub options: Options,
}

fn signature_of(switches: &[crate::dynamics::adhesion::hybrid::Switch]) -> Vec<Contact> {
    switches.iter().map(|w| w.to).collect()
}

fn changed(detail: &str, omega: f64) -> Error {
    Error::NotConverged { method: "adhesive continuation".into(), detail: format!("at Ω = {omega}: {detail}") }
}

impl AdhesiveShooting<'_> {
    fn differences(&self) -> bool {
        matches!(self.oscillator.law.branches, Branches::Closed(_)) && self.oscillator.law.exponent < 1.0
    }

    fn check(
        &self,
        contact: Contact,
        switches: &[crate::dynamics::adhesion::hybrid::Switch],
        omega: f64,
    ) -> Result<()> {
        if contact != self.contact {
            return Err(changed("the orbit ends on the other branch", omega));
        }
        if let Some(sig) = &self.signature {
            if *sig != signature_of(switches) {
                return Err(changed("the switch sequence changed (grazing)", omega));
            }
        }
        Ok(())
    }

    fn map(&self, x: [f64; 2], omega: f64) -> Result<[f64; 2]> {
        let run = self.oscillator.at(omega).period_map(x, self.contact, self.options)?;

        self.check(run.end.contact, &run.switches, omega)?;
        Ok([run.end.y[0], run.end.y[1]])
    }

    fn by_differences(&self, x: [f64; 2], omega: f64) -> Result<Linearisation> {
        let y = self.map(x, omega)?;
        let mut jac_x = DMatrix::zeros(2, 2);
        for j in 0..2 {
            let h = 1e-6 * (1.0 + x[j].abs());
            let (mut xp, mut xm) = (x, x);
            xp[j] += h;
            xm[j] -= h;
            let (yp, ym) = (self.map(xp, omega)?, self.map(xm, omega)?);
            for i in 0..2 {
                jac_x[(i, j)] = (yp[i] - ym[i]) / (2.0 * h) - if i == j { 1.0 } else { 0.0 };
            }
        }
        let h = 1e-6 * omega;
        let (yp, ym) = (self.map(x, omega + h)?, self.map(x, omega - h)?);
        Ok(Linearisation {
            residual: DVector::from_vec(vec![y[0] - x[0], y[1] - x[1]]),
            jac_x,
            jac_lambda: DVector::from_vec(vec![(yp[0] - ym[0]) / (2.0 * h), (yp[1] - ym[1]) / (2.0 * h)]),
        })
    }

    /// The signature and grazing margin of the orbit through x at Ω.
    pub fn orbit_signature(&self, x: [f64; 2], omega: f64) -> Result<(Vec<Contact>, f64)> {
        let lp = self.oscillator.at(omega).linearised_period_map(x, self.contact, self.options)?;
        Ok((signature_of(&lp.switches), lp.grazing_margin))
    }
}

impl Problem for AdhesiveShooting<'_> {
    fn evaluate(&self, x: &DVector<f64>, omega: f64) -> Result<Linearisation> {
        require(omega.is_finite() && omega > 0.0, "omega", omega, "the frequency Ω must be finite and > 0")?;
        let x = [x[0], x[1]];
        if self.differences() {
            return self.by_differences(x, omega);
        }
        let lp = self.oscillator.at(omega).linearised_period_map(x, self.contact, self.options)?;
        self.check(lp.contact, &lp.switches, omega)?;
        let m = lp.monodromy;
        Ok(Linearisation {
            residual: DVector::from_vec(vec![lp.end[0] - x[0], lp.end[1] - x[1]]),
            jac_x: DMatrix::from_row_slice(2, 2, &[m[0][0] - 1.0, m[0][1], m[1][0], m[1][1] - 1.0]),
            jac_lambda: DVector::from_vec(lp.d_omega.to_vec()),
        })
    }

    fn multipliers(&self, _x: &DVector<f64>, _omega: f64, lin: &Linearisation) -> Result<Vec<Complex<f64>>> {
        Ok(eigenvalues_2x2(&(&lin.jac_x + DMatrix::identity(2, 2))))
    }
}

/// How a piece ends in one direction.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
#[serde(rename_all = "snake_case", tag = "kind")]
pub enum PieceEnd {
    /// At Ω_min or Ω_max.
    Bound,
    /// At a grazing orbit (margin below [`GRAZING_MARGIN`]).
    Grazing { omega: f64, margin: f64 },
    /// The corrector failed for another reason (the message).
    Stopped { omega: f64, reason: String },
}

/// One point of a piece: the orbit with its stability.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ContinuedOrbit {
    #[serde(flatten)]
    pub orbit: AdhesiveOrbit,
    /// The Floquet multipliers (re, im).
    pub multipliers: [[f64; 2]; 2],
    /// Distance to grazing ([`crate::dynamics::adhesion::saltation`]).
    pub grazing_margin: f64,
    pub piece: usize,
}

/// A located fold (saddle-node) on a piece.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Fold {
    pub omega: f64,
    pub amplitude: f64,
    pub piece: usize,
}

/// A grazing orbit where a piece ends.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Grazing {
    pub omega: f64,
    pub amplitude: f64,
    pub state: [f64; 2],
    pub margin: f64,
    pub piece: usize,
    /// The stability of the piece's orbit there.
    pub stable: bool,
}

/// One smooth piece: a fixed branch at τ = 0 and a fixed signature, in order along the curve.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Piece {
    pub contact: Contact,
    pub signature: Vec<Contact>,
    /// Pull-offs per period on this piece.
    pub pull_offs: usize,
    pub points: Vec<ContinuedOrbit>,
    /// How the piece ends at its first and its last point.
    pub ends: [PieceEnd; 2],
}

/// The assembled curve.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct AdhesiveContinuation {
    pub pieces: Vec<Piece>,
    pub folds: Vec<Fold>,
    /// Located period doublings (a multiplier crosses −1); the period-2 branch is not followed.
    pub period_doublings: Vec<Fold>,
    pub grazings: Vec<Grazing>,
    pub notes: Vec<String>,
}

/// Settings of [`adhesive_continuation`].
#[derive(Debug, Clone)]
pub struct AdhesiveContinuationSettings {
    pub omega_min: f64,
    pub omega_max: f64,
    pub continuation: Settings,
    pub shooting: ShootingSettings,
    /// For the seeds' steady states.
    pub sweep: AdhesiveSweepSettings,
}

impl Default for AdhesiveContinuationSettings {
    fn default() -> Self {
        AdhesiveContinuationSettings {
            omega_min: 0.3,
            omega_max: 1.5,
            continuation: Settings { max_step: 0.03, max_turn: 0.1, min_step: 1e-6, ..Default::default() },
            shooting: ShootingSettings {
                options: crate::dynamics::shooting::default_options(),
                ..ShootingSettings::default()
            },
            sweep: AdhesiveSweepSettings::default(),
        }
    }
}

struct Seed {
    omega: f64,
    state: [f64; 2],
    contact: Contact,
}

fn end_of(e: Option<Error>, last: &Point, problem: &AdhesiveShooting) -> PieceEnd {
    match e {
        None => PieceEnd::Bound,
        Some(err) => {
            let margin = problem.orbit_signature([last.x[0], last.x[1]], last.lambda).map_or(f64::INFINITY, |r| r.1);
            if margin < GRAZING_MARGIN {
                PieceEnd::Grazing { omega: last.lambda, margin }
            } else {
                PieceEnd::Stopped { omega: last.lambda, reason: err.to_string() }
            }
        }
    }
}

impl AdhesiveContinuationSettings {
    fn validate(&self) -> Result<Settings> {
        let (lo, hi) = (self.omega_min, self.omega_max);
        require(lo.is_finite() && lo > 0.0, "omega_min", lo, "the lowest frequency must be finite and > 0")?;
        require(hi.is_finite() && hi > lo, "omega_max", hi, "the highest frequency must be finite and > omega_min")?;
        let s = Settings { lambda_range: (lo, hi), ..self.continuation.clone() };
        s.validate()?;
        Ok(s)
    }
}

/// Does the seed lie on a traced piece (same branch and signature, (Ω, x) within
/// 1e-3 (1 + |x|) of a chord between consecutive points; the chords of steps ≤ 0.03 turning
/// by ≤ 0.1 rad deviate from the curve by less than 4e-4)?
fn on_piece(pieces: &[Piece], seed: &Seed, signature: &[Contact]) -> bool {
    let z = [seed.omega, seed.state[0], seed.state[1]];
    let tol = 1e-3 * (1.0 + seed.state[0].hypot(seed.state[1]));
    pieces.iter().filter(|p| p.contact == seed.contact && p.signature == signature).any(|p| {
        p.points.windows(2).any(|w| {
            let (a, b) = (&w[0].orbit, &w[1].orbit);
            let pa = [a.omega, a.state[0], a.state[1]];
            let d: Vec<f64> = (0..3).map(|i| [b.omega, b.state[0], b.state[1]][i] - pa[i]).collect();
            let dd: f64 = d.iter().map(|v| v * v).sum();
            let t =
                if dd > 0.0 { ((0..3).map(|i| (z[i] - pa[i]) * d[i]).sum::<f64>() / dd).clamp(0.0, 1.0) } else { 0.0 };
            (0..3).map(|i| (z[i] - pa[i] - t * d[i]).powi(2)).sum::<f64>().sqrt() < tol
        })
    })
}

impl AdhesiveOscillator {
    fn continued(&self, p: &Point, problem: &AdhesiveShooting, piece: usize) -> Result<ContinuedOrbit> {
        let x = [p.x[0], p.x[1]];
        let a = self.at(p.lambda);
        let mut orbit = a.orbit_over_period(x, problem.contact, problem.options)?;
        let mu = p.multipliers.iter().map(|z| z.norm()).fold(0.0, f64::max);
        orbit.max_multiplier = mu;
        orbit.stable = p.stable;
        orbit.periodic = true;
        let margin = problem.orbit_signature(x, p.lambda)?.1;
        Ok(ContinuedOrbit {
            orbit,
            multipliers: [[p.multipliers[0].re, p.multipliers[0].im], [p.multipliers[1].re, p.multipliers[1].im]],
            grazing_margin: margin,
            piece,
        })
    }

    /// The steady state reached from (x, s) at Ω by the hybrid Poincaré map (None: none).
    fn seed_at(&self, omega: f64, x: [f64; 2], s: Contact, st: &AdhesiveContinuationSettings) -> Result<Option<Seed>> {
        let a = self.at(omega);
        let (xs, ss, _, steady) = adhesive_steady_state(&a, x, s, &st.sweep)?;
        if !steady {
            return Ok(None);
        }
        Ok(Some(Seed { omega, state: xs, contact: ss }))
    }
}

/// The attached equilibrium u_e (g_att(u_e) = 0, by bisection) and the linearised steady
/// state there, u = u_e + A cos(Ωτ − φ) with A = p̂/√((k − Ω²)² + (2ζΩ)²), k = g_att'(u_e),
/// tan φ = 2ζΩ/(k − Ω²), p̂ = p(0): a start near the small-amplitude attached orbit, which
/// the steady state from rest may miss where it coexists with a larger one.
fn linear_start(ao: &AdhesiveOscillator, omega: f64) -> Option<[f64; 2]> {
    let law = &ao.law;
    let g = |u: f64| law.force(Contact::Attached, u);
    let top = law.domain().1;
    let (mut lo, mut hi) = (law.pull_off(), 0.0f64.min(top));
    while g(hi) < 0.0 {
        hi = (2.0 * hi + 1.0).min(top);
        if hi >= top && g(hi) < 0.0 || hi > 1e6 {
            return None;
        }
    }
    if g(lo) > 0.0 {
        return None;
    }
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if g(mid) < 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let (ue, k) = (hi, law.stiffness(Contact::Attached, hi));
    let osc = ao.at(omega).oscillator;
    let (d, c) = (k - omega * omega, 2.0 * osc.damping_ratio * omega);
    let a = osc.forcing(0.0).abs() / d.hypot(c);
    let phi = c.atan2(d);
    let x = [ue + a * phi.cos(), a * omega * phi.sin()];
    (x[0].is_finite() && x[1].is_finite()).then_some(x)
}

/// A traced piece with its located bifurcations (point index, kind).
type TracedPiece = (Piece, Vec<(usize, BifurcationKind)>);

/// Trace one piece from a seed in both directions; None when the seed does not converge
/// or lies on a traced piece.
fn trace_piece(
    ao: &AdhesiveOscillator,
    seed: &Seed,
    pieces: &[Piece],
    s: &Settings,
    st: &AdhesiveContinuationSettings,
    exclude: Option<&[Contact]>,
) -> Result<Option<TracedPiece>> {
    let free =
        AdhesiveShooting { oscillator: ao, contact: seed.contact, signature: None, options: st.shooting.options };
    let x0 = DVector::from_vec(seed.state.to_vec());
    let Ok(first) = continuation::correct_at(&free, &x0, seed.omega, s) else { return Ok(None) };
    let Ok((signature, _)) = free.orbit_signature([first.x[0], first.x[1]], first.lambda) else { return Ok(None) };
    if exclude == Some(signature.as_slice()) {
        return Ok(None);
    }
    let at = Seed { omega: first.lambda, state: [first.x[0], first.x[1]], contact: seed.contact };
    if on_piece(pieces, &at, &signature) {
        return Ok(None);
    }
    let problem = AdhesiveShooting { signature: Some(signature.clone()), ..free };
    let index = pieces.len();
    let mut halves = Vec::new();
    for dir in [-1.0, 1.0] {
        let mut p = first.clone();
        if (p.tangent[2] > 0.0) != (dir > 0.0) {
            p.tangent = -p.tangent;
        }
        let (curve, stop) = continuation::trace_from(&problem, p, s);
        let end = end_of(stop, curve.points.last().unwrap_or(&first), &problem);
        halves.push((curve, end));
    }
    let (down, down_end) = halves.remove(0);
    let (up, up_end) = halves.remove(0);
    // The curve in order: the downward half reversed, then the upward half without its first point.
    let n_down = down.points.len();
    let mut points = Vec::new();
    for p in down.points.iter().rev().chain(up.points.iter().skip(1)) {
        points.push(ao.continued(p, &problem, index)?);
    }
    let mut bifurcations = Vec::new();
    for b in &down.bifurcations {
        bifurcations.push((n_down - 1 - b.point, b.kind));
    }
    for b in &up.bifurcations {
        bifurcations.push((n_down - 1 + b.point, b.kind));
    }
    let pull_offs = signature.iter().filter(|c| **c == Contact::Detached).count();
    Ok(Some((Piece { contact: seed.contact, signature, pull_offs, points, ends: [down_end, up_end] }, bifurcations)))
}

/// The curve over [Ω_min, Ω_max] (module doc).
pub fn adhesive_continuation(
    ao: &AdhesiveOscillator,
    st: &AdhesiveContinuationSettings,
) -> Result<AdhesiveContinuation> {
    let s = st.validate()?;
    let mut out = AdhesiveContinuation {
        pieces: Vec::new(),
        folds: Vec::new(),
        period_doublings: Vec::new(),
        grazings: Vec::new(),
        notes: Vec::new(),
    };
    let rest = ao.law.initial_state(0.0);
    let mut queue: Vec<(Seed, Option<Vec<Contact>>)> = Vec::new();
    for omega in [st.omega_min, st.omega_max] {
        let mut found = false;
        for x in [Some([0.0, 0.0]), linear_start(ao, omega)].into_iter().flatten() {
            if let Some(seed) = ao.seed_at(omega, x, if x == [0.0, 0.0] { rest } else { Contact::Attached }, st)? {
                queue.push((seed, None));
                found = true;
            }
        }
        if !found {
            out.notes.push(format!("no period-1 steady state from rest at Ω = {omega}"));
        }
    }
    queue.reverse();
    while let Some((seed, exclude)) = queue.pop() {
        if out.pieces.len() >= MAX_PIECES {
            out.notes.push(format!("stopped after {MAX_PIECES} pieces"));
            break;
        }
        let Some((piece, bifs)) = trace_piece(ao, &seed, &out.pieces, &s, st, exclude.as_deref())? else {
            continue;
        };
        let index = out.pieces.len();
        for (k, kind) in bifs {
            let o = &piece.points[k].orbit;
            match kind {
                BifurcationKind::Fold => out.folds.push(Fold { omega: o.omega, amplitude: o.amplitude, piece: index }),
                BifurcationKind::PeriodDoubling => {
                    out.period_doublings.push(Fold { omega: o.omega, amplitude: o.amplitude, piece: index })
                }
            }
        }
        // Restarts past the grazing ends.
        for (k, end) in piece.ends.iter().enumerate() {
            let p = if k == 0 { &piece.points[0] } else { piece.points.last().unwrap_or(&piece.points[0]) };
            match end {
                PieceEnd::Grazing { omega, margin } => {
                    out.grazings.push(Grazing {
                        omega: *omega,
                        amplitude: p.orbit.amplitude,
                        state: p.orbit.state,
                        margin: *margin,
                        piece: index,
                        stable: p.orbit.stable,
                    });
                    for side in [1.0, -1.0] {
                        let w = omega * (1.0 + side * 1e-3);
                        if w > st.omega_min && w < st.omega_max {
                            queue.push((
                                Seed { omega: w, state: p.orbit.state, contact: p.orbit.contact },
                                Some(piece.signature.clone()),
                            ));
                            if let Some(seed) = ao.seed_at(w, p.orbit.state, p.orbit.contact, st)? {
                                queue.push((seed, None));
                            }
                        }
                    }
                }
                PieceEnd::Stopped { omega, reason } => {
                    out.notes.push(format!("piece {index} stops at Ω = {omega:.6}: {reason}"));
                    // A switch crossing the section τ = 0 changes the branch there: restart
                    // from the same state on the other branch.
                    let other = match p.orbit.contact {
                        Contact::Attached => Contact::Detached,
                        Contact::Detached => Contact::Attached,
                    };
                    // At the crossing the switch sits on the section itself (τ ≈ 0), where
                    // neither branch closes the orbit: try 10⁻³ to either side as well, where
                    // the switch is clear of the section.
                    for w in [*omega, omega * (1.0 + 1e-3), omega * (1.0 - 1e-3)] {
                        if w > st.omega_min && w < st.omega_max {
                            queue.push((Seed { omega: w, state: p.orbit.state, contact: other }, None));
                        }
                    }
                }
                PieceEnd::Bound => {}
            }
        }
        out.pieces.push(piece);
    }
    if out.pieces.is_empty() {
        return Err(Error::NotConverged {
            method: "adhesive continuation".into(),
            detail: "no periodic orbit found to start from at Ω_min or Ω_max".into(),
        });
    }
    Ok(out)
}

/// The Ω hull of the set covered by `k` or more of `intervals`.
fn covered(intervals: &[[f64; 2]], k: usize) -> Option<[f64; 2]> {
    let mut cuts: Vec<f64> = intervals.iter().flat_map(|i| [i[0], i[1]]).collect();
    cuts.sort_by(f64::total_cmp);
    let mut hull: Option<[f64; 2]> = None;
    for w in cuts.windows(2) {
        let mid = 0.5 * (w[0] + w[1]);
        if w[1] > w[0] && intervals.iter().filter(|i| i[0] <= mid && mid <= i[1]).count() >= k {
            hull = Some(hull.map_or([w[0], w[1]], |h| [h[0].min(w[0]), h[1].max(w[1])]));
        }
    }
    hull
}

impl AdhesiveContinuation {
    /// The Ω intervals of the stable stretches of every piece (with their pull-offs).
    pub fn stable_intervals(&self) -> Vec<([f64; 2], usize)> {
        let mut out = Vec::new();
        for p in &self.pieces {
            let mut start: Option<f64> = None;
            let lo_hi = |a: f64, b: f64| ([a.min(b), a.max(b)], p.pull_offs);
            let mut prev = f64::NAN;
            for q in &p.points {
                match (q.orbit.stable, start) {
                    (true, None) => start = Some(q.orbit.omega),
                    (false, Some(s)) => {
                        out.push(lo_hi(s, prev));
                        start = None;
                    }
                    _ => {}
                }
                prev = q.orbit.omega;
            }
            if let Some(s) = start {
                out.push(lo_hi(s, prev));
            }
        }
        out
    }

    /// [Ω_lo, Ω_hi] of the frequencies with two or more stable period-1 orbits.
    pub fn bistable(&self) -> Option<[f64; 2]> {
        let iv: Vec<[f64; 2]> = self.stable_intervals().into_iter().map(|(i, _)| i).collect();
        covered(&iv, 2)
    }

    /// [Ω_lo, Ω_hi] of the frequencies with a stable orbit that pulls off (loses contact).
    pub fn contact_loss(&self) -> Option<[f64; 2]> {
        let iv: Vec<[f64; 2]> = self.stable_intervals().into_iter().filter(|(_, k)| *k > 0).map(|(i, _)| i).collect();
        covered(&iv, 1)
    }
}
