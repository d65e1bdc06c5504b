//! The contact oscillator with adhesion (docs/theory.md §3.1): the energy balance over a steady
//! cycle, a steady state with contact loss against an independent brute-force integration of the
//! two-branch law, the free vibration's closed forms, the tabulated law against the closed form
//! and the exact law, and bad tables.

mod common;

use common::two_branch_rk4::BruteForce;
use roughcontact::dynamics::adhesion::free::{adhesive_free_orbit, adhesive_u_max, equilibrium};
use roughcontact::dynamics::adhesion::periodic::{AdhesiveOrbit, ShootingSettings};
use roughcontact::dynamics::adhesion::sweep::{adhesive_steady_state, AdhesiveSweepSettings};
use roughcontact::dynamics::adhesion::table::TableLaw;
use roughcontact::dynamics::adhesion::{AdhesiveLaw, AdhesiveOscillator, Branches, ClosedForm, Contact};
use roughcontact::dynamics::model::{Excitation, Oscillator, Restoring};

const N: f64 = 1.5;
const GAMMA: f64 = 0.2;
const ETA: f64 = 0.3;

fn oscillator(n: f64, zeta: f64, force: f64, omega: f64) -> Oscillator {
    Oscillator {
        exponent: n,
        damping_ratio: zeta,
        excitation: Excitation::Force { amplitude: force },
        restoring: Restoring::Exact,
        omega,
    }
}

fn closed() -> AdhesiveLaw {
    AdhesiveLaw::closed(N, ClosedForm { gamma: GAMMA, eta: ETA }).unwrap()
}

/// The steady orbit from rest at the equilibrium, polished by shooting.
fn steady(ao: &AdhesiveOscillator) -> AdhesiveOrbit {
    let st = AdhesiveSweepSettings::default();
    let (x, s, _, ok) = adhesive_steady_state(ao, [0.0, 0.0], Contact::Attached, &st).unwrap();
    assert!(ok, "no steady state at Ω = {}", ao.oscillator.omega);
    ao.periodic_orbit(x, s, &ShootingSettings::default()).unwrap()
}

#[test]
fn energy_balance_over_a_steady_cycle_with_contact_loss() {
    // F̂ = 1, ζ = 0.1: one pull-off per period at Ω = 1 (short flight) and Ω = 0.8 (long flight).
    for omega in [1.0, 0.8] {
        let ao = AdhesiveOscillator::new(oscillator(N, 0.1, 1.0, omega), closed()).unwrap();
        let o = steady(&ao);
        assert!(o.periodic && o.stable, "{o:?}");
        assert_eq!(o.pull_offs, 1, "{o:?}");
        assert!(o.min < -1.0 - ETA, "the orbit must pull off: {o:?}");
        // Forcing work = viscous loss + one loop area γη (closed form), to 1e-6 relative.
        let lhs = o.forcing_work;
        let rhs = o.viscous_loss + GAMMA * ETA;
        assert!(((lhs - rhs) / lhs).abs() < 1e-6, "Ω = {omega}: W_f = {lhs}, D + γη = {rhs}");
        // The hysteresis loss is a visible part of the balance, not rounding.
        assert!(GAMMA * ETA / lhs > 0.01);
    }
    // Without a pull-off the loop is not run: W_f = D alone.
    let ao = AdhesiveOscillator::new(oscillator(N, 0.1, 0.5, 0.8), closed()).unwrap();
    let o = steady(&ao);
    assert_eq!(o.pull_offs, 0);
    assert!(((o.forcing_work - o.viscous_loss) / o.forcing_work).abs() < 1e-6, "{o:?}");
}

