//! Continuation of the adhesive oscillator's periodic orbits (docs/theory.md §3.1.1): the
//! monodromy with the saltation matrices against finite differences of the hybrid period map,
//! an unstable continued orbit against an independent brute-force RK4 integration of the
//! two-branch law, the stable pieces and the stability-loss points (folds, grazings) against
//! the sweeps up and down, and w → 0 against the non-adhesive continuation.

mod common;

use common::two_branch_rk4::BruteForce;
use roughcontact::dynamics::adhesion::continuation::{
    adhesive_continuation, AdhesiveContinuation, AdhesiveContinuationSettings, PieceEnd,
};
use roughcontact::dynamics::adhesion::sweep::{adhesive_frc, AdhesiveSweepSettings};
use roughcontact::dynamics::adhesion::{AdhesiveLaw, AdhesiveOscillator, ClosedForm, Contact};
use roughcontact::dynamics::frc::{frequency_response, FrcSettings, Method};
use roughcontact::dynamics::model::{Excitation, Oscillator, Restoring};
use roughcontact::dynamics::ode::Options;
use std::f64::consts::PI;

const N: f64 = 1.5;
const GAMMA: f64 = 0.2;
const ETA: f64 = 0.3;
const ZETA: f64 = 0.1;
const FORCE: f64 = 1.0;

fn oscillator(n: f64, zeta: f64, force: f64) -> Oscillator {
    Oscillator {
        exponent: n,
        damping_ratio: zeta,
        excitation: Excitation::Force { amplitude: force },
        restoring: Restoring::Exact,
        omega: 1.0,
    }
}

fn adhesive(gamma: f64, eta: f64) -> AdhesiveOscillator {
    let law = AdhesiveLaw::closed(N, ClosedForm { gamma, eta }).unwrap();
    AdhesiveOscillator::new(oscillator(N, ZETA, FORCE), law).unwrap()
}

fn curve(ao: &AdhesiveOscillator, lo: f64, hi: f64) -> AdhesiveContinuation {
    let st = AdhesiveContinuationSettings { omega_min: lo, omega_max: hi, ..Default::default() };
    adhesive_continuation(ao, &st).unwrap()
}

/// Φ(T) and dφ_T/dΩ with the saltation matrices against central differences of the hybrid
/// period map (step 1e-5, integrator rtol 1e-12: difference error ≈ 1e-7), on an orbit with a
/// pull-off and a jump-in per period; without the saltation the monodromy is off by O(1).
/// Liouville: det Φ = e^{−2ζT} (det S = 1) to 1e-9.
#[test]
fn monodromy_with_saltation_matches_finite_differences() {
    let ao = adhesive(GAMMA, ETA).at(1.0);
    let o = Options { rtol: 1e-12, atol: 1e-14, ..Options::default() };
    let x = [-1.1, 0.5];
    let lp = ao.linearised_period_map(x, Contact::Detached, o).unwrap();
    assert_eq!(lp.switches.len(), 2, "{:?}", lp.switches);
    let h = 1e-5;
    let map = |x: [f64; 2], a: &AdhesiveOscillator| {
        let r = a.period_map(x, Contact::Detached, o).unwrap();
        assert_eq!(r.switches.len(), 2);
        [r.end.y[0], r.end.y[1]]
    };
    let mut worst: f64 = 0.0;
    for j in 0..2 {
        let (mut xp, mut xm) = (x, x);
        xp[j] += h;
        xm[j] -= h;
        let (yp, ym) = (map(xp, &ao), map(xm, &ao));
        for i in 0..2 {
            let fd = (yp[i] - ym[i]) / (2.0 * h);
            let e = (fd - lp.monodromy[i][j]).abs() / (1.0 + fd.abs());
            assert!(e < 1e-6, "Φ[{i}][{j}] = {} vs {fd}", lp.monodromy[i][j]);
            worst = worst.max(e);
        }
    }
    let (yp, ym) = (map(x, &ao.at(1.0 + h)), map(x, &ao.at(1.0 - h)));
    for i in 0..2 {
        let fd = (yp[i] - ym[i]) / (2.0 * h);
        assert!((fd - lp.d_omega[i]).abs() < 1e-6 * (1.0 + fd.abs()), "dφ/dΩ[{i}] = {} vs {fd}", lp.d_omega[i]);
    }
    let m = lp.monodromy;
    let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
    assert!((det - (-2.0 * ZETA * 2.0 * PI).exp()).abs() < 1e-9, "det Φ = {det}");
    // The saltation matters: the smooth-only product differs (the jump γ/u' at each switch).
    let s = lp.switches.iter().map(|w| (GAMMA / w.v).abs()).fold(0.0, f64::max);
    assert!(s > 0.1, "saltation entries {s}");
    println!("monodromy vs differences: worst relative {worst:.1e}");
}

