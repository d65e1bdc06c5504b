//! The Dormand-Prince 5(4) integrator on the contact oscillator: energy conservation, measured
//! convergence order (with and without restarts at the contact-loss kink), closed forms.

use roughcontact::dynamics::free::orbit;
use roughcontact::dynamics::model::{Excitation, Oscillator, Restoring};
use roughcontact::dynamics::ode::{Direction, Dopri5, Event, Options};
use roughcontact::dynamics::samples::linear_forced;
use roughcontact::fit::convergence_order;
use roughcontact::reference::oscillator::u_max;

fn free(n: f64) -> Oscillator {
    Oscillator {
        exponent: n,
        damping_ratio: 0.0,
        excitation: Excitation::Force { amplitude: 0.0 },
        restoring: Restoring::Exact,
        omega: 1.0,
    }
}

fn contact_event<'a>() -> Event<'a> {
    Event::new(|_t, y: &[f64]| y[0] + 1.0, Direction::Both).switching()
}

#[test]
fn energy_is_conserved_to_the_tolerance() {
    // Undamped, unforced: E = u'²/2 + V(u) is constant. Over 20 periods the largest relative
    // drift is a fixed multiple of rtol, for rtol from 1e-8 to 1e-11: ≤ 100 rtol in contact
    // (measured 30-42 rtol), ≤ 1000 rtol with 40 contact losses and re-contacts (measured
    // 80-550 rtol with restarts at u = -1; straddling steps gave up to 7500 rtol).
    for rtol in [1e-8, 1e-11] {
        for (n, u0) in [(1.5372, 0.5), (2.1092, -0.9), (1.5372, u_max(1.5372) + 0.3), (0.6914, u_max(0.6914) + 0.3)] {
            let osc = free(n);
            let o = orbit(n, u0).unwrap();
            let times: Vec<f64> = (1..=400).map(|k| k as f64 * 20.0 * o.period / 400.0).collect();
            let sol = Dopri5::new(Options { rtol, atol: rtol * 1e-2, ..Default::default() })
                .with_event(contact_event())
                .with_stop_times(times)
                .solve(&osc, 0.0, &[u0, 0.0], 20.0 * o.period)
                .unwrap();
            let e0 = osc.potential(u0);
            let drift =
                sol.stops.iter().map(|(_, y)| (0.5 * y[1] * y[1] + osc.potential(y[0]) - e0).abs()).fold(0.0, f64::max);
            let bound = if o.contact_loss { 1000.0 } else { 100.0 } * rtol;
            assert!(drift / e0 < bound, "n = {n}, u0 = {u0}, rtol = {rtol:e}: relative drift {:e}", drift / e0);
            assert_eq!(sol.stops.len(), 400);
            assert_eq!(sol.events.len(), if o.contact_loss { 40 } else { 0 }, "n = {n}, u0 = {u0}, rtol = {rtol:e}");
        }
    }
}

/// Global error at τ = 10 of fixed steps h against an rtol = 1e-13 reference.
fn fixed_step_errors(n: f64, u0: f64, switching: bool) -> Vec<(f64, f64)> {
    let osc = free(n);
    let t_end = 10.0;
    let ev = || if switching { contact_event() } else { Event::new(|_t, y: &[f64]| y[0] + 1.0, Direction::Both) };
    let reference = Dopri5::new(Options { rtol: 1e-13, atol: 1e-15, ..Default::default() })
        .with_event(contact_event())
        .solve(&osc, 0.0, &[u0, 0.0], t_end)
        .unwrap();
    [40, 56, 80, 113, 160]
        .iter()
        .map(|&steps| {
            let h = t_end / steps as f64;
            let sol = Dopri5::new(Options { fixed_step: Some(h), ..Default::default() })
                .with_event(ev())
                .solve(&osc, 0.0, &[u0, 0.0], t_end)
                .unwrap();
            (h, (sol.y[0] - reference.y[0]).abs().max((sol.y[1] - reference.y[1]).abs()))
        })
        .collect()
}

#[test]
fn measured_order_is_five() {
    // Smooth orbit in contact: the 5th-order solution converges as h^5 (|p - 5| < 0.3).
    let p = convergence_order(&fixed_step_errors(1.5372, 0.5, false)).unwrap();
    assert!((p - 5.0).abs() < 0.3, "order in contact: {p}");
    // With contact loss, steps restarting exactly at u = -1 keep order 5 when the law is smooth
    // enough there (n = 2.1092; measured 5.04 with restarts).
    let p = convergence_order(&fixed_step_errors(2.1092, u_max(2.1092) + 0.3, true)).unwrap();
    assert!((p - 5.0).abs() < 0.3, "order with restarts at u = -1, n = 2.1092: {p}");
    // For n < 1 the solution itself is only C^2 at contact loss (u'' ∝ (1+u)^n, g' singular):
    // with fixed steps no method keeps order 5 there (measured ≈ 1.2, for n = 1.5372 ≈ 2.7), so
    // adaptive steps are the remedy: they reach the requested tolerance (checked below).
}