#[test]
fn steady_state_with_contact_loss_matches_brute_force_integration() {
    let (zeta, force, omega) = (0.1, 1.0, 1.0);
    let ao = AdhesiveOscillator::new(oscillator(N, zeta, force, omega), closed()).unwrap();
    let o = steady(&ao);
    assert_eq!(o.pull_offs, 1);
    let bf = BruteForce { n: N, gamma: GAMMA, eta: ETA, zeta, force, omega }.poincare(300, 4000);
    let (y, a) = bf[bf.len() - 1];
    let d = (y[0] - o.state[0]).hypot(y[1] - o.state[1]);
    assert_eq!(a, o.contact == Contact::Attached);
    assert!(d < 1e-6, "brute force {y:?} vs shooting {:?}: {d:e}", o.state);
    // The transient has died out in the brute force too (its last two periods agree).
    let (yp, _) = bf[bf.len() - 2];
    assert!((yp[0] - y[0]).hypot(yp[1] - y[1]) < 1e-9);
}

#[test]
fn free_vibration_closed_forms() {
    let law = closed();
    let ue = equilibrium(N, GAMMA);
    assert!(((1.0 + ue).powf(N) - (1.0 + N * GAMMA)).abs() < 1e-14);
    // Small amplitude about the shifted equilibrium: Ω₀ = √g'(u_e) = (1 + u_e)^((n-1)/2).
    let o = adhesive_free_orbit(&law, ue + 1e-4).unwrap();
    let linear = (1.0 + ue).powf((N - 1.0) / 2.0);
    assert!((o.omega0 - linear).abs() < 1e-7, "{} vs {linear}", o.omega0);
    assert!(!o.pull_off);
    // The adhesive u_max: just below it the orbit's lower turning point is the pull-off point
    // u_off = -1 - η and it stays attached; just above it the orbit pulls off.
    let um = adhesive_u_max(&law).unwrap();
    let below = adhesive_free_orbit(&law, um - 1e-7).unwrap();
    assert!(!below.pull_off && (below.u_low - (-1.0 - ETA)).abs() < 1e-4, "{below:?}");
    assert!(adhesive_free_orbit(&law, um + 1e-7).unwrap().pull_off);
    // Larger than the non-adhesive u_max = (n+1)^(1/n) - 1: the neck holds the orbit.
    assert!(um > (N + 1.0).powf(1.0 / N) - 1.0);
}

/// The closed form's static curves written as a table (W = 1, δ_s = 1): retract P_R(δ) from
/// δ_max down to the pull-off -η, approach 0 out of contact, jumping onto P_R at touch.
fn write_closed_form_table(path: &std::path::Path, m: usize) {
    let pr = |d: f64| d.max(0.0).powf(N) - N * GAMMA;
    let dmax = 4.0;
    let mut s = String::from("delta,force,branch\n");
    for k in 0..=m / 4 {
        let d = -0.6 + 0.6 * k as f64 / (m / 4) as f64;
        s += &format!("{d:e},0,approach\n");
    }
    for k in 1..=m {
        let d = dmax * (k as f64 / m as f64);
        s += &format!("{d:e},{:e},approach\n", pr(d));
    }
    for k in (0..=m).rev() {
        let d = dmax * (k as f64 / m as f64);
        s += &format!("{d:e},{:e},retract\n", pr(d));
    }
    for k in 1..=m / 4 {
        let d = -ETA * k as f64 / (m / 4) as f64;
        s += &format!("{d:e},{:e},retract\n", pr(d));
    }
    std::fs::write(path, s).unwrap();
}