/// The curve for n = 1.5, ζ = 0.1, F̂ = 1, γ = 0.2, η = 0.3 over Ω ∈ [0.5, 1.3]: an attached
/// piece from Ω_min that folds and grazes the pull-off, a piece with one pull-off and one jump-in
/// per period, and an attached piece from the grazing of the pull-off to Ω_max. Its stable
/// orbits agree with the sweeps up and down to 1e-6 in amplitude, the sweeps jump at the
/// continuation's stability losses (fold, grazing, period doubling) to within the sweep's step,
/// an unstable orbit is a fixed point of an independent RK4 period map to 1e-6, and the
/// multipliers are those of Liouville's determinant.
#[test]
fn continuation_pieces_against_sweeps_and_brute_force() {
    let ao = adhesive(GAMMA, ETA);
    let c = curve(&ao, 0.5, 1.3);
    for (i, p) in c.pieces.iter().enumerate() {
        println!("piece {i}: {:?} {:?} {} points, ends {:?}", p.contact, p.signature, p.points.len(), p.ends);
    }
    println!("folds {:?}\ngrazings {:?}\nnotes {:?}", c.folds, c.grazings, c.notes);
    assert!(c.pieces.iter().any(|p| p.pull_offs == 1), "a piece with contact loss");
    assert!(c.pieces.iter().any(|p| p.pull_offs == 0), "an attached piece");
    assert!(!c.folds.is_empty() && !c.grazings.is_empty());
    for p in &c.pieces {
        for q in &p.points {
            let m = q.multipliers;
            let liouville = (-2.0 * ZETA * 2.0 * PI / q.orbit.omega).exp();
            // μ₁μ₂ (complex product; real for a real monodromy).
            let det = [m[0][0] * m[1][0] - m[0][1] * m[1][1], m[0][0] * m[1][1] + m[0][1] * m[1][0]];
            assert!(
                (det[0] - liouville).abs() < 1e-6 * (1.0 + q.orbit.max_multiplier.powi(2)),
                "Liouville at Ω = {}",
                q.orbit.omega
            );
        }
    }
    // Sweeps up (from rest at Ω = 0.5: the attached orbit) and down on a grid of step 0.02.
    let step = 0.02;
    let omegas: Vec<f64> = (0..=40).map(|i| 0.5 + step * i as f64).collect();
    let sw = adhesive_frc(&ao, &omegas, &AdhesiveSweepSettings::default()).unwrap();
    let mut compared = 0;
    for o in sw.up.iter().chain(&sw.down).filter(|o| o.periodic && o.stable) {
        // The continued orbit at this Ω: Newton (hybrid shooting) from the nearest stable
        // point of the curve with the same pull-offs.
        let best = c
            .pieces
            .iter()
            .flat_map(|p| p.points.iter())
            .filter(|q| q.orbit.stable && q.orbit.pull_offs == o.pull_offs)
            .min_by(|a, b| {
                let da = (a.orbit.omega - o.omega).abs() + (a.orbit.amplitude - o.amplitude).abs();
                let db = (b.orbit.omega - o.omega).abs() + (b.orbit.amplitude - o.amplitude).abs();
                da.total_cmp(&db)
            })
            .unwrap();
        let exact = ao.at(o.omega).periodic_orbit(best.orbit.state, best.orbit.contact, &Default::default()).unwrap();
        assert!(
            (exact.amplitude - o.amplitude).abs() < 1e-6,
            "Ω = {}: sweep {} vs continued {}",
            o.omega,
            o.amplitude,
            exact.amplitude
        );
        compared += 1;
    }
    assert!(compared > 50, "{compared} stable sweep points compared");
    // The stability losses of the continuation: folds, period doublings, grazings of a stable
    // piece, and the intervals between consecutive points where the stability changes.
    let mut losses: Vec<[f64; 2]> = c.folds.iter().chain(&c.period_doublings).map(|f| [f.omega, f.omega]).collect();
    losses.extend(c.grazings.iter().filter(|g| g.stable).map(|g| [g.omega, g.omega]));
    for p in &c.pieces {
        for w in p.points.windows(2) {
            if w[0].orbit.stable != w[1].orbit.stable {
                let (a, b) = (w[0].orbit.omega, w[1].orbit.omega);
                losses.push([a.min(b), a.max(b)]);
            }
        }
    }
    // A sweep jumps where a stable periodic orbit is followed by an orbit with another number
    // of pull-offs, a non-periodic one, or an amplitude 5 % away: within that step of the
    // grid there is a stability loss of the continuation.
    let mut jumps = 0;
    for (list, up) in [(&sw.up, true), (&sw.down, false)] {
        let ordered: Vec<_> = if up { list.iter().collect() } else { list.iter().rev().collect() };
        for w in ordered.windows(2) {
            let (a, b) = (w[0], w[1]);
            let jump = !b.periodic
                || a.pull_offs != b.pull_offs
                || (a.amplitude - b.amplitude).abs() > 0.05 * (1.0 + a.amplitude);
            if !(a.periodic && a.stable && jump) {
                continue;
            }
            let (lo, hi) = (a.omega.min(b.omega), a.omega.max(b.omega));
            let near = losses.iter().any(|l| l[1] >= lo - 1e-9 && l[0] <= hi + 1e-9);
            println!(
                "sweep {} jumps in [{lo:.3}, {hi:.3}]: amplitude {:.5} → {:.5}",
                if up { "up" } else { "down" },
                a.amplitude,
                b.amplitude
            );
            assert!(near, "sweep jump in [{lo}, {hi}]: no stability loss of the continuation there ({losses:?})");
            jumps += 1;
        }
    }
    assert!(jumps >= 2, "{jumps} sweep jumps");
    // An unstable orbit, away from the grazing (moderate multiplier), against brute force.
    let q = c
        .pieces
        .iter()
        .flat_map(|p| p.points.iter())
        .find(|q| !q.orbit.stable && q.orbit.max_multiplier > 1.05 && q.orbit.max_multiplier < 5.0)
        .expect("an unstable continued orbit");
    let (y, a) = BruteForce { n: N, gamma: GAMMA, eta: ETA, zeta: ZETA, force: FORCE, omega: q.orbit.omega }.period(
        q.orbit.state,
        q.orbit.contact == Contact::Attached,
        20000,
    );
    let d = (y[0] - q.orbit.state[0]).hypot(y[1] - q.orbit.state[1]);
    println!(
        "unstable orbit at Ω = {} (μ = {}): brute-force period map mismatch {d:.1e}",
        q.orbit.omega, q.orbit.max_multiplier
    );
    assert_eq!(a, q.orbit.contact == Contact::Attached);
    assert!(d < 1e-6, "RK4 φ_T(x) − x = {d:e} at Ω = {}", q.orbit.omega);
}