#[test]
fn adaptive_steps_reach_tolerance_through_singular_contact_loss() {
    // n = 0.6914 (thesis Table 2.2), orbit with contact loss; reference at rtol = 1e-13.
    let (n, u0, t_end) = (0.6914, u_max(0.6914) + 0.3, 10.0);
    let osc = free(n);
    let run = |rtol: f64| {
        Dopri5::new(Options { rtol, atol: rtol * 1e-2, ..Default::default() })
            .with_event(contact_event())
            .solve(&osc, 0.0, &[u0, 0.0], t_end)
            .unwrap()
    };
    let reference = run(1e-13);
    assert!(reference.events.len() >= 2, "contact loss and re-contact located");
    for rtol in [1e-6, 1e-8, 1e-10] {
        let y = run(rtol).y;
        let err = (y[0] - reference.y[0]).abs().max((y[1] - reference.y[1]).abs());
        assert!(err < 100.0 * rtol, "rtol = {rtol:e}: error {err:e}");
    }
}

#[test]
fn damped_linear_oscillator_matches_closed_form() {
    // n = 1, Model I: u'' + 2ζu' + u = F̂ cos(Ωτ); reference::oscillator::LinearOscillator.
    let s = linear_forced();
    let l = s.oscillator;
    let osc = s.model();
    let stops: Vec<f64> = (1..=50).map(|k| k as f64 * s.t_end / 50.0).collect();
    let sol = Dopri5::new(Options { rtol: 1e-11, atol: 1e-13, ..Default::default() })
        .with_stop_times(stops)
        .solve(&osc, 0.0, &[s.u0, s.v0], s.t_end)
        .unwrap();
    for (t, y) in &sol.stops {
        let (u, v) = l.solution(s.u0, s.v0, *t);
        assert!((y[0] - u).abs() < 1e-9 && (y[1] - v).abs() < 1e-9, "τ = {t}: {:e}", y[0] - u);
    }
}

#[test]
fn hard_integration_inputs_error_cleanly() {
    let osc = free(1.5);
    let solver = Dopri5::new(Options::default());
    assert!(solver.solve(&osc, 0.0, &[f64::NAN, 0.0], 1.0).unwrap_err().to_string().contains("y0[0]"));
    assert!(solver.solve(&osc, 1.0, &[0.1, 0.0], 0.5).unwrap_err().to_string().contains("t_end"));
    let bad = Dopri5::new(Options { rtol: -1.0, ..Default::default() });
    assert!(bad.solve(&osc, 0.0, &[0.1, 0.0], 1.0).unwrap_err().to_string().contains("rtol"));
    // A finite-time blow-up y' = y² from y = 1 (singular at t = 1): an error, not a hang or NaN.
    let blow = |_t: f64, y: &[f64], dy: &mut [f64]| dy[0] = y[0] * y[0];
    assert!(Dopri5::new(Options { max_steps: 100_000, ..Default::default() }).solve(&blow, 0.0, &[1.0], 2.0).is_err());
}

#[test]
fn contact_loss_located_and_restarted_exactly() {
    // n = 1 from u₀ = 2 at rest: u = 2 cos τ in contact, so contact is lost at τ* = 2π/3 with
    // u' = -√3; then the flight u'' = 1 lasts 2√3 and contact resumes at τ* + 2√3.
    let osc = free(1.0);
    let sol = Dopri5::new(Options { rtol: 1e-12, atol: 1e-14, ..Default::default() })
        .with_event(contact_event())
        .solve(&osc, 0.0, &[2.0, 0.0], 6.0)
        .unwrap();
    assert_eq!(sol.events.len(), 2);
    let (loss, land) = (&sol.events[0], &sol.events[1]);
    let t_loss = 2.0 * std::f64::consts::PI / 3.0;
    assert!(!loss.rising && land.rising);
    assert!((loss.t - t_loss).abs() < 1e-11, "{:e}", loss.t - t_loss);
    assert!((loss.y[0] + 1.0).abs() < 1e-12 && (loss.y[1] + 3f64.sqrt()).abs() < 1e-11);
    assert!((land.t - (t_loss + 2.0 * 3f64.sqrt())).abs() < 1e-10);
    assert!((land.y[1] - 3f64.sqrt()).abs() < 1e-10);
}