#[test]
fn table_of_the_closed_form_reproduces_it() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("force.csv");
    write_closed_form_table(&path, 8000);
    let t = TableLaw::read(&path, N, 1.0).unwrap();
    // The table's δ_s is the adhesive static approach: P_R(δ_s) = W.
    let ds = (1.0 + N * GAMMA).powf(1.0 / N);
    assert!((t.static_approach - ds).abs() < 1e-12, "{}", t.static_approach);
    assert!(t.is_hysteretic());
    // Loop: the table's jump-in is its first contact row (δ = 5e-4), the pull-off at -η.
    assert!((t.loop_energy_joules() - GAMMA * N * ETA).abs() < 1e-3 * GAMMA * N * ETA, "{}", t.loop_energy_joules());
    assert!(((1.0 + t.pull_off()) * ds + ETA).abs() < 1e-12);
    // Same motion in the table's scales: L_t = δ_s, ω_t = ω_c/√L_t, so Ω_t = Ω_c √L_t and
    // ζ_t = ζ_c √L_t (m = n, W = 1 makes ω_c = 1); lengths compare as δ = (1 + u) L.
    let law = AdhesiveLaw { exponent: N, branches: Branches::Table(Box::new(t)) };
    let root = ds.sqrt();
    let c = steady(&AdhesiveOscillator::new(oscillator(N, 0.1, 1.0, 1.0), closed()).unwrap());
    let tb = steady(&AdhesiveOscillator::new(oscillator(N, 0.1 * root, 1.0, root), law).unwrap());
    assert_eq!(tb.pull_offs, 1);
    let (amp_c, amp_t) = (c.amplitude, tb.amplitude * ds);
    assert!(((amp_t - amp_c) / amp_c).abs() < 1e-4, "closed {amp_c} vs table {amp_t}");
    assert!((((1.0 + tb.min) * ds) - (1.0 + c.min)).abs() < 1e-4);
}

#[test]
fn table_of_the_power_law_is_the_exact_law_with_third_order_error() {
    // A non-adhesive static curve P = δ^n (W = 1, δ_s = 1): g(u) = (1/n)[(1+u)^n - 1], to the
    // PCHIP error, which falls like h³ on the smooth part (docs/theory.md §3.1).
    let dir = tempfile::tempdir().unwrap();
    let err = |m: usize| {
        let path = dir.path().join(format!("p{m}.csv"));
        let mut s = String::from("delta,force\n");
        for k in 1..=m {
            let d = 3.0 * k as f64 / m as f64;
            s += &format!("{d:e},{:e}\n", d.powf(N));
        }
        std::fs::write(&path, s).unwrap();
        let law =
            AdhesiveLaw { exponent: N, branches: Branches::Table(Box::new(TableLaw::read(&path, N, 1.0).unwrap())) };
        assert!(!law.pull_off().is_finite());
        (0..=400)
            .map(|j| -0.5 + 1.5 * j as f64 / 400.0)
            .map(|u| (law.force(Contact::Attached, u) - roughcontact::dynamics::restoring::exact_force(N, u)).abs())
            .fold(0.0, f64::max)
    };
    let (e1, e2) = (err(150), err(300));
    assert!(e1 < 1e-6 && (e1 / e2).log2() > 2.7, "{e1:e} {e2:e}");
}

#[test]
fn bad_tables_are_errors_naming_the_line() {
    let dir = tempfile::tempdir().unwrap();
    let write = |name: &str, text: &str| {
        let p = dir.path().join(name);
        std::fs::write(&p, text).unwrap();
        p
    };
    let p = write("a.csv", "delta,force,branch\n0,0,approach\n2,1,approach\n1,2,approach\n");
    let e = TableLaw::read(&p, N, 0.5).unwrap_err().to_string();
    assert!(e.contains(":4:") && e.contains("not monotone"), "{e}");
    let p = write("b.csv", "delta,force,branch\n0,0,approach\n2,1,sideways\n");
    let e = TableLaw::read(&p, N, 0.5).unwrap_err().to_string();
    assert!(e.contains(":3:") && e.contains("sideways"), "{e}");
    let p = write("c.csv", "delta,force\n1,1\n2,2\n");
    let e = TableLaw::read(&p, N, 5.0).unwrap_err().to_string();
    assert!(e.contains("below the static load"), "{e}");
    let p = write("d.csv", "delta,force,branch\n0,0,approach\n1,1,approach\n2,3,approach\n");
    let e = TableLaw::read(&p, N, 0.5).unwrap_err().to_string();
    assert!(e.contains("retract"), "{e}");
    let p = write("e.csv", "delta,force\n1,nan\n2,2\n");
    assert!(TableLaw::read(&p, N, 1.0).unwrap_err().to_string().contains("not a finite number"));
}