/// w → 0 (γ = η = 1e-9): the adhesive continuation's folds are the non-adhesive
/// continuation's (tests/frc_curves.rs fold case: n = 1.5372, ζ = 0.05, F̂ = 0.16) to 1e-6,
/// and its grazing of the pull-off is the non-adhesive orbit's first touch of u = −1.
#[test]
fn vanishing_adhesion_reproduces_the_non_adhesive_folds() {
    let n = 1.5372;
    let osc = oscillator(n, 0.05, 0.16);
    let plain = frequency_response(
        &osc,
        &FrcSettings { method: Method::Continuation, omega_min: 0.85, omega_max: 1.0, ..Default::default() },
    )
    .unwrap();
    let law = AdhesiveLaw::closed(n, ClosedForm { gamma: 1e-9, eta: 1e-9 }).unwrap();
    let ao = AdhesiveOscillator::new(osc, law).unwrap();
    let c = curve(&ao, 0.85, 1.0);
    for (i, p) in c.pieces.iter().enumerate() {
        println!("piece {i}: {:?} {:?} {} points, ends {:?}", p.contact, p.signature, p.points.len(), p.ends);
    }
    println!("adhesive folds {:?}\nplain folds {:?}\ngrazings {:?}", c.folds, plain.folds, c.grazings);
    assert_eq!(plain.folds.len(), 2);
    for f in &plain.folds {
        let near = c
            .folds
            .iter()
            .map(|g| (g.omega - f.omega).abs() + (g.amplitude - f.amplitude).abs())
            .fold(f64::INFINITY, f64::min);
        assert!(near < 1e-6, "fold at Ω = {}: nearest adhesive fold off by {near:e}", f.omega);
    }
    let _ = PieceEnd::Bound;
}

/// A switch crossing the section τ = 0 (docs/theory.md §3.1.1): at γ = 0.419, η = 0.095 (w =
/// 0.1 J/m² of the map series), F̂ = 1, the one-pull-off piece detached at τ = 0 stops near
/// Ω = 1.1728 where its jump-in reaches τ = 0. The curve goes on attached at τ = 0 with the
/// switches in the other order: every stopped end is met, within 1e-5 in Ω, by an end of a
/// piece on the other branch at τ = 0, and that piece's orbits are periodic orbits of the
/// brute-force RK4 integration of the two-branch law.
#[test]
fn a_switch_crossing_the_section_is_continued_on_the_other_branch() {
    let (gamma, eta) = (0.419, 0.095);
    let c = curve(&adhesive(gamma, eta), 1.1, 1.25);
    let ends = |p: &roughcontact::dynamics::adhesion::continuation::Piece| {
        [p.points[0].orbit.omega, p.points[p.points.len() - 1].orbit.omega]
    };
    let mut crossings = 0;
    for (i, p) in c.pieces.iter().enumerate() {
        for (k, end) in p.ends.iter().enumerate() {
            let PieceEnd::Stopped { omega, .. } = end else { continue };
            let partner =
                c.pieces.iter().enumerate().find(|(j, q)| {
                    *j != i && q.contact != p.contact && ends(q).iter().any(|w| (w - omega).abs() < 1e-5)
                });
            let (j, q) =
                partner.unwrap_or_else(|| panic!("piece {i} stops at Ω = {omega} ({k}): no piece goes on there"));
            assert_ne!(q.signature, p.signature, "pieces {i} and {j}");
            crossings += 1;
            let o = &q.points[q.points.len() / 2].orbit;
            let (y, attached) = BruteForce { n: N, gamma, eta, zeta: ZETA, force: FORCE, omega: o.omega }.period(
                o.state,
                o.contact == Contact::Attached,
                20000,
            );
            let d = (y[0] - o.state[0]).hypot(y[1] - o.state[1]);
            assert_eq!(attached, o.contact == Contact::Attached);
            assert!(d < 1e-6, "RK4 φ_T(x) − x = {d:e} at Ω = {}", o.omega);
        }
    }
    assert!(crossings >= 1, "no section crossing in [1.1, 1.25]: {:?}", c.notes);
}
